// The Weibull fit of the seed-mean N_L with censored seeds (verification/element/censored_weibull.hpp, docs/effective-stress.md
// §10.21): (a) the maximum is the one an independent grid search of the same likelihood, written in (k, λ) on N, finds, and it
// solves the censored Weibull's profile equations (found here by bisection); (b) the observed information equals finite
// differences of that likelihood; (c) the mean is λΓ(1 + 1/k), which equals the integral of the survival; (d) a large simulated
// censored sample gives back its (k, λ) and the delta-method se the spread of refits; (e) the Weibull plot's correlation is 1 on
// Weibull quantiles and below 1 on log-normal ones.
#include <catch2/catch.hpp>

#include <gsl/gsl_integration.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "verification/element/censored_lognormal.hpp"
#include "verification/element/censored_weibull.hpp"

using namespace ryudo::verification::element;

namespace {
// No2_sand on slip_area, seeds 1–40 at α 0.2 (docs/effective-stress.md §10.18): seeds 29, 30 and 32 censored at 150 cycles
// (their N_L here is ignored); the same sample as censored_lognormal_test's.
const std::vector<double> kA200 = {30, 17,   24, 13,   9.5, 15.5, 16, 17, 50.5, 17, 32.5, 26.5, 17.5, 19.5, 8,  10.5, 55.5, 99, 38.5, 54,
                                   12, 28.5, 23.5, 94.5, 17.5, 14, 30.5, 42, 0, 0, 7.5, 0, 9, 21.5, 36, 13, 98.5, 10, 28.5, 14.5};
std::vector<bool> liquefied_a200() {
  std::vector<bool> l(kA200.size(), true);
  l[28] = l[29] = l[31] = false;
  return l;
}

// The likelihood written again in the Weibull's own parameters on N, apart from the code under test: a liquefied seed
// ln(k/λ) + (k − 1) ln(N/λ) − (N/λ)^k, a censored one −(cap/λ)^k. It differs from the fit's ℓ(u, b) by Σ ln N_i only.
double loglik_ref(const std::vector<double>& N, const std::vector<bool>& liq, double cap, double k, double lambda) {
  double l = 0;
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (liq[i]) l += std::log(k / lambda) + (k - 1) * std::log(N[i] / lambda) - std::pow(N[i] / lambda, k);
    else l -= std::pow(cap / lambda, k);
  }
  return l;
}

// The censored Weibull's profile equations (d ℓ/dλ = 0 gives λ^k = Σ t^k / n_L; then d ℓ/dk = 0 gives
// 1/k = Σ t^k ln t / Σ t^k − mean of ln N over the liquefied seeds; t = N_i liquefied, cap censored), k by bisection.
void profile_mle(const std::vector<double>& N, const std::vector<bool>& liq, double cap, double& k, double& lambda) {
  std::vector<double> t;
  double mlx = 0;
  int nl = 0;
  for (std::size_t i = 0; i < N.size(); ++i) {
    t.push_back(liq[i] ? N[i] : cap);
    if (liq[i]) mlx += std::log(N[i]), ++nl;
  }
  mlx /= nl;
  const auto g = [&](double kk) {
    double a = 0, b = 0;
    for (double ti : t) a += std::pow(ti, kk) * std::log(ti), b += std::pow(ti, kk);
    return a / b - mlx - 1 / kk;  // increasing in k
  };
  double lo = 0.05, hi = 50;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(mid) > 0 ? hi : lo) = mid;
  }
  k = 0.5 * (lo + hi);
  double s = 0;
  for (double ti : t) s += std::pow(ti, k);
  lambda = std::pow(s / nl, 1 / k);
}

double survival_cb(double x, void* p) {
  const double* kl = static_cast<const double*>(p);
  return std::exp(-std::pow(x / kl[1], kl[0]));
}
}  // namespace

