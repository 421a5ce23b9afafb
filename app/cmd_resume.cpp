// ryudo resume CHECKPOINT [--threads N]: continues an interrupted run from one of its checkpoints
// (OUT/<name>/checkpoint_*.bin) in the folder the checkpoint lies in, to the same final outputs as
// an uninterrupted run.
#include "app/commands.hpp"
#include "coupling/pipeline.hpp"
#include "io/case.hpp"
#include "verification/slip/run_slip.hpp"
#include "verification/table4.hpp"

namespace {
struct Opts {
  std::string file;
  int threads = 0;
} o;
ryudo::app::CommandRegistrar reg("resume", [](CLI::App& root) {
  auto* sub = root.add_subcommand("resume", "continue an interrupted run from its checkpoint (OUT/<name>/checkpoint_*.bin)");
  sub->add_option("checkpoint", o.file, "checkpoint file written by ryudo run")->required();
  sub->add_option("--threads", o.threads, "OpenMP threads (default: run.threads, else all cores); any count gives the same results")
      ->check(CLI::NonNegativeNumber);
  return []() -> int {
    ryudo::coupling::RunOptions opt;
    opt.threads = o.threads;
    // the same additions as `ryudo run` (app/cmd_run.cpp): circular slip, Table 4 class
    opt.on_case_summary = [](const ryudo::io::CaseFile& cs, const std::filesystem::path& dir, ryudo::io::JsonObject& j) {
      ryudo::verification::sliprun::add_to_run_summary(cs, dir, j);
      for (const auto& [k, v] : j.items())
        if (k == "crest_settlement_over_H")
          if (const double* r = std::get_if<double>(&v)) {
            ryudo::verification::table4::add_settlement(j, *r);
            return;
          }
    };
    return ryudo::coupling::resume_run(o.file, opt);
  };
});
}  // namespace
