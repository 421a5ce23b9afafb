// The small-strain G fit of the DEM simple shear test (coupling/simple_shear.hpp fit_modulus) and
// the DEM calibration loops on a reduced specimen (docs/effective-stress.md §7.1).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>

#include "coupling/simple_shear.hpp"
#include "tests/table12_specimen.hpp"

using namespace ryudo::coupling;

namespace {
std::vector<ShearSample> hyperbola(double G0, double tmax, double noise_Pa, double tau0, int n = 400, double gmax = 4e-4,
                                   unsigned seed = 1) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<ShearSample> v;
  const double gr = tmax / G0;
  for (int i = 0; i <= n; ++i) {
    ShearSample x;
    x.gamma = 1e-3 + gmax * i / n;  // γ_0 = 1e-3: the fit works on γ − γ_0
    const double g = x.gamma - 1e-3;
    x.tau = tau0 + G0 * g / (1 + g / gr) + noise_Pa * N(rng);
    v.push_back(x);
  }
  return v;
}

SimpleShearSpec reduced(const char* law) {
  return ryudo::test::table12_specimen(law, true);
}
}  // namespace

TEST_CASE("G fit: a clean backbone gives the backbone's window modulus; an offset tau_0 does not matter", "[dem_calibrate]") {
  const auto v = hyperbola(73.6e6, 59e3, 0.0, 350.0);
  const auto f = fit_modulus(v, 1e-3, kGFitLo, kGFitHi);
  const double ref = backbone_window_modulus(v, 1e-3, kGFitLo, kGFitHi, 73.6e6, 59e3);
  std::printf("clean: G measured %.6g Pa reference %.6g Pa error %.2e tolerance 1e-9 (%d points; backbone G0 73.6e6)\n",
              f.G_Pa, ref, f.G_Pa / ref - 1, f.points);
  REQUIRE(f.ok);
  CHECK(std::fabs(f.G_Pa / ref - 1) < 1e-9);
  const auto f0 = fit_modulus(hyperbola(73.6e6, 59e3, 0.0, 0.0), 1e-3, kGFitLo, kGFitHi);
  CHECK(std::fabs(f0.G_Pa / f.G_Pa - 1) < 1e-9);               // τ_0 goes into the intercept only
  CHECK(std::fabs(f.intercept_Pa - f0.intercept_Pa - 350.0) < 1e-6);
  CHECK(ref < 73.6e6);
  CHECK(ref > 0.85 * 73.6e6);  // over [1e-5, 1e-4] the secant of the hyperbola (γ_r = 8e-4) is 0.89–0.99 G0
}

TEST_CASE("G fit: noisy, negative and empty windows are refused, not returned", "[dem_calibrate]") {
  // noise of 2 kPa on a 7 kPa rise over the window: standard error far above 10 % of G
  const auto noisy = hyperbola(73.6e6, 59e3, 2000.0, 0.0, 60);
  const auto fn = fit_modulus(noisy, 1e-3, kGFitLo, kGFitHi);
  std::printf("noisy: G %.4g ± %.2g Pa, ok %d (%s)\n", fn.G_Pa, fn.se_Pa, fn.ok ? 1 : 0, fn.why.c_str());
  CHECK_FALSE(fn.ok);
  // a falling record (the −0.5 MPa fit of docs/effective-stress.md §9)
  auto fall = hyperbola(73.6e6, 59e3, 0.0, 0.0);
  for (auto& x : fall) x.tau = -0.5e6 * (x.gamma - 1e-3);
  const auto ff = fit_modulus(fall, 1e-3, kGFitLo, kGFitHi);
  std::printf("falling: G %.4g Pa, ok %d (%s)\n", ff.G_Pa, ff.ok ? 1 : 0, ff.why.c_str());
  CHECK_FALSE(ff.ok);
  CHECK(ff.G_Pa < 0);
  const auto fe = fit_modulus(fall, 1e-3, 1.0, 2.0);
  CHECK_FALSE(fe.ok);
  CHECK(fe.points == 0);
  // mild noise passes and is close
  const auto mild = hyperbola(73.6e6, 59e3, 50.0, 0.0);
  const auto fm = fit_modulus(mild, 1e-3, kGFitLo, kGFitHi);
  const double ref = backbone_window_modulus(mild, 1e-3, kGFitLo, kGFitHi, 73.6e6, 59e3);
  std::printf("mild noise: G measured %.5g Pa reference %.5g Pa error %.3f tolerance 0.03 (se %.2g)\n", fm.G_Pa, ref,
              fm.G_Pa / ref - 1, fm.se_Pa);
  CHECK(fm.ok);
  CHECK(std::fabs(fm.G_Pa / ref - 1) < 0.03);
}

TEST_CASE("G fit on the reduced DEM specimen: positive, and its standard error within 10 %", "[dem_calibrate]") {
  for (std::uint64_t seed : {1u, 3u}) {
    SimpleShearSpec s = reduced("iwan_dry");
    s.seed = seed;
    Specimen S = build_specimen(s);
    const auto r = run_monotonic(S, 0.002, 0.002);
    std::printf("reduced specimen seed %d: %zu discs, Iwan equilibrium unbalanced %.2e; G %.4g ± %.2g Pa over [%g, %g] "
                "(%d points) %s; tau_peak(γ ≤ 0.2 %%) %.4g Pa; wall %.2f s\n",
                static_cast<int>(seed), S.discs, S.iwan_equilibrium_ratio, r.fit.G_Pa, r.fit.se_Pa, r.fit.lo, r.fit.hi,
                r.fit.points, r.fit.ok ? "ok" : r.fit.why.c_str(), r.tau_peak_Pa, r.wall_s + S.wall_s);
    CHECK(r.fit.ok);
    CHECK(r.G_Pa > 1e6);
    CHECK(r.fit.se_Pa < 0.1 * r.fit.G_Pa);
  }
}
