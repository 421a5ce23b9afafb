// Pile–soil coupling: beam-only cantilever through the coupling, a reduced single-pile run (p–y file,
// beam energy balance, 1 vs 2 threads), bad inputs (exit 2).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "beam/beam.hpp"
#include "coupling/piles.hpp"
#include "dem/model.hpp"
#include "../test_util.hpp"

using namespace ryudo;

TEST_CASE("fixed-tip pile without soil reproduces the beam-only cantilever") {
  coupling::PileSpec s;
  s.name = "p";
  s.axis = {{0, 10}, {0, 0}};
  s.proxy_radius = 0.15;
  s.E = 2.06e11;
  s.section.I = 1.49e-4;
  s.tip = "fixed";
  coupling::PileModel P(s);
  dem::Model m;
  m.set_dt(1e-4);
  P.install(m, 0, 2000, 16);
  m.set_default_law(dem::LinearLaw::Params{1e8, 1e8, 0.5, 0, 0});
  P.start(1e-4, 500, 12.0, 2e-4);  // near-critical damping of mode 1 (ω₁ ≈ 8.7 rad/s)
  const double F = 1e5;
  for (int k = 0; k < 120000; ++k) {
    m.step(1);
    P.post_step(m, F);
  }
  const double EI = s.E * s.section.I, L = 10;
  const double w_exact = F * L * L * L / (3 * EI);
  CHECK(P.head_dx() == Approx(w_exact).epsilon(1e-4));
  CHECK(P.equilibrium_residual() < 1e-4);
  // the beam's energy balance: head work = strain + kinetic + damping (no soil)
  const auto& e = P.energy();
  CHECK(std::fabs(e.beam_residual()) < 1e-6 * e.head_work);
  // the proxies follow the beam
  const auto ids = P.proxy_ids();
  CHECK(m.x()[m.slot(ids.front())] == Approx(P.head_dx()).margin(1e-9));
}

TEST_CASE("reduced single pile: p-y curves, beam energy, thread independence") {
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  auto r1 = test::run_ryudo("run " + c + " --threads 1 --out pile_t1");
  INFO(r1.output);
  REQUIRE(r1.rc == 0);
  auto r2 = test::run_ryudo("run " + c + " --threads 2 --out pile_t2 --set run.parallel_min_discs=0");
  REQUIRE(r2.rc == 0);
  const auto s1 = test::slurp("pile_t1/single_pile_reduced/summary.json"), s2 = test::slurp("pile_t2/single_pile_reduced/summary.json");
  CHECK(test::json_key(s1, "pile_top_dx_m") == test::json_key(s2, "pile_top_dx_m"));
  CHECK(test::json_key(s1, "pile_M_max_Nm_per_m") == test::json_key(s2, "pile_M_max_Nm_per_m"));
  CHECK(test::json_key(s1, "pile_top_dx_m") > 0);
  CHECK(std::fabs(test::json_key(s1, "pile_energy_beam_balance_rel")) < 1e-6);
  // the coupled balance (head work = beam strain + beam damping + soil strain, kinetic, gravity and every
  // dissipation dem tracks) closes within 2 % of the head work at equilibrium (issue 6)
  CHECK(std::fabs(test::json_key(s1, "pile_energy_coupled_balance_rel")) < 0.02);
  CHECK(test::json_key(s1, "pile_equilibrium_residual") < 1e-3);
  const auto py = test::slurp("pile_t1/single_pile_reduced/pile_0_py.csv");
  CHECK(py.rfind("time_s,depth_m,y_m,p_N_per_m_per_m", 0) == 0);
  CHECK(std::count(py.begin(), py.end(), '\n') > 20);
}

TEST_CASE("the slot left by the absorbed discs is filled: the soil touches the pile after seating") {
  // Without the fill the reduced pile stands in a slot (measured: 2 of 13 proxies touch the soil in
  // front, mean gap 0.17 m); with it 8 of 13, mean gap 0.008 m.
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  auto r = test::run_ryudo("run " + c + " --threads 1 --out pile_fill0 --set piles.pile.trench_fill_radius=0");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const auto s0 = test::slurp("pile_fill0/single_pile_reduced/summary.json");
  auto r1 = test::run_ryudo("run " + c + " --threads 1 --out pile_fill1");
  REQUIRE(r1.rc == 0);
  const auto s1 = test::slurp("pile_fill1/single_pile_reduced/summary.json");
  CHECK(test::json_key(s0, "pile_trench_discs_added") == 0);
  CHECK(test::json_key(s1, "pile_trench_discs_added") > 0);
  const double n = test::json_key(s1, "pile_proxies_below_ground");
  CHECK(test::json_key(s1, "pile_proxies_touching_front") >= 0.5 * n);
  CHECK(test::json_key(s1, "pile_proxies_touching_back") >= 0.5 * n);
  CHECK(test::json_key(s1, "pile_soil_gap_front_mean_m") < 0.03);
  CHECK(test::json_key(s0, "pile_proxies_touching_front") < test::json_key(s1, "pile_proxies_touching_front"));
  CHECK(test::json_key(s0, "pile_soil_gap_front_mean_m") > 0.1);
}

