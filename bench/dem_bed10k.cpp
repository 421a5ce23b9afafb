// ryudo's side of the DEM throughput benchmark (../shared/bench/README.md): the settled 10,000-disc
// bed, the bench law (LAMMPS gran/hooke/history mirrored), dt = 1e-4 s, 2,000 untimed steps under
// gravity, then the timed phase: horizontal shaking 0.15 g at 0.5 Hz as a time-varying gravity
// vector. Prints the rate (particle-steps/s of the timed phase), the mean contact count and the
// mean kinetic energy of the timed phase (sampled every 100 steps and at the thermo steps).
// usage: bench_dem_bed10k [--steps N] [--threads T] [--law hooke_bench|linear] [--bed FILE]
//                         [--thermo FILE]   (FILE: one "step ke contacts" line per sample)
//                         [--rolling MU_R]  (rolling resistance on every pair; 0 = none, the default)
//                         [--thread-cpu]    (per-thread phase times in each thread's CPU seconds)
//                         [--no-split]      (2+ threads: every disc gathered after the passes)
//                         [--spin-us US]    (2+ threads: Model::set_barrier_spin, µs; default 0)
#include <array>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "dem/bench_setup.hpp"
#include "dem/model.hpp"
#include "io/paths.hpp"

using namespace ryudo;

int main(int argc, char** argv) {
  long steps = 20000, neq = 2000;
  int threads = 1;
  std::string law = "hooke_bench", thermo;
  std::string bed;
  double mu_r = 0;
  bool thread_cpu = false, split = true;
  double spin_us = 0;
  for (int a = 1; a < argc; ++a) {
    std::string s = argv[a];
    auto next = [&]() { return std::string(a + 1 < argc ? argv[++a] : ""); };
    if (s == "--steps") steps = std::stol(next());
    else if (s == "--neq") neq = std::stol(next());
    else if (s == "--threads") threads = std::stoi(next());
    else if (s == "--law") law = next();
    else if (s == "--bed") bed = next();
    else if (s == "--thermo") thermo = next();
    else if (s == "--rolling") mu_r = std::stod(next());
    else if (s == "--thread-cpu") thread_cpu = true;
    else if (s == "--no-split") split = false;
    else if (s == "--spin-us") spin_us = std::stod(next());
    else { std::fprintf(stderr, "unknown option %s\n", s.c_str()); return 2; }
  }
  if (bed.empty()) bed = (io::shared_root() / "bench" / "bed10k.txt").string();
  std::ifstream in(bed);
  if (!in) { std::fprintf(stderr, "%s: cannot open\n", bed.c_str()); return 2; }
  std::string line;
  std::getline(in, line);
  double W = 60.0;
  if (auto k = line.find("W="); k != std::string::npos) W = std::stod(line.substr(k + 2));
  std::vector<std::array<double, 3>> discs;
  double x, y, r;
  while (in >> x >> y >> r) discs.push_back({x, y, r});
  dem::Model m;
  dem::bench::setup_bed(m, discs, W, law);
  m.set_threads(threads);
  m.set_thread_cpu_times(thread_cpu);
  m.set_parallel_split(split);
  m.set_barrier_spin(1e-6 * spin_us);
  m.set_parallel_min_discs(0);  // the parallel path at any size (what is compared)
  m.set_gravity({0, -9.81});
  if (mu_r > 0) m.set_default_rolling_friction(mu_r);
  const long n = static_cast<long>(m.size());
  std::FILE* th = thermo.empty() ? nullptr : std::fopen(thermo.c_str(), "w");
  auto sample = [&](long step) {
    if (th) std::fprintf(th, "%ld %.10g %zu\n", step, m.translational_kinetic_energy(), m.contact_count());
  };
  m.update_forces();
  sample(0);
  for (long s = 0; s < neq; s += 100) { m.step(std::min(100L, neq - s)); sample(s + std::min(100L, neq - s)); }
  dem::bench::start_shaking(m);
  double ke_sum = 0, c_sum = 0;
  long samples = 0;
  Stopwatch sw;
  double loop = 0;
  const std::clock_t c0 = std::clock();
  const long chunk = 100;
  for (long s = 0; s < steps; s += chunk) {
    const long k = std::min(chunk, steps - s);
    sw.reset();
    m.step(k);
    loop += sw.seconds();
    const double ke = m.translational_kinetic_energy();
    const double nc = static_cast<double>(m.contact_count());
    ke_sum += ke; c_sum += nc; ++samples;
    sample(neq + s + k);
  }
  const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  if (th) std::fclose(th);
  std::printf("ryudo: %.3f s for %ld steps of %ld discs = %.2f M particle-steps/s (law %s, %d thread%s)\n", loop,
              steps, n, n * steps / loop / 1e6, law.c_str(), threads, threads > 1 ? "s" : "");
  std::printf("ryudo_cpu: %.3f s CPU time = %.2f M particle-steps per CPU-second\n", cpu, n * steps / cpu / 1e6);
  std::printf("ryudo_physics: mean_ke_J %.6g mean_contacts %.1f samples %ld rebuilds %ld\n", ke_sum / samples,
              c_sum / samples, samples, m.rebuilds());
  const auto& t = m.step_times();
  std::printf("ryudo_phases: pairs %.3f s, rebuild %.3f s, integrate %.3f s (untimed steps included)\n", t.pairs, t.rebuild,
              t.integrate);
  for (std::size_t k = 0; k < t.work_by_thread.size(); ++k) {
    const auto& w = t.work_by_thread[k];
    std::printf("ryudo_thread: %zu: kick-drift %.3f s, passes %.3f s, gather %.3f s, finalize %.3f s, rebuild %.3f s (%s); waited %.3f s (wall)\n", k,
                w.kick_drift, w.passes, w.gather, w.finalize, w.rebuild, thread_cpu ? "its CPU seconds" : "wall", t.wait_by_thread[k]);
  }
  return 0;
}
