// ryudo info CASE.toml: counts, dt, dt_crit, memory and run-time estimate, the resolved case.
#include <fmt/format.h>

#include "app/commands.hpp"
#include "coupling/extension.hpp"
#include "coupling/plan.hpp"
#include "io/case.hpp"

namespace {
struct Opts {
  std::string file;
  std::vector<std::string> set;
  bool resolved = true;
} o;
ryudo::app::CommandRegistrar reg("info", [](CLI::App& root) {
  auto* sub = root.add_subcommand("info", "check a case and print counts, dt, memory and run-time estimates");
  sub->add_option("case", o.file, "case file (case.toml)")->required();
  sub->add_option("--set", o.set, "override a key: --set key=value (repeatable)");
  return []() -> int {
    auto cs = ryudo::io::CaseFile::load(o.file, o.set);
    auto plan = ryudo::coupling::make_plan(cs);
    (void)ryudo::coupling::make_extensions(plan);  // their input checks (piles, improved ground), as run makes them
    fmt::print("case {} ({})\n{}\n--- resolved case ---\n{}", cs.name(), cs.path().string(), plan.summary(),
               cs.resolved_toml());
    return 0;
  };
});
}  // namespace
