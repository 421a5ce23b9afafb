// A calibrated specimen against its calibration's own targets (#20): the damaged Yodo-gawa No.2 sand with the contact
// parameters of cases/yodogawa_damaged/ground.toml, on the element that calibration ran on (`ryudo calibrate --case`: cut
// from a settled periodic column, 24 m × 6 m, σ'v = σ_ini at mid-height; docs/effective-stress.md §10.8–10.9). Over packing
// seeds 1…K it checks the seed means of
//   G     the band-median interior G of 3 small cycles at γ_a 2e-5, 0.125 Hz (the calibration's G), against target.G_Pa;
//   τ     the peak τ of a drained monotonic shear to γ 3 % at 0.002 /s, against target.tau_max_Pa;
// each within the tolerance the calibration's own seed scatter allows for a K-seed mean: 3 sd/√K, with sd = se √n from
// the file's achieved standard error over its n seeds (both printed with the result). The entry is No.2's slope-holding
// one (μ_r 0.2 with a low shear cap; the μ_r 0 entry it replaced: docs/effective-stress.md §10.10). So the contacts of a
// ground several times too soft or too stiff fail, and so does the strength of the uncalibrated case contacts (μ_r 0.2
// and the default cap: τ_peak 1.9 × τ_max); a G error within the scatter of three seeds passes. The targets and the
// scatter come from the file; nothing here is fitted to this test's seeds.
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

using namespace ryudo;

TEST_CASE("No.2 sand on its calibrated contacts gives the calibration's G and peak tau within its seed scatter") {
  const std::string case_file = test::source("cases/yodogawa_damaged/case.toml").string();
  const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
  const io::GroundCalibration& e = test::ground_entry(g, "No2_sand");
  io::LayerMaterial lm = io::read_layer_material(case_file, "No2_sand", "box", "iwan_dry");
  REQUIRE(e.radius == Approx(lm.radius_m.value_or(0.3)));
  // the tangential form the entry holds for (its condition, written by calibrate --case --shear-update), as a run applies it
  for (const auto& cd : e.conditions)
    if (cd.key == "shear_update" && cd.str) lm.shear_update = *cd.str;
  verification::element::CalibrationSet set;
  for (const auto& v : e.set) set.emplace_back(v.key, v.value);
  const coupling::SimpleShearSpec sp = verification::element::case_element(lm, "calibrated_specimen_test", *e.sigma_v, 24.0, set);
  const test::CalibratedMeans m = test::measure_calibrated(e, sp, 3);
  CHECK(m.tol_G < 0.5);  // a calibration whose scatter allows any G would make this check empty
  CHECK(m.tol_tau < 0.3);
}