TEST_CASE("censored Weibull: the maximum is the grid search's and solves the profile equations", "[censored_weibull]") {
  const double cap = 150;
  const std::vector<bool> all(kA200.size(), true);
  // uncensored: the 37 liquefied seeds of α 0.2 alone
  std::vector<double> N37;
  for (std::size_t i = 0; i < kA200.size(); ++i)
    if (liquefied_a200()[i]) N37.push_back(kA200[i]);
  const std::vector<bool> l37(N37.size(), true);
  for (int c = 0; c < 2; ++c) {
    const std::vector<double>& N = c ? kA200 : N37;
    const std::vector<bool> liq = c ? liquefied_a200() : l37;
    const WeibullFit f = fit_weibull_censored(N, liq, cap);
    REQUIRE(f.ok);
    CHECK(f.censored == (c ? 3 : 0));
    CHECK(f.n == static_cast<int>(N.size()));
    double kp = 0, lp = 0;
    profile_mle(N, liq, cap, kp, lp);
    // the grid (the likelihood above): k on [0.5, 4] by 0.01, λ on [5, 80] by 0.1, then k by 0.001 and λ by 0.01 within
    // ±0.05 and ±0.5 of the coarse maximum
    double best = -INFINITY, kg = 0, lg = 0;
    for (int i = 0; i <= 350; ++i)
      for (int j = 0; j <= 750; ++j) {
        const double k = 0.5 + 0.01 * i, lam = 5 + 0.1 * j, l = loglik_ref(N, liq, cap, k, lam);
        if (l > best) best = l, kg = k, lg = lam;
      }
    const double kc = kg, lc = lg;
    for (int i = -50; i <= 50; ++i)
      for (int j = -50; j <= 50; ++j) {
        const double k = kc + 0.001 * i, lam = lc + 0.01 * j, l = loglik_ref(N, liq, cap, k, lam);
        if (l > best) best = l, kg = k, lg = lam;
      }
    std::printf("%s: k %.8f (profile %.8f, grid %.3f), lambda %.8f (profile %.8f, grid %.2f), mean %.6g se %.4g, ppcc %.4f, %d "
                "iterations\n", c ? "censored, 40 seeds (3 censored)" : "no censoring, 37 seeds", f.k, kp, kg, f.lambda, lp, lg, f.mean,
                f.se, f.ppcc, f.iterations);
    CHECK(f.k == Approx(kp).epsilon(1e-7));
    CHECK(f.lambda == Approx(lp).epsilon(1e-7));
    CHECK(std::fabs(f.k - kg) <= 0.0015);
    CHECK(std::fabs(f.lambda - lg) <= 0.015);
    // ℓ(u, b) and the likelihood above differ by Σ ln N over the liquefied seeds only
    double sl = 0;
    for (std::size_t i = 0; i < N.size(); ++i)
      if (liq[i]) sl += std::log(N[i]);
    CHECK(weibull_censored_loglik(N, liq, cap, std::log(lp), 1 / kp) - sl == Approx(loglik_ref(N, liq, cap, kp, lp)).epsilon(1e-12));
    CHECK(f.loglik - sl == Approx(loglik_ref(N, liq, cap, f.k, f.lambda)).epsilon(1e-12));
  }
  CHECK_THROWS(fit_weibull_censored({1, 2}, {true}, 10));
  CHECK_THROWS(fit_weibull_censored({0, 2}, {true, true}, 10));
  CHECK_THROWS(fit_weibull_censored({11, 2}, {true, true}, 10));  // liquefied above the cap
  CHECK_FALSE(fit_weibull_censored({5, 5, 1}, {true, true, false}, 10).ok);  // two liquefied seeds at one N_L: no fit
  CHECK_FALSE(fit_weibull_censored({5, 1, 1}, {true, false, false}, 10).ok);
}

