#pragma once
// Size and time guards: a run estimated above a limit (hours, files, disk) is refused before any work
// with exit 2, naming the key that caused it and the key that raises the limit (run.max_hours,
// run.max_files, run.max_disk_GiB) -- never a prompt (CI and Slurm have no terminal).
#include "io/case.hpp"

namespace ryudo::io {

// The DEM loop's measured single-core rate used for every run-time estimate (the run limits, `ryudo info`'s plan
// summary, the sweep's cost per row) [contact updates per second].
inline constexpr double kContactUpdatesPerS = 2.0e7;

struct RunEstimate {
  double discs = 0, contacts = 0;  // estimated from the regions' areas
  double dt_s = 0;                 // the time step the run will use
  double shake_s = 0;              // the shake's simulated time (a lower bound of the run's)
  double settle_max_s = 0;         // the settle stage's time cap
};

// Throws InputError when an estimate exceeds its limit.
void check_run_limits(const CaseFile& cs, const RunEstimate& e);

}  // namespace ryudo::io
