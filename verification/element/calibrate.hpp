#pragma once
// Calibration of the pore-law constants α (and β) with the 0-D element driver (element_driver.hpp):
// the paper's Figure 6 step 7 (theory.md §3.3) made automatic. N_L decreases monotonically with α
// (theory.md §2.6), so α is found by bisection; N_L has half-cycle resolution, so the result is the
// middle of the α interval on which N_L equals the target ("plateau"), and that interval is reported.
// With a second target (R_L5 at N = 5) β is chosen on a grid, α refitted to the first target for
// each β, the β whose N_L at the second target is closest (ties: closest to the starting β).
#include <string>
#include <vector>

#include "verification/element/element_driver.hpp"

namespace ryudo::verification::element {

struct CalibTarget {
  double csr = 0;  // cyclic stress ratio τ_d/σ_ini (e.g. R_L20)
  double N = 0;    // cycles to liquefaction at that CSR (e.g. 20)
};

struct CalibStep {
  double alpha, beta, csr, N_L;  // one driver run (N_L < 0: not liquefied within the cycle cap)
};

struct CalibResult {
  bool ok = false;           // every target met within a half cycle
  std::string message;       // why not, if not
  double alpha = 0, beta = 0;
  double alpha_lo = 0, alpha_hi = 0;  // the α interval with N_L(target 1) = N (at this β)
  std::vector<double> N_at;           // N_L at each target with the result
  std::vector<CalibStep> steps;       // every driver run, in order
};

// N_L at `csr` (liquefied within o.max_half_cycles), or −1.
double cycles_to_liquefaction(const Material& m, const Options& o, double csr);

// α so that N_L(t.csr) = t.N, with β = m.beta; α searched in [a_min, a_max].
CalibResult calibrate_alpha(Material m, const Options& o, const CalibTarget& t, double a_min = 1e-4,
                            double a_max = 10.0);
// (α, β) for two targets (t1 fitted exactly by α for each β of the grid [b_min, b_max] step db).
CalibResult calibrate_alpha_beta(Material m, const Options& o, const CalibTarget& t1, const CalibTarget& t2,
                                 double b_min = 0.0, double b_max = 3.0, double db = 0.05);

}  // namespace ryudo::verification::element
