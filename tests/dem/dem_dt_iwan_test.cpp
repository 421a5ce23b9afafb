// The automatic time step includes the effective-stress laws' Iwan shear stiffness
// S r G0 / d_c (S = A_c = F^n/sigma_ini, G0 = contact_G_factor x G) once store_fb0() has ended the
// static stage: a disc resting in a groove of two fixed discs, with a contact_G_factor that puts the
// Iwan stiffness at 22 K_n. Checked analytically (dt_crit against the contacts' own forces) and
// dynamically: at the step the old rule (max(K_n, K_t) only) gives, the resting disc chatters and
// its kinetic energy grows by orders of magnitude within a few hundred steps; at the new automatic
// step it stays at rest.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <variant>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double kKn = 1e8, kG = 1e8, kSigma = 1e4, kR = 0.1, kRho = 2000.0;

std::map<std::string, double> law_values(double kappa) {
  return {{"kn_N_per_m", kKn}, {"friction_deg", 30.0}, {"G_Pa", kG},        {"K_Pa", 2e8},
          {"tau_max_Pa", 1e5}, {"sigma_ini_Pa", kSigma}, {"contact_G_factor", kappa}};
}

// a free disc (id 2) in the groove of two fixed discs, settled under gravity with the static stage
Model groove(double kappa) {
  Model m;
  m.set_quiet(true);
  m.add_disc({-0.12, 0.0, kR, kRho, 0, 0, kFixed});
  m.add_disc({0.12, 0.0, kR, kRho, 0, 0, kFixed});
  m.add_disc({0.0, 0.16, kR, kRho, 0, 0, 0});
  m.set_default_law(make_law("iwan_dry", law_values(kappa)));
  m.set_gravity({0, -9.81});
  SettleParams sp;
  sp.tolerance = 1e-9;
  sp.t_max = 5.0;
  sp.store_fb0 = false;
  settle(m, sp);
  return m;
}

double max_kinetic(Model& m, long steps) {
  double e = 0;
  for (long k = 0; k < steps; ++k) {
    m.step(1);
    e = std::max(e, m.kinetic_energy());
  }
  return e;
}

}  // namespace

TEST_CASE("automatic dt: the Iwan shear stiffness S G0/d_c enters dt_crit after store_fb0", "[dem][iwan][dt]") {
  // the contact forces of the settled groove fix A_c/d_c; choose kappa so that S G0/d_c = 22 K_n
  Model probe = groove(1.0);
  probe.store_fb0();
  const auto c0 = probe.contacts();
  REQUIRE(c0.size() == 2);
  const double fb0 = std::max(c0[0].fb0, c0[1].fb0);
  const double dc = 2 * kR - c0[0].overlap;
  const double kappa = 22.0 * kKn * dc * kSigma / (fb0 * kG);

  Model m = groove(kappa);
  const double m_disc = kRho * M_PI * kR * kR;
  const double dt_old = 0.2 * std::sqrt(m_disc / kKn);  // the rule without the Iwan stiffness
  std::printf("static stage: dt_crit %.6g s, sqrt(m/K_n) %.6g s\n", m.critical_dt(), std::sqrt(m_disc / kKn));
  CHECK(m.critical_dt() == std::sqrt(m_disc / kKn));  // before store_fb0: max(K_n, K_t) as before
  m.store_fb0();
  // reference from the contacts themselves: max over contacts of (F^n / sigma_ini) kappa G / d_c
  double k_ref = 0;
  for (const auto& c : m.contacts()) k_ref = std::max(k_ref, (std::max(c.fn, c.fb0) / kSigma) * kappa * kG / (2 * kR - c.overlap));
  const double crit_ref = std::sqrt(m_disc / k_ref);
  const double err = std::fabs(m.critical_dt() - crit_ref) / crit_ref;
  std::printf("Iwan stage: k_Iwan %.6g N/m = %.3f K_n; dt_crit measured %.9g s, reference %.9g s, rel.error %.2e, "
              "tolerance 1e-12; dt %.6g s (old rule %.6g s)\n",
              k_ref, k_ref / kKn, m.critical_dt(), crit_ref, err, m.dt(), dt_old);
  CHECK(k_ref / kKn == Approx(22.0).epsilon(1e-9));
  CHECK(err < 1e-12);
  CHECK(m.dt() == Approx(0.2 * crit_ref).epsilon(1e-12));
  REQUIRE(dt_old <= m.critical_dt());  // so set_dt accepts the old step for the comparison below

  // the groove is symmetric: seed the antisymmetric (sway and rocking) mode with 1 micrometre/s
  m.set_disc_velocity(2, {1e-6, 0.0});
  Model old_dt = m;
  old_dt.set_dt(dt_old);
  const long steps = 400;
  const double ke0 = m.kinetic_energy();
  const double ke_new = max_kinetic(m, static_cast<long>(steps * dt_old / m.dt()));
  const double ke_old = max_kinetic(old_dt, steps);
  std::printf("resting disc over %.4g s: max kinetic energy at the new dt %.3e J/m, at the old dt %.3e J/m "
              "(start %.3e J/m)\n",
              steps * dt_old, ke_new, ke_old, ke0);
  CHECK(ke_new < 1e-9);
  CHECK(ke_old > 1e4 * std::max(ke_new, 1e-15));
}

TEST_CASE("automatic dt: kappa = 1 contacts softer than K_n leave dt unchanged", "[dem][iwan][dt]") {
  Model m = groove(1.0);
  const double before = m.critical_dt();
  m.store_fb0();
  std::printf("kappa = 1: dt_crit before store_fb0 %.9g s, after %.9g s\n", before, m.critical_dt());
  CHECK(m.critical_dt() == before);
}

TEST_CASE("automatic dt: a user dt above the Iwan dt_crit is refused", "[dem][iwan][dt]") {
  Model m = groove(1.0);
  m.store_fb0();
  const auto c0 = m.contacts();
  const double kappa = 200.0 * kKn * (2 * kR - c0[0].overlap) * kSigma / (std::max(c0[0].fb0, c0[1].fb0) * kG);
  Model n = groove(kappa);
  n.store_fb0();
  n.set_dt(0.2 * std::sqrt(kRho * M_PI * kR * kR / kKn));
  CHECK_THROWS_AS(n.dt(), InputError);
}
