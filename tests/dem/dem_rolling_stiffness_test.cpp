// The rolling spring's stiffness of an effective-stress contact (Model::set_rolling_stiffness):
// a disc spun against another disc (or a wall) loads its rolling spring by k_r omega dt a step. Static stage: k_r = k_t Rbar^2 under either rule. After
// store_fb0(): `static_kt` keeps k_t Rbar^2; `iwan` gives (S kappa G0 / d_c) Rbar^2 with
// S = F^n/sigma_ini, and under the effective cap rule r (S kappa G0 / d_c) Rbar^2 with
// r = 1 - u/sigma_ini of the contact, u built by the contact's own shear (iwan_sand). The
// automatic dt bounds it (es_stiffness_max() >= S kappa G0 / d_c; dt is the same under both rules),
// and a checkpoint carries the rule.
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

constexpr double kKn = 5e7, kG = 5e6, kKappa = 1.5, kSig = 50e3, kR = 0.1, kMuR = 0.2, kOmega = 0.005;

std::map<std::string, double> law_values(double alpha) {
  return {{"kn_N_per_m", kKn}, {"friction_deg", 30.0}, {"G_Pa", kG},    {"K_Pa", 1e8},
          {"tau_max_Pa", 25e3}, {"sigma_ini_Pa", kSig},  {"alpha", alpha}, {"beta", 0.0},
          {"gamma_tv", 0.0},    {"contact_G_factor", kKappa}};
}

struct Run {
  double static_err = 0;   // max relative error of |dM_r| against k_t Rbar^2 omega dt (static stage)
  double shake_err = 0;    // the same after store_fb0() against the rule's k_r
  double u_end = 0;        // u/sigma_ini of the contact at the end
  double k_iwan = 0;       // S kappa G0 / d_c of the contact
  double es_kmax = 0;      // Model::es_stiffness_max()
  double dt = 0;
  double restart_diff = 1;  // |M_r| of a checkpointed copy vs the original after 200 more steps
  bool restart_rule = false;
};

// wall: a heavy free disc spinning on a wall (Rbar = R, d_c = 2R; its half-step omega taken as the
// mean of the full-step values around the step, an O(dt^2) approximation), else a disc held in
// place and spun at a prescribed omega presses a heavy free disc that does not rotate (exact).
Run spin(bool wall, const char* law, Model::RollingStiffness rule, Model::RollingCapRule cap) {
  Model m;
  m.set_quiet(true);
  const double heavy = 1e10;  // kg/m^3: the pushed disc barely moves, the spinning one barely slows
  int a;
  if (wall) {
    a = m.add_disc({0.0, kR - 0.001, kR, heavy, 0, 0, 0, 0.0, 0.0, kOmega});
    m.add_wall({{-5, 0}, {5, 0}, 0, 0});
  } else {
    a = m.add_disc({0.0, 0.0, kR, 2000.0, 0, 0, kFixed | kSpin});
    m.add_disc({2 * kR - 0.001, 0.0, kR, heavy, 0, 0, kNoRotation});
    m.set_disc_spin(a, kOmega);
  }
  m.add_disc({20.0, 20.0, kR, 2000.0, 0, 0, 0});  // a light free disc far away (sets the dt)
  m.set_default_law(make_law(law, law_values(0.02)));
  m.set_default_rolling_friction(kMuR);
  m.set_rolling_stiffness(rule);
  m.set_rolling_cap_rule(cap);
  m.set_gravity({0, 0});
  const double rbar = wall ? kR : 0.5 * kR;
  Run r;
  auto contact = [&]() {
    const auto c = m.contacts();
    REQUIRE(c.size() == 1);
    return c[0];
  };
  auto omega = [&]() { return m.omega()[m.slot(a)]; };
  // one step; |dM_r| against k_r |omega_half| dt with k_r from the step's result (rolling_k)
  auto check = [&](auto rolling_k, double& err) {
    const double mr0 = contact().mr, w0 = omega();
    m.step(1);
    const ContactRecord c = contact();
    const double w_half = 0.5 * (w0 + omega());
    const double want = rolling_k(c) * std::fabs(w_half) * m.dt();
    err = std::max(err, std::fabs(std::fabs(c.mr - mr0) - want) / want);
    REQUIRE(std::fabs(c.mr) < kMuR * rbar * c.fn * 0.999);  // never at the cap here
  };
  m.update_forces();
  for (int s = 0; s < 200; ++s) check([&](const ContactRecord&) { return kKn * rbar * rbar; }, r.static_err);
  m.store_fb0();
  r.dt = m.dt();
  r.es_kmax = m.es_stiffness_max();
  for (int s = 0; s < 800; ++s) {
    check(
        [&](const ContactRecord& c) {
          const double dc = wall ? 2 * kR : 2 * kR - c.overlap;
          r.k_iwan = (c.fn / kSig) * kKappa * kG / dc;
          r.u_end = m.effective_stress_summary().max_contact_ratio;
          double k = rule == Model::RollingStiffness::iwan ? r.k_iwan * rbar * rbar : kKn * rbar * rbar;
          if (cap == Model::RollingCapRule::effective) k *= 1.0 - r.u_end;
          return k;
        },
        r.shake_err);
  }
  Model copy;
  copy.set_quiet(true);
  copy.read_state(m.write_state(), "rolling stiffness test");
  r.restart_rule = copy.rolling_stiffness() == rule;
  m.step(200);
  copy.step(200);
  r.restart_diff = std::fabs(m.contacts()[0].mr - copy.contacts()[0].mr);
  return r;
}

}  // namespace

