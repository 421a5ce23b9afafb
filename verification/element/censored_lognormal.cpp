// The log-normal fit with censored seeds and the α search on it (verification/element/censored_lognormal.hpp).
#include "verification/element/censored_lognormal.hpp"
#include "verification/element/censored_fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_erf.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace ryudo::verification::element {
namespace {

using censored::LogSample;

LogSample log_sample(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  return censored::log_sample(N, liquefied, cap, "log-normal");
}

// ln Q(w), Q the standard normal's upper tail, without underflow (erfc(w/√2)/2).
double log_Q(double w) { return gsl_sf_log_erfc(w / M_SQRT2) - M_LN2; }

double loglik(const LogSample& s, double mu, double sigma) {
  double l = -static_cast<double>(s.x.size()) * std::log(sigma);
  for (double xi : s.x) {
    const double z = (xi - mu) / sigma;
    l -= 0.5 * z * z;
  }
  if (s.censored) l += s.censored * log_Q((s.log_cap - mu) / sigma);
  return l;
}

// −ℓ and its gradient in θ = (μ, ln σ): ∂ℓ/∂μ = (Σz + cλ)/σ, ∂ℓ/∂σ = (−n_L + Σz² + cλw)/σ, λ = φ(w)/Q(w) (gsl_sf_hazard).
void neg_loglik_grad(const LogSample& s, double mu, double sigma, double* f, double g[2]) {
  double sz = 0, sz2 = 0;
  for (double xi : s.x) {
    const double z = (xi - mu) / sigma;
    sz += z, sz2 += z * z;
  }
  const double nl = static_cast<double>(s.x.size());
  double lq = 0, lw = 0, lam = 0;
  if (s.censored) {
    const double w = (s.log_cap - mu) / sigma;
    lam = gsl_sf_hazard(w);
    lq = log_Q(w);
    lw = lam * w;
  }
  if (f) *f = nl * std::log(sigma) + 0.5 * sz2 - s.censored * lq;
  if (g) {
    g[0] = -(sz + s.censored * lam) / sigma;
    g[1] = -(-nl + sz2 + s.censored * lw);  // σ ∂ℓ/∂σ
  }
}

LognormalFit fit(const LogSample& s, double cap) {
  LognormalFit r;
  r.n = s.n();
  r.censored = s.censored;
  r.cap = cap;
  if (!s.distinct()) {
    r.message = fmt::format("{} of {} seeds liquefied{}: the log-normal needs two with distinct N_L", s.x.size(), r.n,
                            s.x.size() >= 2 ? " at one N_L" : "");
    return r;
  }
  // start: the mean and sample sd of ln N with the censored seeds at the cap (the exact μ̂ when none is censored)
  const std::vector<double> all = s.at_cap();
  const double m0 = gsl_stats_mean(all.data(), 1, all.size());
  const double s0 = std::max(gsl_stats_sd_m(all.data(), 1, all.size(), m0), 1e-3);
  const auto nlg = [&s](double mu, double sigma, double* f, double g[2]) { neg_loglik_grad(s, mu, sigma, f, g); };
  const censored::Minimum mn = censored::minimise(nlg, m0, s0, r.n);
  r.iterations = mn.iterations;
  r.mu = mn.a;
  r.sigma = mn.b;
  if (!mn.found) {
    r.message = fmt::format("the maximum was not found (gradient {:.3g} after {} iterations)", mn.gnorm, mn.iterations);
    return r;
  }
  r.loglik = loglik(s, r.mu, r.sigma);
  // the observed information J = −∂²ℓ in (μ, σ): with λ' = λ(λ − w),
  //   J_μμ = (n_L + cλ')/σ², J_μσ = (2Σz + cλ'w + cλ)/σ², J_σσ = (3Σz² − n_L + cλ'w² + 2cλw)/σ²
  double sz = 0, sz2 = 0;
  for (double xi : s.x) {
    const double z = (xi - r.mu) / r.sigma;
    sz += z, sz2 += z * z;
  }
  const double nl = static_cast<double>(s.x.size()), c = s.censored, s2 = r.sigma * r.sigma;
  double lam = 0, dlam = 0, w = 0;
  if (s.censored) {
    w = (s.log_cap - r.mu) / r.sigma;
    lam = gsl_sf_hazard(w);
    dlam = lam * (lam - w);
  }
  const double J11 = (nl + c * dlam) / s2, J12 = (2 * sz + c * dlam * w + c * lam) / s2,
               J22 = (3 * sz2 - nl + c * dlam * w * w + 2 * c * lam * w) / s2;
  const double det = J11 * J22 - J12 * J12;
  if (!(J11 > 0) || !(det > 0)) {
    r.message = fmt::format("the observed information is not positive definite at μ {:.6g}, σ {:.6g}", r.mu, r.sigma);
    return r;
  }
  r.var_mu = J22 / det;
  r.cov_mu_sigma = -J12 / det;
  r.var_sigma = J11 / det;
  // the delta method: ∂m/∂μ = m, ∂m/∂σ = mσ
  r.mean = std::exp(r.mu + 0.5 * s2);
  const double v = r.var_mu + 2 * r.sigma * r.cov_mu_sigma + s2 * r.var_sigma;
  r.se = r.mean * std::sqrt(std::max(v, 0.0));
  r.ok = true;
  return r;
}
}  // namespace

