#pragma once
// The seed-mean N_L of the α stage with censored seeds (docs/effective-stress.md §10.19). N_L is a fatigue life and a seed
// that does not liquefy within the cycle cap is a run-out: ln N ~ Normal(μ, σ²) is fitted by maximum likelihood with the
// run-outs as right-censored observations (the treatment of run-outs in fatigue statistics, ISO 12107 / ASTM E739). A
// liquefied seed enters by its density, a censored one by its survival 1 − Φ((ln cap − μ)/σ); the estimated mean is
// exp(μ̂ + σ̂²/2), its standard error by the delta method from the inverse observed information. The maximum is found by
// GSL's BFGS minimiser (gsl_multimin) on (μ, ln σ), the normal tails by gsl_sf_log_erfc and gsl_sf_hazard.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "verification/element/censored_weibull.hpp"

namespace ryudo::verification::element {

struct LognormalFit {
  bool ok = false;              // the maximum was found (at least two liquefied seeds with distinct N_L)
  std::string message;          // why not, when !ok
  int n = 0, censored = 0;      // seeds, of which did not liquefy within the cap
  double cap = 0;               // the cycle cap (the censoring point)
  double mu = 0, sigma = 0;     // μ̂, σ̂ of ln N
  double mean = 0, se = 0;      // exp(μ̂ + σ̂²/2) and its delta-method standard error
  double var_mu = 0, cov_mu_sigma = 0, var_sigma = 0;  // the inverse observed information at (μ̂, σ̂)
  double loglik = 0;            // the log-likelihood there (the constant −n_L ln √(2π) and the Jacobian 1/N dropped)
  int iterations = 0;
};

// The log-likelihood of (μ, σ) for seeds with N_L `N` (N[i] > 0 where liquefied[i]; ignored elsewhere: a run-out at `cap`),
// without the constants (−n_L ln √(2π) − Σ ln N_i) that do not depend on (μ, σ).
double lognormal_censored_loglik(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap, double mu, double sigma);

// The fit. Throws std::invalid_argument when the vectors differ in length, a liquefied N is not > 0, or cap is not > 0 or is
// below a liquefied N.
LognormalFit fit_lognormal_censored(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap);

// The figures reported beside the estimate (decision 1 of session 16): the arithmetic mean of the liquefied seeds, the
// lower bound (censored seeds at the cap: coupling::seed_stats' mean), the median (censored at the cap: exact while fewer
// than half are censored), the sample sd (n − 1) of ln N of the liquefied seeds, and the model check: the correlation of the
// liquefied seeds' sorted ln N with the normal quantiles of their ranks among all n seeds (Blom's positions
// (i − 3/8)/(n + 1/4); the censored seeds hold the top ranks), 1 for a sample on the log-normal's line.
struct SeedFigures {
  int n = 0, censored = 0;
  double liquefied_mean = 0, lower_bound = 0, median = 0, sd_ln = 0, ppcc = 0;
};
SeedFigures seed_figures(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap);

// The standard deviation of the estimated mean over `replicates` parametric-bootstrap samples: n seeds drawn from
// ln N ~ Normal(f.mu, f.sigma²), censored at f.cap, each refitted (replicates whose fit fails are skipped and counted in
// *failed). gsl_rng_mt19937 seeded with `seed`. The check of the delta-method se.
// `means`, when given, gets the replicates' estimated means.
// The model check's reference (as tools/ppcc_lognormal.py): seed_figures' PPCC over `replicates` samples of n seeds drawn
// from ln N ~ Normal(f.mu, f.sigma²) (gsl_rng_mt19937 seeded with `seed`), censored at f.cap; sorted ascending.
std::vector<double> lognormal_ppcc_reference(const LognormalFit& f, int n, int replicates, unsigned long seed);

double bootstrap_mean_sd(const LognormalFit& f, int n, int replicates, unsigned long seed, int* failed = nullptr,
                         std::vector<double>* means = nullptr);

// ---- α on the estimate ------------------------------------------------------------------------------------------------
// The pass rule (decision 1): the estimated mean within target ± tol, its se ≤ se_max, at most censored_share of the
// seeds censored, at least min_seeds seeds, the same seeds for every α.
// Defaults: the ground file's acceptance of such an entry (io/ground.hpp), so the calibrator and the reader hold one rule.
struct AlphaLognormalRule {
  double N_target = 20, tol = io::kAchievedNLCycles, se_max = io::kAchievedNLse, censored_share = io::kAchievedNLCensoredShare;
  int min_seeds = static_cast<int>(io::kAchievedNLSeeds);
  // N_L ∝ α^−slope for the first step (and while no two fitted points are at hand): §10.18's No.2 rows give 4.4 for the
  // estimate (α 0.2 → 39.1, 0.255 → 13.2) and 4.3 for the median
  double slope = 4.4;
};
struct AlphaLognormalStep {
  double alpha = 0;
  coupling::CyclicSeedsResult seeds;  // per seed (runs) and the arithmetic statistics (stats: censored at the cap)
  LognormalFit fit;
  SeedFigures fig;
  WeibullFit weibull;  // the same seeds under a censored Weibull (information: the sensitivity to the model, §10.21)
  bool pass = false;
  std::string why;  // what misses, when !pass ("" when it passes)
};
struct AlphaLognormalResult {
  bool ok = false;
  double alpha = 0;          // the α that passed, else the one whose estimate came closest to the target
  int best = -1;             // its step (−1: no step had a fit)
  std::vector<AlphaLognormalStep> steps;
  std::string message;
};
// Each criterion of the rule on one step (the estimate's two need a fit: false without one).
struct AlphaStepChecks {
  bool fit = false, seeds = false, censored = false, mean = false, se = false;
};
AlphaStepChecks alpha_step_checks(const LognormalFit& f, const AlphaLognormalRule& rule);
// Why a step does not pass ("" when it does).
std::string alpha_step_misses(const AlphaLognormalStep& s, const AlphaLognormalRule& rule);
// From alpha0, at most max_runs αs, each on seeds first … first + seeds − 1 through `run` (coupling::SeedRunner: the spec of
// `c` with α set and seed = first): a log–log secant on the estimated mean inside a bracket (N falls with α). Stops when a
// step passes, or when the estimate is within tolerance but the se, the censored share or the seed count misses (no α
// mends those: more seeds or a larger cap do).
AlphaLognormalResult calibrate_alpha_lognormal(const coupling::SimpleShearCase& c, double alpha0, std::uint64_t first, int seeds,
                                               int max_runs, const AlphaLognormalRule& rule, const coupling::SeedRunner& run,
                                               const std::function<void(const AlphaLognormalStep&)>& on_step = {});

}  // namespace ryudo::verification::element
