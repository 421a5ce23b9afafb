// ryudo report OUT_DIR: figures and report.md for one run folder, by /usr/bin/python3 tools/report.py OUT_DIR.
// tools/report.py is found as app/python_tool.hpp describes ($RYUDO_TOOLS, <executable>/../tools, the source tree).
#include <fmt/format.h>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/python_tool.hpp"
#include "core/error.hpp"

namespace {
namespace fs = std::filesystem;

struct Opts {
  std::string dir;
  std::string python = "/usr/bin/python3";
} o;

ryudo::app::CommandRegistrar reg("report", [](CLI::App& root) {
  auto* sub = root.add_subcommand("report", "figures (OUT_DIR/png/) and OUT_DIR/report.md for a run folder OUT/<name>/");
  sub->add_option("out_dir", o.dir, "run folder written by `ryudo run` (holds summary.json)")->required();
  return []() -> int {
    if (!fs::exists(fs::path(o.dir) / "summary.json"))
      throw ryudo::InputError(o.dir, "summary.json", "no summary.json in the folder",
                              "a run folder OUT/<name>/ written by `ryudo run`");
    return ryudo::app::run_python(o.python, ryudo::app::find_tool_script("report.py"), {o.dir},
                                  "/usr/bin/python3 with numpy, matplotlib, meshio");
  };
});
}  // namespace
