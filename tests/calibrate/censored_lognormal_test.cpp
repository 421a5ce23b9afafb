// The log-normal estimate of the seed-mean N_L with censored seeds (verification/element/censored_lognormal.hpp,
// docs/effective-stress.md §10.19): (a) without censoring the fit is the closed form; (b) with censoring the maximum is the one
// an independent grid search of the same likelihood finds, and the delta-method se agrees with a parametric bootstrap;
// (c) the α search on it runs every α on the same seeds and passes only by the rule.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "verification/element/censored_lognormal.hpp"

using namespace ryudo::verification::element;

namespace {
// No2_sand on slip_area, seeds 1–40 (docs/effective-stress.md §10.18): at α 0.255 the 39 liquefied seeds (seed 30, censored,
// left out), and at α 0.2 all 40 with seeds 29, 30 and 32 censored at the cap of 150 cycles (their N_L here is ignored).
const std::vector<double> kA255 = {7.5, 5.5, 11, 1,  7,   8,  8, 7,    6.5, 8.5, 23, 9.5, 7, 10.5, 1,  4, 53.5, 20.5, 8,   12,
                                   5,   10.5, 12.5, 8, 9.5, 5.5, 12, 11, 54, 8,   12.5, 4.5, 12,  9, 7.5,  1.5, 4, 6,    1};
const std::vector<double> kA200 = {30, 17,   24, 13,   9.5, 15.5, 16, 17, 50.5, 17, 32.5, 26.5, 17.5, 19.5, 8,  10.5, 55.5, 99, 38.5, 54,
                                   12, 28.5, 23.5, 94.5, 17.5, 14, 30.5, 42, 0, 0, 7.5, 0, 9, 21.5, 36, 13, 98.5, 10, 28.5, 14.5};
std::vector<bool> liquefied_a200() {
  std::vector<bool> l(kA200.size(), true);
  l[28] = l[29] = l[31] = false;
  return l;
}

// The same likelihood written again, apart from the code under test: Σ ln φ(z)/σ over the liquefied seeds + c ln Q(w),
// with Q(w) = erfc(w/√2)/2 from the standard library (constants dropped as there).
double loglik_ref(const std::vector<double>& N, const std::vector<bool>& liq, double cap, double mu, double sigma) {
  double l = 0;
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (liq[i]) {
      const double z = (std::log(N[i]) - mu) / sigma;
      l += -std::log(sigma) - 0.5 * z * z;
    } else {
      l += std::log(0.5 * std::erfc((std::log(cap) - mu) / sigma / std::sqrt(2.0)));
    }
  }
  return l;
}
}  // namespace

TEST_CASE("censored log-normal: without censoring, μ̂ is the mean of ln N and σ̂² its biased variance", "[censored_lognormal]") {
  const std::vector<bool> all(kA255.size(), true);
  double m = 0, v = 0;
  for (double x : kA255) m += std::log(x) / kA255.size();
  for (double x : kA255) v += (std::log(x) - m) * (std::log(x) - m) / kA255.size();
  const LognormalFit f = fit_lognormal_censored(kA255, all, 150);
  const double n = static_cast<double>(kA255.size());
  // the delta method on exp(μ + σ²/2) with Var μ̂ = σ²/n, Var σ̂ = σ²/(2n), independent: se = m √(σ²/n + σ⁴/(2n))
  const double mean = std::exp(m + 0.5 * v), se = mean * std::sqrt(v / n + v * v / (2 * n));
  std::printf("no censoring, 39 seeds: mu %.12f (closed form %.12f), sigma^2 %.12f (%.12f), mean %.10g (%.10g), se %.10g (%.10g), %d "
              "iterations\n", f.mu, m, f.sigma * f.sigma, v, f.mean, mean, f.se, se, f.iterations);
  REQUIRE(f.ok);
  CHECK(f.censored == 0);
  CHECK(f.n == 39);
  CHECK(std::fabs(f.mu - m) <= 1e-9);
  CHECK(std::fabs(f.sigma * f.sigma - v) <= 1e-9 * v);
  CHECK(f.mean == Approx(mean).epsilon(1e-9));
  CHECK(f.se == Approx(se).epsilon(1e-6));
  CHECK(std::fabs(f.cov_mu_sigma) <= 1e-8);
  // a start not at the maximum: the same sample with one seed censored at a cap above every N_L moves the fit (cap 150 > 54)
  std::vector<bool> one = all;
  one[16] = false;  // 53.5 becomes a run-out at 150
  const LognormalFit g = fit_lognormal_censored(kA255, one, 150);
  REQUIRE(g.ok);
  CHECK(g.mu > f.mu);
  CHECK_THROWS(fit_lognormal_censored({1, 2}, {true}, 10));
  CHECK_THROWS(fit_lognormal_censored({0, 2}, {true, true}, 10));
  CHECK_THROWS(fit_lognormal_censored({11, 2}, {true, true}, 10));  // liquefied above the cap
  CHECK_FALSE(fit_lognormal_censored({5, 5, 1}, {true, true, false}, 10).ok);  // two liquefied seeds at one N_L: no fit
  CHECK_FALSE(fit_lognormal_censored({5, 1, 1}, {true, false, false}, 10).ok);
}

