// Seed averaging of the DEM element test (docs/effective-stress.md §7.4): the statistics, the rule
// for a seed that does not liquefy (it enters at the cap, flagged; the mean is a lower bound), and
// the calibrator working on the seed mean, on the reduced specimen (3 m × 3 m, R̄ = 15 cm, 106 discs).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "coupling/simple_shear.hpp"
#include "tests/table12_specimen.hpp"

using namespace ryudo::coupling;

namespace {
SimpleShearCase reduced(double alpha) {
  SimpleShearCase c;
  c.spec = ryudo::test::table12_specimen("iwan_sand", true);
  SimpleShearSpec& s = c.spec;
  s.material.alpha = alpha;
  c.frequency = 2.0;
  c.max_cycles = 3;
  return c;
}
}  // namespace

TEST_CASE("seed_stats: mean, sample sd, standard error, median; a censored seed enters at the cap", "[seed_average]") {
  const auto a = seed_stats({18, 20, 22}, {true, true, true}, 40);
  std::printf("{18, 20, 22}: mean %g sd %g se %g median %g (reference 20, 2, 2/sqrt(3) = %g, 20)\n", a.mean, a.sd, a.se,
              a.median, 2 / std::sqrt(3.0));
  CHECK(a.n == 3);
  CHECK(a.censored == 0);
  CHECK_FALSE(a.lower_bound);
  CHECK(a.mean == Approx(20).epsilon(1e-15));
  CHECK(a.sd == Approx(2).epsilon(1e-15));
  CHECK(a.se == Approx(2 / std::sqrt(3.0)).epsilon(1e-15));
  CHECK(a.median == 20);
  // the second seed did not liquefy within 40 cycles: its N_L (ignored) is replaced by the cap
  const auto b = seed_stats({18, 7, 22}, {true, false, true}, 40);
  std::printf("{18, >40, 22}: mean %g (reference (18+40+22)/3 = %g, a lower bound), median %g, censored %d\n", b.mean,
              80.0 / 3, b.median, b.censored);
  CHECK(b.censored == 1);
  CHECK(b.liquefied() == 2);
  CHECK(b.lower_bound);
  CHECK(b.mean == Approx(80.0 / 3).epsilon(1e-15));
  CHECK(b.median == 22);
  CHECK(b.max == 40);
  const auto c = seed_stats({1, 2}, {false, false}, 30);
  CHECK(c.liquefied() == 0);
  CHECK(c.mean == 30);
  const auto one = seed_stats({16}, {true}, 40);
  CHECK(one.sd == 0);
  CHECK(one.mean == 16);
  CHECK_THROWS(seed_stats({1, 2}, {true}, 10));
}

