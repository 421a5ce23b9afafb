#pragma once
// Beam FE checks with closed-form answers: a cantilever with a tip load (exact with one element),
// and the free vibration of a simply supported beam (modes 1–3 from Newmark time histories through
// an FFT, cross-checked with the generalised eigenproblem).
#include <vector>

#include "beam/beam.hpp"

namespace ryudo::verification {

struct CantileverResult {
  double w_tip = 0, theta_tip = 0;        // FE
  double w_exact = 0, theta_exact = 0;    // PL³/3EI, PL²/2EI
  double M_root = 0, M_root_exact = 0;    // +PL (M = EI w'')
  double V_root = 0, V_exact = 0;         // dM/ds = −P
};
// Cantilever along `dir` (any direction: the element frame is rotated), clamped at the origin,
// lateral tip load P, n_el elements.
CantileverResult cantilever(double P, double L, double EI, int n_el, double dir_rad = 0.0);

struct FreeVibration {
  std::vector<double> f_newmark, f_eigen, f_exact;  // Hz, modes 1..3
  double dt = 0;
  int steps = 0;
  double periods_mode1 = 0;
  double energy_drift = 0;  // max |E(t)/E(0) − 1| over the run
};
// Simply supported beam (Table 6 section, L = 10 m), n_el elements, consistent or lumped mass,
// Δt = T₃/dt_per_T3, `periods` periods of mode 1, initial deflection Σ sin(nπx/L), n = 1..3.
FreeVibration ss_free_vibration(int n_el, double periods = 25, double dt_per_T3 = 100,
                                beam::MatrixKind mass = beam::MatrixKind::Consistent);

}  // namespace ryudo::verification
