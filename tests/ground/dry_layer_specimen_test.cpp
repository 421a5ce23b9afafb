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
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"
#include "verification/ground/layer_water.hpp"

using namespace ryudo;

TEST_CASE("No.1 embankment: the dry cut element on its calibrated contacts gives the calibration's G and peak tau") {
  const std::string case_file = test::source("cases/yodogawa_damaged/case.toml").string();
  const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
  const io::GroundCalibration* e = nullptr;
  for (const auto& x : g.entries)
    if (x.material == "No1_embankment") e = &x;
  REQUIRE(e != nullptr);
  REQUIRE(e->sigma_v.has_value());
  REQUIRE(e->seeds.size() >= 5);
  const io::LayerMaterial lm = io::read_layer_material(case_file, "No1_embankment", "box", "iwan_dry");
  REQUIRE(e->radius == Approx(lm.radius_m.value_or(0.3)));
  verification::element::CalibrationSet set;
  for (const auto& v : e->set) set.emplace_back(v.key, v.value);
  coupling::SimpleShearSpec sp = verification::element::case_element(lm, "dry_layer_specimen_test", *e->sigma_v, 24.0, set);
  const auto water = verification::ground::layer_water(case_file, "No1_embankment");
  REQUIRE_FALSE(water.submerged);
  sp.submerged = water.submerged;
  const double gamma_t = lm.unit_weight_N_per_m3.value(), buoyant_3m = (gamma_t - 9.81e3) * 3.0;
  const int K = 3;
  std::vector<double> G, tau;
  for (int s = 1; s <= K; ++s) {
    coupling::SimpleShearSpec x = sp;
    x.seed = static_cast<std::uint64_t>(s);
    coupling::Specimen S = coupling::build_specimen(x);
    INFO("seed " << s << ": overburden above mid-height " << S.overburden_mid << " Pa, buoyant bound " << buoyant_3m << " Pa");
    CHECK(S.overburden_mid > buoyant_3m);
    G.push_back(coupling::run_small_cycles(S, 2e-5, 3, 0.125).G_interior_median_Pa);
    tau.push_back(coupling::run_monotonic(S, 0.03, 0.002, 20).tau_peak_Pa);
  }
  const auto Gs = coupling::sample_stats(G), Ts = coupling::sample_stats(tau);
  const double n = static_cast<double>(e->seeds.size());
  const double sd_G = e->G_se * std::sqrt(n) / e->G_mean, sd_T = e->tau_se * std::sqrt(n) / e->tau_mean;  // relative, per seed
  const double tol_G = 3.0 * sd_G / std::sqrt(K), tol_T = 3.0 * sd_T / std::sqrt(K);
  INFO("G seeds 1-" << K << ": " << Gs.mean << " Pa (target " << e->target_G << ", tolerance " << tol_G << "); tau_peak "
                    << Ts.mean << " Pa (target " << e->target_tau << ", tolerance " << tol_T << ")");
  CHECK(tol_G < 0.5);
  CHECK(tol_T < 0.5);
  CHECK(std::fabs(Gs.mean / e->target_G - 1.0) <= tol_G);
  CHECK(std::fabs(Ts.mean / e->target_tau - 1.0) <= tol_T);
}
