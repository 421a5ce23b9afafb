// shear_update = "potential" (docs/effective-stress.md §10.15): F^s = S r T is a function of the contact's state, the
// shear cap is slip outside the Iwan, and the normal force takes ∂Ψ/∂δ_n of the tangential energy Ψ = S r d_c E (E the
// Iwan's W − W_d from its seat, S = F^n/σ_ini with F^n = k_n δ_n). Then a closed path of (δ_n, u_t) that returns the
// Iwan to its state does no work but the sliders' (Masing's), and the force cannot drift. Driven through
// IwanClosedLaw::eval (normal n = (1, 0), tangent t = (0, 1), d_c fixed), so the normal term's wiring is checked too.
// Each check fails with the incremental √(S/S_prev) rule (the orbits of shear_area_drift_test return work and drift
// its force) or with the total form without the normal term (it returns work over closed cycles, §9 item 1).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <variant>

#include "dem/laws.hpp"

using namespace ryudo;
using namespace ryudo::dem;
using Law = IwanClosedLaw;
using Shear = Law::Shear;

namespace {

// No1_embankment's contacts of cases/yodogawa_damaged/ground.toml (κ 2.2, tan φ_max 0.526), as shear_area_drift_test.
constexpr double kG = 39.06e6, kKappa = 2.2, kSigma = 55.8e3, kTanPhi = 0.5263799205016576, kDc = 0.6, kKn = 394e6;

Law::Params params(const std::string& law, const std::string& update) {
  std::map<std::string, double> v = {{"kn_N_per_m", kKn},        {"friction_deg", 30},   {"G_Pa", kG},
                                     {"K_Pa", 377.58e6},         {"tau_max_Pa", 39.1e3}, {"sigma_ini_Pa", kSigma},
                                     {"tan_phi_max", kTanPhi},   {"contact_G_factor", kKappa}};
  if (law == "iwan_sand") {
    v["alpha"] = 0.25;
    v["beta"] = 0.6;
  }
  return std::get<Law::Params>(make_law(law, v, {{"contact_area", "current"}, {"shear_update", update}}));
}

// One contact driven along (δ_n, u_t); work done on it by the discs, ∫ F^n dδ_n + ∫ F^s du_t (trapezoid), and the
// sliders' work Σ S d_c ΔW_d (of the Iwan: the pore law's own dW_d is cut by γ_tv) and the shear cap's slip work
// Σ F^s (Δu_t − d_c Δγ_Iwan) (the part of a step's Δu_t the Iwan does not take).
struct Contact {
  const Law::Params& P;
  Law::Coef c;
  Law::State s;
  double delta = 0, u = 0, fn = 0, fs = 0, work = 0, slider = 0, cap_slip = 0;
  Contact(const Law::Params& p, double delta0, double Fs0) : P(p), c(Law::coef(p, 1.0)), delta(delta0) {
    c.shaking = 1;
    s.mode = 1;
    s.es = Shear::initial(P.es, kKn * delta0, Fs0, kSigma);
    eval(0.0, 0.0);  // the seat (F^s_0 with this step's S) and the first forces
  }
  void eval(double ddelta, double du) {
    const double dt = 1e-4;
    const double Wd0 = s.es.iwan.Wd, g0 = s.es.iwan.gamma;
    double f, ftx, fty;
    Law::eval(P, c, s, true, 1.0, 0.0, delta + ddelta, 0.0, du / dt, dt, kDc, f, ftx, fty);
    const double F = -fty;  // the force on disc i is −F^s t
    work += 0.5 * (fn + f) * ddelta + 0.5 * (fs + F) * du;
    slider += s.es.pore.S * kDc * (s.es.iwan.Wd - Wd0);  // S of the step (potential: k_n δ/σ_ini)
    cap_slip += F * (du - kDc * (s.es.iwan.gamma - g0));
    delta += ddelta;
    u += du;
    fn = f;
    fs = F;
  }
  void go_to(double delta1, double u1) { eval(delta1 - delta, u1 - u); }
  double elastic_fn() const { return kKn * delta; }
  // Ψ = S r d_c E, the tangential energy the potential form stores (J/m)
  double psi() const {
    const double r = 1.0 - s.es.pore.u / kSigma;
    return kKn * delta / kSigma * r * kDc * (s.es.iwan.W - s.es.iwan.Wd);
  }
};

}  // namespace