TEST_CASE("censored log-normal: the maximum is the grid search's, the delta-method se the bootstrap's", "[censored_lognormal]") {
  const std::vector<bool> liq = liquefied_a200();
  const double cap = 150;
  const LognormalFit f = fit_lognormal_censored(kA200, liq, cap);
  REQUIRE(f.ok);
  CHECK(f.censored == 3);
  // the grid: μ in [1.5, 5], σ in [0.2, 2.5], step 0.001 (a range set by the data's spread, not by the fit)
  const double h = 1e-3;
  double best = -INFINITY, mu_g = 0, s_g = 0;
  for (int i = 0; i <= 3500; ++i)
    for (int j = 0; j <= 2300; ++j) {
      const double mu = 1.5 + i * h, s = 0.2 + j * h, l = loglik_ref(kA200, liq, cap, mu, s);
      if (l > best) best = l, mu_g = mu, s_g = s;
    }
  const double l_fit = lognormal_censored_loglik(kA200, liq, cap, f.mu, f.sigma);
  std::printf("alpha 0.2, 40 seeds, 3 censored at 150: MLE mu %.6f sigma %.6f (grid %.3f %.3f, step %g), loglik %.9f (grid max %.9f, the "
              "reference formula at the MLE %.9f); mean %.4f se %.4f; %d iterations\n",
              f.mu, f.sigma, mu_g, s_g, h, l_fit, best, loglik_ref(kA200, liq, cap, f.mu, f.sigma), f.mean, f.se, f.iterations);
  CHECK(std::fabs(f.mu - mu_g) <= h);
  CHECK(std::fabs(f.sigma - s_g) <= h);
  CHECK(l_fit >= best - 1e-12);
  CHECK(l_fit == Approx(loglik_ref(kA200, liq, cap, f.mu, f.sigma)).epsilon(1e-12));
  // the inverse observed information against central differences of the reference likelihood (step 1e-4: error ≈ 1e-8 of
  // the curvature, far inside the 1e-5 checked)
  {
    const double d = 1e-4;
    const auto L = [&](double mu, double s) { return loglik_ref(kA200, liq, cap, mu, s); };
    const double l0 = L(f.mu, f.sigma);
    const double hmm = (L(f.mu + d, f.sigma) - 2 * l0 + L(f.mu - d, f.sigma)) / (d * d);
    const double hss = (L(f.mu, f.sigma + d) - 2 * l0 + L(f.mu, f.sigma - d)) / (d * d);
    const double hms = (L(f.mu + d, f.sigma + d) - L(f.mu + d, f.sigma - d) - L(f.mu - d, f.sigma + d) + L(f.mu - d, f.sigma - d)) / (4 * d * d);
    const double det = hmm * hss - hms * hms;  // J = −H; J⁻¹ = [hss, −hms; −hms, hmm]/det (the signs cancel)
    std::printf("inverse information: var mu %.6g (differences %.6g), cov %.6g (%.6g), var sigma %.6g (%.6g)\n", f.var_mu, -hss / det,
                f.cov_mu_sigma, hms / det, f.var_sigma, -hmm / det);
    CHECK(f.var_mu == Approx(-hss / det).epsilon(1e-5));
    CHECK(f.cov_mu_sigma == Approx(hms / det).epsilon(1e-4));
    CHECK(f.var_sigma == Approx(-hmm / det).epsilon(1e-5));
  }
  {  // α 0.255 of the same rows (seed 30 censored): reported (docs/effective-stress.md §10.19)
    std::vector<double> N = kA255;
    N.insert(N.begin() + 29, 0.0);
    std::vector<bool> l(N.size(), true);
    l[29] = false;
    const LognormalFit h = fit_lognormal_censored(N, l, cap);
    const SeedFigures fh = seed_figures(N, l, cap);
    std::printf("alpha 0.255, 40 seeds, 1 censored at 150: MLE mu %.6f sigma %.6f, mean %.4f se %.4f; ppcc %.4f; alpha 0.2 -> 0.255: "
                "N ~ alpha^-%.3f\n", h.mu, h.sigma, h.mean, h.se, fh.ppcc, std::log(f.mean / h.mean) / std::log(0.255 / 0.2));
    CHECK(h.ok);
  }
  // censoring raises the estimate above the liquefied seeds' own log-normal (the run-outs lie above the cap)
  std::vector<double> Nl;
  for (std::size_t i = 0; i < kA200.size(); ++i)
    if (liq[i]) Nl.push_back(kA200[i]);
  const LognormalFit fl = fit_lognormal_censored(Nl, std::vector<bool>(Nl.size(), true), cap);
  CHECK(f.mu > fl.mu);
  CHECK(f.sigma > fl.sigma);

  // the delta-method se against a parametric bootstrap of the same n and cap, at two seed counts. With B replicates the bootstrap
  // sd has a relative standard error √((k − 1)/(4B)), k the replicates' kurtosis (3 for a normal statistic: 1.1 % at B = 4000),
  // taken from the replicates themselves; the tolerance at n = 120 is 3 of those standard errors. The delta method is first order
  // in 1/n: its own shortfall (≈ 1 % at n = 120 here, 2.6 % at n = 40) is inside that at n = 120; n = 40 is reported.
  for (const int n : {120, 40}) {
    // n seeds' worth of information near (μ̂, σ̂): a sample of n seeds whose ln N are the normal quantiles (Blom) of (μ̂, σ̂),
    // run-outs at and above the cap, fitted; its delta-method se is checked against the bootstrap at its own fit
    std::vector<double> Nq(n);
    std::vector<bool> lq(n);
    for (int i = 0; i < n; ++i) {
      const double p = (i + 1 - 0.375) / (n + 0.25);
      // the normal quantile by bisection on erfc (independent of GSL's)
      double lo = -10, hi = 10;
      for (int k = 0; k < 200; ++k) {
        const double mid = 0.5 * (lo + hi);
        (0.5 * std::erfc(-mid / std::sqrt(2.0)) < p ? lo : hi) = mid;
      }
      const double v = std::exp(f.mu + f.sigma * 0.5 * (lo + hi));
      lq[i] = v < cap;
      Nq[i] = lq[i] ? v : cap;
    }
    const LognormalFit g = fit_lognormal_censored(Nq, lq, cap);
    REQUIRE(g.ok);
    int failed = 0;
    const int B = 4000;
    std::vector<double> means;
    const double sd_boot = bootstrap_mean_sd(g, n, B, 20261224, &failed, &means);
    double m1 = 0, m2 = 0, m4 = 0;
    for (double x : means) m1 += x / means.size();
    for (double x : means) m2 += std::pow(x - m1, 2) / means.size(), m4 += std::pow(x - m1, 4) / means.size();
    const double kurt = m4 / (m2 * m2), rel = std::sqrt((kurt - 1) / (4.0 * B));
    std::printf("n %d: fit of the quantile sample mu %.4f sigma %.4f, %d censored: delta-method se %.4f, bootstrap sd %.4f over %d "
                "replicates (%d fits failed; kurtosis %.2f, so the bootstrap sd's relative se %.4f), ratio %.4f\n", n, g.mu, g.sigma,
                g.censored, g.se, sd_boot, B, failed, kurt, rel, g.se / sd_boot);
    CHECK(failed == 0);
    if (n == 120) CHECK(std::fabs(g.se / sd_boot - 1.0) <= 3 * rel);
  }
}

