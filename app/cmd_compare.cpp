// ryudo compare RUN_DIR... [-o OUT]: one table (OUT.md) and one figure (OUT.png) across runs — the
// countermeasure study — by /usr/bin/python3 tools/compare.py. tools/ is found as for `ryudo report`:
// $RYUDO_TOOLS; <folder of the executable>/../tools; the source tree this file was compiled from.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace {
namespace fs = std::filesystem;

struct Opts {
  std::vector<std::string> dirs;
  std::string out;
  std::string python = "/usr/bin/python3";
} o;

fs::path find_script(const std::string& name) {
  std::vector<fs::path> v;
  if (const char* e = std::getenv("RYUDO_TOOLS"); e && *e) v.emplace_back(e);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) v.push_back(exe.parent_path().parent_path() / "tools");
  const fs::path src = fs::path(__FILE__);
  if (src.is_absolute()) v.push_back(src.parent_path().parent_path() / "tools");
  std::string looked;
  for (const auto& d : v) {
    if (fs::exists(d / name)) return d / name;
    looked += (looked.empty() ? "" : ", ") + d.string();
  }
  throw ryudo::InputError("tools/" + name, "RYUDO_TOOLS", name + " not found in " + looked,
                          "the checkout's tools/ folder (set RYUDO_TOOLS to it)");
}

int run_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw ryudo::Error(ryudo::ExitCode::bad_input, "compare: cannot start " + args[0]);
  if (pid == 0) {
    execv(argv[0], argv.data());
    std::fprintf(stderr, "compare: cannot run %s\n", argv[0]);
    _exit(127);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}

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
    const fs::path script = find_script("compare.py");
    if (access(o.python.c_str(), X_OK) != 0)
      throw ryudo::InputError(o.python, "python", "not executable", "/usr/bin/python3 with matplotlib and meshio");
    std::vector<std::string> args{o.python, script.string()};
    args.insert(args.end(), o.dirs.begin(), o.dirs.end());
    if (!o.out.empty()) args.insert(args.end(), {"-o", o.out});
    return run_child(args);
  };
});
}  // namespace
