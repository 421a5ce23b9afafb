#pragma once
// The reduced Table 1/2 simple-shear specimen of the element tests (3 m × 3 m, R = 0.15 m, seed 1): K_n 200 MN/m,
// friction 20°, G0 73.6 MPa, K 98.133 MPa, τ_max 59 kPa, σ_ini 98 kPa; with alpha_beta also α 0.14, β 1.02 (Table 2).
#include <string>

#include "coupling/simple_shear.hpp"

namespace ryudo::test {

inline coupling::SimpleShearSpec table12_specimen(const std::string& law, bool alpha_beta) {
  coupling::SimpleShearSpec s;
  s.width = s.height = 3.0;
  s.radius = 0.15;
  s.seed = 1;
  s.law = law;
  s.material.kn = 200e6;
  s.material.friction_deg = 20.0;
  s.material.G = 73.6e6;
  s.material.K = 98.133e6;
  s.material.tau_max = 59e3;
  s.material.sigma_ini = 98e3;
  if (alpha_beta) {
    s.material.alpha = 0.14;
    s.material.beta = 1.02;
  }
  return s;
}

}  // namespace ryudo::test
