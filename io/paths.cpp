#include "io/paths.hpp"

#include <cstdlib>

#include "core/error.hpp"

#ifndef RYUDO_SOURCE_ROOT
#define RYUDO_SOURCE_ROOT "."
#endif

namespace ryudo::io {

std::filesystem::path shared_root() {
  namespace fs = std::filesystem;
  if (const char* e = std::getenv("RYUDO_SHARED"); e && *e) {
    fs::path p(e);
    if (!fs::is_directory(p))
      throw InputError("", "RYUDO_SHARED", "'" + p.string() + "' is not a folder",
                       "the path of the shared data folder (holding data/ and bench/)");
    return p;
  }
  for (fs::path p : {fs::path(RYUDO_SOURCE_ROOT) / ".." / "shared", fs::current_path() / ".." / "shared",
                     fs::path(RYUDO_SOURCE_ROOT) / "shared"})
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

}  // namespace ryudo::io
