#include "io/run_limits.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace ryudo::io {

// The limits' defaults (case_schema shows them as "48 h", "2000 files", "20 GiB"; not filled into the
// resolved case, so resolved.toml and the checkpoints of a run within the limits are as before).

void check_run_limits(const CaseFile& cs, const RunEstimate& e) {
  const std::string file = cs.path().string();
  // simulated time that surely runs: the shake (when enabled; settling may end early)
  const double t_run = cs.flag("stages.shake.enabled") ? e.shake_s : 0.0;
  // time: the DEM loop's measured single-core rate (Plan::summary uses the same)
  const double rate = kContactUpdatesPerS;
  if (e.dt_s > 0 && t_run > 0) {
    const double steps = t_run / e.dt_s, hours = steps * std::max(e.contacts, 1.0) / rate / 3600.0;
    const double max_h = cs.num("run.max_hours", 48.0);
    if (hours > max_h)
      throw InputError(file, cs.has("run.dt_s") ? cs.where("run.dt_s").substr(file.size() + 2) : "run",
                       fmt::format("the run is estimated at about {:.3g} h ({:.3g} steps of dt = {:.3g} s over the {:g} s shake, "
                                   "≈ {:.0f} contacts at ~{:.0e} contact updates/s), more than run.max_hours = {:g}",
                                   hours, steps, e.dt_s, t_run, e.contacts, rate, max_h),
                       "a larger run.dt_s (or the automatic one), a shorter shake, or a larger run.max_hours");
  }
  // files: one snapshot per outputs.vtu_interval_s and one checkpoint per outputs.checkpoint_interval_s
  const double vtu = cs.num("outputs.vtu_interval_s"), ckp = cs.num("outputs.checkpoint_interval_s");
  const double snapshots = vtu > 0 ? std::floor(t_run / vtu) + 4 : 4, checkpoints = ckp > 0 ? std::floor(t_run / ckp) + 3 : 3;
  const double max_files = cs.num("run.max_files", 2000.0);
  if (snapshots + checkpoints > max_files) {
    const bool by_vtu = snapshots >= checkpoints;
    const std::string key = by_vtu ? "outputs.vtu_interval_s" : "outputs.checkpoint_interval_s";
    throw InputError(file, cs.has(key) ? cs.where(key).substr(file.size() + 2) : key,
                     fmt::format("{:g} s over the {:g} s shake writes about {:.3g} files ({:.3g} snapshots, {:.3g} checkpoints), "
                                 "more than run.max_files = {:g}",
                                 by_vtu ? vtu : ckp, t_run, snapshots + checkpoints, snapshots, checkpoints, max_files),
                     fmt::format("an interval of at least {:.3g} s, or a larger run.max_files", t_run / std::max(max_files - 7, 1.0)));
  }
  // disk: a snapshot ~140 B per disc, a checkpoint ~600 B per disc, a history row ~100 B (measured on the demo)
  const double hist = cs.num("outputs.history_interval_s");
  const double rows = hist > 0 ? t_run / hist : (e.dt_s > 0 ? t_run / e.dt_s : 0);
  const double bytes = snapshots * 140.0 * e.discs + checkpoints * 600.0 * e.discs + rows * 100.0;
  const double max_gib = cs.num("run.max_disk_GiB", 20.0);
  if (bytes > max_gib * 1073741824.0)
    throw InputError(file, "run.max_disk_GiB",
                     fmt::format("the run would write about {:.3g} GiB ({:.3g} snapshots and {:.3g} checkpoints of ≈ {:.0f} discs, "
                                 "{:.3g} history rows), more than run.max_disk_GiB = {:g}",
                                 bytes / 1073741824.0, snapshots, checkpoints, e.discs, rows, max_gib),
                     "longer output intervals (outputs.*_interval_s) or a larger run.max_disk_GiB");
}

}  // namespace ryudo::io
