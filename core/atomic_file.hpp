#pragma once
// Atomic file writes: write to a temporary name in the same folder, fsync, rename.
#include <filesystem>
#include <string>
#include <string_view>

namespace ryudo {

// Writes `content` to `path` atomically (creating parent folders). Throws ryudo::Error on failure.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Streams content into a temporary file, then commits it by rename. Destroyed uncommitted, the
// temporary is removed and `path` is untouched.
class AtomicFile {
 public:
  explicit AtomicFile(std::filesystem::path path);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;
  void write(std::string_view bytes);
  void commit();

 private:
  std::filesystem::path path_, tmp_;
  int fd_ = -1;
};

std::string read_file(const std::filesystem::path& path);

}  // namespace ryudo
