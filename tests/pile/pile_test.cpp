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

namespace {
std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}
double key(const std::string& json, const std::string& k) {
  const auto i = json.find("\"" + k + "\"");
  REQUIRE(i != std::string::npos);
  return std::stod(json.substr(json.find(':', i) + 1));
}
}  // namespace

TEST_CASE("fixed-tip pile without soil reproduces the beam-only cantilever") {
  coupling::PileSpec s;
  s.name = "p";
  s.axis = {{0, 10}, {0, 0}};
  s.proxy_radius = 0.15;
  s.E = 2.06e11;
  s.I = 1.49e-4;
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
  const double EI = s.E * s.I, L = 10;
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
  auto r2 = test::run_ryudo("run " + c + " --threads 2 --out pile_t2");
  REQUIRE(r2.rc == 0);
  const auto s1 = slurp("pile_t1/single_pile_reduced/summary.json"), s2 = slurp("pile_t2/single_pile_reduced/summary.json");
  CHECK(key(s1, "pile_top_dx_m") == key(s2, "pile_top_dx_m"));
  CHECK(key(s1, "pile_M_max_Nm_per_m") == key(s2, "pile_M_max_Nm_per_m"));
  CHECK(key(s1, "pile_top_dx_m") > 0);
  CHECK(std::fabs(key(s1, "pile_energy_beam_balance_rel")) < 1e-6);
  // the coupled balance (head work = beam strain + beam damping + soil strain, kinetic, gravity and every
  // dissipation dem tracks) closes within 2 % of the head work at equilibrium (issue 6)
  CHECK(std::fabs(key(s1, "pile_energy_coupled_balance_rel")) < 0.02);
  CHECK(key(s1, "pile_equilibrium_residual") < 1e-3);
  const auto py = slurp("pile_t1/single_pile_reduced/pile_0_py.csv");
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
  const auto s0 = slurp("pile_fill0/single_pile_reduced/summary.json");
  auto r1 = test::run_ryudo("run " + c + " --threads 1 --out pile_fill1");
  REQUIRE(r1.rc == 0);
  const auto s1 = slurp("pile_fill1/single_pile_reduced/summary.json");
  CHECK(key(s0, "pile_trench_discs_added") == 0);
  CHECK(key(s1, "pile_trench_discs_added") > 0);
  const double n = key(s1, "pile_proxies_below_ground");
  CHECK(key(s1, "pile_proxies_touching_front") >= 0.5 * n);
  CHECK(key(s1, "pile_proxies_touching_back") >= 0.5 * n);
  CHECK(key(s1, "pile_soil_gap_front_mean_m") < 0.03);
  CHECK(key(s0, "pile_proxies_touching_front") < key(s1, "pile_proxies_touching_front"));
  CHECK(key(s0, "pile_soil_gap_front_mean_m") > 0.1);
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
