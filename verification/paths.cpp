#include "verification/paths.hpp"

#include <cstdlib>

#include "core/error.hpp"
#include "io/paths.hpp"

#ifndef RYUDO_SOURCE_ROOT
#define RYUDO_SOURCE_ROOT ""
#endif

namespace ryudo::verification {

namespace fs = std::filesystem;

fs::path project_root() {
  const char* e = std::getenv("RYUDO_ROOT");
  if (e && *e) {
    if (!fs::is_directory(fs::path(e) / "cases"))
      throw InputError("", "RYUDO_ROOT", "'" + std::string(e) + "' holds no cases/ folder",
                       "the path of a ryudo checkout or install (the folder holding cases/)");
    return e;
  }
  if (const fs::path d = io::install_data_dir(); !d.empty()) return d;  // an installed ryudo: its share/ryudo
  const fs::path src = RYUDO_SOURCE_ROOT;
  if (!src.empty() && fs::is_directory(src / "cases")) return src;
  throw InputError("", "RYUDO_ROOT",
                   "the project's cases were not found: RYUDO_ROOT is unset and the source tree this binary was built "
                   "from (" + (src.empty() ? std::string("unknown") : src.string()) + ") holds no cases/ folder",
                   "RYUDO_ROOT=/path/to/ryudo (the folder holding cases/)");
}

fs::path project_file(const std::string& rel) { return project_root() / rel; }

fs::path out_root() {
  const char* e = std::getenv("RYUDO_OUT");
  return e && *e ? fs::path(e) : fs::path("out");
}

}  // namespace ryudo::verification
