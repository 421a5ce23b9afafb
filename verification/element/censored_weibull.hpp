#pragma once
// The seed-mean N_L under a Weibull model with censored seeds: the α stage's sensitivity beside the log-normal estimate
// (docs/effective-stress.md §10.21; session 17's decision 2). N ~ Weibull(k, λ), survival exp(−(N/λ)^k), fitted by maximum
// likelihood with the seeds not liquefied within the cap right-censored there, as censored_lognormal.hpp does for ln N ~ Normal.
// On x = ln N the Weibull is the smallest-extreme-value law with location u = ln λ and scale b = 1/k:
//   ℓ(u, b) = −n_L ln b + Σ_L (z_i − e^{z_i}) − c e^{w},   z_i = (ln N_i − u)/b,   w = (ln cap − u)/b,
// maximised by GSL's BFGS (gsl_multimin_fdfminimizer_vector_bfgs2) on (u, ln b), the minimiser the log-normal fit uses.
// The mean is λ Γ(1 + 1/k) = e^u Γ(1 + b) (gsl_sf_gamma), its se by the delta method from the inverse observed information
// (∂m/∂u = m, ∂m/∂b = m ψ(1 + b), gsl_sf_psi). Information only: the pass stays on the log-normal estimate.
#include <string>
#include <vector>

namespace ryudo::verification::element {

struct WeibullFit {
  bool ok = false;            // the maximum was found (at least two liquefied seeds with distinct N_L)
  std::string message;        // why not, when !ok
  int n = 0, censored = 0;    // seeds, of which did not liquefy within the cap
  double cap = 0;             // the cycle cap (the censoring point)
  double k = 0, lambda = 0;   // shape k̂ = 1/b̂, scale λ̂ = e^û
  double u = 0, b = 0;        // û = ln λ̂, b̂ = 1/k̂ (the smallest-extreme-value law of ln N)
  double mean = 0, se = 0;    // λ̂ Γ(1 + 1/k̂) and its delta-method standard error
  double var_u = 0, cov_u_b = 0, var_b = 0;  // the inverse observed information at (û, b̂)
  double loglik = 0;          // ℓ there (the Jacobian −Σ ln N_i dropped, as the log-normal's)
  double ppcc = 0;            // the Weibull plot's correlation: the liquefied seeds' sorted ln N against ln(−ln(1 − p_i)),
                              // p_i Blom's positions (i − 3/8)/(n + 1/4) among all n seeds (the censored at the top ranks)
  int iterations = 0;
};

// ℓ(u, b) for seeds with N_L `N` (N[i] in (0, cap] where liquefied[i]; a run-out at `cap` elsewhere), without −Σ ln N_i.
double weibull_censored_loglik(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap, double u, double b);

// The fit and the Weibull plot's PPCC. Throws std::invalid_argument when the vectors differ in length, a liquefied N is not in
// (0, cap], or cap is not > 0.
WeibullFit fit_weibull_censored(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap);

// The model check's reference: the Weibull-plot PPCC over `replicates` samples of n seeds drawn from Weibull(f.k, f.lambda)
// (gsl_ran_weibull, gsl_rng_mt19937 seeded with `seed`), censored at f.cap as the seeds are; sorted ascending (a sample with
// fewer than 3 liquefied seeds is skipped). Its 1 % point is the PPCC below which the fitted Weibull is rejected at 1 %.
std::vector<double> weibull_ppcc_reference(const WeibullFit& f, int n, int replicates, unsigned long seed);

}  // namespace ryudo::verification::element
