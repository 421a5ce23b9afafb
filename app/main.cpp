// The `ryudo` command-line program.
#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "ryudo/build_commit.hpp"
#include "ryudo/version.hpp"

namespace ryudo::app {
std::vector<CommandEntry>& command_registry() {
  static std::vector<CommandEntry> r;
  return r;
}
std::string default_out_dir() {
  const char* e = std::getenv("RYUDO_OUT");
  return e && *e ? e : "out";
}
}  // namespace ryudo::app

int main(int argc, char** argv) {
  using namespace ryudo;
  CLI::App root{"ryudo — liquefaction-induced flow of river dikes by the distinct element method", "ryudo"};
  root.set_version_flag("--version", std::string("ryudo ") + kVersion + " (" + kBuildCommit + ")");
  root.require_subcommand(1);
  bool quiet = false, verbose = false;
  root.add_flag("-q,--quiet", quiet, "only warnings and errors");
  root.add_flag("-v,--verbose", verbose, "debug messages");
  auto& reg = app::command_registry();
  std::sort(reg.begin(), reg.end(), [](auto& a, auto& b) { return a.name < b.name; });
  std::vector<std::pair<CLI::App*, std::function<int()>>> actions;
  for (auto& e : reg) {
    size_t before = root.get_subcommands({}).size();
    auto fn = e.setup(root);
    auto subs = root.get_subcommands({});
    if (subs.size() > before) actions.emplace_back(subs.back(), std::move(fn));
  }
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int rc = root.exit(e);
    return rc == 0 ? 0 : 2;
  }
  if (quiet) log::set_level(log::Level::warn);
  if (verbose) log::set_level(log::Level::debug);
  try {
    for (auto& [sub, fn] : actions)
      if (sub->parsed()) return fn();
    return 2;
  } catch (const Error& e) {
    log::error("{}", e.what());
    return static_cast<int>(e.code());
  } catch (const std::exception& e) {
    log::error("{}", e.what());
    return 2;
  }
}
