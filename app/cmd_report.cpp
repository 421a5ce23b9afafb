// ryudo report OUT_DIR: figures and report.md for one run folder, by /usr/bin/python3 tools/report.py OUT_DIR.
// tools/ is found, in this order: $RYUDO_TOOLS; <folder of the executable>/../tools (a build folder inside the
// checkout); the source tree this file was compiled from (__FILE__ is app/cmd_report.cpp).
#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "core/error.hpp"

namespace {
namespace fs = std::filesystem;

struct Opts {
  std::string dir;
  std::string python = "/usr/bin/python3";
} o;

// The candidate tools/ folders, in search order.
std::vector<fs::path> tool_dirs() {
  std::vector<fs::path> v;
  if (const char* e = std::getenv("RYUDO_TOOLS"); e && *e) v.emplace_back(e);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) v.push_back(exe.parent_path().parent_path() / "tools");
  const fs::path src = fs::path(__FILE__);
  if (src.is_absolute()) v.push_back(src.parent_path().parent_path() / "tools");
  return v;
}

int run_child(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw ryudo::Error(ryudo::ExitCode::bad_input, "report: cannot start " + args[0]);
  if (pid == 0) {
    execv(argv[0], argv.data());
    std::fprintf(stderr, "report: cannot run %s\n", argv[0]);
    _exit(127);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {
  }
  if (WIFEXITED(st)) return WEXITSTATUS(st);
  return 1;
}

ryudo::app::CommandRegistrar reg("report", [](CLI::App& root) {
  auto* sub = root.add_subcommand("report", "figures (OUT_DIR/png/) and OUT_DIR/report.md for a run folder OUT/<name>/");
  sub->add_option("out_dir", o.dir, "run folder written by `ryudo run` (holds summary.json)")->required();
  return []() -> int {
    fs::path script;
    std::string looked;
    for (const auto& d : tool_dirs()) {
      looked += (looked.empty() ? "" : ", ") + d.string();
      if (fs::exists(d / "report.py")) {
        script = d / "report.py";
        break;
      }
    }
    if (script.empty())
      throw ryudo::InputError("tools/report.py", "RYUDO_TOOLS", "report.py not found in " + looked,
                              "the checkout's tools/ folder (set RYUDO_TOOLS to it)");
    if (access(o.python.c_str(), X_OK) != 0)
      throw ryudo::InputError(o.python, "python", "not executable", "/usr/bin/python3 with numpy, matplotlib, meshio");
    if (!fs::exists(fs::path(o.dir) / "summary.json"))
      throw ryudo::InputError(o.dir, "summary.json", "no summary.json in the folder",
                              "a run folder OUT/<name>/ written by `ryudo run`");
    return run_child({o.python, script.string(), o.dir});
  };
});
}  // namespace
