#include "verification/params/layer_params.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/layer_table.hpp"

namespace ryudo::verification::params {

namespace {
constexpr double PI = 3.14159265358979323846;

std::string fmtnum(double v) { return fmt::format("{:.9g}", v); }
}  // namespace

double bulk_from_shear(double G, double nu) { return 2.0 * G * (1.0 + nu) / (3.0 * (1.0 - 2.0 * nu)); }
double kn_from_moduli(double K, double G, double n) { return PI / 4.0 * (1.0 + n) * (K + 4.0 * G / 3.0); }

Derived derive(const Layer& L) {
  Derived d;
  d.rho = L.unit_weight / kGravity;
  d.Vs = 97.0 * std::pow(L.N, 0.314);  // Imai & Tonouchi (1982), all soils
  d.G = d.rho * d.Vs * d.Vs;
  d.K = bulk_from_shear(d.G, L.nu);
  d.M = d.K + 4.0 * d.G / 3.0;
  d.Kn = kn_from_moduli(d.K, d.G, L.porosity);
  if (std::isfinite(L.phi_deg)) {
    d.tau_f = L.sigma_v * std::tan(L.phi_deg * PI / 180.0);
    d.law = std::isfinite(L.alpha) || std::isfinite(L.R_L20) ? "iwan_sand" : "iwan_dry";
  } else {
    d.tau_f = L.c;
    d.law = "iwan_clay";
  }
  return d;
}

std::vector<Layer> parse_layers(const std::string& text, const std::string& file) { return io::parse_layer_table(text, file); }

std::vector<Layer> read_layers(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string(), "", "file not found", "a layer table (TOML)");
  return parse_layers(read_file(path), path.string());
}

std::string snippet_toml(const std::vector<Layer>& layers, const std::string& source) {
  std::string s = fmt::format(
      "# ryudo params: Figure 6 steps 2–5 (theory.md §3.3) from {}\n"
      "# G = ρ(97.0 N^0.314)², ρ = γ_t/{}; K = 2G(1+ν)/(3(1−2ν)); K_n = (π/4)(1+n)(K+4G/3);\n"
      "# τ_max = σ'v tan φ (sand) or c (clay). Merge into a case file's [materials] (add group, radius_m).\n",
      source, kGravity);
  for (const auto& L : layers) {
    const Derived d = derive(L);
    s += fmt::format("\n[materials.{}]\n", L.name);
    s += fmt::format("law = \"{}\"\n", d.law);
    s += fmt::format("unit_weight_N_per_m3 = {}\n", fmtnum(L.unit_weight));
    s += fmt::format("sigma_ini_Pa = {}\n", fmtnum(L.sigma_v));
    s += fmt::format("G_Pa = {}          # V_s = {:.2f} m/s\n", fmtnum(d.G), d.Vs);
    s += fmt::format("K_Pa = {}          # ν = {}\n", fmtnum(d.K), fmtnum(L.nu));
    s += fmt::format("kn_N_per_m = {}    # n = {}\n", fmtnum(d.Kn), fmtnum(L.porosity));
    s += fmt::format("tau_max_Pa = {}\n", fmtnum(d.tau_f));
    s += fmt::format("porosity = {}\n", fmtnum(L.porosity));
    if (std::isfinite(L.phi_deg)) s += fmt::format("phi_deg = {}\n", fmtnum(L.phi_deg));
    if (std::isfinite(L.c)) s += fmt::format("c_Pa = {}\n", fmtnum(L.c));
    if (std::isfinite(L.alpha)) s += fmt::format("alpha = {}\n", fmtnum(L.alpha));
    if (std::isfinite(L.beta)) s += fmt::format("beta = {}\n", fmtnum(L.beta));
    if (std::isfinite(L.R_L20)) s += fmt::format("R_L20 = {}\n", fmtnum(L.R_L20));
    if (std::isfinite(L.R_L5)) s += fmt::format("# R_L5 = {}\n", fmtnum(L.R_L5));
  }
  return s;
}

const std::vector<Table8Row>& table8() {
  // tables.md, Table 8 (Naka-gawa). Inputs: N, γ_t [kN/m³], φ [deg] or c [kPa], σ'v [kPa];
  // printed results: G [MN/m²], K [MN/m²], τ_f [kPa], K_n [MN/m²]. Converted to SI here.
  auto L = [](const char* name, double N, double gt, double phi, double c, double sv, double a, double b, double rl20,
              double rl5) {
    Layer l;
    l.name = name;
    l.N = N;
    l.unit_weight = gt * 1e3;
    l.phi_deg = phi;
    l.c = c * 1e3;
    l.sigma_v = sv * 1e3;
    l.alpha = a;
    l.beta = b;
    l.R_L20 = rl20;
    l.R_L5 = rl5;
    return l;
  };
  const double X = kNaN;
  static const std::vector<Table8Row> rows = {
      {L("embankment_A", 3, 16.7, 30, X, 48.4, X, X, X, X), 31.92e6, 308.59e6, 28.0e3, 319.91e6},
      {L("embankment_B", 3, 18.6, 30, X, 109.1, 0.07, 0.21, 0.19, 0.23), 35.68e6, 344.89e6, 63.0e3, 357.56e6},
      {L("sand_3", 9, 18.6, 35.4, X, 154.1, 0.07, 0.19, 0.24, 0.29), 71.12e6, 687.51e6, 109.5e3, 712.77e6},
      {L("clay_4", 3, 16.2, X, 52.0, 198.9, X, X, X, X), 30.98e6, 299.47e6, 52.0e3, 310.47e6},
      {L("clay_5", 2, 16.2, X, 65.7, 223.1, X, X, X, X), 24.01e6, 232.13e6, 65.7e3, 240.67e6},
      {L("clay_6", 2, 16.2, X, 89.3, 247.4, X, X, X, X), 24.01e6, 232.13e6, 89.3e3, 240.67e6},
      {L("clay_7", 4, 16.2, X, 112.8, 271.6, X, X, X, X), 37.12e6, 358.85e6, 112.8e3, 372.01e6},
      {L("clay_8", 5, 16.2, X, 143.2, 293.9, X, X, X, X), 42.70e6, 412.80e6, 143.2e3, 427.95e6},
  };
  return rows;
}

}  // namespace ryudo::verification::params
