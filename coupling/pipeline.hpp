#pragma once
// The run loop of `ryudo run`: pack → settle → shake, with recorders, checkpoints, the instability
// checks and the output contract of docs/outputs.md.
#include <filesystem>
#include <functional>
#include <string>

#include "io/case.hpp"
#include "io/geometry.hpp"
#include "io/json.hpp"

namespace ryudo::dem {
class Model;
}

namespace ryudo::coupling {

struct RunOptions {
  std::filesystem::path out_root = "out";
  int threads = 0;       // 0: the case's run.threads (0 there: all cores)
  double t_end = -1;     // > 0: shake only this long (a shortened run)
  // Called with the summary before it is written, with the case, the geometry and the output
  // folder the run used (for a resume: the checkpoint's; the app adds the circular slip and the
  // Table 4 class here, app::add_run_summary, for `run` and `resume` alike).
  std::function<void(const io::CaseFile&, const io::Geometry&, const std::filesystem::path&, io::JsonObject&)> on_summary;
  // `ryudo run CASE --from CHECKPOINT`: start from the settled state of another run (settle once,
  // shake many); refused when the geometry, materials, packing or settling differ.
  std::filesystem::path from;
  // Tests only: called after every shake step, before the instability checks.
  std::function<void(dem::Model&)> test_shake_hook;
};

// Runs the case; returns the process exit code. Throws ryudo::Error for bad input (2) and
// instability (3, naming the last good checkpoint).
int run_case(const io::CaseFile& cs, const RunOptions& opt);

// `ryudo resume CHECKPOINT`: continues the run the checkpoint belongs to, in the folder the
// checkpoint lies in, to the same final outputs as an uninterrupted run (threads from opt, the
// rest from the checkpoint). A corrupt, truncated or incompatible checkpoint is refused (2).
int resume_run(const std::filesystem::path& checkpoint, const RunOptions& opt);

// Keys a branched run (run --from) may change: what comes after the settled state (run.name,
// run.threads, run.parallel_min_discs, motion.*, stages.shake.*, stages.load.*, outputs.*, piles*,
// modifiers*). Every other key of the resolved case must equal the settled run's.
bool branch_may_differ(const std::string& resolved_key);

}  // namespace ryudo::coupling