double lognormal_censored_loglik(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap, double mu, double sigma) {
  return loglik(log_sample(N, liquefied, cap), mu, sigma);
}

LognormalFit fit_lognormal_censored(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  return fit(log_sample(N, liquefied, cap), cap);
}

SeedFigures seed_figures(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  const LogSample s = log_sample(N, liquefied, cap);
  SeedFigures f;
  f.n = static_cast<int>(N.size());
  f.censored = s.censored;
  std::vector<double> Nl, all;
  for (std::size_t i = 0; i < N.size(); ++i) {
    all.push_back(liquefied[i] ? N[i] : cap);
    if (liquefied[i]) Nl.push_back(N[i]);
  }
  if (!Nl.empty()) f.liquefied_mean = gsl_stats_mean(Nl.data(), 1, Nl.size());
  if (!all.empty()) {
    f.lower_bound = gsl_stats_mean(all.data(), 1, all.size());
    std::sort(all.begin(), all.end());
    f.median = gsl_stats_median_from_sorted_data(all.data(), 1, all.size());
  }
  std::vector<double> x = s.x;
  std::sort(x.begin(), x.end());
  if (x.size() >= 2) f.sd_ln = gsl_stats_sd(x.data(), 1, x.size());
  if (x.size() >= 3 && x.back() > x.front()) {
    std::vector<double> q(x.size());
    for (std::size_t i = 0; i < x.size(); ++i)
      q[i] = gsl_cdf_ugaussian_Pinv((static_cast<double>(i + 1) - 0.375) / (static_cast<double>(f.n) + 0.25));
    f.ppcc = gsl_stats_correlation(x.data(), 1, q.data(), 1, x.size());
  }
  return f;
}

double bootstrap_mean_sd(const LognormalFit& f, int n, int replicates, unsigned long seed, int* failed, std::vector<double>* out) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  std::vector<double> means;
  int bad = 0;
  std::vector<double> N(static_cast<std::size_t>(n));
  std::vector<bool> liq(static_cast<std::size_t>(n));
  for (int r = 0; r < replicates; ++r) {
    for (int i = 0; i < n; ++i) {
      const double v = std::exp(f.mu + f.sigma * gsl_ran_ugaussian(rng.get()));
      liq[i] = v < f.cap;
      N[i] = liq[i] ? v : f.cap;
    }
    const LognormalFit b = fit_lognormal_censored(N, liq, f.cap);
    if (b.ok) means.push_back(b.mean);
    else ++bad;
  }
  if (failed) *failed = bad;
  if (out) *out = means;
  return means.size() >= 2 ? gsl_stats_sd(means.data(), 1, means.size()) : NAN;
}

std::vector<double> lognormal_ppcc_reference(const LognormalFit& f, int n, int replicates, unsigned long seed) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  std::vector<double> r, N(static_cast<std::size_t>(n));
  std::vector<bool> liq(static_cast<std::size_t>(n));
  for (int k = 0; k < replicates; ++k) {
    int nl = 0;
    for (int i = 0; i < n; ++i) {
      const double v = std::exp(f.mu + f.sigma * gsl_ran_ugaussian(rng.get()));
      liq[i] = v < f.cap;
      N[i] = liq[i] ? v : f.cap;
      nl += liq[i];
    }
    if (nl >= 3) r.push_back(seed_figures(N, liq, f.cap).ppcc);
  }
  std::sort(r.begin(), r.end());
  return r;
}

AlphaStepChecks alpha_step_checks(const LognormalFit& f, const AlphaLognormalRule& rule) {
  AlphaStepChecks c;
  c.fit = f.ok;
  c.seeds = f.n >= rule.min_seeds;
  c.censored = f.censored <= rule.censored_share * f.n;
  c.mean = f.ok && std::fabs(f.mean - rule.N_target) <= rule.tol;
  c.se = f.ok && f.se <= rule.se_max;
  return c;
}

