// A dry layer's calibrated specimen (#20 item 3; docs/effective-stress.md §10.11): the damaged Yodo-gawa No.1 embankment lies
// above the case's water table, so the element `ryudo calibrate --case` cuts for it comes from a column settled under γ_t, not
// the buoyant weight (verification::ground::layer_water). On the contacts of cases/yodogawa_damaged/ground.toml, packing seeds
// 1…3, it checks
//   * the column is dry: the free discs' weight above the element's mid-height (Specimen::overburden_mid) exceeds what a buoyant
//     column could carry over the 3 m above mid-height, γ' · 3 m (measured ≈ 41 kPa dry, ≈ 18 kPa buoyant, seed 1);
//   * the seed means of the band-median interior G (3 cycles at γ_a 2e-5, 0.125 Hz) and of the drained peak τ (γ 3 %, 0.002 /s)
//     against the file's targets within 3 sd/√3, sd = se √n of the file's own seed scatter (as calibrated_specimen_test).
// The buoyant column reads τ_peak 67.3 kPa on seed 1 (+72 % of τ_max 39.1 kPa) and fails both.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "tests/ground/calibrated_layer.hpp"
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"
#include "verification/ground/layer_water.hpp"

using namespace ryudo;

TEST_CASE("No.1 embankment: the dry cut element on its calibrated contacts gives the calibration's G and peak tau") {
  const std::string case_file = test::source("cases/yodogawa_damaged/case.toml").string();
  const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
  const io::GroundCalibration& e = test::ground_entry(g, "No1_embankment");
  const io::LayerMaterial lm = io::read_layer_material(case_file, "No1_embankment", "box", "iwan_dry");
  REQUIRE(e.radius == Approx(lm.radius_m.value_or(0.3)));
  verification::element::CalibrationSet set;
  for (const auto& v : e.set) set.emplace_back(v.key, v.value);
  coupling::SimpleShearSpec sp = verification::element::case_element(lm, "dry_layer_specimen_test", *e.sigma_v, 24.0, set);
  const auto water = verification::ground::layer_water(case_file, "No1_embankment");
  REQUIRE_FALSE(water.submerged);
  sp.submerged = water.submerged;
  const double gamma_t = lm.unit_weight_N_per_m3.value(), buoyant_3m = (gamma_t - 9.81e3) * 3.0;
  const test::CalibratedMeans m = test::measure_calibrated(e, sp, 3, [&](const coupling::Specimen& S, int s) {
    INFO("seed " << s << ": overburden above mid-height " << S.overburden_mid << " Pa, buoyant bound " << buoyant_3m << " Pa");
    CHECK(S.overburden_mid > buoyant_3m);
  });
  CHECK(m.tol_G < 0.5);
  CHECK(m.tol_tau < 0.5);
}
