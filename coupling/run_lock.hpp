#pragma once
// A run's claim on its output folder (OUT/<name>/run.lock): two runs into one folder would mix
// their results, so the second is refused (InputError, exit 2) naming the process that holds the
// folder: its pid, host and, under Slurm, job id. A lock left by a process that is gone (a run killed
// with SIGKILL) is recognised when it names this host and its pid no longer runs (or now belongs to
// another process, told by its start time) and is replaced, with a message. A lock naming another
// host cannot be checked from here and is never broken silently: the message says how to clear it.
#include <filesystem>
#include <string>

namespace ryudo::coupling {

struct LockOwner {
  long pid = 0;
  std::string host, slurm_job, started, command;
  unsigned long long proc_start = 0;  // /proc/<pid>/stat start time (clock ticks since boot), 0: unknown
  std::string describe() const;       // "process 123 on host h (Slurm job 45), started ..., ryudo run"
};

class FolderLock {
 public:
  static constexpr const char* kFileName = "run.lock";
  // Claims `dir` (which must exist) for this process; `command` is written into the lock ("run", "resume").
  FolderLock(const std::filesystem::path& dir, const std::string& command);
  ~FolderLock();  // removes the lock if it is still this process's
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  std::filesystem::path path_;
  std::string content_;
};

// Reads a lock file's fields (tests and messages); a missing or unreadable field stays empty/0.
LockOwner read_lock(const std::filesystem::path& file);

}  // namespace ryudo::coupling