std::string alpha_step_misses(const AlphaLognormalStep& s, const AlphaLognormalRule& rule) {
  const AlphaStepChecks c = alpha_step_checks(s.fit, rule);
  std::string why;
  auto add = [&](const std::string& w) { why += (why.empty() ? "" : "; ") + w; };
  if (!c.fit) add("no log-normal fit (" + s.fit.message + ")");
  if (!c.seeds) add(fmt::format("{} seeds (at least {})", s.fit.n, rule.min_seeds));
  if (!c.censored) add(fmt::format("{} of {} seeds censored (at most {:g} %)", s.fit.censored, s.fit.n, 100 * rule.censored_share));
  if (c.fit && !c.mean) add(fmt::format("estimated mean {:.4g} off the target {:g} ± {:g}", s.fit.mean, rule.N_target, rule.tol));
  if (c.fit && !c.se) add(fmt::format("se {:.3g} above {:g}", s.fit.se, rule.se_max));
  return why;
}

AlphaLognormalResult calibrate_alpha_lognormal(const coupling::SimpleShearCase& c, double alpha0, std::uint64_t first, int seeds,
                                               int max_runs, const AlphaLognormalRule& rule, const coupling::SeedRunner& run,
                                               const std::function<void(const AlphaLognormalStep&)>& on_step) {
  AlphaLognormalResult r;
  r.alpha = alpha0;
  const double cap = c.max_cycles;
  double a = alpha0, best = std::numeric_limits<double>::infinity();
  double a_lo = -1, N_lo = 0, a_hi = -1, N_hi = 0;  // a_lo: estimate above the target (α too small); a_hi: below
  double a_prev = -1, N_prev = 0;                   // the last fitted step
  for (int it = 0; it < max_runs; ++it) {
    coupling::SimpleShearSpec sp = c.spec;
    sp.material.alpha = a;
    sp.seed = first;
    AlphaLognormalStep st;
    st.alpha = a;
    st.seeds = run(sp, seeds);
    std::vector<double> N;
    std::vector<bool> liq;
    for (const auto& x : st.seeds.runs) N.push_back(x.N_L), liq.push_back(x.liquefied);
    st.fit = fit_lognormal_censored(N, liq, cap);
    st.fig = seed_figures(N, liq, cap);
    st.weibull = fit_weibull_censored(N, liq, cap);
    st.why = alpha_step_misses(st, rule);
    st.pass = st.why.empty();
    r.steps.push_back(st);
    if (on_step) on_step(r.steps.back());
    if (st.fit.ok && std::fabs(st.fit.mean - rule.N_target) < best) {
      best = std::fabs(st.fit.mean - rule.N_target);
      r.alpha = a;
      r.best = it;
    }
    if (st.pass) {
      r.ok = true;
      r.alpha = a;
      r.best = it;
      return r;
    }
    if (alpha_step_checks(st.fit, rule).mean) {
      r.message = fmt::format("at α = {:.6g} the estimated mean {:.4g} is within {:g} ± {:g}, but: {} (no α mends that: more seeds, or "
                              "a larger cycle cap for the censored share)", a, st.fit.mean, rule.N_target, rule.tol, st.why);
      return r;
    }
    double next;
    if (!st.fit.ok) {
      next = a * 1.25;  // too few liquefied seeds to fit: α too small
    } else {
      const double Nh = st.fit.mean;
      if (Nh > rule.N_target) a_lo = a, N_lo = Nh;
      else a_hi = a, N_hi = Nh;
      if (a_lo > 0 && a_hi > 0) {
        const double w = std::clamp(std::log(N_lo / rule.N_target) / std::log(N_lo / N_hi), 0.15, 0.85);
        next = std::exp(std::log(a_lo) + w * (std::log(a_hi) - std::log(a_lo)));
      } else {
        double p = rule.slope;
        if (a_prev > 0 && a_prev != a && N_prev != Nh) p = std::clamp(std::log(N_prev / Nh) / std::log(a / a_prev), 1.0, 10.0);
        next = a * std::clamp(std::pow(Nh / rule.N_target, 1.0 / p), 0.5, 2.0);
      }
      a_prev = a, N_prev = Nh;
    }
    a = next;
  }
  r.message = r.best >= 0 ? fmt::format("no α passed in {} runs (closest estimate: α = {:.6g}, {:.4g}: {})", max_runs, r.alpha,
                                        r.steps[r.best].fit.mean, r.steps[r.best].why)
                          : fmt::format("no α passed in {} runs (no step had a log-normal fit)", max_runs);
  return r;
}

}  // namespace ryudo::verification::element
