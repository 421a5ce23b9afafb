// Soil–pile bonds (issue 6, docs/piles.md "Pinned pile bonds"): a parallel bond on a turning proxy passes
// the bond moment k̄_n I Δθ (I = (2 R_b)³/12, R_b = min(R_i, R_j)) besides its shear × arm; a pinned bond
// (BondParams::moment_factor = 0, case key modifiers.*.pile_bond = "pinned") passes the shear × arm only.
#include <catch2/catch.hpp>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "../test_util.hpp"

using namespace ryudo;

namespace {
struct Turned {
  double torque = 0, moment = 0, fs = 0, theta = 0, arm = 0, strain = 0;
};
// A proxy-like fixed disc A (R = 0.15) turning at ω about its centre, a soil disc B (R = 0.30) held still
// beside it with a 0.01 m gap (no contact: only the bond acts), bonded; no gravity. Returns A's unbalanced
// torque, the bond's moment and shear force (on A), A's angle Σ ω dt, A's arm to the bond centre and the
// bond strain energy.
Turned turn(double moment_factor, double ks_per_area, int steps) {
  dem::Model m;
  m.set_quiet(true);
  m.set_default_law(dem::LinearLaw::Params{3.6e8, 3.6e8, 0.5, 0, 0});
  const double dt = 1e-5, w = 0.5, ra = 0.15, rb = 0.30, gap = 0.01;
  m.set_dt(dt);
  const int a = m.add_disc({0, 0, ra, 2000, 0, 0});
  const int b = m.add_disc({ra + rb + gap, 0, rb, 2000, 0, 0});
  m.set_disc_follow_group(a, -1);
  m.set_disc_follow_group(b, -1);
  dem::BondParams p;
  p.kn_per_area = 6e8;
  p.ks_per_area = ks_per_area;
  p.moment_factor = moment_factor;
  REQUIRE(m.bond_pairs([](int, int) { return true; }, p, 0.02) == 1);
  m.set_disc_spin(a, w);
  m.set_energy_tracking(true);
  Turned t;
  for (int n = 0; n < steps; ++n) {
    m.step(1);
    t.theta += m.omega()[m.slot(a)] * dt;
  }
  const auto bonds = m.bonds();
  REQUIRE(bonds.size() == 1);
  t.torque = m.unbalanced_torque()[m.slot(a)];
  t.moment = bonds[0].id_i == a ? bonds[0].moment : -bonds[0].moment;
  t.fs = bonds[0].fs;
  t.arm = ra + 0.5 * gap;  // r_a − (r_a + r_b − d)/2
  t.strain = m.energy().bond_strain;
  return t;
}
}  // namespace

TEST_CASE("a bonded soil disc on a turning proxy: parallel passes k_n I dtheta, pinned no bond moment") {
  const double kbar = 6e8, Rb = 0.15, I = std::pow(2 * Rb, 3) / 12.0;
  const int steps = 2000;
  // no shear stiffness: the torque on the proxy is the bond moment alone
  const auto par = turn(1.0, 0.0, steps);
  REQUIRE(par.theta > 1e-3);
  CHECK(par.moment == Approx(-kbar * I * par.theta).epsilon(1e-9));
  CHECK(par.torque == Approx(par.moment).epsilon(1e-12));
  const auto pin = turn(0.0, 0.0, steps);
  CHECK(pin.theta == par.theta);
  CHECK(pin.moment == 0.0);
  CHECK(pin.torque == 0.0);
  // with shear stiffness the pinned bond still passes its shear force × arm: the proxy's surface moves
  // by a θ against the held disc, f_s = k̄_s A a θ, torque −a f_s (the skin-shear couple of a wide pile)
  const double ks = 6e8, A = 2 * Rb;
  const auto pin_s = turn(0.0, ks, steps);
  CHECK(pin_s.moment == 0.0);
  CHECK(std::fabs(pin_s.fs) == Approx(ks * A * pin_s.arm * pin_s.theta).epsilon(1e-9));
  CHECK(pin_s.torque == Approx(-pin_s.arm * pin_s.fs).epsilon(1e-12));
  CHECK(pin_s.torque == Approx(-ks * A * pin_s.arm * pin_s.arm * pin_s.theta).epsilon(1e-9));
  const auto par_s = turn(1.0, ks, steps);
  CHECK(par_s.torque == Approx(-par_s.arm * par_s.fs + par_s.moment).epsilon(1e-12));
  // the bond's strain energy: ½ k_m θ² for the parallel bond, none for the pinned one (k_m = 0, no 0/0)
  CHECK(par.strain == Approx(0.5 * kbar * I * par.theta * par.theta).epsilon(1e-6));
  CHECK(pin.strain == 0.0);
  CHECK(std::isfinite(pin_s.strain));
  CHECK(pin_s.strain == Approx(0.5 * pin_s.fs * pin_s.fs / (ks * A)).epsilon(1e-9));
  // a negative factor is bad input
  dem::Model m;
  m.set_quiet(true);
  m.add_disc({0, 0, 0.15, 2000, 0, 0});
  m.add_disc({0.45, 0, 0.3, 2000, 0, 0});
  dem::BondParams bad;
  bad.kn_per_area = 6e8;
  bad.moment_factor = -1;
  CHECK_THROWS(m.bond_pairs([](int, int) { return true; }, bad, 0.01));
}

