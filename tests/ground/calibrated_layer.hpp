// The calibrated-layer check shared by the ground tests: a layer's entry of a ground file, its cut element run over
// seeds 1..K (small cycles for G, drained monotonic shear for the peak tau), and the tolerance the entry's own seed
// scatter allows for a K-seed mean (3 sd / sqrt(K), sd = se sqrt(n) of the entry's n seeds, relative).
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"

namespace ryudo::test {

// The entry of `material` in the ground file g (REQUIREs that it exists, has its sigma_v and at least five seeds).
inline const io::GroundCalibration& ground_entry(const io::GroundFile& g, const std::string& material) {
  const io::GroundCalibration* e = nullptr;
  for (const auto& x : g.entries)
    if (x.material == material) e = &x;
  REQUIRE(e != nullptr);
  REQUIRE(e->sigma_v.has_value());
  REQUIRE(e->seeds.size() >= 5);
  return *e;
}

struct CalibratedMeans {
  double G_mean = 0, tau_mean = 0;  // seed means over 1..K [Pa]
  double tol_G = 0, tol_tau = 0;    // relative tolerances from the entry's scatter
};

// Seeds 1..K of the element sp, packed on the entry's fabric (its pack_placement); per_seed (optional) sees each built
// specimen before it is sheared.
inline CalibratedMeans measure_calibrated(const io::GroundCalibration& e, const coupling::SimpleShearSpec& sp, int K,
                                          const std::function<void(const coupling::Specimen&, int)>& per_seed = {}) {
  std::vector<double> G, tau;
  for (int s = 1; s <= K; ++s) {
    coupling::SimpleShearSpec x = sp;
    x.seed = static_cast<std::uint64_t>(s);
    x.pack_placement = e.fabric();  // the fabric the entry was measured on (absent: random)
    coupling::Specimen S = coupling::build_specimen(x);
    if (per_seed) per_seed(S, s);
    G.push_back(coupling::run_small_cycles(S, 2e-5, 3, 0.125).G_interior_median_Pa);
    tau.push_back(coupling::run_monotonic(S, 0.03, 0.002, 20).tau_peak_Pa);
  }
  CalibratedMeans m;
  m.G_mean = coupling::sample_stats(G).mean;
  m.tau_mean = coupling::sample_stats(tau).mean;
  const double n = static_cast<double>(e.seeds.size());
  const double sd_G = e.G_se * std::sqrt(n) / e.G_mean, sd_T = e.tau_se * std::sqrt(n) / e.tau_mean;  // relative, per seed
  m.tol_G = 3.0 * sd_G / std::sqrt(K);
  m.tol_tau = 3.0 * sd_T / std::sqrt(K);
  INFO("G seeds 1-" << K << ": " << m.G_mean << " Pa (target " << e.target_G << ", tolerance " << m.tol_G << "); tau_peak "
                    << m.tau_mean << " Pa (target " << e.target_tau << ", tolerance " << m.tol_tau << ")");
  CHECK(std::fabs(m.G_mean / e.target_G - 1.0) <= m.tol_G);
  CHECK(std::fabs(m.tau_mean / e.target_tau - 1.0) <= m.tol_tau);
  return m;
}

}  // namespace ryudo::test
