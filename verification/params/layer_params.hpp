#pragma once
// The paper's Figure 6 parameter steps 2–5 (theory.md §3.3) from a layer table:
//   G    = ρ V_s²,  V_s = 97.0 N^0.314 m/s (Imai & Tonouchi 1982),  ρ = γ_t / g
//   K    = 2G(1+ν) / [3(1−2ν)]
//   K_n  = (π/4)(1 + n)(K + 4G/3)   (disc-chain P-wave speed; N/m per m of thickness)
//   τ_f  = σ'_v tan φ (sand) or c (clay)
// Layer tables are TOML files with one [[layer]] table per layer (SI units; φ in degrees):
//   name, unit_weight_N_per_m3, sigma_v_Pa, N, phi_deg | c_Pa, nu (default 0.45),
//   porosity (default 0.16), optional alpha, beta, R_L20, R_L5 (passed through).
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "io/layer_table.hpp"

namespace ryudo::verification::params {

inline constexpr double kGravity = 9.81;  // m/s², as in the paper's tables (tables.md, Table 8)
inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

using Layer = io::LayerRow;  // a row of the layer table (io/layer_table.hpp reads and checks it)

struct Derived {
  double rho;      // kg/m³
  double Vs;       // m/s
  double G;        // Pa
  double K;        // Pa
  double M;        // constrained modulus K + 4G/3 [Pa]
  double Kn;       // N/m per m
  double tau_f;    // Pa
  std::string law; // "iwan_sand" (φ and α or R_L20 given), "iwan_dry" (φ only), "iwan_clay" (c)
};

Derived derive(const Layer& layer);
double bulk_from_shear(double G, double nu);
double kn_from_moduli(double K, double G, double porosity);

// Reads and validates a layer table; errors name the file, layer[i].key, what was found and what
// was expected (with a unit hint where a value looks like kN/m³ or kPa).
std::vector<Layer> read_layers(const std::filesystem::path& path);
std::vector<Layer> parse_layers(const std::string& text, const std::string& file_name);

// The TOML snippet for a case file ([materials.<name>] tables).
std::string snippet_toml(const std::vector<Layer>& layers, const std::string& source);

// Table 8 of the paper (Naka-gawa): the layer inputs and the printed G, K, τ_f, K_n (SI).
struct Table8Row {
  Layer layer;
  double G, K, tau_f, Kn;
};
const std::vector<Table8Row>& table8();

}  // namespace ryudo::verification::params
