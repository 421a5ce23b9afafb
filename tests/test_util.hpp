#pragma once
// Helpers for tests that run the `ryudo` program.
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <thread>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace ryudo::test {

struct Run {
  int rc = -1;
  std::string output;  // stdout and stderr together
};

// `ryudo ARGS` (in the folder `cwd` when given), waited for.
inline Run run_ryudo(const std::string& args, const std::filesystem::path& cwd = {}) {
  Run r;
  const std::string cd = cwd.empty() ? std::string() : "cd \"" + cwd.string() + "\" && ";
  const std::string cmd = cd + "\"" + RYUDO_BINARY + "\" " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.output.append(buf.data(), n);
  int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

// The whole file as a string (empty if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

// `ryudo ARGS` started in the background, its output into `log`; returns its process id (the shell
// execs the program, so the pid is ryudo's own).
inline pid_t start_ryudo(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = "exec \"" + std::string(RYUDO_BINARY) + "\" " + args + " > \"" + log.string() + "\" 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

// Waits for a process from start_ryudo: its exit code, or 128 + the signal that ended it.
inline int wait_ryudo(pid_t pid) {
  int st = 0;
  if (waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
}

// Waits until `file` exists (inotify on its folder, so a checkpoint renamed into place is seen within
// microseconds), the process `pid` has ended (not reaped: wait_ryudo still gets its status) or
// `timeout_s` passed; true when the file appeared while the process ran.
inline bool wait_for_file(const std::filesystem::path& file, pid_t pid, double timeout_s = 300) {
  const auto t0 = std::chrono::steady_clock::now();
  const int fd = inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  int wd = -1;
  bool found = false;
  while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < timeout_s) {
    if (wd < 0 && fd >= 0 && std::filesystem::is_directory(file.parent_path()))
      wd = inotify_add_watch(fd, file.parent_path().c_str(), IN_CREATE | IN_MOVED_TO | IN_CLOSE_WRITE);
    if (std::filesystem::exists(file)) {
      found = true;
      break;
    }
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    if (wd >= 0) {
      pollfd p{fd, POLLIN, 0};
      if (poll(&p, 1, 5) > 0) {
        char buf[4096];
        while (read(fd, buf, sizeof buf) > 0) {
        }
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  if (fd >= 0) close(fd);
  return found;
}

// `ryudo ARGS` killed with SIGKILL as soon as `file` (a checkpoint: written under a temporary name and
// renamed, so whole once it exists) appears. Returns 137 when killed, else the run's own exit code.
inline Run run_killed_at(const std::string& args, const std::filesystem::path& file, const std::filesystem::path& log) {
  Run r;
  const pid_t pid = start_ryudo(args, log);
  if (wait_for_file(file, pid)) kill(pid, SIGKILL);
  r.rc = wait_ryudo(pid);
  r.output = slurp(log);
  return r;
}

inline std::filesystem::path source(const std::string& rel) { return std::filesystem::path(RYUDO_SOURCE_DIR) / rel; }

// The number after "key": in a flat JSON text; throws (the test fails) when the key is absent.
inline double json_key(const std::string& json, const std::string& k) {
  const auto i = json.find("\"" + k + "\"");
  if (i == std::string::npos) throw std::runtime_error("key \"" + k + "\" not in the JSON");
  return std::stod(json.substr(json.find(':', i) + 1));
}

// The numeric rows of a CSV text after its header line (the header is returned in *header if given).
inline std::vector<std::vector<double>> csv_rows(const std::string& text, std::string* header = nullptr) {
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (header) *header = line;
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> v;
    std::istringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) v.push_back(std::stod(c));
    rows.push_back(std::move(v));
  }
  return rows;
}

// The rows of a CSV file with a header as column -> text (for files with text columns, e.g. compare's
// *_seeds.csv / *_diff.csv); cells past the header's width are dropped.
inline std::vector<std::map<std::string, std::string>> csv_table(const std::string& text) {
  std::vector<std::map<std::string, std::string>> rows;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> head;
  std::istringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) head.push_back(c);
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::map<std::string, std::string> r;
    size_t k = 0;
    for (std::string c; std::getline(ls, c, ',') && k < head.size(); ++k) r[head[k]] = c;
    rows.push_back(std::move(r));
  }
  return rows;
}

}  // namespace ryudo::test

// ---- a shared DEM bed ---------------------------------------------------------------------------------
#include <map>

#include "dem/laws.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"

namespace ryudo::test {

// The effective-stress sand of the bed tests (SI): K_n 5e7 N/m, 20°, G 50 MPa, K 100 MPa, τ_max 25 kPa,
// σ_ini 50 kPa, α 0.02, β 0.
inline constexpr double kBedKn = 5e7;
inline const std::map<std::string, double>& bed_sand() {
  static const std::map<std::string, double> s = {
      {"kn_N_per_m", kBedKn}, {"friction_deg", 20.0}, {"G_Pa", 5e7}, {"K_Pa", 1e8}, {"tau_max_Pa", 25e3},
      {"sigma_ini_Pa", 50e3}, {"alpha", 0.02}, {"beta", 0.0}};
  return s;
}

// A 4 m x 1.8 m box of four 2 m x 0.9 m regions, one per law kind (materials 0 linear default, 1
// hooke_bench, 2 iwan_sand closed, 3 iwan_sand discrete; 2-3 closed), R̄ 0.12 m, n 0.18, seed 11; walls
// of material 4 (the default linear law), the base wall group 0. Packed, not settled; the parallel
// path at any size (parallel_min_discs 0).
inline void pack_four_law_bed(dem::Model& m, int threads) {
  using namespace ryudo::dem;
  m.set_quiet(true);
  m.set_threads(threads);
  m.set_parallel_min_discs(0);
  std::vector<PackRegion> regs;
  const double w = 2.0, h = 0.9;
  for (int k = 0; k < 4; ++k) {
    PackRegion r;
    r.id = k + 1; r.material = k; r.rho_t = 1900; r.r_mean = 0.12; r.porosity = 0.18;
    const double x0 = (k % 2) * w, y0 = (k / 2) * h;
    r.polygon = {{x0, y0}, {x0 + w, y0}, {x0 + w, y0 + h}, {x0, y0 + h}};
    regs.push_back(r);
  }
  PackParams pp;
  pp.seed = 11;
  pp.kn = kBedKn;
  pp.max_rescales = 2;
  pack_regions(m, regs, pp);
  m.add_wall({{-1, 0}, {5, 0}, 4, 0});
  m.add_wall({{0, -1}, {0, 4}, 4, 1});
  m.add_wall({{4, -1}, {4, 4}, 4, 1});
  m.set_default_law(LinearLaw::Params{kBedKn, kBedKn, 0.5, 0.1, 0.05});
  m.set_law(1, 1, HookeBenchLaw::Params{kBedKn, kBedKn, 0.5, 100.0, 50.0});
  m.set_law(2, 2, make_law("iwan_sand", bed_sand(), {{"iwan", "closed"}}));
  m.set_law(3, 3, make_law("iwan_sand", bed_sand(), {{"iwan", "discrete"}}));
  m.set_law(2, 3, make_law("iwan_sand", bed_sand(), {{"iwan", "closed"}}));
}

}  // namespace ryudo::test
