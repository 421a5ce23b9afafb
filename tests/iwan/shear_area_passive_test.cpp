// The incremental form of eq. (5) with the area factor S = F^n/σ_ini (contact_area = current) must not return more
// work than it took (docs/effective-stress.md §9.3). A contact whose normal force falls while its shear unloads is a
// spring whose stiffness S κG/d_c falls: keeping its force through the fall (F^s ← F^s + S ΔT alone) makes it push
// back harder than it was pushed. Over a closed cycle stretched at a high normal force and released at a low one, and
// over small sinusoidal cycles with the normal force varying at twice their frequency (what a disc rocking on its
// contacts does), the work done on the contact must be ≥ 0; each check fails on the rule without the area scaling.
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

Shear::Params params(const std::string& law, const std::string& area) {
  const std::map<std::string, double> v = {{"kn_N_per_m", 1e8}, {"friction_deg", 30}, {"G_Pa", 5e7},
                                           {"K_Pa", 1e8}, {"tau_max_Pa", 6e4}, {"sigma_ini_Pa", 1e5},
                                           {"alpha", 0.1}, {"beta", 0.5}, {"gamma_tv", 0.0}};
  const LawParams lp = make_law(law, v, {{"contact_area", area}, {"shear_update", "incremental"}});
  return std::get<IwanClosedLaw::Params>(lp).es;
}

// Work done on the contact [J/m] along a path of (Δγ, F^n) steps, d_c = 0.5 m (trapezoid in F^s).
struct Walk {
  Shear::State s;
  double work = 0, dc = 0.5, Fs = 0;
  void step(const Shear::Params& p, double dgamma, double Fn) {
    const double F1 = Shear::step_commit(p, s, {dgamma, Fn, dc});
    work += 0.5 * (Fs + F1) * dgamma * dc;
    Fs = F1;
  }
  void go(const Shear::Params& p, double dgamma, double Fn, int n) {
    for (int k = 0; k < n; ++k) step(p, dgamma, Fn);
  }
};

}  // namespace

TEST_CASE("shear area: a cycle stretched at a high normal force and released at a low one absorbs work", "[iwan][shear_area]") {
  const auto p = params("iwan_dry", "current");
  const double lo = 1e4, hi = 3e4, sigma = 1e5;
  Walk w{Shear::initial(p, hi, 0.0, sigma)};
  for (int cycle = 0; cycle < 5; ++cycle) {
    w.go(p, 1e-7, hi, 100);   // stretch at the high normal force (to γ = 1e-5, 0.008 γ_r: nearly elastic)
    w.go(p, 0.0, lo, 1);      // unload normally
    w.go(p, -1e-7, lo, 100);  // release at the low normal force
    w.go(p, 0.0, hi, 1);      // load normally
  }
  std::printf("stretched at %.3g N/m, released at %.3g N/m, 5 closed cycles: work done on the contact %.6g J/m "
              "(must be >= 0), F^s at the end %.6g N/m\n", hi, lo, w.work, w.Fs);
  CHECK(w.work >= 0.0);
}

TEST_CASE("shear area: small cycles with the normal force varying at twice their frequency absorb work at every phase",
          "[iwan][shear_area]") {
  for (const char* law : {"iwan_dry", "iwan_clay"}) {
    const auto p = params(law, "current");
    const double sigma = 1e5, Fn0 = 3e4, gamma_r = 6e4 / 5e7;
    double worst = 1e300, worst_phase = 0, masing = 0;
    for (double xa : {1e-3, 1e-2}) {  // amplitude / γ_r: Masing's loops dissipate ~x_a³, the area term ~x_a²
      for (int ip = 0; ip < 24; ++ip) {
        const double phase = 2.0 * M_PI * ip / 24.0, a = xa * gamma_r, eps = 0.2;
        Walk w{Shear::initial(p, Fn0, 0.0, sigma)};
        const int N = 2000;
        double g = 0, w_before = 0;
        for (int c = 0; c < 8; ++c) {
          w_before = w.work;
          for (int k = 1; k <= N; ++k) {
            const double t = c + static_cast<double>(k) / N;
            const double gn = a * std::sin(2.0 * M_PI * t);
            w.step(p, gn - g, Fn0 * (1.0 + eps * std::sin(4.0 * M_PI * t + phase)));
            g = gn;
          }
        }
        // the last cycle's work over the elastic energy at the amplitude, S κG a²/2 · d_c
        const double e = (w.work - w_before) / (0.5 * (Fn0 / sigma) * 5e7 * a * a * w.dc);
        if (e < worst) {
          worst = e;
          worst_phase = phase;
          masing = 4.0 * M_PI * contact::Hyperbola::masing_damping(xa);
        }
      }
    }
    std::printf("%s: normal force ±20 %% at twice the shear frequency, 24 phases, x_a 1e-3 and 1e-2: least work per cycle "
                "%.4g of the elastic energy (phase %.2f rad; Masing's loops alone %.4g); must be >= 0\n",
                law, worst, worst_phase, masing);
    CHECK(worst >= 0.0);
  }
}