TEST_CASE("censored Weibull: the information is the likelihood's curvature, the mean λΓ(1 + 1/k)", "[censored_weibull]") {
  const double cap = 150;
  const std::vector<bool> liq = liquefied_a200();
  const WeibullFit f = fit_weibull_censored(kA200, liq, cap);
  REQUIRE(f.ok);
  // −∂²ℓ in (u, b) by central differences of the likelihood above (k = 1/b, λ = e^u); V = J⁻¹
  const auto L = [&](double u, double b) { return loglik_ref(kA200, liq, cap, 1 / b, std::exp(u)); };
  const double h = 1e-4, u = f.u, b = f.b;
  const double Juu = -(L(u + h, b) - 2 * L(u, b) + L(u - h, b)) / (h * h);
  const double Jbb = -(L(u, b + h) - 2 * L(u, b) + L(u, b - h)) / (h * h);
  const double Jub = -(L(u + h, b + h) - L(u + h, b - h) - L(u - h, b + h) + L(u - h, b - h)) / (4 * h * h);
  const double det = Juu * Jbb - Jub * Jub;
  std::printf("information: var_u %.8g (fd %.8g), cov %.8g (%.8g), var_b %.8g (%.8g)\n", f.var_u, Jbb / det, f.cov_u_b, -Jub / det,
              f.var_b, Juu / det);
  CHECK(f.var_u == Approx(Jbb / det).epsilon(1e-5));
  CHECK(f.cov_u_b == Approx(-Jub / det).epsilon(1e-5));
  CHECK(f.var_b == Approx(Juu / det).epsilon(1e-5));
  // the mean: λΓ(1 + 1/k) by the standard library, and the integral of the survival exp(−(t/λ)^k) over t ≥ 0 (GSL's qagiu)
  CHECK(f.mean == Approx(f.lambda * std::tgamma(1 + 1 / f.k)).epsilon(1e-12));
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(gsl_integration_workspace_alloc(1000),
                                                                                        &gsl_integration_workspace_free);
  for (double kk : {0.7, 1.0, 1.3, 2.5}) {
    double kl[2] = {kk, 17.0}, res = 0, err = 0;
    gsl_function F{&survival_cb, kl};
    gsl_integration_qagiu(&F, 0, 1e-12, 1e-10, 1000, ws.get(), &res, &err);
    CHECK(17.0 * std::tgamma(1 + 1 / kk) == Approx(res).epsilon(1e-8));
  }
  // the delta method: ∂m/∂u = m, ∂m/∂b = m ψ(1 + b); ψ by a central difference of ln Γ
  const double psi = (std::lgamma(1 + b + 1e-6) - std::lgamma(1 + b - 1e-6)) / 2e-6;
  const double v = f.var_u + 2 * psi * f.cov_u_b + psi * psi * f.var_b;
  CHECK(f.se == Approx(f.mean * std::sqrt(v)).epsilon(1e-6));
}

TEST_CASE("censored Weibull: a simulated censored sample gives back its parameters; se against the spread of refits",
          "[censored_weibull]") {
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 20261225);
  const double k = 1.2, lambda = 20, cap = 40;  // P(censored) = exp(−2^1.2) ≈ 10 %
  const auto sample = [&](int n, std::vector<double>& N, std::vector<bool>& liq) {
    N.assign(n, 0);
    liq.assign(n, true);
    for (int i = 0; i < n; ++i) {
      const double x = gsl_ran_weibull(rng.get(), lambda, k);
      liq[i] = x < cap;
      N[i] = liq[i] ? x : cap;
    }
  };
  std::vector<double> N;
  std::vector<bool> liq;
  sample(20000, N, liq);
  const WeibullFit f = fit_weibull_censored(N, liq, cap);
  REQUIRE(f.ok);
  const double m_true = lambda * std::tgamma(1 + 1 / k);
  std::printf("20000 seeds, %d censored: k %.5f (1.2), lambda %.5f (20), mean %.5f (%.5f) se %.4f\n", f.censored, f.k, f.lambda, f.mean,
              m_true, f.se);
  CHECK(std::fabs(f.u - std::log(lambda)) <= 4 * std::sqrt(f.var_u));
  CHECK(std::fabs(f.b - 1 / k) <= 4 * std::sqrt(f.var_b));
  CHECK(std::fabs(f.mean - m_true) <= 4 * f.se);
  // n 120: the delta-method se at the true parameters against the sd of 2000 refits
  std::vector<double> means;
  double se_sum = 0;
  for (int r = 0; r < 2000; ++r) {
    sample(120, N, liq);
    const WeibullFit g = fit_weibull_censored(N, liq, cap);
    if (!g.ok) continue;
    means.push_back(g.mean);
    se_sum += g.se;
  }
  REQUIRE(means.size() >= 1990);
  double mm = 0, vv = 0;
  for (double x : means) mm += x / means.size();
  for (double x : means) vv += (x - mm) * (x - mm) / (means.size() - 1);
  const double sd = std::sqrt(vv), se_mean = se_sum / means.size();
  std::printf("n 120, %zu refits: sd of the mean %.4f, mean delta-method se %.4f (ratio %.3f); mean of the means %.4f (%.4f)\n",
              means.size(), sd, se_mean, se_mean / sd, mm, m_true);
  // the sd of 2000 refits is itself uncertain by ≈ 1/√(2·2000) ≈ 1.6 %: within 5 %
  CHECK(se_mean / sd == Approx(1.0).epsilon(0.05));
  CHECK(std::fabs(mm - m_true) <= 4 * sd / std::sqrt(static_cast<double>(means.size())) + 0.02 * m_true);
}

