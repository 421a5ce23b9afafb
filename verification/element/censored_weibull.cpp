// The Weibull fit with censored seeds (verification/element/censored_weibull.hpp).
#include "verification/element/censored_weibull.hpp"
#include "verification/element/censored_fit.hpp"

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_sf_gamma.h>
#include <gsl/gsl_sf_psi.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

namespace ryudo::verification::element {
namespace {

constexpr double kEulerGamma = 0.57721566490153286061;

using censored::LogSample;

LogSample log_sample(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  return censored::log_sample(N, liquefied, cap, "Weibull");
}

// The sums the likelihood and its derivatives need at (u, b): Σz, Σe^z, Σz e^z, Σz² e^z over the liquefied seeds, and the
// censored seeds' w = (ln cap − u)/b, e^w.
struct Sums {
  double z = 0, ez = 0, zez = 0, z2ez = 0, w = 0, ew = 0;
};
Sums sums(const LogSample& s, double u, double b) {
  Sums m;
  for (double xi : s.x) {
    const double z = (xi - u) / b, e = std::exp(z);
    m.z += z, m.ez += e, m.zez += z * e, m.z2ez += z * z * e;
  }
  m.w = (s.log_cap - u) / b;
  m.ew = s.censored ? std::exp(m.w) : 0.0;
  return m;
}

double loglik(const LogSample& s, double u, double b) {
  const Sums m = sums(s, u, b);
  return -static_cast<double>(s.x.size()) * std::log(b) + m.z - m.ez - s.censored * m.ew;
}

// −ℓ and its gradient in θ = (u, ln b): ∂ℓ/∂u = (−n_L + Σe^z + c e^w)/b, b ∂ℓ/∂b = −n_L − Σz + Σz e^z + c w e^w.
void neg_loglik_grad(const LogSample& s, double u, double b, double* f, double g[2]) {
  const Sums m = sums(s, u, b);
  const double nl = static_cast<double>(s.x.size()), c = s.censored;
  if (f) *f = nl * std::log(b) - m.z + m.ez + c * m.ew;
  if (g) {
    g[0] = -(-nl + m.ez + c * m.ew) / b;
    g[1] = -(-nl - m.z + m.zez + c * m.w * m.ew);
  }
}

// The Weibull plot's correlation (the header's positions).
double weibull_ppcc(const LogSample& s, int n) {
  std::vector<double> x = s.x;
  if (x.size() < 3) return 0;
  std::sort(x.begin(), x.end());
  if (!(x.back() > x.front())) return 0;
  std::vector<double> q(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double p = (static_cast<double>(i + 1) - 0.375) / (static_cast<double>(n) + 0.25);
    q[i] = std::log(-std::log1p(-p));
  }
  return gsl_stats_correlation(x.data(), 1, q.data(), 1, x.size());
}

}  // namespace

double weibull_censored_loglik(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap, double u, double b) {
  return loglik(log_sample(N, liquefied, cap), u, b);
}

WeibullFit fit_weibull_censored(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  const LogSample s = log_sample(N, liquefied, cap);
  WeibullFit r;
  r.n = s.n();
  r.censored = s.censored;
  r.cap = cap;
  r.ppcc = weibull_ppcc(s, r.n);
  if (!s.distinct()) {
    r.message = fmt::format("{} of {} seeds liquefied{}: the Weibull needs two with distinct N_L", s.x.size(), r.n,
                            s.x.size() >= 2 ? " at one N_L" : "");
    return r;
  }
  // start: the smallest-extreme-value moments of ln N with the censored seeds at the cap (mean u − γb, sd πb/√6)
  const std::vector<double> all = s.at_cap();
  const double m0 = gsl_stats_mean(all.data(), 1, all.size());
  const double b0 = std::max(gsl_stats_sd_m(all.data(), 1, all.size(), m0) * std::sqrt(6.0) / M_PI, 1e-3);
  const double u0 = m0 + kEulerGamma * b0;
  const auto nlg = [&s](double u, double b, double* f, double g[2]) { neg_loglik_grad(s, u, b, f, g); };
  const censored::Minimum mn = censored::minimise(nlg, u0, b0, r.n);
  r.iterations = mn.iterations;
  r.u = mn.a;
  r.b = mn.b;
  if (!mn.found) {
    r.message = fmt::format("the maximum was not found (gradient {:.3g} after {} iterations)", mn.gnorm, mn.iterations);
    return r;
  }
  r.k = 1 / r.b;
  r.lambda = std::exp(r.u);
  r.loglik = loglik(s, r.u, r.b);
  // the observed information J = −∂²ℓ in (u, b) (at the maximum, where ∂ℓ/∂u = ∂ℓ/∂b = 0 is not assumed):
  //   J_uu = (Σe^z + c e^w)/b²,
  //   J_ub = (A + Σz e^z + c w e^w)/b²,                 A = −n_L + Σe^z + c e^w,
  //   J_bb = (B − Σz + Σz e^z + Σz² e^z + c w e^w (1 + w))/b²,   B = −n_L − Σz + Σz e^z + c w e^w
  const Sums m = sums(s, r.u, r.b);
  const double nl = static_cast<double>(s.x.size()), c = s.censored, b2 = r.b * r.b;
  const double A = -nl + m.ez + c * m.ew, B = -nl - m.z + m.zez + c * m.w * m.ew;
  const double J11 = (m.ez + c * m.ew) / b2, J12 = (A + m.zez + c * m.w * m.ew) / b2,
               J22 = (B - m.z + m.zez + m.z2ez + c * m.w * m.ew * (1 + m.w)) / b2;
  const double det = J11 * J22 - J12 * J12;
  if (!(J11 > 0) || !(det > 0)) {
    r.message = fmt::format("the observed information is not positive definite at u {:.6g}, b {:.6g}", r.u, r.b);
    return r;
  }
  r.var_u = J22 / det;
  r.cov_u_b = -J12 / det;
  r.var_b = J11 / det;
  r.mean = r.lambda * gsl_sf_gamma(1 + r.b);
  const double psi = gsl_sf_psi(1 + r.b);
  const double v = r.var_u + 2 * psi * r.cov_u_b + psi * psi * r.var_b;
  r.se = r.mean * std::sqrt(std::max(v, 0.0));
  r.ok = true;
  return r;
}

std::vector<double> weibull_ppcc_reference(const WeibullFit& f, int n, int replicates, unsigned long seed) {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), seed);
  std::vector<double> r;
  LogSample s;
  for (int k = 0; k < replicates; ++k) {
    s.x.clear();
    s.censored = 0;
    for (int i = 0; i < n; ++i) {
      const double v = gsl_ran_weibull(rng.get(), f.lambda, f.k);
      if (v < f.cap) s.x.push_back(std::log(v));
      else ++s.censored;
    }
    if (s.x.size() >= 3) r.push_back(weibull_ppcc(s, n));
  }
  std::sort(r.begin(), r.end());
  return r;
}

}  // namespace ryudo::verification::element