TEST_CASE("bad pile inputs exit 2 with a message") {
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  auto a = test::run_ryudo("run " + c + " --out pile_bad --set 'piles.pile.axis=[[40.0, 6.0], [40.0, 2.0]]'");
  CHECK(a.rc == 2);
  CHECK(a.output.find("piles.pile.axis") != std::string::npos);
  auto b = test::run_ryudo("run " + c + " --out pile_bad --set piles.pile.proxy_radius_m=0");
  CHECK(b.rc == 2);
  CHECK(b.output.find("proxy_radius_m") != std::string::npos);
  auto d = test::run_ryudo("run " + c + " --out pile_bad --set 'modifiers.band.pile=\"nope\"'");
  CHECK(d.rc == 2);
  CHECK(d.output.find("modifiers.band.pile") != std::string::npos);
  auto e = test::run_ryudo("run " + c + " --out pile_bad --set 'modifiers.band.group=\"nowhere\"'");
  CHECK(e.rc == 2);
  CHECK(e.output.find("nowhere") != std::string::npos);
}

TEST_CASE("a fixed disc with a prescribed spin keeps it and its surface drags the disc it touches") {
  // Disc A (fixed, R = 0.1) at the origin, disc B (free, R = 0.1) on top of it, overlap 1e-5 m, no
  // gravity. A turns counter-clockwise at ω: its top moves in −x, so after one step the tangential
  // spring pushes B by −k_t ω a dt (a ≈ R, the arm to the contact point) and A feels the opposite torque.
  // Without set_disc_spin the kick zeroes a fixed disc's ω (no drag): this test then fails.
  auto make = [](bool spin, double w) {
    dem::Model m;
    m.set_quiet(true);
    m.set_default_law(dem::LinearLaw::Params{1e7, 1e7, 10.0, 0, 0});
    m.set_dt(1e-6);
    const int a = m.add_disc({0, 0, 0.1, 2000, 0, 0});
    m.add_disc({0, 0.2 - 1e-5, 0.1, 2000, 0, 0});
    m.set_disc_follow_group(a, -1);
    if (spin) m.set_disc_spin(a, w);
    else m.set_disc_velocity(a, {0, 0}, w);
    m.step(1);
    return m;
  };
  const double w = 2.0, kt = 1e7, dt = 1e-6, arm = 0.1 - 0.5e-5;
  auto m = make(true, w);
  const size_t sa = m.slot(0), sb = m.slot(1);
  CHECK(m.omega()[sa] == w);
  CHECK(m.unbalanced_fx()[sb] == Approx(-kt * w * arm * dt).epsilon(1e-3));
  CHECK(m.unbalanced_torque()[sa] == Approx(-kt * w * arm * arm * dt).epsilon(2e-3));
  auto m0 = make(false, w);
  CHECK(m0.omega()[m0.slot(0)] == 0.0);
  // (the uncommitted force evaluation before the first kick still sees the ω set by set_disc_velocity:
  // B starts with 1.6e-8 m/s, 4.8e-7 N of the 2 N drag)
  CHECK(std::fabs(m0.unbalanced_fx()[m0.slot(1)]) < 1e-5 * kt * w * arm * dt);
}

TEST_CASE("proxies turn with the beam, and their torque reaches the beam as a nodal moment") {
  // A cantilever (fixed tip, head load) with one heavy free disc touching the middle proxy. The
  // integrated proxy spin Σ ω dt equals the beam's rotation at the proxy's arc position (to one step:
  // ω for the next drift is set by post_step), and the proxy's unbalanced torque is the beam's nodal
  // moment load at its node (the proxies sit on the nodes).
  coupling::PileSpec s;
  s.name = "p";
  s.axis = {{0, 3}, {0, 0}};
  s.proxy_radius = 0.15;
  s.E = 2.06e11;
  s.section.I = 1.49e-4;
  s.tip = "fixed";
  coupling::PileModel P(s);
  dem::Model m;
  m.set_quiet(true);
  const double dt = 1e-5;
  m.set_dt(dt);
  P.install(m, 0, 2000, 16);
  m.set_default_law(dem::LinearLaw::Params{1e8, 1e8, 10.0, 0, 0});
  const auto ids = P.proxy_ids();
  const size_t k = ids.size() / 2;
  const Vec2 c{m.x()[m.slot(ids[k])], m.y()[m.slot(ids[k])]};
  m.add_disc({c.x + 0.3 - 1e-4, c.y, 0.15, 1e6, 0, 0});  // beside proxy k, touching; heavy, no gravity
  P.start(dt, 500, 12.0, 2 * dt);
  std::vector<double> ang(ids.size(), 0.0);
  for (int n = 0; n < 3000; ++n) {
    m.step(1);
    for (size_t j = 0; j < ids.size(); ++j) ang[j] += m.omega()[m.slot(ids[j])] * dt;
    P.post_step(m, 1e5);
  }
  double th_max = 0;
  for (size_t j = 0; j < ids.size(); ++j) {
    const auto& a = P.attached()[j];
    REQUIRE(a.id == ids[j]);
    const double th = P.beam().point_state(P.u(), a.s).rotation;
    th_max = std::max(th_max, std::fabs(th));
    CHECK(ang[j] + m.omega()[m.slot(ids[j])] * dt == Approx(th).margin(1e-12 + 1e-9 * std::fabs(th)));
  }
  CHECK(th_max > 1e-4);  // the beam did turn
  // the torque of the soil disc's contact on proxy k is the nodal moment at node k
  const double tq = m.unbalanced_torque()[m.slot(ids[k])];
  CHECK(std::fabs(tq) > 0);
  CHECK(P.soil_loads()[beam::Beam::dof(k, beam::Dof::R)] == Approx(tq).epsilon(1e-12));
}