TEST_CASE("potential and slip_area forms: orbits in quadrature under a static shear do no work but Masing's and do not "
          "drift",
          "[iwan][shear_area]") {
  for (const char* form : {"potential", "slip_area"}) {
  const auto P = params("iwan_dry", form);
  const double Fn0 = 5000, eps = 0.04, phase = 1.5 * M_PI;
  for (double pre : {0.5, 0.95}) {
    for (double a : {1e-7, 1e-6}) {
      Contact k(P, Fn0 / kKn, 0.0);
      // load monotonically to `pre` of the shear cap at F^n = Fn0
      for (int q = 0; q < 1000000 && k.fs < pre * Fn0 * kTanPhi; ++q) k.go_to(k.delta, k.u + 1e-7 * kDc);
      REQUIRE(k.fs >= pre * Fn0 * kTanPhi);
      const double u0 = k.u;
      const int N = 400, C = 60;
      double F_start = 0, work0 = 0, slider0 = 0, fn_start = 0;
      for (int cyc = 0; cyc < C; ++cyc) {
        if (cyc == 10) {
          F_start = k.fs;
          fn_start = k.fn;
          work0 = k.work;
          slider0 = k.slider;
        }
        for (int q = 1; q <= N; ++q) {
          const double t = cyc + static_cast<double>(q) / N;
          k.go_to(Fn0 * (1.0 + eps * std::sin(2.0 * M_PI * t + phase)) / kKn, u0 + a * kDc * std::sin(2.0 * M_PI * t));
        }
      }
      const double work = k.work - work0, slider = k.slider - slider0;
      const double scale = k.fs * k.fs / (2.0 * kKappa * kG / kDc * Fn0 / kSigma);  // the spring's stored energy, J/m
      std::printf("%s, static shear %.2f of the cap, orbit amplitude %.0e (F^n ±4 %% in quadrature), 50 orbits: work "
                  "on the contact %+.4e J/m, sliders %+.4e J/m (stored energy %.4g J/m); F^s %.6f -> %.6f N/m, F^n %.6f -> "
                  "%.6f N/m (normal term %.4g N/m)\n",
                  form, pre, a, work, slider, scale, F_start, k.fs, fn_start, k.fn, k.fn - k.elastic_fn());
      // no drift: the force is a function of the state, and the Masing loop closes every cycle
      CHECK(std::fabs(k.fs - F_start) <= 1e-9 * std::fabs(F_start));
      CHECK(std::fabs(k.fn - fn_start) <= 1e-9 * fn_start);
      // no work but the sliders': the √ rule returns ~1e-6 of the stored energy a cycle here (shear_area_drift_test)
      CHECK(work >= 0.0);
      CHECK(std::fabs(work - slider) <= 1e-3 * slider + 1e-12 * scale);
    }
  }
  }
}

TEST_CASE("potential form: at a constant normal force it is the total form (Masing's loops unchanged)", "[iwan][shear_area]") {
  for (const char* law : {"iwan_dry", "iwan_sand"}) {
    const auto Pp = params(law, "potential"), Pt = params(law, "total"), Pi = params(law, "incremental");
    const auto Ps = params(law, "slip_area");
    const double Fn = 5000, delta = Fn / kKn;
    Contact kp(Pp, delta, 0.0), kt(Pt, delta, 0.0), ki(Pi, delta, 0.0), ks(Ps, delta, 0.0);
    double dmax_s = 0;
    const double gr = 39.1e3 / (kKappa * kG);
    double dmax_t = 0, dmax_i = 0, Fmax = 0, fn_max = 0;
    // Masing loops of growing amplitude up to 0.5 γ_r (below the cap: S τ at 0.5 γ_r is 1/3 τ_max < tan φ_max σ)
    for (int cyc = 0; cyc < 6; ++cyc) {
      const double amp = gr * 0.5 * (cyc + 1) / 6.0;
      for (int q = 1; q <= 800; ++q) {
        const double u = amp * kDc * std::sin(2.0 * M_PI * q / 800.0);
        kp.go_to(delta, u);
        kt.go_to(delta, u);
        ki.go_to(delta, u);
        ks.go_to(delta, u);
        dmax_s = std::max(dmax_s, std::fabs(ks.fs - kt.fs));
        dmax_t = std::max(dmax_t, std::fabs(kp.fs - kt.fs));
        dmax_i = std::max(dmax_i, std::fabs(kp.fs - ki.fs));
        Fmax = std::max(Fmax, std::fabs(kp.fs));
        fn_max = std::max(fn_max, kp.fn - kp.elastic_fn());
      }
    }
    std::printf("%s, F^n constant, Masing loops to 0.5 γ_r: |F^s slip_area − total| max %.3g N/m; potential − total %.3g N/m, − "
                "incremental %.3g N/m "
                "(|F^s| max %.4g N/m; normal term up to %.4g N/m; u/σ_ini %.3g)\n",
                law, dmax_s, dmax_t, dmax_i, Fmax, fn_max, kp.s.es.pore.u / kSigma);
    CHECK(dmax_t == 0.0);
    CHECK(dmax_s == 0.0);
    CHECK(dmax_i <= 1e-12 * Fmax);
    CHECK(fn_max > 0.0);  // the normal term acts (the loops store energy): a potential, not a rename of `total`
  }
}

