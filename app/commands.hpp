#pragma once
// Subcommands register themselves: one file per command in app/, each with a static
// CommandRegistrar. The callback returns the process exit code (0 ok, 1 check failed); bad input
// and instability are thrown as ryudo::Error and mapped to 2 and 3 by main.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace ryudo::io {
class CaseFile;
class JsonObject;
struct Geometry;
}  // namespace ryudo::io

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

// What `ryudo run` and `ryudo resume` add to a run's summary before it is written
// (coupling::RunOptions::on_summary): the circular slip on the run's own section and Δu, and the
// Table 4 class of the crest settlement.
void add_run_summary(const io::CaseFile& cs, const io::Geometry& geometry, const std::filesystem::path& dir,
                     io::JsonObject& j);

}  // namespace ryudo::app
