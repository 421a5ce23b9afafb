// ryudo run CASE.toml [--threads N] [--out DIR] [--t-end S] [--set key=value ...] [--from CHECKPOINT]
#include <fmt/format.h>

#include <cmath>

#include "app/commands.hpp"
#include "core/error.hpp"
#include "coupling/pipeline.hpp"
#include "io/case.hpp"

namespace {
struct Opts {
  std::string file, out, from;
  int threads = 0;
  double t_end = -1;
  std::vector<std::string> set;
} o;
ryudo::app::CommandRegistrar reg("run", [](CLI::App& root) {
  auto* sub = root.add_subcommand("run", "run a case: pack, settle, shake; results in OUT/<name>/");
  sub->add_option("case", o.file, "case file (case.toml, or its folder)")->required();
  sub->add_option("--threads", o.threads, "OpenMP threads (default: run.threads, else all cores)")->check(CLI::Range(0, 256));
  sub->add_option("--out", o.out, "output root (default: $RYUDO_OUT or ./out)");
  sub->add_option("--t-end", o.t_end, "shake only this many seconds (a shortened run)")->check(CLI::PositiveNumber);
  sub->add_option("--set", o.set, "override a case key: --set key=value (repeatable; echoed in resolved.toml)");
  sub->add_option("--from", o.from,
                  "start from the settled state of another run (its checkpoint_settle.bin): settle once, shake many");
  return []() -> int {
    if (!std::isfinite(o.t_end))
      throw ryudo::InputError("", "--t-end", fmt::format("{}", o.t_end), "a finite number of seconds > 0");
    auto cs = ryudo::io::CaseFile::load(o.file, o.set);
    ryudo::coupling::RunOptions opt;
    opt.out_root = o.out.empty() ? ryudo::app::default_out_dir() : o.out;
    opt.threads = o.threads;
    opt.t_end = o.t_end;
    opt.from = o.from;
    opt.on_summary = ryudo::app::add_run_summary;
    return ryudo::coupling::run_case(cs, opt);
  };
});
}  // namespace
