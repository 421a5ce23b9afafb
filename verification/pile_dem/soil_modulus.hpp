#pragma once
// The modulus of a case's settled DEM soil, measured in situ (#20 item 8: does the single pile's soil have Table 5's
// E = 100 MN/m²?). The case is packed and settled as `ryudo run` does (its soil alone: a pile with install = "slot"
// comes after settling), brought to rest (local damping 0.7, unbalanced ratio `tolerance`), then its self-weight is
// raised by `dg` (gravity × (1 + dg)) and the soil brought to rest again (loading), then lowered back (unloading).
// Between two rest states, in the middle third of the box in x (away from the side walls, which hold the soil
// laterally: nearly an oedometric test of every depth at once), over the depths y_lo..y_hi above the base:
//   Δσ_yy, Δσ_xx: the mean Love–Weber stress of the window (dem::stress_profile's bands), later minus earlier state
//   ε_yy = (Δv(y_lo) − Δv(y_hi)) / (y_hi − y_lo), Δv(y): the mean vertical displacement of the window's discs whose
//          centres lie within `half_band` of y (compression positive)
//   ε_xx = (Δu(x_lo) − Δu(x_hi)) / (x_hi − x_lo), Δu(x): the mean horizontal displacement of the discs in y_lo..y_hi
//          within `half_band` of x (the walls are springs, not rigid: ε_xx is small, not zero)
//   Δσ_yy = M ε_yy + λ ε_xx,  Δσ_xx = λ ε_yy + M ε_xx  (isotropic, plane strain): M = λ + 2μ and λ
// and, reading the plane-strain slice as an isotropic elastic solid: μ = (M − λ)/2, ν = λ / (2 (λ + μ)),
// E = 2 μ (1 + ν). A linear contact law (law = "linear") makes this the assembly's modulus at any stress below
// sliding; contacts that slide during the increment make the loading figure smaller than the unloading one.
#include <string>

#include "io/case.hpp"

namespace ryudo::dem {
class Model;
}

namespace ryudo::verification {

struct SoilModulusStep {
  double M = 0, lambda = 0, mu = 0, nu = 0, E = 0;  // Pa, Pa, Pa, -, Pa
  double dv = 0;              // Δv(y_lo) − Δv(y_hi) (m, > 0: the column shortens under the added weight)
  double du = 0;              // Δu(x_lo) − Δu(x_hi) (m)
  double strain = 0;          // the mean |Δε_yy| over the window
  double exx_over_eyy = 0;    // ε_xx / ε_yy (0: oedometric)
  double dsyy_ratio = 0;      // ∫ Δσ_yy dy / ∫ σ_yy dy of the earlier state (dg for a proportional load)
  double ratio = 0, time = 0; // the unbalanced ratio reached and the simulated time of the rest (s)
};

struct SoilModulus {
  SoilModulusStep loading, unloading;
  double y_lo = 0, y_hi = 0, x_lo = 0, x_hi = 0, surface = 0;  // the window (m), the highest disc top in it
  double K0 = 0;          // σ_xx / σ_yy of the state before the increment (the window, y_lo..y_hi)
  long discs = 0, window_discs = 0;
  double settle_ratio = 0, rest_ratio = 0;  // after settling; after the first rest
};

struct SoilModulusOptions {
  double dg = 0.1;            // the self-weight increment, a fraction of gravity
  double tolerance = 1e-5;    // the unbalanced ratio of each rest state
  double t_max = 20;          // s, per rest
  double depth_top = 2.0;     // y_hi = the window's surface − depth_top (m)
  double y_lo = 2.0;          // m above the base
  double half_band = 0.5;     // m
};

// Packs and settles `cs` as `ryudo run` does (one thread) and measures its soil in the middle third of the box.
// Throws ryudo::Error when a rest does not reach the tolerance.
SoilModulus measure_soil_modulus(const io::CaseFile& cs, const SoilModulusOptions& opt = {});
// The measurement on a model at rest under gravity (its settled state), in the window x_lo..x_hi, depths from
// base_y (the base's height): the rests, the increment and the figures.
SoilModulus measure_modulus(dem::Model& m, double x_lo, double x_hi, double base_y, const SoilModulusOptions& opt = {});

}  // namespace ryudo::verification
