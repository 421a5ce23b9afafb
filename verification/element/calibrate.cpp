#include "verification/element/calibrate.hpp"

#include <fmt/format.h>

#include <cmath>

namespace ryudo::verification::element {

double cycles_to_liquefaction(const Material& m, const Options& o, double csr) {
  const auto r = run_stress_controlled(m, o, csr);
  return r.liquefied ? r.N_L : -1.0;
}

namespace {
// N ≥ target, with "not liquefied" counting as infinitely many cycles
bool at_least(double N, double target) { return N < 0 || N >= target; }
}  // namespace

CalibResult calibrate_alpha(Material m, const Options& o, const CalibTarget& t, double a_min, double a_max) {
  CalibResult res;
  res.beta = m.beta;
  auto N_of = [&](double a) {
    m.alpha = a;
    const double N = cycles_to_liquefaction(m, o, t.csr);
    res.steps.push_back({a, m.beta, t.csr, N});
    return N;
  };
  // sup{α : N_L(α) ≥ level} by bisection in [a_min, a_max] (N_L decreasing in α)
  auto sup_alpha = [&](double level, double lo, double hi) {
    for (int i = 0; i < 60 && hi - lo > 1e-9 * hi; ++i) {
      const double mid = 0.5 * (lo + hi);
      (at_least(N_of(mid), level) ? lo : hi) = mid;
    }
    return lo;
  };
  const double N_min = N_of(a_min), N_max = N_of(a_max);
  if (!at_least(N_min, t.N)) {
    res.message = fmt::format("N_L({:g}) = {:g} < {:g} already at α = {:g}: target not reachable (CSR too high for "
                              "this G, τ_max, K, β?)", t.csr, N_min, t.N, a_min);
    return res;
  }
  if (at_least(N_max, t.N)) {
    res.message = fmt::format("N_L({:g}) = {} ≥ {:g} even at α = {:g}: target not reachable (CSR too low?)", t.csr,
                              N_max < 0 ? std::string("none") : fmt::format("{:g}", N_max), t.N, a_max);
    return res;
  }
  res.alpha_hi = sup_alpha(t.N, a_min, a_max);  // N_L ≥ N up to here
  // the plateau N_L = N starts above sup{α : N_L ≥ N + 0.5}
  res.alpha_lo = at_least(N_min, t.N + 0.5) ? sup_alpha(t.N + 0.5, a_min, res.alpha_hi) : a_min;
  res.alpha = 0.5 * (res.alpha_lo + res.alpha_hi);
  double N = N_of(res.alpha);
  if (N != t.N) {  // no plateau at exactly N (N_L jumps over it): the end with N_L ≥ N
    res.alpha = res.alpha_hi;
    N = N_of(res.alpha);
  }
  res.N_at = {N};
  res.ok = std::fabs(N - t.N) <= 0.5 && N >= 0;
  if (!res.ok) res.message = fmt::format("closest N_L = {:g} at α = {:.6g} (target {:g})", N, res.alpha, t.N);
  return res;
}

CalibResult calibrate_alpha_beta(Material m, const Options& o, const CalibTarget& t1, const CalibTarget& t2,
                                 double b_min, double b_max, double db) {
  CalibResult best;
  double best_err = INFINITY, best_db = INFINITY;
  std::vector<CalibStep> all;
  const double b_start = m.beta;
  const int n = static_cast<int>(std::lround((b_max - b_min) / db));
  for (int i = 0; i <= n; ++i) {
    Material mb = m;
    mb.beta = b_min + i * db;
    CalibResult r = calibrate_alpha(mb, o, t1);
    all.insert(all.end(), r.steps.begin(), r.steps.end());
    if (!r.ok) continue;
    mb.alpha = r.alpha;
    const double N2 = cycles_to_liquefaction(mb, o, t2.csr);
    all.push_back({mb.alpha, mb.beta, t2.csr, N2});
    const double err = N2 < 0 ? INFINITY : std::fabs(N2 - t2.N);
    const double dist = std::fabs(mb.beta - b_start);
    if (err < best_err || (err == best_err && dist < best_db)) {
      best = r;
      best.N_at = {r.N_at[0], N2};
      best_err = err;
      best_db = dist;
    }
  }
  best.steps = std::move(all);
  if (!std::isfinite(best_err)) {
    best.ok = false;
    best.message = fmt::format("no β in [{:g}, {:g}] gives N_L({:g}) = {:g} and a finite N_L({:g})", b_min, b_max, t1.csr,
                               t1.N, t2.csr);
    return best;
  }
  best.ok = best_err <= 0.5;
  if (!best.ok)
    best.message = fmt::format("closest N_L({:g}) = {:g} (target {:g}) at β = {:g}", t2.csr, best.N_at[1], t2.N, best.beta);
  return best;
}

}  // namespace ryudo::verification::element
