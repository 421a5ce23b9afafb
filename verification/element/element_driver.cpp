#include "verification/element/element_driver.hpp"

#include <cmath>

namespace ryudo::verification::element {

using namespace ryudo::dem::contact;

PoreParams pore_params(const Material& m, const Options& o) {
  PoreParams p;
  p.law = PoreLaw::sand;
  p.sigma_ini = m.sigma_ini;
  p.G0 = m.G0;
  p.K = m.K;
  p.K_pp = m.K_pp;
  p.alpha = m.alpha;
  p.beta = m.beta;
  p.mv_choice = o.mv;
  p.energy = o.energy;
  p.negative_u = o.negative_u;
  p.gamma_tv = o.gamma_tv;
  p.shear_cap = false;  // one contact at constant F^n: r·T is the specimen stress
  return PoreParams::make(p, m.tau_max);
}

namespace {

template <class Iwan>
typename Iwan::Params iwan_params(const Material& m, const Options& o);
template <>
IwanClosed::Params iwan_params<IwanClosed>(const Material& m, const Options&) {
  return Hyperbola::make(m.G0, m.tau_max);
}
template <>
IwanDiscrete::Params iwan_params<IwanDiscrete>(const Material& m, const Options& o) {
  return IwanDiscrete::Params::make(m.G0, m.tau_max, o.elements);
}

template <class Iwan>
struct Contact {
  using Law = EffectiveStressShear<Iwan>;
  typename Law::Params P;
  typename Law::State S;
  double Fb0, sigma;

  Contact(const Material& m, const Options& o) {
    P.iwan = iwan_params<Iwan>(m, o);
    P.pore = pore_params(m, o);
    sigma = m.sigma_ini;
    Fb0 = m.sigma_ini * 1.0;  // A_c = 1 m
    S = Law::initial(P, Fb0, 0.0, sigma, InitialShear::virgin);
  }
  typename Law::Result trial(double dgamma) const { return Law::step(P, S, {dgamma, Fb0, 1.0}, 0.0); }

  Sample sample(const typename Law::State& s, long step, int h) const {
    Sample x{};
    x.step = step;
    x.half_cycle = h;
    x.gamma = s.iwan.gamma;
    x.T = s.iwan.T;
    x.ru = s.pore.u / sigma;
    x.rT = (1.0 - x.ru) * x.T;
    x.W = s.pore.W;
    x.Wd = s.pore.Wd;
    x.Ee = s.pore.W - s.pore.Wd;
    x.eps_n = std::sqrt(2.0 * P.pore.mv * P.pore.alpha * std::max(x.Wd, 0.0));
    x.eps_p = -P.pore.beta * x.Ee / sigma;
    x.u_raw = P.pore.K_pp * (x.eps_n + x.eps_p);
    return x;
  }
};

template <class Iwan>
StressResult stress_controlled(const Material& m, const Options& o, double csr) {
  Contact<Iwan> c(m, o);
  StressResult res;
  const double gr = m.tau_max / m.G0;
  const double dg = gr / o.steps_per_gamma_r;
  const double tau_d = csr * m.sigma_ini;
  int d = +1, h = 0;
  double gamma_last_rev = 0.0;
  long step = 0;
  if (o.record_history) res.history.push_back(c.sample(c.S, 0, 0));
  while (step < o.max_steps && h < o.max_half_cycles) {
    ++step;
    auto R = c.trial(d * dg);
    // Check 1: liquefaction in the trial state.
    if (R.u / c.sigma >= o.ru_liquefied) {
      Contact<Iwan>::Law::commit(c.S, R.trial);
      res.liquefied = true;
      res.criterion = "ru";
      res.N_L = 0.5 * (h + 1);
      if (o.record_history) res.history.push_back(c.sample(c.S, step, h));
      break;
    }
    // Check 2: reversal where d·r·T reaches τ_d.
    if (d * R.r * R.T >= tau_d) {
      if (o.reversal == Reversal::exact) {
        double lo = 0.0, hi = 1.0;
        for (int i = 0; i < 50; ++i) {
          const double mid = 0.5 * (lo + hi);
          const auto Rm = c.trial(mid * d * dg);
          if (d * Rm.r * Rm.T >= tau_d)
            hi = mid;
          else
            lo = mid;
        }
        R = c.trial(hi * d * dg);
      }
      Contact<Iwan>::Law::commit(c.S, R.trial);
      ++h;
      const Sample x = c.sample(c.S, step, h);
      res.reversals.push_back(x);
      if (o.record_history) res.history.push_back(x);
      if (h % 2 == 0) res.ru_end_of_cycle.push_back(x.ru);
      const double da = std::fabs(x.gamma - gamma_last_rev);
      gamma_last_rev = x.gamma;
      res.max_double_amplitude = std::max(res.max_double_amplitude, da);
      if (o.da_criterion && da >= o.da_limit) {
        res.liquefied = true;
        res.criterion = "double_amplitude";
        res.N_L = 0.5 * h;
        break;
      }
      d = -d;
      continue;
    }
    Contact<Iwan>::Law::commit(c.S, R.trial);
    if (o.record_history) res.history.push_back(c.sample(c.S, step, h));
  }
  res.half_cycles = h;
  res.steps = step;
  res.drops = c.S.iwan.drops;
  return res;
}

template <class Iwan>
StrainResult strain_path(const Material& m, const Options& o, const std::vector<double>& targets,
                         double dgamma) {
  Contact<Iwan> c(m, o);
  StrainResult res;
  long step = 0;
  int leg = 0;
  res.samples.push_back(c.sample(c.S, 0, 0));
  for (double target : targets) {
    const double start = c.S.iwan.gamma, span = target - start;
    const long n = std::max<long>(1, static_cast<long>(std::ceil(std::fabs(span) / dgamma - 1e-9)));
    for (long k = 1; k <= n; ++k) {
      const double g = k == n ? target : start + span * static_cast<double>(k) / static_cast<double>(n);
      const auto R = c.trial(g - c.S.iwan.gamma);
      Contact<Iwan>::Law::commit(c.S, R.trial);
      res.samples.push_back(c.sample(c.S, ++step, leg));
    }
    ++leg;
    res.ends.push_back(c.sample(c.S, step, leg));
  }
  res.drops = c.S.iwan.drops;
  return res;
}

}  // namespace

StressResult run_stress_controlled(const Material& m, const Options& o, double csr) {
  return o.iwan == IwanKind::closed ? stress_controlled<IwanClosed>(m, o, csr)
                                    : stress_controlled<IwanDiscrete>(m, o, csr);
}

StrainResult run_strain_path(const Material& m, const Options& o, const std::vector<double>& targets,
                             double dgamma) {
  return o.iwan == IwanKind::closed ? strain_path<IwanClosed>(m, o, targets, dgamma)
                                    : strain_path<IwanDiscrete>(m, o, targets, dgamma);
}

}  // namespace ryudo::verification::element
