#include "io/layer_table.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>

#include "core/error.hpp"
#include "io/spec.hpp"

namespace ryudo::io {

namespace {
constexpr double kNaN = LayerRow::kNaN;
std::string fmtnum(double v) { return fmt::format("{:.9g}", v); }
}  // namespace

std::vector<LayerRow> parse_layer_table(const std::string& text, const std::string& file) {
  const SpecTable tbl = parse_spec(text, file, "valid TOML");
  for (const auto& k : tbl.keys())
    if (k != "layer") throw InputError(file, k, "unknown top-level key", "only [[layer]] tables");
  const auto layers = tbl.tables("layer");
  if (layers.empty()) throw InputError(file, "layer", "no [[layer]] tables", "at least one [[layer]]");
  std::vector<LayerRow> out;
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const SpecTable& t = layers[i];
    const std::string at = t.path();
    t.allow({"name", "unit_weight_N_per_m3", "sigma_v_Pa", "N", "phi_deg", "c_Pa", "nu", "porosity", "alpha", "beta", "R_L20",
             "R_L5"},
            "one of name, unit_weight_N_per_m3, sigma_v_Pa, N, phi_deg, c_Pa, nu, porosity, alpha, beta, R_L20, R_L5");
    auto where = [&](const char* key) { return t.where(key); };
    auto num = [&](const char* key, double fallback, bool required) {
      const auto v = t.num(key);
      if (!v && required) throw InputError(file, where(key), "missing", "a number");
      return v ? *v : fallback;
    };
    auto range = [&](const char* key, double v, double lo, double hi, const std::string& hint) {
      if (!(v >= lo && v <= hi))
        throw InputError(file, where(key), fmt::format("{} = {}", key, fmtnum(v)),
                         fmt::format("{} … {}{}", fmtnum(lo), fmtnum(hi), hint.empty() ? "" : " (" + hint + ")"));
    };
    LayerRow L;
    L.name = t.str("name").value_or(fmt::format("layer{}", i + 1));
    for (char ch : L.name)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-'))
        throw InputError(file, where("name"), "name '" + L.name + "'", "letters, digits, '_' or '-'");
    L.unit_weight = num("unit_weight_N_per_m3", kNaN, true);
    range("unit_weight_N_per_m3", L.unit_weight, 5e3, 3e4, L.unit_weight < 5e3 ? "given in kN/m³?" : "");
    L.sigma_v = num("sigma_v_Pa", kNaN, true);
    range("sigma_v_Pa", L.sigma_v, 1e3, 1e8, L.sigma_v < 1e3 ? "given in kPa?" : "");
    L.N = num("N", kNaN, true);
    range("N", L.N, 0.5, 100, "SPT blow count");
    const bool has_phi = t.has("phi_deg"), has_c = t.has("c_Pa");
    if (has_phi == has_c)
      throw InputError(file, at, has_phi ? "both phi_deg and c_Pa" : "neither phi_deg nor c_Pa",
                       "exactly one: phi_deg (sand) or c_Pa (clay)");
    if (has_phi) {
      L.phi_deg = num("phi_deg", kNaN, true);
      range("phi_deg", L.phi_deg, 1, 60, L.phi_deg < 1 ? "given in radians?" : "");
    } else {
      L.c = num("c_Pa", kNaN, true);
      range("c_Pa", L.c, 1e3, 1e8, L.c < 1e3 ? "given in kPa?" : "");
    }
    L.nu = num("nu", 0.45, false);
    range("nu", L.nu, 0.0, 0.499, "");
    L.porosity = num("porosity", 0.16, false);
    range("porosity", L.porosity, 0.01, 0.6, "");
    L.alpha = num("alpha", kNaN, false);
    L.beta = num("beta", kNaN, false);
    L.R_L20 = num("R_L20", kNaN, false);
    L.R_L5 = num("R_L5", kNaN, false);
    if (std::isfinite(L.alpha)) range("alpha", L.alpha, 0, 10, "");
    if (std::isfinite(L.beta)) range("beta", L.beta, 0, 10, "");
    if (std::isfinite(L.R_L20)) range("R_L20", L.R_L20, 0, 5, "");
    if (std::isfinite(L.R_L5)) range("R_L5", L.R_L5, 0, 5, "");
    if (std::isfinite(L.c) && (std::isfinite(L.alpha) || std::isfinite(L.R_L20)))
      throw InputError(file, where(std::isfinite(L.alpha) ? "alpha" : "R_L20"), "a clay layer (c_Pa) with a liquefaction parameter",
                       "alpha/beta/R_L only for sand layers (phi_deg)");
    for (const auto& prev : out)
      if (prev.name == L.name) throw InputError(file, where("name"), "duplicate name '" + L.name + "'", "unique layer names");
    out.push_back(L);
  }
  return out;
}

}  // namespace ryudo::io
