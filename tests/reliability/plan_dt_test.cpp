// The plan's time step for the effective-stress stages (coupling/plan.cpp, Plan::dt_shake): once settled,
// Model::critical_dt() adds every contact's Iwan shear stiffness S κ G / d_c, which on calibrated ground can
// exceed K_n; `ryudo info`, the run limits and the sweep's cost estimate the shake's steps from it. The
// expected values are written from the formula (0.2 √(m_min / (5 κ G))) with the case's numbers, not read
// back from the plan's own arithmetic.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "coupling/plan.hpp"
#include "io/case.hpp"
#include "io/ground.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

namespace {
const std::string kDamaged = test::source("cases/yodogawa_damaged/case.toml").string();

coupling::Plan plan_of(const std::vector<std::string>& sets) {
  const auto cs = io::CaseFile::load(kDamaged, sets);
  return coupling::make_plan(cs);
}
}  // namespace

TEST_CASE("the shake's dt estimate includes the Iwan stiffness once κ G at the force chains exceeds K_n", "[plan]") {
  SECTION("the case's own κ = 1 (no ground file): 5 κ G of its stiffest layer (No.5: 6.05e8 N/m) stays below K_n 1.22e9: one dt") {
    const auto p = plan_of({"ground.file="});
    CHECK(!p.ground.file);
    CHECK(p.k_es_est == Approx(5.0 * 120.91e6).epsilon(1e-12));
    CHECK(p.dt_shake == p.dt);
  }
  SECTION("on the case's ground.toml: 5 κ G of the stiffest calibrated layer, κ as the file sets it") {
    const auto p = plan_of({});
    REQUIRE(p.ground.file);
    // the file's κ for each layer (read here by the reader alone) times the layer's G_Pa from the case
    const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
    const auto cs = io::CaseFile::load(kDamaged, {"ground.file="});
    double k = 0.0;
    for (const auto& e : g.entries) {
      const std::string law = cs.str("materials." + e.material + ".law");
      if (law.rfind("iwan_", 0) != 0) continue;
      double kappa = 1.0;
      for (const auto& v : e.set)
        if (v.key == "contact_G_factor") kappa = v.value;
      k = std::max(k, 5.0 * kappa * cs.num("materials." + e.material + ".G_Pa"));
    }
    CHECK(k > 1.22e9);  // above K_n: the shake's dt is the Iwan one
    CHECK(p.k_es_est == Approx(k).epsilon(1e-12));
    CHECK(p.dt_shake == Approx(0.2 * std::sqrt(p.m_min / k)).epsilon(1e-12));
  }
  SECTION("κ = 20 on No.5: the shake's dt is 0.2 √(m_min / (5 κ G)), below the settle's") {
    const auto p = plan_of({"materials.No5_sand.contact_G_factor=20"});
    const double k = 5.0 * 20.0 * 120.91e6;
    CHECK(p.k_es_est == Approx(k).epsilon(1e-12));
    // m_min: the lightest disc of any layer, ρ_d π (r_lo R̄)² with every layer at R̄ = 0.30 m, r_lo 0.833 (the case's
    // radii); the lightest is the layer of least ρ_d = γ_t / (g (1 − n))
    CHECK(p.dt_shake == Approx(0.2 * std::sqrt(p.m_min / k)).epsilon(1e-12));
    CHECK(p.dt_shake < p.dt);
    CHECK(p.dt == Approx(0.2 * std::sqrt(p.m_min / 1.22e9)).epsilon(1e-12));  // the settle's: K_n of No.5
    const std::string s = p.summary();
    INFO(s);
    CHECK(s.find("dt once the Iwan laws are on") != std::string::npos);
    // the shake's step count is its duration over the shake's dt
    char want[64];
    std::snprintf(want, sizeof want, "steps: shake %.0f", p.shake_duration / p.dt_shake);
    CHECK(s.find(want) != std::string::npos);
  }
  SECTION("run.dt_s given: the user's dt everywhere (the run refuses it if it is above the shaking dt_crit)") {
    const auto p = plan_of({"materials.No5_sand.contact_G_factor=20", "run.dt_s=5e-5"});
    CHECK(p.dt == 5e-5);
    CHECK(p.dt_shake == 5e-5);
  }
  SECTION("a law without Iwan shear adds nothing") {
    std::vector<std::string> sets{"ground.file="};  // the file's entries are Iwan calibrations
    for (const char* m : {"No1_embankment", "No2_sand", "No3_sand", "No4_clay", "No5_sand", "No6_bearing"})
      sets.push_back(std::string("materials.") + m + ".law=linear");
    const auto p = plan_of(sets);
    CHECK(p.k_es_est == 0.0);
    CHECK(p.dt_shake == p.dt);
  }
}
