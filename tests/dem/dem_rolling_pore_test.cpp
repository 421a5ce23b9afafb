// How the rolling resistance of an effective-stress contact follows its pore pressure
// (Model::set_rolling_cap_rule): a disc rolling on a shaken wall with iwan_sand builds pore
// pressure; with `effective` its rolling moment never exceeds mu_r R r F^n (r = 1 - u/sigma_ini)
// and reaches it, with `total` (the default) it reaches mu_r R F^n, above the effective cap.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>

#include "dem/model.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double kKn = 5e7, kMuR = 0.2, kR = 0.1;
const std::map<std::string, double> kSand = {
    {"kn_N_per_m", kKn}, {"friction_deg", 30.0}, {"G_Pa", 5e7}, {"K_Pa", 1e8}, {"tau_max_Pa", 25e3},
    {"sigma_ini_Pa", 50e3}, {"alpha", 0.02}, {"beta", 0.0}, {"gamma_tv", 0.0}};

struct Run {
  double max_over_effective = 0;  // max |M_r| / (mu_r R r F^n)
  double max_over_total = 0;      // max |M_r| / (mu_r R F^n)
  double u_end = 0;               // u/sigma_ini at the end
};

Run shaken(Model::RollingCapRule rule) {
  Model m;
  m.set_quiet(true);
  const int id = m.add_disc({0.0, kR - 0.001, kR, 2000.0, 0, 0, 0});
  m.add_wall({{-50, 0}, {50, 0}, 1, 0});
  m.set_default_law(make_law("iwan_sand", kSand));
  m.set_default_rolling_friction(kMuR);
  m.set_rolling_cap_rule(rule);
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  m.step(4000);
  m.set_local_damping(0.0);
  m.store_fb0();
  const double t0 = m.time();
  m.set_pre_force_hook([&](Model& mm) {
    const double t = mm.time() - t0;
    mm.set_wall_group_velocity(0, {0.3 * std::sin(2 * M_PI * 4.0 * t), 0});
  });
  Run r;
  const long n = static_cast<long>(2.0 / m.dt());
  for (long k = 0; k < n; ++k) {
    m.step(1);
    const auto c = m.contacts();
    if (c.size() != 1 || !(c[0].fn > 0)) continue;
    const double ratio = m.effective_stress_summary().max_contact_ratio;
    const double rr = 1.0 - ratio;
    r.max_over_total = std::max(r.max_over_total, std::fabs(c[0].mr) / (kMuR * kR * c[0].fn));
    if (rr > 0) r.max_over_effective = std::max(r.max_over_effective, std::fabs(c[0].mr) / (kMuR * kR * (rr * c[0].fn)));
    r.u_end = ratio;
  }
  (void)id;
  return r;
}

}  // namespace

TEST_CASE("rolling cap rule: effective caps M_r at mu_r R r F^n, total at mu_r R F^n", "[dem][rolling][iwan]") {
  CHECK(Model().rolling_cap_rule() == Model::RollingCapRule::total);
  const Run tot = shaken(Model::RollingCapRule::total);
  const Run eff = shaken(Model::RollingCapRule::effective);
  std::printf("rolling cap, total: max |M_r|/(mu_r R F^n) %.12f, max |M_r|/(mu_r R r F^n) %.4f, u/sigma_ini at the end %.4f\n",
              tot.max_over_total, tot.max_over_effective, tot.u_end);
  std::printf("rolling cap, effective: max |M_r|/(mu_r R F^n) %.4f, max |M_r|/(mu_r R r F^n) %.12f (bound 1, tolerance 1e-12), "
              "u/sigma_ini at the end %.4f\n",
              eff.max_over_total, eff.max_over_effective, eff.u_end);
  CHECK(tot.u_end > 0.05);
  CHECK(eff.u_end > 0.05);
  CHECK(tot.max_over_total <= 1.0 + 1e-12);
  CHECK(tot.max_over_total > 0.999);       // the cap is reached
  CHECK(tot.max_over_effective > 1.01);    // and lies above the effective cap once u > 0
  CHECK(eff.max_over_effective <= 1.0 + 1e-12);
  CHECK(eff.max_over_effective > 0.999);
}