TEST_CASE("rolling stiffness: iwan contacts take k_r from the Iwan shear stiffness on request", "[dem][rolling][iwan]") {
  CHECK(Model().rolling_stiffness() == Model::RollingStiffness::static_kt);
  using RS = Model::RollingStiffness;
  using RC = Model::RollingCapRule;
  for (bool wall : {false, true}) {
    const char* where = wall ? "disc-wall" : "disc-disc";
    const Run st = spin(wall, "iwan_dry", RS::static_kt, RC::total);
    const Run iw = spin(wall, "iwan_dry", RS::iwan, RC::total);
    const Run ie = spin(wall, "iwan_sand", RS::iwan, RC::effective);
    std::printf("%s static_kt: static-stage error %.2e, shaking error %.2e (vs k_t Rbar^2; tolerance 1e-9, 1e-6 at the wall)\n", where,
                st.static_err, st.shake_err);
    std::printf("%s iwan: static-stage error %.2e, shaking error %.2e (vs S kappa G0/d_c Rbar^2 = %.4g N m/rad; "
                "k_t Rbar^2 = %.4g)\n",
                where, iw.static_err, iw.shake_err, iw.k_iwan * (wall ? kR * kR : 0.25 * kR * kR),
                kKn * (wall ? kR * kR : 0.25 * kR * kR));
    std::printf("%s iwan + effective (iwan_sand): shaking error %.2e vs r S kappa G0/d_c Rbar^2, u/sigma_ini at the end %.4f\n",
                where, ie.shake_err, ie.u_end);
    std::printf("%s dt: %.9g s (static_kt) vs %.9g s (iwan); es_stiffness_max %.6g N/m vs the contact's S kappa G0/d_c %.6g\n",
                where, st.dt, iw.dt, iw.es_kmax, iw.k_iwan);
    const double tol = wall ? 1e-6 : 1e-9;  // the wall case's half-step omega is approximated
    CHECK(st.static_err < tol);
    CHECK(st.shake_err < tol);
    CHECK(iw.static_err < tol);
    CHECK(iw.shake_err < tol);
    CHECK(ie.static_err < tol);
    CHECK(ie.shake_err < tol);
    CHECK(ie.u_end > 0.01);  // r really differs from 1
    CHECK(std::fabs(iw.k_iwan - kKn) / kKn > 0.1);  // the two rules differ here
    CHECK(iw.es_kmax >= iw.k_iwan * (1 - 1e-12));  // critical_dt counts the stiffness k_r is made of
    CHECK(iw.dt == st.dt);
    CHECK(iw.restart_rule);
    CHECK(ie.restart_rule);
    CHECK(iw.restart_diff == 0.0);
    CHECK(ie.restart_diff == 0.0);
  }
}
