#include "app/python_tool.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>

#include "core/error.hpp"
#include "io/paths.hpp"

namespace ryudo::app {
namespace fs = std::filesystem;

fs::path find_tool_script(const std::string& name) {
  std::vector<fs::path> dirs;
  if (const char* e = std::getenv("RYUDO_TOOLS"); e && *e) dirs.emplace_back(e);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "tools");
  if (const fs::path d = io::install_data_dir(); !d.empty()) dirs.push_back(d / "tools");  // cmake --install
  const fs::path src = fs::path(__FILE__);  // app/python_tool.cpp
  if (src.is_absolute()) dirs.push_back(src.parent_path().parent_path() / "tools");
  std::string looked;
  for (const auto& d : dirs) {
    if (fs::exists(d / name)) return d / name;
    looked += (looked.empty() ? "" : ", ") + d.string();
  }
  throw InputError("tools/" + name, "RYUDO_TOOLS", name + " not found in " + looked,
                   "the checkout's tools/ folder (set RYUDO_TOOLS to it)");
}

int run_python(const std::string& python, const fs::path& script, const std::vector<std::string>& args,
               const std::string& needs) {
  if (access(python.c_str(), X_OK) != 0) throw InputError(python, "python", "not executable", needs);
  std::vector<std::string> all{python, script.string()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw Error(ExitCode::bad_input, "cannot start " + python);
  if (pid == 0) {
    execv(argv[0], argv.data());
    std::fprintf(stderr, "cannot run %s\n", argv[0]);
    _exit(127);
  }
  int st = 0;
  while (waitpid(pid, &st, 0) < 0) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 1;
}

}  // namespace ryudo::app
