// ryudo verify [NAME]: runs every verification case, or one; rows go to out/verification/summary.csv.
#include <fmt/format.h>

#include <cstdlib>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "verification/report.hpp"

namespace {
struct Opts {
  std::string name, out;
  bool list = false;
  int seeds = 0;
};
Opts opts;

ryudo::app::CommandRegistrar reg("verify", [](CLI::App& root) {
  auto* sub = root.add_subcommand("verify", "run the verification cases (all, or one by name)");
  sub->add_option("name", opts.name, "verification case name (default: all)");
  sub->add_option("--out", opts.out, "output root (default: $RYUDO_OUT or ./out)");
  sub->add_flag("--list", opts.list, "list the verification cases");
  sub->add_option("--seeds", opts.seeds, "packing seeds per DEM case (pile-dem: the case file's seed and the next K-1; default 5)")
      ->check(CLI::Range(1, 100));
  return []() -> int {
    using namespace ryudo::verification;
    auto& cases = registry();
    std::sort(cases.begin(), cases.end(), [](auto& a, auto& b) { return a.name < b.name; });
    if (opts.list) {
      for (auto& c : cases) fmt::print("{:<20} {}\n", c.name, c.description);
      return 0;
    }
    const std::string out = opts.out.empty() ? ryudo::app::default_out_dir() : opts.out;
    ::setenv("RYUDO_OUT", out.c_str(), 1);  // cases that write figures' data follow --out
    if (opts.seeds > 0) ::setenv("RYUDO_VERIFY_SEEDS", std::to_string(opts.seeds).c_str(), 1);  // DEM cases: packing seeds
    int failures = 0, ran = 0;
    for (auto& c : cases) {
      if (!opts.name.empty() && c.name != opts.name) continue;
      Report rep(c.name);
      fmt::print("== verify {}: {}\n", c.name, c.description);
      c.run(rep);
      rep.print();
      write_summary(out, rep);
      failures += rep.failures();
      ++ran;
    }
    if (ran == 0 && !opts.name.empty()) {
      std::string names;
      for (auto& c : cases) names += " " + c.name;
      throw ryudo::InputError("", "verify", "no verification case named '" + opts.name + "'",
                              "one of:" + names);
    }
    fmt::print("verify: {} case(s), {} failure(s); rows in {}/verification/summary.csv\n", ran,
               failures, out);
    return failures > 0 ? 1 : 0;
  };
});
}  // namespace