TEST_CASE("potential form: closed normal–shear cycles absorb work, at the cap too; the stiffness is symmetric",
          "[iwan][shear_area]") {
  const double lo = 1e4, hi = 3e4;
  // §9 item 1's cycle (stretched at a low normal force, released at a high one) and its opposite (§9.3), near elastic
  // and through the shear cap (the cap binds at tan φ_max F^n: there the excess is slip outside the Iwan)
  for (double du : {1e-8 * kDc, 2e-6 * kDc}) {
    for (int order = 0; order < 2; ++order) {
      double w[3];
      for (int f = 0; f < 3; ++f) {
        const auto P = params("iwan_dry", f == 0 ? "potential" : f == 1 ? "total" : "slip_area");
        const double a = order == 0 ? lo : hi, b = order == 0 ? hi : lo;
        Contact k(P, a / kKn, 0.0);
        const double psi0 = k.psi();
        for (int cyc = 0; cyc < 5; ++cyc) {
          for (int q = 0; q < 1000; ++q) k.go_to(a / kKn, k.u + du);
          k.go_to(b / kKn, k.u);
          for (int q = 0; q < 1000; ++q) k.go_to(b / kKn, k.u - du);
          k.go_to(a / kKn, k.u);
        }
        w[f] = k.work;
        if (f == 2) {  // slip_area: work = ΔΨ_v + the cap's slip + the rest (sliders + the area's falls − its rises, ≥ 0)
          const double psi_v = k.s.es.pore.S * kDc * Shear::virgin_energy(P.es, k.s.es.iwan, k.s.es.pore.gamma_ref);
          const double rest = k.work - psi_v - k.cap_slip;
          std::printf("  slip_area on the same cycles: work %+.5g J/m, cap slip %+.5g, stored S d_c E_v %+.5g, the rest "
                      "(sliders %+.5g, the area's falls less its rises) %+.5g J/m\n",
                      k.work, k.cap_slip, psi_v, k.slider, rest);
          CHECK(k.work >= 0.0);
          CHECK(rest >= 0.0);
        }
        if (f == 0)
          std::printf("potential, stretched at %.0f N/m and released at %.0f N/m, 5 cycles of %g m: work on the contact %+.5g "
                      "J/m, sliders %+.5g J/m, the cap's slip %+.5g J/m, stored Ψ %+.5g J/m, F^s at the end %.5g N/m (cap "
                      "%.5g)\n",
                      a, b, 1000 * du, k.work, k.slider, k.cap_slip, k.psi() - psi0, k.fs, b * kTanPhi);
        // the balance closes: work = ΔΨ + sliders + the cap's slip, each dissipation ≥ 0
        if (f == 0) CHECK(k.cap_slip >= -1e-12);
        if (f == 0) CHECK(std::fabs(k.work - (k.psi() - psi0) - k.slider - k.cap_slip) <= 1e-3 * (k.slider + k.cap_slip) + 1e-12);
      }
      std::printf("  the total form (no normal term) on the same cycles: %+.5g J/m\n", w[1]);
      // the negative control: on §9 item 1's near-elastic cycle the total form returns work (measured −4.4e-3 J/m), so
      // this cycle tells a form that pumps from one that does not
      if (order == 0 && du < 1e-7 * kDc) CHECK(w[1] < 0.0);
    }
  }
  // Maxwell's symmetry of the elastic stiffness: ∂F^n/∂u_t = ∂F^s/∂δ_n = r k_n T/σ_ini, checked by differences on an
  // unloading step (on the loading branch the sliders take dW_d at first order: there ∂F^n/∂u_t < r k_n T/σ_ini)
  const auto P = params("iwan_dry", "potential");
  Contact k(P, 1e4 / kKn, 0.0);
  for (int q = 0; q < 300; ++q) k.go_to(k.delta, k.u + 1e-7 * kDc);
  Contact kd = k, ku = k;
  const double h = 1e-10;
  kd.go_to(k.delta + h, k.u);
  ku.go_to(k.delta, k.u - h);
  const double dFs_dd = (kd.fs - k.fs) / h, dFn_du = (ku.fn - k.fn) / -h;
  const double T = k.s.es.iwan.T;
  std::printf("stiffness: dF^s/dδ_n %.6g, dF^n/du_t %.6g, k_n T/σ_ini %.6g (N/m per m)\n", dFs_dd, dFn_du, kKn * T / kSigma);
  CHECK(std::fabs(dFs_dd - kKn * T / kSigma) <= 1e-4 * std::fabs(kKn * T / kSigma));
  CHECK(std::fabs(dFn_du - dFs_dd) <= 1e-3 * std::fabs(dFs_dd));
}
