// The pore-pressure laws and the composed effective-stress shear law (dem/contact/pore.hpp).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dem/contact/pore.hpp"

using namespace ryudo::dem::contact;

namespace {
constexpr double G0 = 73.6e6, TMAX = 59.0e3, SIG = 98.0e3, K = 98.133e6;

PoreParams sand(PoreLaw law = PoreLaw::sand) {
  PoreParams p;
  p.law = law;
  p.sigma_ini = SIG;
  p.G0 = G0;
  p.K = K;
  p.alpha = 0.14;
  p.beta = 1.02;
  return PoreParams::make(p, TMAX);
}
SandClosed::Params law_params(PoreParams pp) { return {Hyperbola::make(G0, TMAX), pp}; }
}  // namespace

TEST_CASE("PEC and m_v of theory.md §2.1 [UT]", "[pore]") {
  const auto p = sand();
  CHECK(p.mv * 1e3 == Approx(5.0951173e-6).epsilon(1e-7));  // kPa⁻¹
  CHECK(p.pec() / 1e3 == Approx(0.6990525).epsilon(1e-6));
  CHECK(p.pec() / p.sigma_ini == Approx(0.007133189).epsilon(1e-6));
  PoreParams q = sand();
  q.sigma_ini = 98.1e3;
  CHECK(PoreParams::make(q, TMAX).pec() / 1e3 == Approx(0.7004798).epsilon(1e-6));
  PoreParams b = sand();
  b.mv_choice = MvChoice::bulk;
  CHECK(PoreParams::make(b, TMAX).mv == Approx(1.0 / K).epsilon(1e-15));
  PoreParams bad = sand();
  bad.sigma_ini = 0;
  CHECK_THROWS_AS(PoreParams::make(bad, TMAX), ryudo::InputError);
  bad = sand();
  bad.alpha = -1;
  CHECK_THROWS_AS(PoreParams::make(bad, TMAX), ryudo::InputError);
}

TEST_CASE("sand: F^s = A_c r T and u from eq. (8); clay: S T; dry: A_c T", "[pore]") {
  const double Fb0 = 2.0 * SIG;  // A_c = 2 m
  for (PoreLaw law : {PoreLaw::sand, PoreLaw::clay, PoreLaw::dry}) {
    auto P = law_params(sand(law));
    auto S = SandClosed::initial(P, Fb0, 0.0, SIG, InitialShear::virgin);
    CHECK(S.pore.area() == Approx(2.0));
    const double gr = TMAX / G0;
    for (int k = 0; k < 200; ++k) {  // cycles at ±2 γ_r
      const double target = (k / 40) % 2 ? -2 * gr : 2 * gr;
      const double dg = (target - S.iwan.gamma) / (40 - k % 40);
      auto R = SandClosed::step(P, S, {dg, Fb0, 0.6}, 1e-4);
      SandClosed::commit(S, R.trial);
      if (law == PoreLaw::sand) {
        const double Ee = S.pore.W - S.pore.Wd;
        const double u = std::clamp(K * (std::sqrt(2 * P.pore.mv * 0.14 * S.pore.Wd) - 1.02 * Ee / SIG), 0.0, SIG);
        REQUIRE(R.u == Approx(u).margin(1e-9));
        REQUIRE(R.Fs == Approx(2.0 * (1 - u / SIG) * R.T).margin(1e-9));
      } else {
        REQUIRE(R.u == 0.0);
        REQUIRE(R.Fs == Approx(2.0 * R.T).margin(1e-9));
      }
      REQUIRE(R.dWd_J_per_m == Approx(2.0 * 0.6 * R.dWd).margin(1e-15));
    }
    if (law == PoreLaw::sand) CHECK(S.pore.u > 0.0);
  }
  // The paper's S = 1 m for clay.
  PoreParams c = sand(PoreLaw::clay);
  c.clay_area = ClayArea::paper;
  auto P = law_params(PoreParams::make(c, TMAX));
  auto S = SandClosed::initial(P, Fb0, 0.0, SIG, InitialShear::virgin);
  auto R = SandClosed::step(P, S, {1e-4, Fb0, 0.6});
  CHECK(R.Fs == Approx(1.0 * R.T));
}

