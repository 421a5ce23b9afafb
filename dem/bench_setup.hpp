#pragma once
// The shared DEM benchmark set-up (../shared/bench/README.md) as plain calls, used by
// bench/dem_bed10k.cpp and tests/dem: discs of density 2650 kg/m^3, walls at x = 0, x = W and
// y = 0, k_n = k_t = 4e8 N/m, mu = 0.5, gamma_n = 400 /s, gamma_t = 200 /s, dt = 1e-4 s, skin 0.1 m.
// The timed phase shakes by a time-varying gravity vector g = (0.15 g sin(2 pi 0.5 t), -g).
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "dem/model.hpp"

namespace ryudo::dem::bench {

inline constexpr double kG = 9.81;

// law: "hooke_bench" (LAMMPS gran/hooke/history mirrored) or "linear" (no tension; damping ratios
// giving the same dashpot as gamma_n, gamma_t for two discs of the mean radius 0.30 m).
inline void setup_bed(Model& m, const std::vector<std::array<double, 3>>& discs, double W,
                      const std::string& law = "hooke_bench") {
  for (const auto& d : discs) m.add_disc({d[0], d[1], d[2], 2650.0});
  const double H = 200.0;
  m.add_wall({{0, -1}, {0, H}, 0, 0});
  m.add_wall({{W, -1}, {W, H}, 0, 0});
  m.add_wall({{-1, 0}, {W + 1, 0}, 0, 0});
  if (law == "linear") {
    const double meff = 0.5 * 2650.0 * M_PI * 0.09, s = std::sqrt(meff) / (2 * std::sqrt(4.0e8));
    m.set_default_law(LinearLaw::Params{4.0e8, 4.0e8, 0.5, 400.0 * s, 200.0 * s});
  } else {
    m.set_default_law(HookeBenchLaw::Params{4.0e8, 4.0e8, 0.5, 400.0, 200.0});
  }
  m.set_dt(1.0e-4);
  m.set_skin(0.1);
  m.set_gravity({0, -kG});
}

// Starts the timed phase at the model's current time.
inline void start_shaking(Model& m) {
  const double t0 = m.time();
  m.set_pre_force_hook([t0](Model& mm) {
    mm.set_gravity({0.15 * kG * std::sin(2.0 * M_PI * 0.5 * (mm.time() - t0)), -kG});
  });
}

}  // namespace ryudo::dem::bench
