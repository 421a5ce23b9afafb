// ryudo compare RUN_DIR... [-o OUT]: one table (OUT.md) and one figure (OUT.png) across runs — the
// countermeasure study — by /usr/bin/python3 tools/compare.py, found as app/python_tool.hpp describes.
#include <cstdio>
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
  std::vector<std::string> dirs;
  std::string out;
  std::string python = "/usr/bin/python3";
} o;

ryudo::app::CommandRegistrar reg("compare", [](CLI::App& root) {
  auto* sub = root.add_subcommand(
      "compare", "one table (OUT.md) and one figure (OUT.png) across run folders: settlement/H, pile top, pile stress vs "
                 "SKY400/SKY490, Table 4 class, liquefied area");
  sub->add_option("run_dirs", o.dirs, "run folders OUT/<name>/ written by `ryudo run` (each holds summary.json)")->required();
  sub->add_option("-o,--output", o.out, "output path without extension (default: <parent of the first run>/compare)");
  return []() -> int {
    for (const auto& d : o.dirs)
      if (!fs::exists(fs::path(d) / "summary.json"))
        throw ryudo::InputError(d, "summary.json", "no summary.json in the folder", "a run folder OUT/<name>/ written by `ryudo run`");
    std::vector<std::string> args = o.dirs;
    if (!o.out.empty()) args.insert(args.end(), {"-o", o.out});
    return ryudo::app::run_python(o.python, ryudo::app::find_tool_script("compare.py"), args,
                                  "/usr/bin/python3 with matplotlib and meshio");
  };
});
}  // namespace
