// ryudo sweep plan|run|status|slurm SWEEP.toml: many runs over base cases, axes and packing seeds
// (docs/sweep.md). The sweep file is read in io/sweep (strict, exit 2 on a bad file); every row is
// a `ryudo run` (or `ryudo resume`) child process started with fork/exec and an argv (no shell),
// its stdout/stderr in the row's folder, its exit status recorded in the row's sweep_row.json.
#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "app/commands.hpp"
#include "app/process_pool.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "coupling/improve.hpp"
#include "coupling/plan.hpp"
#include "io/case.hpp"
#include "io/json.hpp"
#include "io/run_limits.hpp"
#include "io/sweep.hpp"

namespace {
namespace fs = std::filesystem;
using ryudo::InputError;
using ryudo::io::Sweep;
using ryudo::io::SweepRow;

struct Opts {
  std::string file, out, script;
  int jobs = 0, threads = 0, index = -1;
  bool submit = false;
} o;

using ryudo::app::build_id;
using ryudo::app::cores;

fs::path out_root() { return fs::absolute(o.out.empty() ? ryudo::app::default_out_dir() : o.out).lexically_normal(); }
fs::path sweep_dir(const Sweep& sw) { return out_root() / sw.name; }
fs::path row_dir(const Sweep& sw, const SweepRow& r) { return sweep_dir(sw) / r.name; }

std::string host_name() {
  char h[256] = {0};
  gethostname(h, sizeof(h) - 1);
  return h;
}

std::string now_utc() {
  std::time_t t = std::time(nullptr);
  char b[32];
  std::strftime(b, sizeof(b), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return b;
}

// ---- cost from the run plan (what `ryudo info` prints) -------------------------------------------
struct Cost {
  double shake_s = 0, settle_s = 0, memory = 0, discs = 0;
  long parallel_min_discs = 2000;
};
Cost estimate(const Sweep& sw, const SweepRow& r) {
  const auto cs = ryudo::io::CaseFile::load(r.case_file, r.overrides);
  // a bad improve zone is refused here (make_plan checks it), not after settling; the spare improved materials a
  // variant may name: no warning per row (the run itself says it)
  const auto plan = ryudo::coupling::make_plan(cs);
  // the contact-update rate `ryudo info` quotes (io/run_limits.hpp)
  const double rate = ryudo::io::kContactUpdatesPerS;
  Cost c;
  const double shake = sw.t_end > 0 ? std::min(sw.t_end, plan.shake_duration) : plan.shake_duration;
  c.shake_s = shake / plan.dt_shake * plan.est_contacts / rate;
  c.settle_s = plan.settle_t_max / plan.dt * plan.est_contacts / rate;
  c.memory = plan.est_memory_bytes;
  c.discs = plan.est_discs;
  c.parallel_min_discs = plan.specs.run.parallel_min_discs;
  return c;
}

// Every row's case with its overrides through make_plan's checks (estimate: a bad improve zone, walls the discs cannot
// resolve, ...) before the sweep writes or runs anything: exit 2 naming the case file and the key, after a line naming
// the sweep file and the row. The rows' costs, in row order.
// only >= 0: that row alone (`sweep run --index`, a Slurm task: `sweep slurm` checked them all when it wrote the scripts).
std::vector<Cost> check_rows(const Sweep& sw, int only = -1) {
  std::vector<Cost> costs;
  for (const auto& r : sw.rows) {
    if (only >= 0 && r.index != only) continue;
    try {
      costs.push_back(estimate(sw, r));
    } catch (const InputError&) {
      fmt::print(stderr, "{}: row {} ({}): its case is refused (nothing written, nothing run):\n", sw.file.string(), r.index, r.name);
      throw;
    }
  }
  return costs;
}

// the build's identity: app::build_id (app/process_pool.hpp), the hash of this executable's bytes
Sweep load_sweep() {
  Sweep sw = Sweep::load(o.file);
  sw.build = build_id();
  return sw;
}

// ---- row state ---------------------------------------------------------------------------------
struct RowState {
  std::string state;   // done, running, failed, interrupted, left
  std::string detail;
  fs::path checkpoint;  // resumable from (interrupted)
};

std::map<std::string, ryudo::io::FlatValue> read_row_json(const fs::path& d) {
  try {
    if (fs::exists(d / "sweep_row.json")) return ryudo::io::read_flat_json(d / "sweep_row.json");
  } catch (const InputError&) {
  }
  return {};
}
std::string jstr(const std::map<std::string, ryudo::io::FlatValue>& j, const std::string& k) {
  auto it = j.find(k);
  if (it == j.end()) return "";
  if (const auto* s = std::get_if<std::string>(&it->second)) return *s;
  if (const auto* d = std::get_if<double>(&it->second)) return fmt::format("{:g}", *d);
  return "";
}

// The folder holds this row's case (resolved.toml as the row resolves it, sweep_row.json with its hash).
bool folder_is_row(const fs::path& d, const SweepRow& r) {
  if (!fs::exists(d / "resolved.toml")) return false;
  if (ryudo::read_file(d / "resolved.toml") != r.resolved) return false;
  return jstr(read_row_json(d), "hash") == r.hash;
}

// The row folder's sweep_row.json was written by this build (folders written before builds were recorded: not).
bool same_build(const fs::path& d) { return jstr(read_row_json(d), "build") == build_id(); }

// Is another process running this row (the row lock held)?
bool lock_held(const fs::path& d) {
  if (!fs::exists(d / ".sweep.lock")) return false;
  const int fd = open((d / ".sweep.lock").c_str(), O_RDWR | O_CLOEXEC);
  if (fd < 0) return false;
  const bool held = flock(fd, LOCK_EX | LOCK_NB) != 0;
  close(fd);
  return held;
}

// The last checkpoint of an interrupted run: the end of shaking, the latest periodic one, settle, pack.
fs::path last_checkpoint(const fs::path& d) {
  fs::path best;
  double rank = -1;
  if (!fs::is_directory(d)) return best;
  for (auto& e : fs::directory_iterator(d)) {
    const std::string f = e.path().filename().string();
    double k = -1;
    int n = 0;
    if (f == "checkpoint_shake.bin") k = 4;
    else if (std::sscanf(f.c_str(), "checkpoint_shake_%d.bin", &n) == 1 && f.size() == 26) k = 3 + n * 1e-6;
    else if (f == "checkpoint_settle.bin") k = 2;
    else if (f == "checkpoint_pack.bin") k = 1;
    if (k > rank) rank = k, best = e.path();
  }
  return best;
}

RowState row_state(const Sweep& sw, const SweepRow& r) {
  const fs::path d = row_dir(sw, r);
  RowState s;
  if (!fs::exists(d)) return {"left", "", {}};
  if (lock_held(d)) return {"running", "this host", {}};
  const auto j = read_row_json(d);
  if (!folder_is_row(d, r)) {
    if (jstr(j, "state") == "running" && jstr(j, "host") != host_name() && jstr(j, "hash") == r.hash)
      return {"running", "on " + jstr(j, "host"), {}};
    return {"left", fs::exists(d / "resolved.toml") ? "the folder holds another case (rerun)" : "", {}};
  }
  if (!same_build(d)) {
    if (jstr(j, "state") == "running" && jstr(j, "host") != host_name()) return {"running", "on " + jstr(j, "host"), {}};
    const std::string b = jstr(j, "build");
    return {"left",
            fmt::format("{} by another build of ryudo ({}; this one {}): runs again",
                        fs::exists(d / "summary.json") ? "finished" : "started", b.empty() ? "build not recorded" : b.substr(0, 16),
                        build_id().substr(0, 16)),
            {}};
  }
  if (fs::exists(d / "summary.json")) return {"done", "", {}};
  if (jstr(j, "state") == "running" && jstr(j, "host") != host_name()) return {"running", "on " + jstr(j, "host"), {}};
  const fs::path cp = last_checkpoint(d);
  const std::string st = jstr(j, "state");
  if (st == "failed") {
    const std::string why = jstr(j, "signal").empty() ? "exit " + jstr(j, "rc") : "signal " + jstr(j, "signal");
    return {"failed", why + ", see " + (d / "stderr.txt").string(), cp};
  }
  if (!cp.empty()) return {"interrupted", "resumable from " + cp.filename().string(), cp};
  return {"interrupted", "no checkpoint yet (starts again)", {}};
}

void write_row_json(const fs::path& d, const SweepRow& r, const std::string& state, const std::string& mode, pid_t pid,
                    int rc, int sig, const std::string& start) {
  ryudo::io::JsonObject j;
  j.set("index", r.index);
  j.set("name", r.name);
  j.set("group", r.group);
  if (r.seed) j.set("seed", *r.seed);
  else j.set_null("seed");
  j.set("hash", r.hash);
  j.set("settle_key", r.settle_key);
  j.set("build", build_id());
  j.set("branch_of", r.branch_of);
  j.set("state", state);
  j.set("mode", mode);
  j.set("host", host_name());
  j.set("pid", static_cast<long>(pid));
  if (rc >= 0) j.set("rc", rc);
  if (sig > 0) j.set("signal", sig);
  j.set("start", start);
  if (state != "running") j.set("end", now_utc());
  ryudo::write_file_atomic(d / "sweep_row.json", j.dump());
}

// ---- children ----------------------------------------------------------------------------------
std::string self_exe() { return ryudo::app::self_exe_path().string(); }

int threads_for(const Sweep& sw, int jobs) {
  if (o.threads > 0) return o.threads;
  if (sw.threads_per_run > 0) return sw.threads_per_run;
  return std::max(1, cores() / std::max(1, jobs));
}

std::string num17(double v) { return fmt::format("{:.17g}", v); }

// argv of the row's child: resume its last checkpoint, branch from its settle row, or a fresh run
std::vector<std::string> row_argv(const Sweep& sw, const SweepRow& r, int threads, const RowState& st, bool fresh, bool straight,
                                  std::string& mode) {
  const std::string exe = self_exe();
  if (!fresh && st.state == "interrupted" && !st.checkpoint.empty()) {
    mode = "resume";
    return {exe, "resume", st.checkpoint.string(), "--threads", std::to_string(threads)};
  }
  std::vector<std::string> a{exe, "run", r.case_file.string(), "--out", sweep_dir(sw).string(), "--threads", std::to_string(threads)};
  if (sw.t_end > 0) a.insert(a.end(), {"--t-end", num17(sw.t_end)});
  for (const auto& s : r.overrides) a.insert(a.end(), {"--set", s});
  mode = "run";
  if (r.branch_of >= 0 && !straight) {
    a.insert(a.end(), {"--from", (row_dir(sw, sw.rows[r.branch_of]) / "checkpoint_settle.bin").string()});
    mode = "branch";
  }
  return a;
}

// the settle row's checkpoint is there (a branch row may start)
bool settle_ready(const Sweep& sw, const SweepRow& r) {
  if (r.branch_of < 0) return true;
  const auto& l = sw.rows[r.branch_of];
  const fs::path d = row_dir(sw, l);
  return folder_is_row(d, l) && same_build(d) && fs::exists(d / "checkpoint_settle.bin");
}

void write_manifest(const Sweep& sw) { ryudo::write_file_atomic(sweep_dir(sw) / "manifest.toml", sw.manifest_toml()); }

// The bookkeeping of one `sweep run` over its rows (run_rows and its steps).
struct RowRun {
  struct Child {
    int lock_fd = -1;
    pid_t pid = -1;
    std::string mode, start;
  };
  const Sweep& sw;
  int threads;
  ryudo::app::ProcessPool pool;
  std::map<int, Child> children;          // by row index
  std::vector<int> todo;
  std::set<int> failed_rows, fresh_rows;  // fresh: its checkpoint was refused on resume, start it again
  std::set<int> straight_rows;            // its settle row finished without a settle checkpoint: pack and settle itself
  int done = 0, failed = 0, skipped = 0, resumed = 0, elsewhere = 0;
  RowRun(const Sweep& s, std::vector<int> t, int jobs) : sw(s), threads(threads_for(s, jobs)), pool(jobs), todo(std::move(t)) {}
  void drop(size_t k) { todo.erase(todo.begin() + static_cast<std::ptrdiff_t>(k)); }
  void fail(size_t k, int row) {
    ++failed;
    failed_rows.insert(row);
    drop(k);
  }
};

// A branch row and its settle row's checkpoint_settle.bin: go (there, or the row runs straight: `straight_rows`), wait (the
// settle row is still to run or running), or given up (failed, removed from todo, the reason printed).
enum class SettleWait { go, wait, given_up };
SettleWait wait_for_settle(RowRun& R, size_t k, const SweepRow& r) {
  const Sweep& sw = R.sw;
  if (!settle_ready(sw, r) && !R.straight_rows.count(r.index) && row_state(sw, sw.rows[r.branch_of]).state == "done") {
    // the settle row is done but its checkpoint_settle.bin is gone (removed since): this row packs and
    // settles itself (a run is reproducible: the same settled state, the same results)
    fmt::print("  row {} {}: its settle row {} is done but has no checkpoint_settle.bin: running it straight\n", r.index, r.name,
               r.branch_of);
    R.straight_rows.insert(r.index);
  }
  if (settle_ready(sw, r) || R.straight_rows.count(r.index)) return SettleWait::go;
  const bool leader_pending = std::find(R.todo.begin(), R.todo.end(), r.branch_of) != R.todo.end() ||
                              R.pool.running(r.branch_of) || row_state(sw, sw.rows[r.branch_of]).state == "running";
  if (!leader_pending) {
    fmt::print("  row {} {}: not started, its settle row {} has no checkpoint_settle.bin (run row {} first)\n", r.index, r.name,
               r.branch_of, r.branch_of);
    R.fail(k, r.index);
    return SettleWait::given_up;
  }
  return SettleWait::wait;
}

// Starts row todo[k] (its lock taken; removed from todo) unless it is done, running elsewhere, or waits for its settle
// row; returns whether todo[k] was consumed (else the caller looks at todo[k + 1]).
bool start_row(RowRun& R, size_t k) {
  const Sweep& sw = R.sw;
  const SweepRow& r = sw.rows[R.todo[k]];
  if (r.branch_of >= 0 && R.failed_rows.count(r.branch_of)) {
    fs::create_directories(row_dir(sw, r));
    fmt::print("  row {} {}: not started, its settle row {} failed\n", r.index, r.name, r.branch_of);
    R.fail(k, r.index);
    return true;
  }
  const RowState st = row_state(sw, r);
  if (st.state == "done" || st.state == "running") {
    if (st.state == "done") fmt::print("  row {} {}: done before, kept\n", r.index, r.name), ++R.skipped;
    else fmt::print("  row {} {}: running elsewhere ({}), left to it\n", r.index, r.name, st.detail), ++R.elsewhere;
    R.drop(k);
    return true;
  }
  const SettleWait w = wait_for_settle(R, k, r);
  if (w != SettleWait::go) return w == SettleWait::given_up;
  const fs::path d = row_dir(sw, r);
  fs::create_directories(d);
  const int fd = open((d / ".sweep.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0 || flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (fd >= 0) close(fd);
    fmt::print("  row {} {}: running elsewhere, left to it\n", r.index, r.name);
    ++R.elsewhere;
    R.drop(k);
    return true;
  }
  RowRun::Child c;
  c.lock_fd = fd;
  c.start = now_utc();
  const auto argv = row_argv(sw, r, R.threads, st, R.fresh_rows.count(r.index) > 0, R.straight_rows.count(r.index) > 0, c.mode);
  if (c.mode == "resume") ++R.resumed;
  // a summary left by another build or case must not stand for this run's if the run stops before it clears it
  else fs::remove(d / "summary.json");
  std::string line = fmt::format("--- {} sweep {} row {}:", c.start, sw.name, r.index);
  for (const auto& a : argv) line += " " + a;
  line += "\n";
  for (const char* f : {"stdout.txt", "stderr.txt"}) {
    const int fo = open((d / f).c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fo >= 0) {
      ssize_t w = write(fo, line.data(), line.size());
      (void)w;
      close(fo);
    }
  }
  // the row's lock stays open in the child (every other descriptor of the sweep is close-on-exec), so the row counts
  // as running until the child has gone, even when the sweep itself was killed
  c.pid = R.pool.start(r.index, argv, d / "stdout.txt", d / "stderr.txt", fd);
  write_row_json(d, r, "running", c.mode, c.pid, -1, 0, c.start);
  fmt::print("  row {} {}: started ({}{})\n", r.index, r.name, c.mode,
             c.mode == "resume"   ? " from " + st.checkpoint.filename().string()
             : c.mode == "branch" ? " from row " + std::to_string(r.branch_of) + "'s settled state"
                                  : std::string());
  std::fflush(stdout);
  R.children[r.index] = c;
  R.drop(k);
  return true;
}

// Records the rows whose children ended; returns whether any did.
bool reap_rows(RowRun& R) {
  const auto ended = R.pool.reap();
  for (const auto& f : ended) {
    const RowRun::Child c = R.children.at(f.tag);
    R.children.erase(f.tag);
    const SweepRow& r = R.sw.rows[f.tag];
    const fs::path d = row_dir(R.sw, r);
    const bool ok = f.rc == 0 && fs::exists(d / "summary.json");
    const std::string state = ok ? "done" : f.sig ? "interrupted" : "failed";
    write_row_json(d, r, state, c.mode, c.pid, f.rc, f.sig, c.start);
    flock(c.lock_fd, LOCK_UN);
    close(c.lock_fd);
    if (c.mode == "resume" && f.rc == 2 && !R.fresh_rows.count(r.index)) {
      // the checkpoint was refused (stderr.txt says why): the row starts again; a run is reproducible,
      // so its results are the same
      fmt::print("  row {} {}: its checkpoint was refused on resume (see {}); starting the row again\n", r.index, r.name,
                 (d / "stderr.txt").string());
      R.fresh_rows.insert(r.index);
      R.todo.insert(R.todo.begin(), r.index);
      --R.resumed;
      continue;
    }
    if (ok) ++R.done;
    else ++R.failed, R.failed_rows.insert(r.index);
    fmt::print("  row {} {}: {}{}\n", r.index, r.name, state,
               ok ? std::string() : f.sig ? fmt::format(" (signal {})", f.sig) : fmt::format(" (exit {}; see {})", f.rc, (d / "stderr.txt").string()));
    std::fflush(stdout);
  }
  return !ended.empty();
}

// Runs the rows in `todo` with a pool of `jobs`; returns the exit code (0 all done, 1 any failed,
// 128 + signal when interrupted).
int run_rows(const Sweep& sw, std::vector<int> todo, int jobs) {
  ryudo::app::catch_stop_signals();
  // settle rows first, then the branches (by index within each)
  std::stable_sort(todo.begin(), todo.end(), [&](int a, int b) { return (sw.rows[a].branch_of >= 0) < (sw.rows[b].branch_of >= 0); });
  RowRun R(sw, std::move(todo), jobs);
  fmt::print("sweep {}: {} row(s) to look at, {} at a time, {} thread(s) each; results in {}\n", sw.name, R.todo.size(), jobs, R.threads,
             sweep_dir(sw).string());
  std::fflush(stdout);
  while (!R.todo.empty() || !R.pool.empty()) {
    if (ryudo::app::caught_signal()) break;
    for (size_t k = 0; k < R.todo.size() && R.pool.can_start();)
      if (!start_row(R, k)) ++k;
    if (!reap_rows(R) && (!R.pool.empty() || !R.todo.empty())) ryudo::app::ProcessPool::nap();
  }
  if (const int s = ryudo::app::caught_signal()) {
    fmt::print("sweep {}: signal {}: forwarded to {} running row(s)\n", sw.name, s, R.pool.size());
    for (const auto& f : R.pool.stop_all(s)) {
      const RowRun::Child& c = R.children.at(f.tag);
      const SweepRow& r = sw.rows[f.tag];
      write_row_json(row_dir(sw, r), r, "interrupted", c.mode, c.pid, f.rc, f.sig, c.start);
      close(c.lock_fd);
    }
    fmt::print("sweep {}: interrupted; `ryudo sweep run` again resumes the interrupted rows from their last checkpoints\n", sw.name);
    return 128 + s;
  }
  fmt::print("sweep {}: {} run now, {} done before, {} resumed, {} failed{}\n", sw.name, R.done, R.skipped, R.resumed, R.failed,
             R.elsewhere ? fmt::format(", {} running elsewhere (see ryudo sweep status)", R.elsewhere) : std::string());
  return R.failed ? 1 : 0;
}

// ---- commands ----------------------------------------------------------------------------------
int cmd_plan() {
  const Sweep sw = load_sweep();
  const std::vector<Cost> costs = check_rows(sw);
  fs::create_directories(sweep_dir(sw));
  write_manifest(sw);
  double shake = 0, settle = 0, mem = 0;
  for (size_t i = 0; i < sw.rows.size(); ++i) {
    shake += costs[i].shake_s;
    if (sw.rows[i].branch_of < 0) settle += costs[i].settle_s;
    mem = std::max(mem, costs[i].memory);
  }
  const int n = static_cast<int>(sw.rows.size()), ns = sw.settle_runs();
  fmt::print("sweep {} ({}): {} run(s): {} base case(s){}{}\n", sw.name, sw.file.string(), n, sw.bases.size(),
             [&] {
               std::string s;
               for (const auto& a : sw.axes) s += fmt::format(" × {} {}", a.variants.size(), a.name);
               return s;
             }(),
             sw.seeds.empty() ? std::string() : fmt::format(" × {} seed(s)", sw.seeds.size()));
  fmt::print("settle runs: {} (pack + settle), {} row(s) branch from their settled state (ryudo run --from)\n", ns, n - ns);
  fmt::print("CPU estimate (ryudo info's rate, one thread): shaking ≈ {:.0f} s, settling ≤ {:.0f} s, total ≤ {:.0f} s "
             "(≈ {:.2f} h); memory ≤ {:.0f} MiB per run\n",
             shake, settle, shake + settle, (shake + settle) / 3600.0, mem / 1048576.0);
  fmt::print("{:>5}  {:<40} {:>9} {:>10}  {}\n", "index", "run", "branch_of", "est. CPU s", "overrides");
  for (size_t i = 0; i < sw.rows.size(); ++i) {
    const auto& r = sw.rows[i];
    std::string ov;
    for (const auto& s : r.overrides)
      if (s.rfind("run.name=", 0) != 0) ov += (ov.empty() ? "" : " ") + s;
    if (ov.size() > 110) ov = ov.substr(0, 100) + " … (manifest.toml)";
    fmt::print("{:>5}  {:<40} {:>9} {:>10.0f}  {}\n", r.index, r.name, r.branch_of < 0 ? std::string("settles") : std::to_string(r.branch_of),
               costs[i].shake_s + (r.branch_of < 0 ? costs[i].settle_s : 0.0), ov);
  }
  fmt::print("manifest: {}\n", (sweep_dir(sw) / "manifest.toml").string());
  return 0;
}

int cmd_run() {
  const Sweep sw = load_sweep();
  check_rows(sw, o.index >= 0 && o.index < static_cast<int>(sw.rows.size()) ? o.index : -1);
  fs::create_directories(sweep_dir(sw));
  write_manifest(sw);
  std::vector<int> todo;
  if (o.index >= 0) {
    if (o.index >= static_cast<int>(sw.rows.size()))
      throw InputError(o.file, "--index", fmt::format("found {}", o.index), fmt::format("a row index within [0, {}]", sw.rows.size() - 1));
    const auto& r = sw.rows[o.index];
    const auto leader_state = [&] { return row_state(sw, sw.rows[r.branch_of]).state; };
    if (!settle_ready(sw, r) && row_state(sw, r).state != "done" && leader_state() != "running" && leader_state() != "done") {
      fmt::print(stderr, "sweep {}: row {} branches from row {}'s settled state, which is not there yet (run row {} first)\n", sw.name,
                 r.index, r.branch_of, r.branch_of);
      return 1;
    }
    if (!settle_ready(sw, r) && row_state(sw, r).state != "done") {
      // the settle row is running elsewhere: wait for its checkpoint
      while (!settle_ready(sw, r) && leader_state() == "running") std::this_thread::sleep_for(std::chrono::seconds(1));
    }
    todo.push_back(o.index);
    return run_rows(sw, todo, 1);
  }
  for (const auto& r : sw.rows) todo.push_back(r.index);
  const int jobs = o.jobs > 0 ? o.jobs : sw.jobs > 0 ? sw.jobs : cores();
  return run_rows(sw, todo, jobs);
}

int cmd_status() {
  const Sweep sw = load_sweep();
  std::map<std::string, int> n;
  std::vector<RowState> st;
  for (const auto& r : sw.rows) {
    st.push_back(row_state(sw, r));
    ++n[st.back().state];
  }
  fmt::print("sweep {} ({}), {} row(s) in {}: done {}, running {}, failed {}, left {} ({} of them interrupted, resumable)\n", sw.name,
             sw.file.string(), sw.rows.size(), sweep_dir(sw).string(), n["done"], n["running"], n["failed"], n["left"] + n["interrupted"],
             n["interrupted"]);
  fmt::print("build {} (the hash of {})\n", build_id(), self_exe());
  fmt::print("{:>5}  {:<40} {:<12} {}\n", "index", "run", "state", "detail");
  for (size_t i = 0; i < sw.rows.size(); ++i)
    fmt::print("{:>5}  {:<40} {:<12} {}\n", sw.rows[i].index, sw.rows[i].name, st[i].state, st[i].detail);
  return 0;
}

std::string sh_quote(const std::string& s) {
  std::string o = "'";
  for (char c : s) o += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return o + "'";
}

int run_capture(const std::vector<std::string>& args, std::string& out) {
  int p[2];
  if (pipe(p) != 0) return -1;
  std::vector<std::string> a = args;
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    dup2(p[1], 1);
    close(p[0]);
    close(p[1]);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(p[1]);
  char buf[4096];
  ssize_t k;
  while ((k = read(p[0], buf, sizeof(buf))) > 0) out.append(buf, static_cast<size_t>(k));
  close(p[0]);
  int st = 0;
  while (waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

int cmd_slurm() {
  const Sweep sw = load_sweep();
  const fs::path dir = sweep_dir(sw);
  // the output folder goes on #SBATCH lines, which take no quoting: no whitespace or control characters there
  for (unsigned char c : dir.string())
    if (std::isspace(c) || c < 0x20 || c == 0x7f)
      throw InputError(o.file, "--out", "the output folder '" + dir.string() + "' holds whitespace or a control character",
                       "an output root without spaces for the Slurm scripts (#SBATCH --output takes no quoting)");
  const std::vector<Cost> costs = check_rows(sw);
  fs::create_directories(dir);
  write_manifest(sw);
  std::vector<int> settle, branch;
  double mem = 0, settle_cpu = 0, branch_cpu = 0, discs = 0;
  long pmin = 2000;
  for (const auto& r : sw.rows) {
    const Cost& c = costs[static_cast<size_t>(&r - sw.rows.data())];
    mem = std::max(mem, c.memory);
    discs = std::max(discs, c.discs);
    pmin = c.parallel_min_discs;
    if (r.branch_of < 0) settle.push_back(r.index), settle_cpu = std::max(settle_cpu, c.settle_s + c.shake_s);
    else branch.push_back(r.index), branch_cpu = std::max(branch_cpu, c.shake_s);
  }
  // threads: the sweep's, else one where the run steps on one thread anyway (fewer discs than run.parallel_min_discs), else 2
  const int threads = o.threads > 0 ? o.threads : sw.threads_per_run > 0 ? sw.threads_per_run : discs < static_cast<double>(pmin) ? 1 : 2;
  const long mem_mb = static_cast<long>(std::ceil(mem * 2.0 / 1048576.0)) + 256;
  const std::string exe = self_exe();
  auto script = [&](const std::string& part, const std::vector<int>& idx, double cpu_s) {
    std::string list;
    for (int i : idx) list += (list.empty() ? "" : ",") + std::to_string(i);
    const long minutes = std::max(10L, static_cast<long>(std::ceil(cpu_s * 4.0 / threads / 60.0)) + 10);
    std::string s = "#!/bin/bash\n";
    s += fmt::format("# ryudo sweep {}: the {} rows, one array task per manifest row (written by `ryudo sweep slurm`)\n", sw.name, part);
    s += fmt::format("#SBATCH --job-name=ryudo-{}-{}\n", sw.name, part);
    s += fmt::format("#SBATCH --array={}\n", list);
    s += fmt::format("#SBATCH --cpus-per-task={}\n", threads);
    s += fmt::format("#SBATCH --mem={}M\n", mem_mb);
    s += fmt::format("#SBATCH --time={}\n", minutes);
    s += fmt::format("#SBATCH --output={}/slurm-%A_%a.out\n", dir.string());
    s += "#SBATCH --export=ALL\n";
    s += fmt::format("# memory: ryudo info's estimate ≤ {:.0f} MiB × 2 + 256 MiB; time: 4 × the CPU estimate ({:.0f} s) / threads + 10 min\n",
                     mem / 1048576.0, cpu_s);
    s += fmt::format("exec {} sweep run {} --out {} --index \"$SLURM_ARRAY_TASK_ID\" --threads {}\n", sh_quote(exe),
                     sh_quote(fs::absolute(sw.file).lexically_normal().string()), sh_quote(out_root().string()), threads);
    return s;
  };
  const fs::path base = o.script.empty() ? dir / "slurm" : fs::path(o.script);
  const fs::path s1 = base.string() + "_settle.sbatch", s2 = base.string() + "_branch.sbatch";
  ryudo::write_file_atomic(s1, script("settle", settle, settle_cpu));
  fs::permissions(s1, fs::perms::owner_exec, fs::perm_options::add);
  if (!branch.empty()) {
    ryudo::write_file_atomic(s2, script("branch", branch, branch_cpu));
    fs::permissions(s2, fs::perms::owner_exec, fs::perm_options::add);
  }
  std::string submit = "#!/bin/bash\n# submits the settle rows, then the rows that branch from them (after every settle task ended)\nset -e\n";
  submit += fmt::format("jid=$(sbatch --parsable {})\necho \"settle rows: job $jid\"\n", sh_quote(s1.string()));
  if (!branch.empty())
    submit += fmt::format("bid=$(sbatch --parsable --dependency=afterany:\"${{jid%%;*}}\" {})\necho \"branch rows: job $bid\"\n",
                          sh_quote(s2.string()));
  const fs::path s0 = base.string() + "_submit.sh";
  ryudo::write_file_atomic(s0, submit);
  fs::permissions(s0, fs::perms::owner_exec, fs::perm_options::add);
  fmt::print("sweep {}: {} settle row(s) in {}\n", sw.name, settle.size(), s1.string());
  if (!branch.empty()) fmt::print("sweep {}: {} branch row(s) in {} (after the settle job)\n", sw.name, branch.size(), s2.string());
  fmt::print("{} thread(s) and {} MiB per task; submit with {} (or ryudo sweep slurm --submit)\n", threads, mem_mb, s0.string());
  if (!o.submit) return 0;
  std::string out;
  int rc = run_capture({"sbatch", "--parsable", s1.string()}, out);
  if (rc != 0) {
    fmt::print(stderr, "sbatch {} failed (exit {}): {}\n", s1.string(), rc, out);
    return 1;
  }
  std::string jid = out.substr(0, out.find_first_of(";\n"));
  fmt::print("settle rows: job {}\n", jid);
  ryudo::write_file_atomic(dir / "slurm_jobs.txt", jid + "\n");
  if (!branch.empty()) {
    out.clear();
    rc = run_capture({"sbatch", "--parsable", "--dependency=afterany:" + jid, s2.string()}, out);
    if (rc != 0) {
      fmt::print(stderr, "sbatch {} failed (exit {}): {}\n", s2.string(), rc, out);
      return 1;
    }
    const std::string bid = out.substr(0, out.find_first_of(";\n"));
    fmt::print("branch rows: job {}\n", bid);
    ryudo::write_file_atomic(dir / "slurm_jobs.txt", jid + "\n" + bid + "\n");
  }
  return 0;
}

ryudo::app::CommandRegistrar reg("sweep", [](CLI::App& root) {
  auto* sub = root.add_subcommand("sweep", "many runs over base cases, axes and packing seeds (docs/sweep.md): plan, run, status, slurm");
  sub->require_subcommand(1);
  auto add = [&](const char* name, const char* help) {
    auto* c = sub->add_subcommand(name, help);
    c->add_option("sweep", o.file, "sweep file (TOML, docs/sweep.md)")->required();
    c->add_option("--out", o.out, "output root (default: $RYUDO_OUT or ./out); the sweep's runs go to OUT/<sweep.name>/");
    return c;
  };
  auto* plan = add("plan", "expand the sweep into its manifest (OUT/<name>/manifest.toml); print the run count and the CPU estimate");
  auto* run = add("run", "run the rows (finished rows kept, interrupted ones resumed from their last checkpoint)");
  run->add_option("-j,--jobs", o.jobs, "runs at once (default: sweep.jobs, else the cores)")->check(CLI::PositiveNumber);
  run->add_option("--index", o.index, "run only this row (a Slurm array task)")->check(CLI::NonNegativeNumber);
  run->add_option("--threads", o.threads, "threads per run (default: sweep.threads_per_run, else cores / jobs)")->check(CLI::PositiveNumber);
  auto* status = add("status", "done / running / failed / left, per row");
  auto* slurm = add("slurm", "write a Slurm batch script (array jobs: settle rows, then the rows branching from them)");
  slurm->add_flag("--submit", o.submit, "submit it with sbatch");
  slurm->add_option("--threads", o.threads, "threads per task (default: sweep.threads_per_run, else from ryudo info)")->check(CLI::PositiveNumber);
  slurm->add_option("--script", o.script, "script path prefix (default OUT/<name>/slurm): PREFIX_settle.sbatch, _branch.sbatch, _submit.sh");
  return [=]() -> int {
    if (plan->parsed()) return cmd_plan();
    if (run->parsed()) return cmd_run();
    if (status->parsed()) return cmd_status();
    if (slurm->parsed()) return cmd_slurm();
    return 2;
  };
});

}  // namespace
