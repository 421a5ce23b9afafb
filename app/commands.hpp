#pragma once
// Subcommands register themselves: one file per command in app/, each with a static
// CommandRegistrar. The callback returns the process exit code (0 ok, 1 check failed); bad input
// and instability are thrown as ryudo::Error and mapped to 2 and 3 by main.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace ryudo::app {

// `setup` adds a subcommand to `root` and returns a function run when it is selected.
using CommandSetup = std::function<std::function<int()>(CLI::App& root)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};
std::vector<CommandEntry>& command_registry();

struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup) {
    command_registry().push_back({std::move(name), std::move(setup)});
  }
};

// The output root: --out, else $RYUDO_OUT, else ./out
std::string default_out_dir();

}  // namespace ryudo::app
