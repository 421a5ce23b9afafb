// The area scaling of the incremental eq. (5), F^s ← F^s √(S/S_prev) + S r ΔT (docs/effective-stress.md §9.3), keeps
// the stored energy F²/(2 k S) of the contact's spring through a change of S. It is not path-independent: a contact
// carrying a static shear whose shear and normal motions run in quadrature (an orbit in (γ, F^n), what a disc rocking
// on its contacts does) drifts its force each cycle, and the work it returns to the discs is the stored energy that
// drift takes away — no more (§10.2.2: on a section under gravity the drift is a creep, and gravity's work then feeds
// the oscillation). This test checks that bookkeeping: over 50 orbits the work done on the contact equals minus the
// change of its stored energy to 1 %, at two static shears and two amplitudes. The total form (F^s = S r T) fails it:
// its force returns to the same value every cycle, so its stored energy does not change, and yet the same orbits
// return work (it creates energy, §9 item 1).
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

// No1_embankment's contacts of cases/yodogawa_damaged/ground.toml (κ 2.2, tan φ_max 0.526), iwan_dry.
constexpr double kG = 39.06e6, kKappa = 2.2, kSigma = 55.8e3, kTanPhi = 0.5263799205016576, kDc = 0.6;

Shear::Params params(const std::string& update) {
  const std::map<std::string, double> v = {{"kn_N_per_m", 394e6}, {"friction_deg", 30},      {"G_Pa", kG},
                                           {"K_Pa", 377.58e6},    {"tau_max_Pa", 39.1e3},    {"sigma_ini_Pa", kSigma},
                                           {"tan_phi_max", kTanPhi}, {"contact_G_factor", kKappa}};
  const LawParams lp = make_law("iwan_dry", v, {{"contact_area", "current"}, {"shear_update", update}});
  return std::get<IwanClosedLaw::Params>(lp).es;
}

struct Orbit {
  double work = 0, dE = 0, F_start = 0, F_end = 0;
};

// Load monotonically to `pre` of the shear cap at F^n = Fn0, then 60 orbits γ = a sin 2πt, F^n = Fn0 (1 + ε sin(2πt +
// 3π/2)); work and stored energy over the last 50 (the elastic stiffness per S on a reversal is κG/d_c).
Orbit orbit(const Shear::Params& p, double pre, double a) {
  const double Fn0 = 5000, eps = 0.04, phase = 1.5 * M_PI, k = kKappa * kG / kDc;
  Shear::State s = Shear::initial(p, Fn0, 0.0, kSigma);
  double Fs = 0;
  for (int q = 0; q < 1000000 && Fs < pre * Fn0 * kTanPhi; ++q) Fs = Shear::step_commit(p, s, {1e-7, Fn0, kDc});
  REQUIRE(Fs >= pre * Fn0 * kTanPhi);  // the orbits start from the preload they are meant to
  const int N = 400, C = 60;
  double gp = 0, work = 0;
  Orbit o;
  for (int c = 0; c < C; ++c) {
    if (c == 10) {
      o.F_start = Fs;
      work = 0;
    }
    for (int q = 1; q <= N; ++q) {
      const double t = c + static_cast<double>(q) / N;
      const double g = a * std::sin(2.0 * M_PI * t), Fn = Fn0 * (1.0 + eps * std::sin(2.0 * M_PI * t + phase));
      const double F1 = Shear::step_commit(p, s, {g - gp, Fn, kDc});
      work += 0.5 * (Fs + F1) * (g - gp) * kDc;
      Fs = F1;
      gp = g;
    }
  }
  const double S = Fn0 * (1.0 + eps * std::sin(phase)) / kSigma;  // the same at the start and the end of a cycle
  o.work = work;
  o.F_end = Fs;
  o.dE = (Fs * Fs - o.F_start * o.F_start) / (2.0 * k * S);
  return o;
}

}  // namespace

TEST_CASE("shear area: under a static shear, orbits in quadrature return only the stored energy the force drifts away",
          "[iwan][shear_area]") {
  const auto p = params("incremental");
  for (double pre : {0.5, 0.95}) {
    for (double a : {1e-7, 1e-6}) {
      const Orbit o = orbit(p, pre, a);
      std::printf("static shear %.2f of the cap, orbit amplitude %.0e (F^n ±4 %% in quadrature), 50 orbits: work done on the "
                  "contact %+.5e J/m, change of its stored energy %+.5e J/m; F^s %.4f -> %.4f N/m (%+.4e a cycle)\n",
                  pre, a, o.work, o.dE, o.F_start, o.F_end, (o.F_end - o.F_start) / 50.0);
      CHECK(o.work < 0.0);  // the orbit runs the way that returns work, so the next check is not met by a zero
      CHECK(std::fabs(o.work - o.dE) <= 1e-2 * std::fabs(o.work));
    }
  }
}