TEST_CASE("censored log-normal: seed figures and the α search on one set of seeds", "[censored_lognormal]") {
  const std::vector<bool> liq = liquefied_a200();
  const SeedFigures g = seed_figures(kA200, liq, 150);
  double lm = 0, lb = 0;
  int nl = 0;
  for (std::size_t i = 0; i < kA200.size(); ++i) {
    lb += (liq[i] ? kA200[i] : 150.0) / kA200.size();
    if (liq[i]) lm += kA200[i], ++nl;
  }
  lm /= nl;
  std::printf("alpha 0.2: liquefied mean %.4f (%.4f), lower bound %.4f (%.4f), median %g, sd ln %.4f, ppcc %.4f\n", g.liquefied_mean, lm,
              g.lower_bound, lb, g.median, g.sd_ln, g.ppcc);
  CHECK(g.censored == 3);
  CHECK(g.liquefied_mean == Approx(lm).epsilon(1e-12));
  CHECK(g.lower_bound == Approx(lb).epsilon(1e-12));
  CHECK(g.median == 22.5);  // §10.18's median at α 0.2
  CHECK(g.ppcc > 0.9);
  CHECK(g.ppcc <= 1.0);
  // a sample on the log-normal's line has ppcc 1; one with its top half at one value, less
  std::vector<double> line, kinked;
  for (int i = 0; i < 20; ++i) {
    line.push_back(std::exp(1 + 0.1 * i));
    kinked.push_back(std::exp(1 + 0.1 * std::min(i, 5)));
  }
  CHECK(seed_figures(kinked, std::vector<bool>(20, true), 1e3).ppcc < seed_figures(line, std::vector<bool>(20, true), 1e3).ppcc);

  // the α search against a synthetic element: seed i has ln N = ln 20 − σ²/2 − p ln(α/0.232) + σ z_i (z_i fixed per seed),
  // capped at 60 cycles. Every α must run seeds first … first + K − 1. σ 0.8: 120 seeds give se ≈ 1.7 (at σ 0.9 ≈ 2.06, which
  // stops the search with the estimate in tolerance: checked below)
  double sigma = 0.8;
  const double p = 4.4, a_true = 0.232;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> nd;
  std::vector<double> z(120);
  for (auto& x : z) x = nd(rng);
  int calls = 0;
  bool same_seeds = true;
  const ryudo::coupling::SeedRunner run = [&](const ryudo::coupling::SimpleShearSpec& s, int K) {
    ++calls;
    same_seeds = same_seeds && s.seed == 1 && K == 120;
    ryudo::coupling::CyclicSeedsResult out;
    for (int i = 0; i < K; ++i) {
      ryudo::coupling::CyclicResult r;
      const double N = std::exp(std::log(20.0) - 0.5 * sigma * sigma - p * std::log(*s.material.alpha / a_true) + sigma * z[i]);
      r.liquefied = N < 60;
      r.N_L = r.liquefied ? std::max(0.5, std::round(2 * N) / 2) : 0;
      out.seeds.push_back(s.seed + i);
      out.runs.push_back(r);
    }
    return out;
  };
  ryudo::coupling::SimpleShearCase c;
  c.max_cycles = 60;
  AlphaLognormalRule rule;
  const AlphaLognormalResult r = calibrate_alpha_lognormal(c, 0.2, 1, 120, 8, rule, run, [](const AlphaLognormalStep& s) {
    std::printf("  search: alpha %.5f: estimate %.3f se %.3f sigma %.3f, %d of %d censored: %s\n", s.alpha, s.fit.mean, s.fit.se,
                s.fit.sigma, s.fit.censored, s.fit.n, s.pass ? "PASS" : s.why.c_str());
  });
  std::printf("search: ok %d alpha %.5f after %d runs (%s)\n", r.ok ? 1 : 0, r.alpha, calls, r.message.c_str());
  CHECK(r.ok);
  CHECK(same_seeds);
  CHECK(calls == static_cast<int>(r.steps.size()));
  REQUIRE(r.best >= 0);
  const auto& b = r.steps[r.best];
  CHECK(std::fabs(b.fit.mean - 20) <= 2);
  CHECK(b.fit.se <= 2);
  CHECK(b.fit.censored <= 12);
  // the first step (α 0.2) censors more than 10 % and is off the target: it does not pass whatever its estimate
  CHECK_FALSE(r.steps.front().pass);
  // too few seeds cannot pass, however close the estimate: the search stops there with a message
  const ryudo::coupling::SeedRunner run30 = [&](const ryudo::coupling::SimpleShearSpec& s, int K) {
    auto out = run(s, 120);
    out.runs.resize(K);
    out.seeds.resize(K);
    return out;
  };
  same_seeds = true;
  const AlphaLognormalResult r30 = calibrate_alpha_lognormal(c, b.alpha, 1, 30, 8, rule, run30);
  std::printf("30 seeds at alpha %.5f: ok %d, %zu run(s), '%s'\n", b.alpha, r30.ok ? 1 : 0, r30.steps.size(), r30.message.c_str());
  CHECK_FALSE(r30.ok);
  CHECK(r30.steps.front().why.find("30 seeds (at least 40)") != std::string::npos);
  // σ 0.9: the estimate reaches the target band, its se does not: the search stops there, saying so
  sigma = 0.9;
  const AlphaLognormalResult r9 = calibrate_alpha_lognormal(c, 0.2, 1, 120, 8, rule, run);
  std::printf("sigma 0.9: ok %d after %zu runs: '%s'\n", r9.ok ? 1 : 0, r9.steps.size(), r9.message.c_str());
  CHECK_FALSE(r9.ok);
  REQUIRE(r9.best >= 0);
  CHECK(std::fabs(r9.steps[r9.best].fit.mean - 20) <= 2);
  CHECK(r9.steps[r9.best].fit.se > 2);
  CHECK(r9.message.find("more seeds") != std::string::npos);
}