TEST_CASE("shear cap |F^s| ≤ F^n tan φ_max with the total normal force", "[pore]") {
  // the cap matters with the paper's frozen area and total eq. (5) (with contact_area = current,
  // S r τ_max = r F^n tan φ already)
  PoreParams pc = sand();
  pc.contact_area = ContactArea::initial;
  pc.shear_update = ShearUpdate::total;
  auto P = law_params(PoreParams::make(pc, TMAX));
  const double Fb0 = SIG;
  auto S = SandClosed::initial(P, Fb0, 0.0, SIG, InitialShear::virgin);
  const double gr = TMAX / G0;
  auto R = SandClosed::step(P, S, {3 * gr, 0.1 * Fb0, 0.6});  // nearly open contact
  CHECK(R.capped);
  CHECK(std::fabs(R.Fs) == Approx(0.1 * Fb0 * TMAX / SIG));
  R = SandClosed::step(P, S, {3 * gr, -1.0, 0.6});  // open: no shear
  CHECK(R.Fs == 0.0);
  PoreParams nc = pc;
  nc.shear_cap = false;
  auto Pn = law_params(PoreParams::make(nc, TMAX));
  R = SandClosed::step(Pn, S, {3 * gr, 0.1 * Fb0, 0.6});
  CHECK_FALSE(R.capped);
  CHECK(R.Fs == Approx(R.r * R.T));
}

TEST_CASE("u clamps: [0, σ_ini] by default, [−σ_ini, (1−r_min)σ_ini] with options", "[pore]") {
  PoreParams p = sand();
  PoreState s;
  s.sigma_ini = SIG;
  s.Fb0 = SIG;
  // Large stored energy, little dissipation: u_raw < 0.
  auto r = pore_step(p, s, 10e3, 1.0);
  CHECK(r.u_raw < 0);
  CHECK(r.u == 0.0);
  p.negative_u = true;
  r = pore_step(p, s, 10e3, 1.0);
  CHECK(r.u == Approx(std::max(r.u_raw, -SIG)));
  // Large dissipation: u reaches the cap.
  p = sand();
  p.r_min = 0.01;
  p = PoreParams::make(p, TMAX);
  r = pore_step(p, s, 1e6, 1e6);
  CHECK(r.u == Approx(0.99 * SIG));
}

TEST_CASE("scaled energies weight the increments by r of the committed state", "[pore]") {
  PoreParams p = sand();
  p.energy = EnergyChoice::scaled;
  PoreState s;
  s.sigma_ini = SIG;
  s.u = 0.25 * SIG;
  s.W = s.Wd = 100.0;
  const auto r = pore_step(p, s, 8.0, 4.0);
  CHECK(r.trial.W == Approx(100.0 + 0.75 * 8.0));
  CHECK(r.trial.Wd == Approx(100.0 + 0.75 * 4.0));
}

TEST_CASE("static initial shear and new contacts (§2.3, §2.4 choice 8)", "[pore]") {
  auto P = law_params(sand());
  const double Fb0 = 3.0 * SIG, Fs0 = 0.3 * Fb0 * TMAX / SIG;  // T_0 = 0.3 τ_max
  auto S = SandClosed::initial(P, Fb0, Fs0, SIG);
  CHECK(S.iwan.T == Approx(0.3 * TMAX).epsilon(1e-12));
  CHECK(S.iwan.W == 0.0);
  CHECK(S.pore.W == 0.0);
  CHECK(S.pore.u == 0.0);
  auto V = SandClosed::initial(P, Fb0, Fs0, SIG, InitialShear::virgin);
  CHECK(V.iwan.T == 0.0);
  // A contact formed in liquefied ground inherits u and stays at that u under no shear.
  auto N = SandClosed::formed(P, 0.5 * SIG, 0.8, SIG);
  CHECK(N.pore.Fb0 == 0.5 * SIG);
  CHECK(N.pore.u == Approx(0.8 * SIG));
  const auto R = SandClosed::step(P, N, {1e-9, 0.5 * SIG, 0.6});
  CHECK(R.u == Approx(0.8 * SIG).epsilon(1e-6));
  auto Z = SandClosed::formed(P, 0.5 * SIG, 0.8, SIG, NewContactRule::virgin);
  CHECK(Z.pore.u == 0.0);
}

TEST_CASE("disc ratio is the F_b0-weighted mean; liquefaction criteria", "[pore]") {
  RatioAccumulator acc;
  CHECK(acc.ratio() == 1.0);
  PoreState a, b;
  a.sigma_ini = b.sigma_ini = SIG;
  a.Fb0 = 1.0;
  a.u = 0.5 * SIG;
  b.Fb0 = 3.0;
  b.u = 0.1 * SIG;
  acc.add(a);
  acc.add(b);
  CHECK(acc.ratio() == Approx((0.5 * 1 + 0.1 * 3) / 4.0));
  CHECK(liquefied(0.95));
  CHECK_FALSE(liquefied(0.94, 0.049));
  CHECK(liquefied(0.1, 0.05));
}

