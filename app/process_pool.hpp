#pragma once
// The one process pool of ryudo (#21 item 1, #20 item 3): `ryudo sweep run` runs its rows through it (a `ryudo run` or
// `ryudo resume` child per row) and `ryudo calibrate --case` its α stage's packing seeds (a `ryudo calibrate-seed` child
// per seed). A child is started by fork/exec with an argument vector (no shell), in its own process group, its stdout and
// stderr appended to files, killed if the parent dies (PR_SET_PDEATHSIG); SIGINT, SIGTERM and SIGHUP sent to the parent are
// caught (catch_stop_signals) and the caller forwards them to the running children (ProcessPool::stop_all).
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace ryudo::app {

// The cores this process may run on (its affinity mask), at least 1.
int cores();

// This executable (/proc/self/exe) and the hash of its bytes (io::file_hash): the build's identity. A rebuilt ryudo that
// differs in any byte is another build, an identical copy elsewhere is the same one. Read once, so a binary replaced on
// disk while a sweep or a calibration runs does not change the identity it records.
std::filesystem::path self_exe_path();
const std::string& build_id();

// CPU seconds (user + system) of this process's children that have ended and been waited for (getrusage RUSAGE_CHILDREN).
double children_cpu_s();

// SIGINT, SIGTERM and SIGHUP set a flag instead of ending the process; caught_signal() is the last one (0: none).
void catch_stop_signals();
int caught_signal();
void default_stop_signals();  // their default action again

// fork/exec of `argv` (argv[0]: the executable's path) with stdout and stderr appended to `out` and `err` (created), stdin
// /dev/null, in its own process group, SIGTERM when the parent dies; `keep_fd` (≥ 0) stays open in the child (every other
// descriptor of the parent should be close-on-exec). Throws ryudo::Error when fork fails.
pid_t spawn_child(const std::vector<std::string>& argv, const std::filesystem::path& out, const std::filesystem::path& err,
                  int keep_fd = -1);

// At most `jobs` children at a time, each tagged by the caller (a row index, a seed).
class ProcessPool {
 public:
  struct Finished {
    int tag = -1;
    pid_t pid = -1;
    int rc = -1;   // exit status (-1 when killed by a signal)
    int sig = 0;   // the signal that ended it (0: exited)
  };
  explicit ProcessPool(int jobs) : jobs_(jobs < 1 ? 1 : jobs) {}
  int jobs() const { return jobs_; }
  bool can_start() const { return static_cast<int>(running_.size()) < jobs_; }
  bool empty() const { return running_.empty(); }
  std::size_t size() const { return running_.size(); }
  bool running(int tag) const;
  pid_t start(int tag, const std::vector<std::string>& argv, const std::filesystem::path& out, const std::filesystem::path& err,
              int keep_fd = -1);
  // The children that have ended since the last call, in the order they were started (does not block).
  std::vector<Finished> reap();
  // Sleeps a moment (40 ms): the poll interval of a caller waiting on reap().
  static void nap();
  // Sends `sig` to every running child and waits for each; their ends, in start order.
  std::vector<Finished> stop_all(int sig);

 private:
  struct Child {
    int tag;
    pid_t pid;
  };
  int jobs_;
  std::vector<Child> running_;
};

}  // namespace ryudo::app
