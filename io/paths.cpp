#include "io/paths.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include "core/error.hpp"

#ifndef RYUDO_SOURCE_ROOT
#define RYUDO_SOURCE_ROOT "."
#endif

#ifndef RYUDO_DATA_FROM_BIN
#define RYUDO_DATA_FROM_BIN "../share/ryudo"
#endif

namespace ryudo::io {

std::filesystem::path install_data_dir() {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const fs::path d = (exe.parent_path() / RYUDO_DATA_FROM_BIN).lexically_normal();
  return fs::is_directory(d / "cases", ec) ? d : fs::path();
}

std::filesystem::path shared_root() {
  namespace fs = std::filesystem;
  if (const char* e = std::getenv("RYUDO_SHARED"); e && *e) {
    fs::path p(e);
    if (!fs::is_directory(p))
      throw InputError("", "RYUDO_SHARED", "'" + p.string() + "' is not a folder",
                       "the path of the shared data folder (holding data/ and bench/)");
    return p;
  }
  std::vector<fs::path> dirs = {fs::path(RYUDO_SOURCE_ROOT) / ".." / "shared", fs::current_path() / ".." / "shared",
                                fs::path(RYUDO_SOURCE_ROOT) / "shared"};
  if (const fs::path d = install_data_dir(); !d.empty()) dirs.push_back(d / "shared");
  for (const fs::path& p : dirs)
    if (fs::is_directory(p / "data")) return fs::weakly_canonical(p);
  throw InputError("", "RYUDO_SHARED",
                   "the shared data folder was not found (RYUDO_SHARED is unset, no 'shared' folder "
                   "lies beside the checkout and the checkout's own shared/ copy is missing)",
                   "RYUDO_SHARED=/path/to/shared");
}

std::filesystem::path resolve_path(const std::string& text, const std::filesystem::path& base_dir) {
  static const std::string k1 = "${RYUDO_SHARED}", k2 = "shared:";
  if (text.rfind(k1, 0) == 0) {
    std::string rest = text.substr(k1.size());
    while (!rest.empty() && rest[0] == '/') rest.erase(0, 1);
    return shared_root() / rest;
  }
  if (text.rfind(k2, 0) == 0) return shared_root() / text.substr(k2.size());
  std::filesystem::path p(text);
  return p.is_absolute() ? p : base_dir / p;
}

std::string read_input_file(const std::filesystem::path& file, const std::string& what, std::uintmax_t max_bytes,
                            const std::string& expected) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (ec || !fs::exists(st)) throw InputError(file.string(), "", "the " + what + " does not exist", expected);
  if (fs::is_directory(st)) throw InputError(file.string(), "", "is a folder, not a " + what, expected);
  if (!fs::is_regular_file(st))
    throw InputError(file.string(), "", std::string("is not a regular file (") +
                                            (fs::is_fifo(st) ? "a FIFO" : fs::is_character_file(st) || fs::is_block_file(st) ? "a device" :
                                             fs::is_socket(st) ? "a socket" : "not a plain file") + ")",
                     expected + ", a regular file");
  const auto size = fs::file_size(file, ec);
  if (ec) throw InputError(file.string(), "", "its size cannot be read (" + ec.message() + ")", expected);
  if (size > max_bytes)
    throw InputError(file.string(), "", fmt::format("is {} bytes, larger than the {} MiB a {} may be", size, max_bytes >> 20, what),
                     expected + " of at most " + std::to_string(max_bytes >> 20) + " MiB");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the " + what, "a readable " + what);
  std::string out(static_cast<size_t>(size), '\0');
  in.read(out.data(), static_cast<std::streamsize>(size));
  out.resize(static_cast<size_t>(in.gcount()));
  if (in.bad()) throw InputError(file.string(), "", "cannot read the " + what, "a readable " + what);
  return out;
}

}  // namespace ryudo::io
