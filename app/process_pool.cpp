// The process pool shared by `ryudo sweep run` and `ryudo calibrate --case` (app/process_pool.hpp).
#include "app/process_pool.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <thread>

#include "core/error.hpp"
#include "io/sweep.hpp"

namespace ryudo::app {
namespace fs = std::filesystem;

namespace {
volatile sig_atomic_t g_signal = 0;
extern "C" void on_signal(int s) { g_signal = s; }
}  // namespace

int cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof(set), &set) == 0) return std::max(1, CPU_COUNT(&set));
  return std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
}

fs::path self_exe_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw ryudo::Error(ryudo::ExitCode::bad_input, "cannot find the ryudo executable (/proc/self/exe)");
  return p;
}

const std::string& build_id() {
  static const std::string id = ryudo::io::file_hash("/proc/self/exe");
  return id;
}

double children_cpu_s() {
  rusage u {};
  getrusage(RUSAGE_CHILDREN, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void catch_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGHUP, &sa, nullptr);
}

int caught_signal() { return g_signal; }

void default_stop_signals() {
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGHUP, SIG_DFL);
}

pid_t spawn_child(const std::vector<std::string>& args, const fs::path& out_path, const fs::path& err_path, int keep_fd) {
  std::vector<char*> argv;
  std::vector<std::string> a = args;
  for (auto& s : a) argv.push_back(s.data());
  argv.push_back(nullptr);
  const std::string out = out_path.string(), err = err_path.string();
  const pid_t parent = getpid();
  std::fflush(stdout);
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw ryudo::Error(ryudo::ExitCode::bad_input, "fork failed");
  if (pid == 0) {
    // own process group (a terminal's ^C reaches the parent, which forwards it); dies with the parent
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(143);
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGHUP, SIG_DFL);
    if (keep_fd >= 0) fcntl(keep_fd, F_SETFD, 0);
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    const int fo = open(out.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    const int fe = open(err.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fo < 0 || fe < 0) _exit(126);
    dup2(fo, 1);
    dup2(fe, 2);
    close(fo);
    close(fe);
    const int fi = open("/dev/null", O_RDONLY);
    if (fi >= 0) dup2(fi, 0), close(fi);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

bool ProcessPool::running(int tag) const {
  return std::any_of(running_.begin(), running_.end(), [&](const Child& c) { return c.tag == tag; });
}

pid_t ProcessPool::start(int tag, const std::vector<std::string>& argv, const fs::path& out, const fs::path& err, int keep_fd) {
  const pid_t pid = spawn_child(argv, out, err, keep_fd);
  running_.push_back({tag, pid});
  return pid;
}

std::vector<ProcessPool::Finished> ProcessPool::reap() {
  std::vector<Finished> done;
  for (std::size_t k = 0; k < running_.size();) {
    int st = 0;
    const pid_t p = waitpid(running_[k].pid, &st, WNOHANG);
    if (p != running_[k].pid) {
      ++k;
      continue;
    }
    done.push_back({running_[k].tag, p, WIFEXITED(st) ? WEXITSTATUS(st) : -1, WIFSIGNALED(st) ? WTERMSIG(st) : 0});
    running_.erase(running_.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return done;
}

void ProcessPool::nap() { std::this_thread::sleep_for(std::chrono::milliseconds(40)); }

std::vector<ProcessPool::Finished> ProcessPool::stop_all(int sig) {
  for (const auto& c : running_) kill(c.pid, sig);
  std::vector<Finished> done;
  for (const auto& c : running_) {
    int st = 0;
    while (waitpid(c.pid, &st, 0) < 0 && errno == EINTR) {
    }
    done.push_back({c.tag, c.pid, WIFEXITED(st) ? WEXITSTATUS(st) : -1, WIFSIGNALED(st) ? WTERMSIG(st) : 0});
  }
  running_.clear();
  return done;
}

}  // namespace ryudo::app
