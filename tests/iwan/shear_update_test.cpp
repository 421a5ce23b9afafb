// shear_update = total | incremental (docs/effective-stress.md §9): the two forms of eq. (5) agree
// while the area S is constant and no limit binds; with S following the normal force
// (contact_area = current) the total form returns more work than it took over a closed
// normal-shear cycle (a contact stretched at a low normal force and released at a high one), the
// incremental form does not.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <variant>

#include "dem/laws.hpp"

using namespace ryudo;
using namespace ryudo::dem;
using Shear = contact::SandClosed;

namespace {

Shear::Params params(const std::string& law, const std::string& area, const std::string& update) {
  const std::map<std::string, double> v = {{"kn_N_per_m", 1e8}, {"friction_deg", 30}, {"G_Pa", 5e7},
                                           {"K_Pa", 1e8}, {"tau_max_Pa", 6e4}, {"sigma_ini_Pa", 1e5},
                                           {"alpha", 0.1}, {"beta", 0.5}, {"gamma_tv", 0.0}};
  const LawParams lp = make_law(law, v, {{"contact_area", area}, {"shear_update", update}});
  return std::get<IwanClosedLaw::Params>(lp).es;
}

// Work done on the contact [J/m] along a path of (Δγ, F^n) steps, d_c = 0.5 m.
struct Walk {
  Shear::State s;
  double work = 0, dc = 0.5, Fs = 0;
  void go(const Shear::Params& p, double dgamma, double Fn, int n) {
    for (int k = 0; k < n; ++k) {
      const auto r = Shear::step(p, s, {dgamma, Fn, dc});
      work += 0.5 * (Fs + r.Fs) * dgamma * dc;  // trapezoid
      Fs = r.Fs;
      Shear::commit(s, r.trial);
    }
  }
};

}  // namespace

TEST_CASE("shear_update: incremental equals total while S is constant and no limit binds", "[iwan][shear_update]") {
  const auto pt = params("iwan_sand", "initial", "total");
  const auto pi = params("iwan_sand", "initial", "incremental");
  const double Fb0 = 3e4;
  Walk a{Shear::initial(pt, Fb0, 2e3, 1e5)}, b{Shear::initial(pi, Fb0, 2e3, 1e5)};
  a.Fs = b.Fs = 2e3;
  double worst = 0;
  for (int cycle = 0; cycle < 20; ++cycle)
    for (int dir : {1, -1, -1, 1}) {
      a.go(pt, dir * 2e-5, Fb0, 50);
      b.go(pi, dir * 2e-5, Fb0, 50);
      worst = std::max(worst, std::fabs(a.Fs - b.Fs) / std::max(1.0, std::fabs(a.Fs)));
    }
  std::printf("total vs incremental, constant S, 20 cycles of +-1e-3, u/sigma_ini %.4f: largest relative force difference %.3g "
              "(tolerance 1e-9)\n", a.s.pore.ratio(), worst);
  CHECK(a.s.pore.ratio() > 0.05);  // the pore pressure did change r along the way
  CHECK(a.s.pore.ratio() == b.s.pore.ratio());
  CHECK(worst < 1e-9);
}

TEST_CASE("shear_update: over a closed normal-shear cycle the total form with S = F^n/sigma_ini returns energy, the incremental form does not",
          "[iwan][shear_update]") {
  for (const char* update : {"total", "incremental"}) {
    const auto p = params("iwan_dry", "current", update);
    const double lo = 1e4, hi = 3e4;
    Walk w{Shear::initial(p, lo, 0.0, 1e5)};
    for (int cycle = 0; cycle < 5; ++cycle) {
      w.go(p, 1e-5, lo, 100);   // stretch at the low normal force
      w.go(p, 0.0, hi, 1);      // load normally
      w.go(p, -1e-5, hi, 100);  // release at the high normal force
      w.go(p, 0.0, lo, 1);      // unload normally
    }
    std::printf("shear_update = %s: work done on the contact over 5 closed cycles %.6g J/m (< 0: the contact returned more)\n",
                update, w.work);
    if (std::string(update) == "total")
      CHECK(w.work < 0.0);
    else
      CHECK(w.work >= 0.0);
  }
}

// The sequence that let the incremental form push a slip (docs/effective-stress.md §9.1–9.2): a
// contact loaded at a low normal force, reversed at a high one (F^s = S_lo ΔT_1 − S_hi ΔT_2 < 0 at
// T ≈ 0), the normal force dropped again, then sheared forward until T saturates. Without the band
// F^s stays negative while the contact slides forward (its force drives the slip); with it F^s has
// T's sign and equals S r T once T saturates.
TEST_CASE("shear_update: a sliding contact's force opposes its slip after the area changed between loading and reversal",
          "[iwan][shear_update]") {
  const auto p = params("iwan_dry", "current", "incremental");
  const double lo = 1e4, hi = 4e4, sigma = 1e5, tau_max = 6e4;
  Walk w{Shear::initial(p, lo, 0.0, sigma)};
  w.go(p, 2e-5, lo, 100);  // forward at F^n = lo: T well up the backbone
  const double T1 = w.s.iwan.T;
  int n_back = 0;
  while (w.s.iwan.T > 0.0 && n_back < 100000) {  // back at F^n = hi until T crosses zero
    w.go(p, -2e-6, hi, 1);
    ++n_back;
  }
  const double Fs_back = w.Fs, T_back = w.s.iwan.T;
  w.go(p, 0.0, lo, 1);
  w.go(p, 2e-5, lo, 10000);  // forward at lo far beyond the reference strain: T saturates
  const double T = w.s.iwan.T, S = lo / sigma;
  std::printf("loaded to T = %.4g Pa at F^n = %.3g, reversed at %.3g until T = %.3g Pa (F^s = %.4g N/m), forward again at %.3g: "
              "T/tau_max = %.5f, F^s = %.5g N/m, S T = %.5g N/m (F^s must have T's sign and lie within S (tau_max - |T|) of S T)\n",
              T1, lo, hi, T_back, Fs_back, lo, T / tau_max, w.Fs, S * T);
  CHECK(T1 > 0.5 * tau_max);
  CHECK(Fs_back < 0.0);  // the high-area reversal did overshoot
  CHECK(T > 0.98 * tau_max);
  CHECK(w.Fs > 0.0);
  CHECK(std::fabs(w.Fs - S * T) <= S * (tau_max - std::fabs(T)) * (1 + 1e-12) + 1e-9);
}
