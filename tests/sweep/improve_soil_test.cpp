// The improved zone's soil at the end of a run (#21 item 4's "mobilised τ/τ_max inside an improved zone", measured on the
// zone's soil contacts, not only its bonds; coupling/improve.cpp soil_stress): the Love–Weber mean stress of the contact
// forces on the zone's discs. On the tests' tiny box at rest after a short shake its vertical stress is the geostatic
// effective stress at the zone's centroid, τ follows from the logged components, the ratio is τ over the material's τ_max,
// and a zone switched off writes none of it.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {
const std::string kCase = test::source("tests/sweep/improve_tiny.toml").string();

struct Logged {
  double sxx = NAN, syy = NAN, sxy = NAN, tau = NAN;
};
Logged logged(const fs::path& run_log) {
  Logged L;
  std::smatch m;
  const std::string t = test::slurp(run_log);
  const std::regex re("modifier dmm: the zone's soil at the end \\(contact forces, bonds apart\\): σxx ([-0-9.e+]+) Pa, σyy ([-0-9.e+]+) Pa, "
                      "σxy ([-0-9.e+]+) Pa \\(compression > 0\\), τ ([-0-9.e+]+) Pa");
  if (std::regex_search(t, m, re)) L = {std::stod(m[1]), std::stod(m[2]), std::stod(m[3]), std::stod(m[4])};
  return L;
}
}  // namespace

TEST_CASE("the improved zone's soil stress: geostatic at rest, τ from its components, the ratio over the material's τ_max",
          "[sweep][improve]") {
  const fs::path out = fs::temp_directory_path() / "ryudo_improve_soil_test";
  fs::remove_all(out);
  const auto r = test::run_ryudo("-q run " + kCase + " --out " + out.string() + " --threads 1 --set materials.DMM.tau_max_Pa=5e4");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::string sum = test::slurp(out / "improve_tiny" / "summary.json");
  const double tau = test::json_key(sum, "improved.dmm.soil_tau_Pa"), ratio = test::json_key(sum, "improved.dmm.soil_tau_ratio");
  CHECK(tau > 0);
  CHECK(ratio == Approx(tau / 5e4).epsilon(1e-9));
  CHECK(test::json_key(sum, "improved_soil_tau_ratio_max") == Approx(ratio).epsilon(1e-12));
  CHECK(test::json_key(sum, "improved_soil_tau_ratio_mean") == Approx(ratio).epsilon(1e-12));
  const Logged L = logged(out / "improve_tiny" / "run.log");
  REQUIRE(std::isfinite(L.syy));
  CHECK(L.tau == Approx(tau).epsilon(1e-3));
  CHECK(L.tau == Approx(std::sqrt(0.25 * (L.sxx - L.syy) * (L.sxx - L.syy) + L.sxy * L.sxy)).epsilon(2e-3));
  // the zone (x 1–2 m, y 0–0.6 m) of the 1 m high box, water at 0.5 m, γ_t 19 kN/m³: at its centroid (y 0.3 m) the
  // effective vertical stress is 0.5 × 19000 + 0.2 × (19000 − 9810) Pa, within the packing's own surface and porosity
  const double sv = 0.5 * 19000.0 + 0.2 * (19000.0 - 9810.0);
  CHECK(L.syy == Approx(sv).epsilon(0.15));  // measured −7.7 % (seed 3); without the (1 − n) of the area −22 %
  CHECK(L.sxx > 0.3 * L.syy);  // compression both ways: an at-rest earth pressure, not a sign error
  CHECK(L.sxx < 1.5 * L.syy);

  // without τ_max (the tiny box's linear DMM): τ only; with the zone switched off: nothing
  const fs::path out2 = fs::temp_directory_path() / "ryudo_improve_soil_test2";
  fs::remove_all(out2);
  const auto r2 = test::run_ryudo("-q run " + kCase + " --out " + out2.string() + " --threads 1");
  REQUIRE(r2.rc == 0);
  const std::string sum2 = test::slurp(out2 / "improve_tiny" / "summary.json");
  CHECK(test::json_key(sum2, "improved.dmm.soil_tau_Pa") == Approx(tau).epsilon(1e-12));  // τ_max does not enter the run
  CHECK(sum2.find("soil_tau_ratio") == std::string::npos);
  const auto r3 = test::run_ryudo("-q run " + kCase + " --out " + out2.string() + " --threads 1 --set modifiers.dmm.enabled=false");
  REQUIRE(r3.rc == 0);
  CHECK(test::slurp(out2 / "improve_tiny" / "summary.json").find("soil_tau") == std::string::npos);
  fs::remove_all(out);
  fs::remove_all(out2);
}
