// ryudo verify params: the Figure 6 chain of `ryudo params` (theory.md §3.3) reproduces the paper's
// Table 8 G, K, K_n and τ_f (tables.md).
//
// Tolerances. Full chain (G from N and γ_t, then K and K_n from that G): FAIL above 0.5 %; WARN
// above the rounding bound of the printed inputs and results, |Δγ_t|/γ_t + |ΔG|/G with half a unit
// in the last printed digit (γ_t has 3 significant figures: 0.05/18.6 = 0.27 %). Formula rows
// (K from the printed G, K_n from the printed K and G): the rounding bound of the printed values.
// τ_f: absolute, half a unit of the printed τ_f plus tan φ times half a unit of the printed σ'v.
#include <cmath>

#include <fmt/format.h>

#include "verification/params/layer_params.hpp"
#include "verification/report.hpp"

namespace {

using namespace ryudo::verification;
using namespace ryudo::verification::params;

ryudo::verification::VerifyRegistrar reg(
    "params", "ryudo params (Imai–Tonouchi G, K from ν, K_n from the P-wave relation, τ_f) vs Table 8",
    [](Report& rep) {
      for (const auto& row : table8()) {
        const Layer& L = row.layer;
        const Derived d = derive(L);
        const std::string c = "params/table8_" + L.name;
        const double half_g = 0.05e3 / L.unit_weight;  // γ_t printed to 0.1 kN/m³
        const double half_G = 0.005e6 / row.G;         // G printed to 0.01 MN/m²
        const double half_K = 0.005e6 / row.K;
        const double half_Kn = 0.005e6 / row.Kn;
        rep.check(c, "G_Pa (Imai–Tonouchi)", d.G, row.G, 5e-3, half_g + half_G);
        rep.check(c, "K_Pa (from the computed G)", d.K, row.K, 5e-3, half_g + half_G + half_K);
        rep.check(c, "kn_N_per_m (from the computed K, G)", d.Kn, row.Kn, 5e-3, half_g + half_G + half_Kn);
        rep.check(c, "K_Pa from the printed G", bulk_from_shear(row.G, L.nu), row.K, half_G + half_K);
        rep.check(c, "kn_N_per_m from the printed K, G", kn_from_moduli(row.K, row.G, L.porosity), row.Kn,
                  half_G + half_K + half_Kn);
        if (std::isfinite(L.phi_deg)) {
          const double tol = 0.05e3 + std::tan(L.phi_deg * 3.14159265358979323846 / 180.0) * 0.05e3;
          rep.check_abs(c, "tau_max_Pa = σ'v tan φ", d.tau_f, row.tau_f, tol);
        } else {
          rep.check_abs(c, "tau_max_Pa = c", d.tau_f, row.tau_f, 0.0);
        }
      }
    });

}  // namespace