TEST_CASE("censored Weibull: the Weibull plot is straight on Weibull quantiles", "[censored_weibull]") {
  // 40 seeds at the Weibull quantiles of Blom's positions, the top 4 censored at a cap above them
  const int n = 40;
  const double k = 1.4, lambda = 15;
  std::vector<double> N(n), Nln(n);
  std::vector<bool> liq(n, true);
  for (int i = 0; i < n; ++i) {
    const double p = (i + 1 - 0.375) / (n + 0.25);
    N[i] = lambda * std::pow(-std::log1p(-p), 1 / k);
    Nln[i] = std::exp(std::log(lambda) + 0.8 * gsl_cdf_ugaussian_Pinv(p));
  }
  const double cap = N[n - 5] * 1.001;
  for (int i = n - 4; i < n; ++i) liq[i] = false;
  const WeibullFit f = fit_weibull_censored(N, liq, cap);
  const WeibullFit g = fit_weibull_censored(Nln, std::vector<bool>(n, true), 1e6);
  std::printf("Weibull plot: %.12f on Weibull quantiles, %.6f on log-normal ones\n", f.ppcc, g.ppcc);
  CHECK(f.ppcc == Approx(1.0).epsilon(1e-12));
  CHECK(g.ppcc < 0.99);
}

TEST_CASE("censored Weibull and log-normal: the PPCC references reject their own model's samples at about 1 %", "[censored_weibull]") {
  // the references at a fitted (k, λ) and (μ, σ), n 120, cap 40: fresh samples of each model against its own 1 % point
  WeibullFit w;
  w.k = 1.2, w.lambda = 20, w.cap = 40;
  LognormalFit l;
  l.mu = std::log(15.0), l.sigma = 0.8, l.cap = 40;
  const int n = 120;
  const std::vector<double> rw = weibull_ppcc_reference(w, n, 4000, 11), rl = lognormal_ppcc_reference(l, n, 4000, 12);
  REQUIRE(rw.size() == 4000);
  REQUIRE(rl.size() == 4000);
  CHECK(std::is_sorted(rw.begin(), rw.end()));
  const double w1 = rw[39], l1 = rl[39];
  std::unique_ptr<gsl_rng, decltype(&gsl_rng_free)> rng(gsl_rng_alloc(gsl_rng_mt19937), &gsl_rng_free);
  gsl_rng_set(rng.get(), 13);
  int rej_w = 0, rej_l = 0, rej_lw = 0, m = 1000;
  std::vector<double> N(n);
  std::vector<bool> liq(n);
  for (int r = 0; r < m; ++r) {
    for (int i = 0; i < n; ++i) {
      const double v = gsl_ran_weibull(rng.get(), w.lambda, w.k);
      liq[i] = v < w.cap, N[i] = liq[i] ? v : w.cap;
    }
    rej_w += fit_weibull_censored(N, liq, w.cap).ppcc < w1;
    for (int i = 0; i < n; ++i) {
      const double v = std::exp(l.mu + l.sigma * gsl_ran_ugaussian(rng.get()));
      liq[i] = v < l.cap, N[i] = liq[i] ? v : l.cap;
    }
    rej_l += seed_figures(N, liq, l.cap).ppcc < l1;
    rej_lw += fit_weibull_censored(N, liq, l.cap).ppcc < w1;  // log-normal seeds on the Weibull plot (printed)
  }
  std::printf("PPCC references at n %d: Weibull 1 %% point %.4f (median %.4f), log-normal %.4f (%.4f); rejected of %d: Weibull samples "
              "%d, log-normal samples %d, log-normal samples on the Weibull plot %d\n", n, w1, rw[2000], l1, rl[2000], m, rej_w, rej_l, rej_lw);
  // 1 % of 1000: 10 expected, sd ≈ 3.2
  CHECK(rej_w <= 25);
  CHECK(rej_l <= 25);
  // (the log-normal samples on the Weibull plot: printed only; at n 120 with the top 11 % censored the plot tells them apart
  // seldom, 19 of 1000 at seed 13)
}

