// ryudo's side of the DEM throughput benchmark (../shared/bench/README.md): the settled 10,000-disc
// bed, the bench law (LAMMPS gran/hooke/history mirrored), dt = 1e-4 s, 2,000 untimed steps under
// gravity, then the timed phase: horizontal shaking 0.15 g at 0.5 Hz as a time-varying gravity
// vector. Prints the rate (particle-steps/s of the timed phase), the mean contact count and the
// mean kinetic energy of the timed phase (sampled every 100 steps and at the thermo steps).
// usage: bench_dem_bed10k [--steps N] [--threads T] [--law hooke_bench|linear] [--bed FILE]
//                         [--thermo FILE]   (FILE: one "step ke contacts" line per sample)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/timer.hpp"
#include "dem/model.hpp"
#include "io/paths.hpp"

using namespace ryudo;

int main(int argc, char** argv) {
  long steps = 20000, neq = 2000;
  int threads = 1;
  std::string law = "hooke_bench", thermo;
  std::string bed;
  for (int a = 1; a < argc; ++a) {
    std::string s = argv[a];
    auto next = [&]() { return std::string(a + 1 < argc ? argv[++a] : ""); };
    if (s == "--steps") steps = std::stol(next());
    else if (s == "--neq") neq = std::stol(next());
    else if (s == "--threads") threads = std::stoi(next());
    else if (s == "--law") law = next();
    else if (s == "--bed") bed = next();
    else if (s == "--thermo") thermo = next();
    else { std::fprintf(stderr, "unknown option %s\n", s.c_str()); return 2; }
  }
  if (bed.empty()) bed = (io::shared_root() / "bench" / "bed10k.txt").string();
  std::ifstream in(bed);
  if (!in) { std::fprintf(stderr, "%s: cannot open\n", bed.c_str()); return 2; }
  std::string line;
  std::getline(in, line);
  double W = 60.0;
  if (auto k = line.find("W="); k != std::string::npos) W = std::stod(line.substr(k + 2));
  dem::Model m;
  double x, y, r;
  while (in >> x >> y >> r) m.add_disc({x, y, r, 2650.0});
  const double H = 200.0;
  m.add_wall({{0, -1}, {0, H}, 0, 0});
  m.add_wall({{W, -1}, {W, H}, 0, 0});
  m.add_wall({{-1, 0}, {W + 1, 0}, 0, 0});
  if (law == "hooke_bench") m.set_default_law(dem::HookeBenchLaw::Params{4.0e8, 4.0e8, 0.5, 400.0, 200.0});
  else {
    // no-tension linear law with the same stiffness; damping ratios giving the same dashpot for two
    // mean discs (zeta = gamma sqrt(m*)/(2 sqrt(k)), m* of two 0.30 m discs)
    const double meff = 0.5 * 2650.0 * M_PI * 0.09;
    m.set_default_law(dem::LinearLaw::Params{4.0e8, 4.0e8, 0.5, 400.0 * std::sqrt(meff) / (2 * std::sqrt(4.0e8)),
                                             200.0 * std::sqrt(meff) / (2 * std::sqrt(4.0e8))});
  }
  m.set_dt(1.0e-4);
  m.set_skin(0.1);
  m.set_threads(threads);
  m.set_gravity({0, -9.81});
  const long n = static_cast<long>(m.size());
  std::FILE* th = thermo.empty() ? nullptr : std::fopen(thermo.c_str(), "w");
  auto sample = [&](long step) {
    if (th) std::fprintf(th, "%ld %.10g %zu\n", step, m.translational_kinetic_energy(), m.contact_count());
  };
  m.update_forces();
  sample(0);
  for (long s = 0; s < neq; s += 100) { m.step(std::min(100L, neq - s)); sample(s + std::min(100L, neq - s)); }
  const double t0 = m.time();
  m.set_pre_force_hook([t0](dem::Model& mm) {
    const double t = mm.time() - t0;
    mm.set_gravity({0.15 * 9.81 * std::sin(2.0 * M_PI * 0.5 * t), -9.81});
  });
  double ke_sum = 0, c_sum = 0;
  long samples = 0;
  Stopwatch sw;
  double loop = 0;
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
  if (th) std::fclose(th);
  std::printf("ryudo: %.3f s for %ld steps of %ld discs = %.2f M particle-steps/s (law %s, %d thread%s)\n", loop,
              steps, n, n * steps / loop / 1e6, law.c_str(), threads, threads > 1 ? "s" : "");
  std::printf("ryudo_physics: mean_ke_J %.6g mean_contacts %.1f samples %ld rebuilds %ld\n", ke_sum / samples,
              c_sum / samples, samples, m.rebuilds());
  const auto& t = m.step_times();
  std::printf("ryudo_phases: pairs %.3f s, rebuild %.3f s, integrate %.3f s\n", t.pairs, t.rebuild, t.integrate);
  return 0;
}
