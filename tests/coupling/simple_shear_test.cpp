// The DEM cyclic simple shear element test (coupling/simple_shear.hpp), reduced: a small specimen
// of Table 2 discs, consolidated by the servo platen; the stress path of a few cycles; u builds
// under cyclic load and not under static load; the platen holds σ_v.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <fmt/format.h>

#include "coupling/simple_shear.hpp"
#include "tests/table12_specimen.hpp"
#include "core/error.hpp"

using namespace ryudo;
using namespace ryudo::coupling;

namespace {
SimpleShearSpec reduced(const char* law = "iwan_sand") {
  return ryudo::test::table12_specimen(law, true);
}
}  // namespace

TEST_CASE("simple shear: consolidation to sigma_v, static hold builds no u, cyclic load builds u", "[simple_shear]") {
  Specimen S = build_specimen(reduced());
  std::printf("specimen: %zu discs, porosity %.4f, platen %zu / base %zu discs, %d segments; sigma_v after packing "
              "%.4g Pa, after consolidation %.6g Pa (target 98000), tau %.3g Pa, eps_v %.3e, K_oed %.4g Pa, %.3f s "
              "simulated, wall %.2f s, dt %.3e s\n",
              S.discs, S.porosity, S.platen.size(), S.base.size(), S.segments, S.sigma_v0, S.sigma_v_now(), S.tau(),
              S.consolidation_eps_v, S.K_oed_Pa, S.consolidation_s, S.wall_s, S.model.dt());
  CHECK(S.discs > 80);
  CHECK(std::fabs(S.sigma_v_now() / 98e3 - 1) < 5e-3);
  CHECK(std::fabs(S.tau()) < 0.005 * 98e3);
  CHECK(std::fabs(S.porosity - 0.16) < 0.005);  // the packing target, then consolidated (unloaded) to sigma_v
  Specimen still = S;
  const double ru_static = run_hold(still, 1.0);
  std::printf("static hold 1 s: U/sigma_ini measured %.3e reference 0; sigma_v %.6g Pa\n", ru_static, still.sigma_v_now());
  CHECK(ru_static < 1e-6);
  CHECK(std::fabs(still.sigma_v_now() / 98e3 - 1) < 5e-3);
  const double tau_d = 0.10 * 98e3;
  const auto r = run_cyclic(S, 0.10, 2.0, 3);
  std::printf("cyclic CSR 0.10, 3 cycles: %d half cycles, liquefied %d, %ld steps, %.3f s simulated, wall %.2f s\n",
              r.half_cycles, r.liquefied ? 1 : 0, r.steps, r.sim_s, r.wall_s);
  for (const auto& x : r.reversals)
    std::printf("  reversal %d: t %.3f s gamma %+.4e tau %+.5g Pa (tau_d %.4g) sigma_v %.5g Pa U/sigma_ini %.4f\n",
                x.half_cycle, x.t, x.gamma, x.tau, tau_d, x.sigma_v, x.ru);
  // the stress path: reversals alternate at ±tau_d, strains alternate in sign, u builds cycle by cycle
  REQUIRE(r.half_cycles == 6);
  REQUIRE(r.ru_end_of_cycle.size() == 3);
  for (std::size_t k = 0; k < r.reversals.size(); ++k) {
    const double sign = k % 2 == 0 ? 1.0 : -1.0;
    CHECK(sign * r.reversals[k].tau >= tau_d);
    CHECK(sign * r.reversals[k].tau < 1.02 * tau_d);
    CHECK(sign * r.reversals[k].gamma > 0);
  }
  CHECK(r.ru_end_of_cycle[0] > 0.005);
  CHECK(r.ru_end_of_cycle[1] > r.ru_end_of_cycle[0]);
  CHECK(r.ru_end_of_cycle[2] > r.ru_end_of_cycle[1]);
  // after the first quarter cycle (its rate is estimated from the contact G0) a cycle lasts about 1/f
  const double period = (r.reversals[5].t - r.reversals[1].t) / 2.0;
  std::printf("  cycles 2-3: period %.3f s (1/f = 0.5 s)\n", period);
  CHECK(period < 1.0);
  for (const auto& x : r.reversals) CHECK(std::fabs(x.sigma_v / 98e3 - 1) < 0.1);  // the servo holds σ_v
}

TEST_CASE("simple shear: monotonic drained shear gives a stiffness and a strength", "[simple_shear]") {
  Specimen S = build_specimen(reduced("iwan_dry"));
  const auto r = run_monotonic(S, 0.01, 0.002);
  std::printf("monotonic (iwan_dry): G %.4g Pa, tau_peak %.4g Pa at gamma %.3e, wall %.2f s\n", r.G_Pa, r.tau_peak_Pa,
              r.gamma_at_peak, r.wall_s);
  CHECK(r.G_Pa > 1e6);
  CHECK(r.tau_peak_Pa > 0.2 * 98e3);
  CHECK(r.samples.back().ru == 0.0);
}

TEST_CASE("simple shear: specimen file errors name the file and key", "[simple_shear]") {
  const std::string dir = std::string(RYUDO_SOURCE_DIR) + "/cases/cyclic_simple_shear/";
  const auto c = read_simple_shear_case(dir + "specimen.toml");
  CHECK(c.spec.width == 12.0);
  CHECK(c.radii.size() == 3);
  CHECK(c.spec.material.alpha.value() == 0.14);
  SimpleShearSpec bad = reduced();
  bad.radius = 15;  // cm?
  CHECK_THROWS_AS(build_specimen(bad), InputError);
  try {
    build_specimen(bad);
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("radius_m") != std::string::npos);
  }
}