TEST_CASE("censored Weibull: No.2's 120 seeds beside the log-normal estimate (printed)", "[censored_weibull]") {
  // No2_sand's α 0.232 on seeds 1–120 (docs/effective-stress.md §10.19, the α stage's "N_L per seed" in its log; 0 here: seeds
  // 30 and 104, censored at 150): the sensitivity of §10.21, printed; the checks only that both fits exist and the censored count
  const std::vector<double> N = {
      13.5, 8.5, 16,   11,   17, 47,   12,   11,  16.5, 10,   16,  13,   11,   15,   4.5,  10, 21,   18,   13.5, 17,
      6.5,  12.5, 23,  11,   14, 8,    15,   15.5, 72.5, 0, 9.5, 12.5, 6.5,  15.5, 30,   8.5, 3.5,  9,    8.5,  12.5,
      20.5, 21,  14,   8.5,  15.5, 8,  25,   10.5, 19.5, 1,   22,  14.5, 2.5,  27,   13,   11.5, 15.5, 16.5, 11,   18.5,
      14,   16.5, 33,  28.5, 19, 13.5, 110.5, 3,   7.5,  13.5, 10.5, 10, 43,   9.5,  21,   19,   16.5, 11.5, 22.5, 8,
      11,   15.5, 13,  35.5, 12.5, 7,  17,   28.5, 21,  16,   28,  13,   15.5, 13.5, 9.5,  11.5, 19.5, 36.5, 5.5,  8,
      15,   10,   7.5, 0,  0.5, 15,  14.5, 25.5, 34,  8.5,  17,  1,    11,   10.5, 14.5, 34.5, 8,    14.5, 14,   13};
  REQUIRE(N.size() == 120);
  std::vector<bool> liq(N.size());
  for (std::size_t i = 0; i < N.size(); ++i) liq[i] = N[i] > 0;
  const LognormalFit ln = fit_lognormal_censored(N, liq, 150);
  const SeedFigures fig = seed_figures(N, liq, 150);
  const WeibullFit w = fit_weibull_censored(N, liq, 150);
  REQUIRE(ln.ok);
  REQUIRE(w.ok);
  CHECK(w.censored == 2);
  std::printf("No.2 at alpha 0.232, 120 seeds: log-normal %.4g (se %.3g, PPCC %.4f); Weibull %.4g (se %.3g, k %.4f, lambda %.4f, "
              "PPCC %.4f); difference %+.3g\n", ln.mean, ln.se, fig.ppcc, w.mean, w.se, w.k, w.lambda, w.ppcc, w.mean - ln.mean);
}
