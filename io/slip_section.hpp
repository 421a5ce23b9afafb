#pragma once
// A circular-slip section file (TOML, docs/slip.md; `ryudo slip --section`, written by --write-section) as typed
// keys, read once through io's checked view (io::SpecTable): every key checked against the list the file allows, each
// value by type, the file, the key path and its line in every error (InputError, exit 2). A key left out is absent
// here (nullopt or empty); `ryudo slip` puts the method's defaults.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "core/vec2.hpp"

namespace ryudo::io {

struct SlipSectionFile {
  std::string file;
  std::optional<std::string> name;
  double unit_weight_water_N_per_m3 = 9.81e3, kh_liquefaction = 0.18;
  std::vector<Vec2> water_table, river_water;  // absent: empty
  std::optional<double> H_m, crest_x_m;
  struct Layer {
    std::optional<std::string> name;
    std::vector<Vec2> polygon;
    std::optional<double> unit_weight_N_per_m3, phi_deg, c_Pa, du_ratio, R_L20;
  };
  std::vector<Layer> layers;  // [[layers]] (required)
  struct Line {
    std::optional<std::string> name;
    std::vector<Vec2> line;
  };
  std::vector<Line> barriers, structures;
  std::vector<std::string> improved;
  struct Search {
    std::optional<double> xc_min_m, xc_max_m, yc_min_m, yc_max_m, yt_min_m, yt_max_m, nx, ny, nt;
  };
  std::optional<Search> search;
};

SlipSectionFile read_slip_section(const std::filesystem::path& path);

}  // namespace ryudo::io
