// ryudo resume CHECKPOINT [--threads N]: continues an interrupted run from one of its checkpoints
// (OUT/<name>/checkpoint_*.bin) in the folder the checkpoint lies in, to the same final outputs as
// an uninterrupted run.
#include "app/commands.hpp"
#include "coupling/pipeline.hpp"
#include "io/case.hpp"

namespace {
struct Opts {
  std::string file;
  int threads = 0;
} o;
ryudo::app::CommandRegistrar reg("resume", [](CLI::App& root) {
  auto* sub = root.add_subcommand("resume", "continue an interrupted run from its checkpoint (OUT/<name>/checkpoint_*.bin)");
  sub->add_option("checkpoint", o.file, "checkpoint file written by ryudo run")->required();
  sub->add_option("--threads", o.threads, "OpenMP threads (default: run.threads, else all cores); any count gives the same results")
      ->check(CLI::Range(0, 256));
  return []() -> int {
    ryudo::coupling::RunOptions opt;
    opt.threads = o.threads;
    opt.on_summary = ryudo::app::add_run_summary;  // the same additions as `ryudo run`
    return ryudo::coupling::resume_run(o.file, opt);
  };
});
}  // namespace
