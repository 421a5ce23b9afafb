// What the censored fits of N_L share (censored_lognormal.cpp, censored_weibull.cpp): the sample of ln N with the run-outs
// counted apart, and the two-parameter maximum-likelihood search in θ = (location, ln scale) by GSL's BFGS2.
#pragma once

#include <fmt/format.h>
#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <vector>

namespace ryudo::verification::element::censored {

// ln N of the liquefied seeds, the count censored (not liquefied within the cap), ln cap.
struct LogSample {
  std::vector<double> x;
  int censored = 0;
  double log_cap = 0;
  int n() const { return static_cast<int>(x.size()) + censored; }
  // two liquefied seeds with distinct N_L: what either two-parameter fit needs
  bool distinct() const { return x.size() >= 2 && *std::max_element(x.begin(), x.end()) > *std::min_element(x.begin(), x.end()); }
  // ln N with the censored seeds at the cap (the fits' starting moments)
  std::vector<double> at_cap() const {
    std::vector<double> all = x;
    all.insert(all.end(), static_cast<std::size_t>(censored), log_cap);
    return all;
  }
};

// `model` names the fit in the messages ("log-normal", "Weibull").
inline LogSample log_sample(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap, std::string_view model) {
  if (N.size() != liquefied.size())
    throw std::invalid_argument(fmt::format("censored {}: {} N_L values, {} flags", model, N.size(), liquefied.size()));
  if (!(cap > 0)) throw std::invalid_argument(fmt::format("censored {}: cycle cap {} (must be > 0)", model, cap));
  LogSample s;
  s.log_cap = std::log(cap);
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (!liquefied[i]) {
      ++s.censored;
      continue;
    }
    if (!(N[i] > 0) || N[i] > cap)
      throw std::invalid_argument(
          fmt::format("censored {}: seed {} liquefied at N_L {} (must be in (0, cap {}])", model, i, N[i], cap));
    s.x.push_back(std::log(N[i]));
  }
  return s;
}

struct Minimum {
  double a = 0, b = 0;  // the location and the scale (b = e^θ₁)
  int iterations = 0;
  double gnorm = 0;  // |∇(−ℓ)| in θ where it stopped
  bool found = false;
};

// Minimises −ℓ over θ = (a, ln b) from (a0, b0); NegLogLikGrad(a, b, double* f, double g[2]) gives −ℓ and its gradient in
// θ (either pointer may be null). n: the seed count, which sets the gradient's scale (−ℓ is a sum over n seeds).
template <class NegLogLikGrad>
Minimum minimise(const NegLogLikGrad& nlg, double a0, double b0, int n) {
  struct Cb {
    // a trial point where −ℓ overflows or is undefined (e^z past the double range at a tiny scale) reads +∞, so that
    // the line search steps back from it instead of comparing with a NaN
    static double finite_or_inf(double f) { return std::isfinite(f) ? f : GSL_POSINF; }
    static double f(const gsl_vector* v, void* p) {
      double f = 0;
      (*static_cast<const NegLogLikGrad*>(p))(gsl_vector_get(v, 0), std::exp(gsl_vector_get(v, 1)), &f, nullptr);
      return finite_or_inf(f);
    }
    static void df(const gsl_vector* v, void* p, gsl_vector* g) {
      double gg[2];
      (*static_cast<const NegLogLikGrad*>(p))(gsl_vector_get(v, 0), std::exp(gsl_vector_get(v, 1)), nullptr, gg);
      gsl_vector_set(g, 0, gg[0]);
      gsl_vector_set(g, 1, gg[1]);
    }
    static void fdf(const gsl_vector* v, void* p, double* f, gsl_vector* g) {
      double gg[2];
      (*static_cast<const NegLogLikGrad*>(p))(gsl_vector_get(v, 0), std::exp(gsl_vector_get(v, 1)), f, gg);
      *f = finite_or_inf(*f);
      gsl_vector_set(g, 0, gg[0]);
      gsl_vector_set(g, 1, gg[1]);
    }
  };
  gsl_multimin_function_fdf fn{&Cb::f, &Cb::df, &Cb::fdf, 2, const_cast<NegLogLikGrad*>(&nlg)};
  std::unique_ptr<gsl_vector, decltype(&gsl_vector_free)> x0(gsl_vector_alloc(2), &gsl_vector_free);
  gsl_vector_set(x0.get(), 0, a0);
  gsl_vector_set(x0.get(), 1, std::log(b0));
  std::unique_ptr<gsl_multimin_fdfminimizer, decltype(&gsl_multimin_fdfminimizer_free)> mz(
      gsl_multimin_fdfminimizer_alloc(gsl_multimin_fdfminimizer_vector_bfgs2, 2), &gsl_multimin_fdfminimizer_free);
  gsl_error_handler_t* old = gsl_set_error_handler_off();
  gsl_multimin_fdfminimizer_set(mz.get(), &fn, x0.get(), 0.1, 0.1);
  const double gtol = 1e-11 * std::max(1, n);
  int status = GSL_CONTINUE, it = 0;
  for (; it < 1000 && status == GSL_CONTINUE; ++it) {
    if (gsl_multimin_fdfminimizer_iterate(mz.get()) != GSL_SUCCESS) break;  // no further progress: judged by the gradient below
    status = gsl_multimin_test_gradient(mz.get()->gradient, gtol);
  }
  gsl_set_error_handler(old);
  Minimum m;
  m.iterations = it;
  m.gnorm = gsl_blas_dnrm2(mz.get()->gradient);
  m.a = gsl_vector_get(mz.get()->x, 0);
  m.b = std::exp(gsl_vector_get(mz.get()->x, 1));
  m.found = m.gnorm <= 1e-6 * std::max(1, n) && std::isfinite(m.a) && std::isfinite(m.b);
  return m;
}

}  // namespace ryudo::verification::element::censored