TEST_CASE("reduced single pile with pinned pile bonds: no bond moment on the pile, energy balance closes") {
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  auto r = test::run_ryudo("run " + c + " --threads 1 --out pile_pinned --set 'modifiers.band.pile_bond=\"pinned\"'");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(r.output.find("soil–proxy bond(s) pinned") != std::string::npos);
  auto q = test::run_ryudo("run " + c + " --threads 1 --out pile_parallel");
  REQUIRE(q.rc == 0);
  // pile_0_py.csv: the last time's rows; columns m_bond_rot (6th) and m_bond_shear (7th)
  auto last_rows = [](const std::string& text, double& rot, double& shear) {
    std::string header;
    const auto rows = test::csv_rows(text, &header);
    REQUIRE(header == "time_s,depth_m,y_m,p_N_per_m_per_m,m_soil_Nm_per_m_per_m,m_bond_rot_Nm_per_m_per_m,m_bond_shear_Nm_per_m_per_m");
    REQUIRE(!rows.empty());
    rot = shear = 0;
    for (const auto& v : rows)
      if (v[0] == rows.back()[0]) rot += std::fabs(v[5]), shear += std::fabs(v[6]);
  };
  double rot_pin, sh_pin, rot_par, sh_par;
  last_rows(test::slurp("pile_pinned/single_pile_reduced/pile_0_py.csv"), rot_pin, sh_pin);
  last_rows(test::slurp("pile_parallel/single_pile_reduced/pile_0_py.csv"), rot_par, sh_par);
  CHECK(rot_pin == 0.0);
  CHECK(sh_pin > 0);
  CHECK(rot_par > 0);
  const auto s = test::slurp("pile_pinned/single_pile_reduced/summary.json");
  CHECK(std::fabs(test::json_key(s, "pile_energy_coupled_balance_rel")) < 0.02);
  CHECK(test::json_key(s, "pile_equilibrium_residual") < 1e-3);
  auto bad = test::run_ryudo("run " + c + " --out pile_pinned_bad --set 'modifiers.band.pile_bond=\"glued\"'");
  CHECK(bad.rc == 2);
  CHECK(bad.output.find("modifiers.band.pile_bond") != std::string::npos);
}

TEST_CASE("reduced single pile, smooth face: no soil moment on the pile") {
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  // Σ over pile_0_py.csv of |p|, |m_soil| and its parts: bond moments, bond shear × arm, contacts (the rest)
  struct Sums { double p = 0, m = 0, rot = 0, shear = 0, contacts = 0; };
  auto run = [&](const std::string& out, const std::string& sets) {
    auto r = test::run_ryudo("run " + c + " --threads 1 --out " + out + " " + sets);
    INFO(r.output);
    REQUIRE(r.rc == 0);
    std::string header;
    const auto rows = test::csv_rows(test::slurp(out + "/single_pile_reduced/pile_0_py.csv"), &header);
    REQUIRE(rows.size() > 10);
    Sums s;
    for (const auto& v : rows)
      s.p += std::fabs(v[3]), s.m += std::fabs(v[4]), s.rot += std::fabs(v[5]), s.shear += std::fabs(v[6]),
          s.contacts += std::fabs(v[4] - v[5] - v[6]);
    return std::pair{s, r.output};
  };
  // friction 0 alone: the contacts pass no shear, the (parallel) bonds still do
  const auto [f0, f0_log] = run("pile_smooth_f0", "--set piles.pile.interface_friction_deg=0");
  CHECK(f0.p > 1e4);
  CHECK(f0.contacts < 1e-9 * f0.p);
  CHECK(f0.rot > 0);
  CHECK(f0.shear > 0);
  // pile_bond = normal alone: the bonds pass neither shear nor moment, the rough contacts still do
  const auto [bn, bn_log] = run("pile_smooth_bn", "--set 'modifiers.band.pile_bond=\"normal\"'");
  CHECK(bn_log.find("normal only (no shear, no moment)") != std::string::npos);
  CHECK(bn.rot == 0.0);
  CHECK(bn.shear == 0.0);
  CHECK(bn.contacts > 1e-3 * bn.p);
  // both: no shear at the face, no bond moment, no rolling; only the round-off of a normal force's arm
  // remains (the rough face of the parallel-bond run above: Σ|m_soil| / Σ|p| = 0.039 m)
  const auto [both, both_log] = run("pile_smooth", "--set 'modifiers.band.pile_bond=\"normal\"' --set piles.pile.interface_friction_deg=0");
  CHECK(both.p > 1e4);  // the lateral reaction is still there
  CHECK(both.m < 1e-12 * both.p);
  const auto s = test::slurp("pile_smooth/single_pile_reduced/summary.json");
  CHECK(std::fabs(test::json_key(s, "pile_energy_coupled_balance_rel")) < 0.02);
  // one proxy material serves every pile: different values, or a value on one pile only, are refused
  // before the soil is packed
  const std::string other = "--set 'piles.other.axis=[[8.0, 6.0], [8.0, 3.0]]' --set piles.other.proxy_radius_m=0.15 "
                            "--set piles.other.I_m4_per_m=1.49e-4";
  for (const std::string& sets : {std::string("--set piles.pile.interface_friction_deg=0 --set piles.other.interface_friction_deg=20"),
                                  std::string("--set piles.pile.interface_friction_deg=0")}) {
    auto two = test::run_ryudo("run " + c + " --out pile_smooth_two " + other + " " + sets);
    INFO(two.output);
    CHECK(two.rc == 2);
    CHECK(two.output.find("the same interface friction for every pile of the case") != std::string::npos);
    CHECK(two.output.find("packed region") == std::string::npos);
  }
}
