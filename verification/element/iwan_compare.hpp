#pragma once
// Discrete Iwan (M elements) against the exact closed form over the multi-amplitude history of
// theory.md §1.2: from the virgin state, reversals at ±0.3, ±0.5, ±1, ±2, ±5, ±10, ±20, ±50 γ_r
// (0 → +0.3 → −0.3 → +0.5 → … → +50 → −50 γ_r); T compared every γ_r/100 where |γ| ≤ 20 γ_r
// (absolute error / τ_max), W_d and E_e at the 16 reversal points (relative error).
#include <algorithm>
#include <cmath>
#include <vector>

#include "dem/contact/iwan.hpp"

namespace ryudo::verification::element {

struct IwanComparison {
  double max_T_err = 0;     // max |T_discrete − T_closed| / τ_max
  double max_Wd_err = 0;    // max |W_d,discrete / W_d,closed − 1| at the reversals
  double max_Ee_err = 0;    // max |E_e,discrete / E_e,closed − 1| at the reversals
  double identity_err = 0;  // discrete |W − (Σ τ_i²/2G_i + W_d)| / W at the end
  double rule4_err = 0;     // max over both models of the state change caused by a closed inner loop
  double strength_ratio = 0;  // Σ τ_y / τ_max
};

// Any path of reversal strains (in units of γ_r), T sampled every γ_r/100 where |γ| ≤ 20 γ_r.
template <int Cap>
IwanComparison compare_on_path(double G0, double tau_max, int M, double g1_over_gr, double gM_over_gr,
                               const std::vector<double>& targets_over_gr,
                               dem::contact::IwanScaling scaling = dem::contact::IwanScaling::none) {
  using namespace dem::contact;
  using D = IwanDiscreteT<Cap>;
  const auto pc = Hyperbola::make(G0, tau_max);
  const auto pd = D::Params::make(G0, tau_max, M, g1_over_gr, gM_over_gr, scaling);
  const double gr = pc.gamma_r;
  IwanComparison out;
  out.strength_ratio = pd.strength() / tau_max;
  IwanClosed::State sc;
  typename D::State sd;
  std::vector<double> targets;
  for (double t : targets_over_gr) targets.push_back(t * gr);
  const double dg = gr / 100.0;
  for (double to : targets) {
    const double from = sc.gamma;
    const long n = std::max<long>(1, std::lround(std::ceil(std::fabs(to - from) / dg - 1e-9)));
    for (long k = 1; k <= n; ++k) {
      const double g = k == n ? to : from + (to - from) * double(k) / double(n);
      sc = IwanClosed::advanced(pc, sc, {g - sc.gamma});
      sd = D::advanced(pd, sd, {g - sd.gamma});
      if (std::fabs(g) <= 20.0 * gr * (1 + 1e-12))
        out.max_T_err = std::max(out.max_T_err, std::fabs(sd.T - sc.T) / tau_max);
    }
    out.max_Wd_err = std::max(out.max_Wd_err, std::fabs(sd.Wd / sc.Wd - 1.0));
    out.max_Ee_err = std::max(out.max_Ee_err, std::fabs(sd.stored_energy_elements(pd) / sc.stored_energy() - 1.0));
  }
  out.identity_err = std::fabs(sd.W - (sd.stored_energy_elements(pd) + sd.Wd)) / sd.W;

  // Rule 4: 0 → 3γr → −1γr, then an inner loop −1 → +0.5 → −1 γr, then on to −3γr.
  auto go = [&](auto& model_state, const auto& params, auto model_tag, double to) {
    using Mdl = decltype(model_tag);
    const double from = model_state.gamma;
    const long n = 37;
    for (long k = 1; k <= n; ++k) {
      const double g = k == n ? to : from + (to - from) * double(k) / double(n);
      model_state = Mdl::advanced(params, model_state, {g - model_state.gamma});
    }
  };
  {
    IwanClosed::State a;
    go(a, pc, IwanClosed{}, 3 * gr);
    go(a, pc, IwanClosed{}, -1 * gr);
    IwanClosed::State b = a;
    go(b, pc, IwanClosed{}, 0.5 * gr);
    go(b, pc, IwanClosed{}, -1 * gr);
    go(a, pc, IwanClosed{}, -3 * gr);
    go(b, pc, IwanClosed{}, -3 * gr);
    out.rule4_err = std::max(out.rule4_err, std::fabs(a.T - b.T) / tau_max);
    out.rule4_err = std::max(out.rule4_err, std::fabs(a.stored_energy() - b.stored_energy()) / a.Wd);
  }
  {
    typename D::State a;
    go(a, pd, D{}, 3 * gr);
    go(a, pd, D{}, -1 * gr);
    typename D::State b = a;
    go(b, pd, D{}, 0.5 * gr);
    go(b, pd, D{}, -1 * gr);
    for (int i = 0; i < pd.M; ++i) out.rule4_err = std::max(out.rule4_err, std::fabs(a.tau[i] - b.tau[i]) / tau_max);
  }
  return out;
}

// The §1.2 reference history: ±0.3, ±0.5, ±1, ±2, ±5, ±10, ±20, ±50 γ_r.
template <int Cap>
IwanComparison compare_discrete_closed(double G0, double tau_max, int M, double g1_over_gr,
                                       double gM_over_gr,
                                       dem::contact::IwanScaling scaling = dem::contact::IwanScaling::none) {
  std::vector<double> t;
  for (double a : {0.3, 0.5, 1.0, 2.0, 5.0, 10.0, 20.0, 50.0}) {
    t.push_back(+a);
    t.push_back(-a);
  }
  return compare_on_path<Cap>(G0, tau_max, M, g1_over_gr, gM_over_gr, t, scaling);
}

}  // namespace ryudo::verification::element
