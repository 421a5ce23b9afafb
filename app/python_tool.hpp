#pragma once
// Running the Python post-processing scripts of tools/ (report.py, compare.py) from a subcommand.
#include <filesystem>
#include <string>
#include <vector>

namespace ryudo::app {

// tools/<name>, searched in this order: $RYUDO_TOOLS; <folder of the executable>/../tools (a build
// folder inside the checkout); an install's share/ryudo/tools (io::install_data_dir); the source tree
// this file was compiled from. InputError if absent.
std::filesystem::path find_tool_script(const std::string& name);

// Checks that `python` is executable (InputError naming `needs` otherwise), runs python script args...
// as a child process and returns its exit status (1 if it did not exit normally).
int run_python(const std::string& python, const std::filesystem::path& script, const std::vector<std::string>& args,
               const std::string& needs);

}  // namespace ryudo::app
