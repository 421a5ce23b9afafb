#pragma once
// The ground file that calibrate --case's α stage starts from for tests/sweep/calib_alpha_tiny.toml: one G and
// strength entry of its Tiny_sand layer (contacts κ 1, the given rolling friction and cap), written at `path`.
// Used by calibrate_seeds_test and prepared_column_test.
#include <filesystem>
#include <fstream>
#include <string>

#include "io/ground.hpp"

namespace ryudo::test {

inline void write_tiny_ground(const std::filesystem::path& path, const std::string& case_file, double rolling_friction,
                              double tan_phi_max, const std::vector<io::GroundCalibration::Value>& extra_set = {}) {
  io::GroundCalibration e;
  e.material = "Tiny_sand";
  e.law = "iwan_sand";
  e.radius = 0.3;
  e.sigma_v = 134.1e3;
  e.seeds = {1, 2, 3};
  e.commit = "test";
  e.date = "2026-12-24T00:00:00Z";
  e.set = {{"contact_G_factor", 1.0, 0}, {"rolling_friction", rolling_friction, 0}, {"tan_phi_max", tan_phi_max, 0}};
  e.set.insert(e.set.end(), extra_set.begin(), extra_set.end());
  e.target_G = 58.83e6;
  e.target_tau = 87.1e3;
  e.G_mean = 58.83e6;
  e.G_se = 1.0e6;
  e.tau_mean = 87.1e3;
  e.tau_se = 1.0e3;
  io::GroundFile g;
  g.case_file = case_file;
  io::put_calibration(g, e);
  std::ofstream(path) << io::ground_toml(g);
}

}  // namespace ryudo::test
