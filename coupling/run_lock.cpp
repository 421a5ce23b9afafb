#include "coupling/run_lock.hpp"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <fmt/format.h>

#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"

namespace ryudo::coupling {

namespace {

std::string host_name() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

// Field 22 of /proc/<pid>/stat: the process's start time in clock ticks after boot (0: unknown).
unsigned long long proc_start_time(long pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');  // the command name may hold spaces and parentheses
  if (close == std::string::npos) return 0;
  std::istringstream in(s.substr(close + 2));
  std::string field;
  for (int k = 3; k <= 22 && in >> field; ++k)
    if (k == 22) return std::strtoull(field.c_str(), nullptr, 10);
  return 0;
}

std::string utc_now() {
  const std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

// Field 3 of /proc/<pid>/stat: the process state ('Z': a zombie, dead but not yet reaped; 0: unknown).
char proc_state(long pid) {
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = s.rfind(')');
  return close != std::string::npos && close + 2 < s.size() ? s[close + 2] : 0;
}

// Whether the process that wrote `o` still runs on this host.
bool alive_here(const LockOwner& o) {
  if (o.pid <= 0) return false;
  if (kill(static_cast<pid_t>(o.pid), 0) != 0 && errno == ESRCH) return false;
  // a killed run whose parent has not reaped it yet (a sweep killed with its rows) still answers kill(pid, 0)
  if (proc_state(o.pid) == 'Z') return false;
  // the pid runs: the same process only if it started when the lock says (pids are reused)
  const unsigned long long now = proc_start_time(o.pid);
  return !(o.proc_start != 0 && now != 0 && now != o.proc_start);
}

}  // namespace

std::string LockOwner::describe() const {
  std::string s = fmt::format("process {} on host {}", pid, host.empty() ? "?" : host);
  if (!slurm_job.empty()) s += fmt::format(" (Slurm job {})", slurm_job);
  if (!command.empty()) s += ", ryudo " + command;
  if (!started.empty()) s += ", started " + started;
  return s;
}

LockOwner read_lock(const std::filesystem::path& file) {
  LockOwner o;
  std::ifstream f(file);
  std::string line;
  while (std::getline(f, line)) {
    const auto eq = line.find(" = ");
    if (eq == std::string::npos) continue;
    const std::string k = line.substr(0, eq), v = line.substr(eq + 3);
    if (k == "pid") o.pid = std::strtol(v.c_str(), nullptr, 10);
    else if (k == "host") o.host = v;
    else if (k == "slurm_job") o.slurm_job = v;
    else if (k == "started") o.started = v;
    else if (k == "command") o.command = v;
    else if (k == "proc_start") o.proc_start = std::strtoull(v.c_str(), nullptr, 10);
  }
  return o;
}

FolderLock::FolderLock(const std::filesystem::path& dir, const std::string& command) : path_(dir / kFileName) {
  const long pid = static_cast<long>(getpid());
  const char* job = std::getenv("SLURM_JOB_ID");
  const std::string host = host_name();
  content_ = fmt::format("pid = {}\nhost = {}\nslurm_job = {}\nstarted = {}\ncommand = {}\nproc_start = {}\n", pid, host,
                         job ? job : "", utc_now(), command, proc_start_time(pid));
  for (int attempt = 0; attempt < 8; ++attempt) {
    const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd >= 0) {
      const ssize_t n = ::write(fd, content_.data(), content_.size());
      const bool ok = n == static_cast<ssize_t>(content_.size()) && ::fsync(fd) == 0;
      ::close(fd);
      if (!ok) {
        std::filesystem::remove(path_);
        throw Error(ExitCode::bad_input, path_.string() + ": cannot write the run's lock file (disk full?)");
      }
      return;
    }
    if (errno != EEXIST)
      throw InputError(path_.string(), "", fmt::format("cannot create the run's lock file ({})", std::strerror(errno)),
                       "a writable output folder");
    const LockOwner o = read_lock(path_);
    if (o.pid <= 0 && o.host.empty()) {
      // being written this instant by another process, or damaged: look again, then refuse
      usleep(20000);
      if (attempt < 7) continue;
      throw InputError(path_.string(), "", "the output folder holds a lock file that names no process",
                       "no other run in this folder (remove " + path_.string() + " if none runs)");
    }
    if (o.host != host)
      throw InputError(dir.string(), "", "the output folder is in use by " + o.describe() + "; this host cannot tell whether it still runs",
                       "another --out or run.name, or, once that run has ended, remove " + path_.string());
    if (alive_here(o))
      throw InputError(dir.string(), "", "the output folder is in use by " + o.describe(),
                       "one run per folder: wait for it, or give another --out or run.name");
    // stale: move it aside under a name of our own (only one process wins the rename), then retry
    const std::filesystem::path aside = path_.string() + fmt::format(".stale.{}", pid);
    if (::rename(path_.c_str(), aside.c_str()) == 0) {
      const LockOwner moved = read_lock(aside);
      if (moved.pid != o.pid || moved.proc_start != o.proc_start || moved.host != o.host) {
        // another process replaced the stale lock between our read and the rename: put its lock back
        if (::link(aside.c_str(), path_.c_str()) != 0) log::warn("{}: a lock changed hands while it was checked", path_.string());
        std::filesystem::remove(aside);
        continue;
      }
      std::filesystem::remove(aside);
      log::warn("{}: removed the stale lock of {} (that process no longer runs)", path_.string(), o.describe());
    }
  }
  throw InputError(path_.string(), "", "could not claim the output folder (its lock kept changing)",
                   "one run per folder");
}

FolderLock::~FolderLock() {
  std::error_code ec;
  std::ifstream f(path_);
  std::string s((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  f.close();
  if (s == content_) std::filesystem::remove(path_, ec);
}

}  // namespace ryudo::coupling
