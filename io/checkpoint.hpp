#pragma once
// Checkpoint container: a versioned binary file of named sections, each with its length and a
// CRC-32, closed by an end marker and a CRC of the whole file. A truncated or corrupted file is
// refused before anything is loaded (InputError, exit 2); a file from another format version or
// another contact-law table is refused with a message saying which.
//
// Layout (little-endian):
//   "RYUDOCKP" | u32 format | str program_version | str law_table | u32 sections
//   per section: str name | u64 bytes | bytes | u32 crc32(bytes)
//   "END!" | u32 crc32(everything before)
// str = u32 length + bytes.
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <type_traits>
#include <vector>

namespace ryudo::io {

// Format 2: a run's checkpoint also carries the case's geometry and file motion (section "inputs")
// and the case text as the run read it. The container is that of format 1, which parse_checkpoint
// still reads; a run refuses a format-1 checkpoint, saying so (coupling/pipeline.cpp): it lacks both.
inline constexpr std::uint32_t kCheckpointFormat = 2;

std::uint32_t crc32(const void* data, std::size_t n, std::uint32_t crc = 0);
// A file's identity for "has it changed": "fnv1a64:<16 hex digits>:<bytes>".
std::string digest(const std::string& bytes);

// A growing byte buffer with typed appends (one section's payload).
class ByteWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* p = reinterpret_cast<const char*>(&v);
    buf_.append(p, sizeof(T));
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<std::uint64_t>(v.size());
    const auto* p = reinterpret_cast<const char*>(v.data());
    buf_.append(p, v.size() * sizeof(T));
  }
  void put_string(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    buf_.append(s);
  }
  void put_bytes(const char* p, std::size_t n) { buf_.append(p, n); }
  void reserve(std::size_t n) { buf_.reserve(n); }
  const std::string& bytes() const { return buf_; }
  std::string take() { return std::move(buf_); }  // the bytes, moved out (the writer is empty after it)

 private:
  std::string buf_;
};

// Reads what a ByteWriter wrote; every read is bounds-checked (InputError on overrun).
class ByteReader {
 public:
  ByteReader(const std::string& bytes, std::string context) : b_(bytes), ctx_(std::move(context)) {}
  template <class T>
  T get() {
    static_assert(std::is_trivially_copyable_v<T>);
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::uint64_t max_count = (1ull << 34)) {
    const auto n = get<std::uint64_t>();
    if (n > max_count || n * sizeof(T) > b_.size() - pos_) fail("array length " + std::to_string(n) + " exceeds the data");
    std::vector<T> v(n);
    if (n) std::memcpy(v.data(), b_.data() + pos_, n * sizeof(T));
    pos_ += n * sizeof(T);
    return v;
  }
  std::string get_string();
  bool done() const { return pos_ == b_.size(); }
  std::size_t left() const { return b_.size() - pos_; }  // bytes not read yet
  [[noreturn]] void fail(const std::string& what) const;

 private:
  void need(std::size_t n) const {
    if (n > b_.size() - pos_) fail("unexpected end of data");
  }
  const std::string& b_;
  std::string ctx_;
  std::size_t pos_ = 0;
};

struct Checkpoint {
  std::uint32_t format = kCheckpointFormat;
  std::string program_version;
  std::string law_table;                       // the contact-law registry's signature
  std::map<std::string, std::string> sections; // name → payload
};

// Writes atomically (temporary name, fsync, rename).
void write_checkpoint(const std::filesystem::path& path, const Checkpoint& cp);
// Reads and verifies everything first. `expected_law_table` non-empty: a different table is refused.
Checkpoint read_checkpoint(const std::filesystem::path& path, const std::string& expected_law_table = "");
Checkpoint parse_checkpoint(const std::string& bytes, const std::string& name, const std::string& expected_law_table = "");

}  // namespace ryudo::io
