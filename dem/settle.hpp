#pragma once
// Static stages and measures: buoyancy below a water table, settling under gravity with local
// damping to an unbalanced-force ratio, the Love-Weber stress profile in horizontal bands, K0.
#include <functional>
#include <map>
#include <vector>

#include "dem/model.hpp"

namespace ryudo::dem {

// Gravity scale per disc: (gamma_t - gamma_w)/gamma_t for discs whose centre lies below the water
// table y_w(x), 1 above (theory.md 2.4 item 11). rho_t per region id (kg/m^3); regions missing
// from the map keep scale 1. Returns the number of discs scaled.
int apply_buoyancy(Model& model, const std::function<double(double x)>& water_table_y,
                   const std::map<int, double>& rho_t_by_region, double rho_w = 1000.0);

struct SettleParams {
  double tolerance = 1e-4;        // mean |unbalanced force| / mean |contact force|
  double t_max = 20.0;            // s of model time; reaching it throws
  double local_damping = 0.7;     // applied during settling, restored afterwards
  long check_interval = 200;      // steps between ratio checks
  double min_time = 0.0;          // s: do not stop before
  bool store_fb0 = true;          // F_b0 := normal force of each contact at the end
};

struct SettleResult {
  double ratio = 0;               // at the end
  double time = 0;                // model time spent (s)
  long steps = 0;
};

// Runs with the model's gravity until the ratio <= tolerance. Hitting t_max throws ryudo::Error
// (exit code 1) naming the ratio reached.
SettleResult settle(Model& model, const SettleParams& params = {});

// One horizontal band of the Love-Weber average: sigma = -(1/A) sum over discs with centre in the
// band of sum over their contacts of (x_c - x_p) (x) f_c, compression positive (Pa).
struct StressBand {
  double y_lo = 0, y_hi = 0, y_mid = 0;
  double sxx = 0, syy = 0, sxy = 0;
  double k0 = 0;                  // sxx / syy
  std::size_t discs = 0;
};

// Bands of height `band` from y_lo to y_hi (defaults: the discs' extent), restricted to discs with
// x_lo <= x < x_hi; the band area is (x_hi - x_lo) * band.
std::vector<StressBand> stress_profile(const Model& model, double band, double x_lo, double x_hi,
                                       double y_lo = 0, double y_hi = 0);

}  // namespace ryudo::dem