TEST_CASE("the discrete and closed laws have fixed-size, trivially copyable states", "[pore]") {
  STATIC_REQUIRE(std::is_trivially_copyable_v<SandClosed::State>);
  STATIC_REQUIRE(std::is_trivially_copyable_v<SandDiscrete::State>);
  CHECK(sizeof(IwanClosed::State) <= 600);
  CHECK(sizeof(IwanDiscrete::State) <= 55 * 8);
}

TEST_CASE("volumetric threshold γ_tv: no u below it, the paper's law above it, E_e untouched", "[pore][threshold]") {
  const double gr = TMAX / G0;
  const double Fb0 = SIG, Fs0 = 0.5 * TMAX;  // static shear T_0 = 0.5 τ_max: on the skeleton at γ_r
  auto cycles = [&](double gamma_tv, double amplitude, double dg, int n) {
    PoreParams pp = sand();
    pp.gamma_tv = gamma_tv;
    auto P = law_params(PoreParams::make(pp, TMAX));
    auto S = SandClosed::initial(P, Fb0, Fs0, SIG);
    const double g0 = S.iwan.gamma;
    CHECK(S.pore.gamma_ref == g0);
    {  // the seat's virgin energy cached in the state: the skeleton's F − D at γ_ref, bit for bit (slip_area's E_v)
      const auto e = P.iwan.eval(g0);
      CHECK(S.pore.Ev_ref == e.F - e.D);
      CHECK(S.pore.Ev_ref > 0.0);
      CHECK(SandClosed::virgin_energy_seated(P, S.iwan, S.pore) == SandClosed::virgin_energy(P, S.iwan, g0));
    }
    CHECK(S.pore.active == (gamma_tv > 0 ? 0 : 1));
    double max_e_err = 0;
    for (int c = 0; c < n; ++c)
      for (double target : {g0 + amplitude, g0 - amplitude}) {
        while (std::fabs(S.iwan.gamma - target) > 1e-18) {
          const double step = std::clamp(target - S.iwan.gamma, -dg, dg);
          S = SandClosed::advanced(P, S, {step, Fb0, 0.6});
          max_e_err = std::max(max_e_err, std::fabs((S.pore.W - S.pore.Wd) - S.iwan.stored_energy()));
        }
      }
    CHECK(max_e_err < 1e-9);  // J/m³: E_e of the pore law is the Iwan stored energy
    return S;
  };
  // Round-off increments at a statically sheared contact: the paper's law builds u at once.
  for (double tv : {0.0, 1e-4}) {
    PoreParams pp = sand();
    pp.gamma_tv = tv;
    auto P = law_params(PoreParams::make(pp, TMAX));
    auto S = SandClosed::initial(P, Fb0, Fs0, SIG);
    for (int k = 0; k < 1000; ++k) S = SandClosed::advanced(P, S, {k % 3 ? 1e-15 : -0.5e-15, Fb0, 0.6});
    std::printf("γ_tv = %g: 1000 round-off steps (±1e-15) at T_0 = 0.5 τ_max: u/σ_ini measured %.3e\n", tv,
                S.pore.ratio());
    if (tv == 0) CHECK(S.pore.ratio() > 1e-8);
    else CHECK(S.pore.ratio() == 0.0);
  }
  // Cycles of amplitude 0.5 γ_tv: none with the threshold, some without; 2 γ_tv: both build u.
  const auto below = cycles(1e-4, 0.5e-4, gr / 400, 20), below0 = cycles(0.0, 0.5e-4, gr / 400, 20);
  const auto above = cycles(1e-4, 2e-4, gr / 400, 20), above0 = cycles(0.0, 2e-4, gr / 400, 20);
  std::printf("20 cycles at 0.5e-4: u/σ_ini %.3e (γ_tv = 1e-4), %.3e (γ_tv = 0); at 2e-4: %.4e, %.4e\n",
              below.pore.ratio(), below0.pore.ratio(), above.pore.ratio(), above0.pore.ratio());
  CHECK(below.pore.ratio() == 0.0);
  CHECK(below.pore.Wd == 0.0);
  CHECK(below0.pore.ratio() > 1e-3);
  CHECK(above.pore.ratio() > 0.0);
  CHECK(above.pore.ratio() < above0.pore.ratio());
  CHECK(above.pore.active == 1);
  // The share of the crossing step: the counted W_d converges with the step.
  const auto coarse = cycles(1e-4, 2e-4, gr / 10, 3), fine = cycles(1e-4, 2e-4, gr / 4000, 3);
  CHECK(coarse.pore.Wd == Approx(fine.pore.Wd).epsilon(2e-2));
  PoreParams bad = sand();
  bad.gamma_tv = -1e-4;
  CHECK_THROWS_AS(PoreParams::make(bad, TMAX), ryudo::InputError);
}