TEST_CASE("calibrate_alpha_dem with seeds: every seed is the single-specimen run of its seed, the secant sees the mean",
          "[seed_average]") {
  const double alpha = 200.0, csr = 0.1;
  SimpleShearCase c = reduced(alpha);
  // each seed alone, as `ryudo element --dem` (seeds 1) runs it
  std::vector<CyclicResult> direct;
  for (std::uint64_t seed : {1u, 2u}) {
    SimpleShearSpec s = c.spec;
    s.seed = seed;
    Specimen S = build_specimen(s);
    direct.push_back(run_cyclic(S, csr, c.frequency, c.max_cycles));
    const auto& r = direct.back();
    std::printf("seed %d alone: N_L %g (%s), %d half cycles, %.4f s simulated\n", static_cast<int>(seed),
                r.liquefied ? r.N_L : -1.0, r.liquefied ? r.criterion.c_str() : "none", r.half_cycles, r.sim_s);
  }
  std::vector<AlphaDemStep> steps;
  const auto ad = calibrate_alpha_dem(c, csr, 20, 2, alpha, 1, [&](const AlphaDemStep& s) { steps.push_back(s); }, 2);
  REQUIRE(steps.size() == 1);
  const auto& st = steps[0];
  REQUIRE(st.runs.size() == 2);
  for (int i = 0; i < 2; ++i) {  // bit for bit the run of that seed alone
    CHECK(st.runs[i].liquefied == direct[i].liquefied);
    CHECK(st.runs[i].N_L == direct[i].N_L);
    CHECK(st.runs[i].half_cycles == direct[i].half_cycles);
    CHECK(st.runs[i].sim_s == direct[i].sim_s);
    CHECK(st.runs[i].ru_end_of_cycle == direct[i].ru_end_of_cycle);
    CHECK(st.runs[i].samples.empty());  // records dropped in the loop
  }
  const auto ref = seed_stats({direct[0].N_L, direct[1].N_L}, {direct[0].liquefied, direct[1].liquefied}, c.max_cycles);
  std::printf("calibrator, 2 seeds: N_L %g (reference mean %g), sd %g, censored %d, criterion '%s'; result alpha %g N_L %g ok %d\n",
              st.N_L, ref.mean, st.stats.sd, st.stats.censored, st.criterion.c_str(), ad.alpha, ad.N_L, ad.ok ? 1 : 0);
  CHECK(st.stats.mean == ref.mean);
  CHECK(st.stats.censored == ref.censored);
  CHECK(st.N_L == (ref.liquefied() > 0 ? ref.mean : -1.0));
  CHECK(ad.alpha == alpha);
  CHECK_FALSE(ad.ok);  // N_L ≤ 3 cycles here, target 20 ± 2
  CHECK_THROWS(calibrate_alpha_dem(c, csr, 20, 2, alpha, 1, {}, 0));

  // a cap of 1 cycle: seed 1 (N_L 2.5) is censored and enters at 1, seed 2 liquefies at 1; the mean 1
  // meets a target of 1 ± 0.5, but a mean with a censored seed is a lower bound: it must not pass
  if (direct[0].liquefied && direct[0].N_L > 1 && direct[1].liquefied && direct[1].N_L <= 1) {
    c.max_cycles = 1;
    std::vector<AlphaDemStep> s1;
    // three runs allowed: the censored mean (1, at or below the target's top 1.5) cannot be placed against the
    // target, so the calibrator stops after the first instead of taking it as a bracket end
    const auto ac = calibrate_alpha_dem(c, csr, 1.0, 0.5, alpha, 3, [&](const AlphaDemStep& s) { s1.push_back(s); }, 2);
    REQUIRE(s1.size() == 1);
    CHECK(ac.message.find("raise --dem-max-cycles") != std::string::npos);
    std::printf("cap 1 cycle: N_L per seed %s %g / %s %g, mean %g (lower bound %d, censored %d), target 1 +- 0.5: ok %d "
                "(reference: not ok)\n",
                s1[0].runs[0].liquefied ? "" : ">", s1[0].runs[0].liquefied ? s1[0].runs[0].N_L : 1.0,
                s1[0].runs[1].liquefied ? "" : ">", s1[0].runs[1].N_L, s1[0].stats.mean, s1[0].stats.lower_bound ? 1 : 0,
                s1[0].stats.censored, ac.ok ? 1 : 0);
    CHECK(s1[0].stats.censored == 1);
    CHECK(s1[0].stats.lower_bound);
    // the censoring rule: seed 1 (not liquefied within the 1-cycle cap) enters at the cap, seed 2 with its N_L
    CHECK(s1[0].stats.mean == Approx((1.0 + s1[0].runs[1].N_L) / 2.0).epsilon(1e-12));
    CHECK_FALSE(ac.ok);
  } else {
    FAIL("the reduced specimen no longer gives seed 1 N_L > 1 and seed 2 N_L <= 1 at alpha 200: pick other seeds");
  }
}

TEST_CASE("calibrate_micro_macro with seeds: the step's G and tau_peak are the seed means", "[seed_average]") {
  SimpleShearCase c = reduced(0.14);
  c.monotonic_gamma = 0.002;
  c.monotonic_rate = 0.002;
  std::vector<double> G, T;
  for (std::uint64_t seed : {1u, 2u}) {
    SimpleShearSpec s = c.spec;
    s.seed = seed;
    s.law = "iwan_dry";
    s.material.contact_G_factor = 1.0;
    Specimen S = build_specimen(s);
    const auto m = run_monotonic(S, c.monotonic_gamma, c.monotonic_rate, 20, c.g_fit_lo, c.g_fit_hi);
    REQUIRE(m.fit.ok);
    G.push_back(m.fit.G_Pa);
    T.push_back(m.tau_peak_Pa);
  }
  std::vector<MicroMacroStep> steps;
  (void)calibrate_micro_macro(c, 0.1, 0.1, 1, 1.0, [&](const MicroMacroStep& s) { steps.push_back(s); }, 2);
  REQUIRE(steps.size() == 1);
  std::printf("micro-macro, 2 seeds: G %.6g Pa (reference mean %.6g of %.6g, %.6g), tau_peak %.6g Pa (reference %.6g)\n",
              steps[0].G_Pa, 0.5 * (G[0] + G[1]), G[0], G[1], steps[0].tau_peak_Pa, 0.5 * (T[0] + T[1]));
  CHECK(steps[0].fit_ok);
  CHECK(steps[0].G_Pa == Approx(0.5 * (G[0] + G[1])).epsilon(1e-14));
  CHECK(steps[0].tau_peak_Pa == Approx(0.5 * (T[0] + T[1])).epsilon(1e-14));
  CHECK(steps[0].G_se_Pa == Approx(std::fabs(G[0] - G[1]) / 2).epsilon(1e-12));  // sd/√2 of two values
}
