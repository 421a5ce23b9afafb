#pragma once
// A layer table (`ryudo params`, verification/params/table8_layers.toml): one [[layer]] table per layer, SI units,
// φ in degrees — name, unit_weight_N_per_m3, sigma_v_Pa, N, phi_deg | c_Pa, nu (default 0.45), porosity (default
// 0.16), optional alpha, beta, R_L20, R_L5 — read through io's checked view (io::SpecTable) and validated: errors name
// the file, layer[i].key and its line, what was found and what was expected (with a unit hint where a value looks
// like kN/m³ or kPa). verification/params derives the paper's parameters from the rows.
#include <limits>
#include <string>
#include <vector>

namespace ryudo::io {

struct LayerRow {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  std::string name;
  double unit_weight = kNaN;  // γ_t [N/m³]
  double sigma_v = kNaN;      // σ'_v(ini) [Pa]
  double N = kNaN;            // SPT N value [-]
  double phi_deg = kNaN;      // friction angle [deg] (sand), or
  double c = kNaN;            // cohesion [Pa] (clay)
  double nu = 0.45;           // Poisson's ratio for K
  double porosity = 0.16;     // 2-D porosity n in the K_n relation
  double alpha = kNaN, beta = kNaN, R_L20 = kNaN, R_L5 = kNaN;  // passed through
};

std::vector<LayerRow> parse_layer_table(const std::string& text, const std::string& file);

}  // namespace ryudo::io
