// Iwan shear models (dem/contact/iwan.hpp) against theory.md §1.3, §1.5 and §1.6.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "dem/contact/iwan.hpp"
#include "verification/element/iwan_compare.hpp"

using namespace ryudo::dem::contact;
using ryudo::verification::element::compare_discrete_closed;
using ryudo::verification::element::compare_on_path;

namespace {
constexpr double G0 = 73.6e6, TMAX = 59.0e3;

double rel(double a, double b) { return std::fabs(a / b - 1.0); }

template <class M>
typename M::State drive(const typename M::Params& p, typename M::State s, double to, double dg) {
  const double from = s.gamma;
  const long n = std::max<long>(1, std::lround(std::ceil(std::fabs(to - from) / dg - 1e-9)));
  for (long k = 1; k <= n; ++k) {
    const double g = k == n ? to : from + (to - from) * double(k) / double(n);
    s = M::advanced(p, s, {g - s.gamma});
  }
  return s;
}
}  // namespace

TEST_CASE("hyperbola constants of Table 2", "[iwan]") {
  const auto h = Hyperbola::make(G0, TMAX);
  CHECK(rel(h.gamma_r, 8.016304e-4) < 1e-6);
  CHECK(rel(h.c / 1e3, 0.04729620) < 1e-6);  // kPa
  CHECK(rel(Hyperbola::masing_damping(1.0), 0.1447745) < 1e-6);
  CHECK_THROWS(Hyperbola::make(-1.0, TMAX));
  CHECK_THROWS(Hyperbola::make(G0, 0.0));
}

TEST_CASE("closed form: the [UT] worked sequence of theory.md §1.5", "[iwan][closed]") {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  struct Leg { double to, T, Wd, Ee; };  // kPa
  const Leg legs[] = {{+1.0, 29.500000, 5.3778441e-3, 9.1351268e-3},
                      {-1.0, -29.500000, 1.6133532e-2, 9.1351268e-3},
                      {+1.0, 29.500000, 2.6889221e-2, 9.1351268e-3},
                      {+0.5, 5.900000, 2.7240433e-2, 2.0406975e-3},
                      {+10.5, 53.869565, 3.3097989e-1, 7.2330240e-2}};
  for (double steps : {1.0, 40.0, 400.0}) {  // the closed form is exact for any step
    IwanClosed::State s;
    for (const auto& L : legs) {
      s = drive<IwanClosed>(p, s, L.to * gr, gr / steps);
      INFO("steps/γr " << steps << " leg to " << L.to);
      CHECK(rel(s.T / 1e3, L.T) < 1e-6);
      CHECK(rel(s.Wd / 1e3, L.Wd) < 1e-6);
      CHECK(rel(s.stored_energy() / 1e3, L.Ee) < 1e-6);
    }
    CHECK(s.n == 0);  // back on the skeleton
    CHECK(rel(s.T, p.f(10.5 * gr)) < 1e-12);
  }
}

TEST_CASE("closed form: loop dissipation and Masing damping at γ_a = γ_r", "[iwan][closed]") {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  IwanClosed::State s = drive<IwanClosed>(p, {}, gr, gr / 50);
  const double wd0 = s.Wd, Ta = s.T;
  s = drive<IwanClosed>(p, s, -gr, gr / 50);
  s = drive<IwanClosed>(p, s, gr, gr / 50);
  const double loop = s.Wd - wd0;
  CHECK(rel(loop / 1e3, 0.02151138) < 1e-6);
  const double h = loop / (4.0 * 3.14159265358979323846 * 0.5 * Ta * gr);
  CHECK(rel(h, 0.1447745) < 1e-6);
}

TEST_CASE("closed form: W equals ∫T dγ (Simpson) and W_d never decreases", "[iwan][closed]") {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-8.0, 8.0);
  IwanClosed::State s;
  double W_num = 0.0, wd_prev = 0.0;
  bool monotone = true;
  for (int leg = 0; leg < 60; ++leg) {
    const double to = U(rng) * gr;
    const int n = 400;
    const double from = s.gamma, h = (to - from) / n;
    for (int k = 0; k < n; ++k) {
      // Simpson over [g, g+h] with the stress at the midpoint from a half step (pure: no commit).
      const double Ta = s.T;
      const double Tm = IwanClosed::step(p, s, {0.5 * h}).T;
      s = IwanClosed::advanced(p, s, {h});
      W_num += h / 6.0 * (Ta + 4.0 * Tm + s.T);
      monotone = monotone && s.Wd >= wd_prev - 1e-18;
      wd_prev = s.Wd;
    }
  }
  CHECK(monotone);
  CHECK(std::fabs(s.W - W_num) < 1e-7 * s.Wd);
  CHECK(s.stored_energy() >= -1e-12 * s.Wd);
}

TEST_CASE("closed form: Masing memory rule 4 (inner loops are forgotten)", "[iwan][closed]") {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  // Outer branch 0 → 3γr → −3γr; an inner loop −1 → 0.5 → −1 inserted on the way down.
  auto a = drive<IwanClosed>(p, {}, 3 * gr, gr / 20);
  auto b = a;
  a = drive<IwanClosed>(p, a, -3 * gr, gr / 20);
  b = drive<IwanClosed>(p, b, -1 * gr, gr / 20);
  b = drive<IwanClosed>(p, b, 0.5 * gr, gr / 20);
  b = drive<IwanClosed>(p, b, -3 * gr, gr / 20);
  CHECK(std::fabs(a.T - b.T) < 1e-9 * TMAX);
  CHECK(a.n == b.n);
  CHECK(b.Wd > a.Wd);  // the inner loop dissipated
  CHECK(std::fabs((a.W - a.Wd) - (b.W - b.Wd)) < 1e-9 * a.Wd);  // same stored energy
}

TEST_CASE("closed form: stack overflow drops the innermost pair and counts it", "[iwan][closed]") {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  IwanClosed::State s;
  // Decreasing nested amplitudes: every reversal stays open.
  for (int k = 0; k < 40; ++k) {
    const double amp = gr * 10.0 * std::pow(0.9, k);
    s = IwanClosed::advanced(p, s, {(k % 2 ? -1 : 1) * amp - s.gamma});
  }
  CHECK(s.n <= IwanClosed::kTurningPoints);
  CHECK(s.drops > 0);
  CHECK(std::isfinite(s.T));
  CHECK(std::fabs(s.T) < TMAX);
}

TEST_CASE("discrete model: fit properties of theory.md §1.2", "[iwan][discrete]") {
  const auto p = IwanDiscrete::Params::make(G0, TMAX);
  CHECK(p.M == 50);
  for (int j = 0; j < p.M; ++j) CHECK(p.G[j] > 0);
  CHECK(rel(p.small_strain_modulus(), G0 / (1.0 + 1e-2)) < 1e-12);
  CHECK(rel(p.strength() / TMAX, 0.9901) < 5e-5);  // Σ τ_y/τ_max, printed to 4 digits
  const auto q = IwanDiscrete::Params::make(G0, TMAX, 50, 1e-2, 1e2, IwanScaling::exact_G0);
  CHECK(rel(q.small_strain_modulus(), G0) < 1e-12);
  const auto t = IwanDiscrete::Params::make(G0, TMAX, 50, 1e-2, 1e2, IwanScaling::tau_max);
  CHECK(rel(t.strength(), TMAX) < 1e-12);
  CHECK_THROWS(IwanDiscrete::Params::make(G0, TMAX, 51));
  // Interpolation: the virgin curve passes through the skeleton at every breakpoint.
  const double gr = p.skeleton.gamma_r;
  const double g10 = 1e-2 * gr * std::pow(1e4, 10.0 / 49.0);
  auto s = IwanDiscrete::advanced(p, {}, {g10});
  CHECK(rel(s.T, p.skeleton.f(g10)) < 1e-10);
}

TEST_CASE("discrete model: W = E_e + W_d to round-off", "[iwan][discrete]") {
  const auto p = IwanDiscrete::Params::make(G0, TMAX);
  const double gr = p.skeleton.gamma_r;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-30.0, 30.0);
  IwanDiscrete::State s;
  double wd_prev = 0;
  bool monotone = true;
  for (int leg = 0; leg < 200; ++leg) {
    s = drive<IwanDiscrete>(p, s, U(rng) * gr, gr / 7);
    monotone = monotone && s.Wd >= wd_prev;
    wd_prev = s.Wd;
  }
  CHECK(monotone);
  CHECK(std::fabs(s.W - (s.stored_energy_elements(p) + s.Wd)) < 1e-12 * s.W);
}

TEST_CASE("discrete vs closed form over the §1.2 history (M = 50 and M = 200)", "[iwan][compare]") {
  const auto c50 = compare_discrete_closed<50>(G0, TMAX, 50, 1e-2, 1e2);
  INFO("T " << c50.max_T_err << " Wd " << c50.max_Wd_err << " Ee " << c50.max_Ee_err);
  CHECK(c50.max_T_err < 4e-3);    // history-independent threshold of §1.2
  CHECK(c50.max_Wd_err < 0.03);   // issue: energies within 3 %
  CHECK(c50.max_Ee_err < 0.03);
  // The reference row of §1.2 (±1 in the last digit).
  CHECK(std::fabs(c50.max_T_err - 2.39e-3) <= 0.011e-3);
  CHECK(std::fabs(c50.max_Wd_err - 2.97e-3) <= 0.011e-3);
  CHECK(std::fabs(c50.max_Ee_err - 3.63e-3) <= 0.011e-3);
  CHECK(c50.identity_err < 1e-12);
  CHECK(c50.rule4_err < 1e-9);
  const auto c200 = compare_discrete_closed<200>(G0, TMAX, 200, 1e-3, 1e3);
  CHECK(c200.max_T_err < 6e-4);
  CHECK(c50.max_T_err / c200.max_T_err > 4.0);  // the error falls as M grows
}

TEST_CASE("discrete vs closed form over the other histories of §1.6", "[iwan][compare]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  std::vector<double> nested;  // random nested inner loops inside a ±8 γ_r envelope
  double lo = -8, hi = 8;
  for (int k = 0; k < 40; ++k) {
    const double t = lo + (hi - lo) * U(rng);
    nested.push_back(t);
    if (k % 2) lo = t; else hi = t;
    if (hi - lo < 0.5) { lo = -8; hi = 8; }
  }
  struct H { const char* name; std::vector<double> path; };
  const H hs[] = {
      {"monotonic to 20 γr", {20.0}},
      {"cycles at 0.1 γr", {0.1, -0.1, 0.1, -0.1, 0.1}},
      {"cycles at 1 γr", {1, -1, 1, -1, 1}},
      {"cycles at 10 γr", {10, -10, 10, -10, 10}},
      {"random nested", nested},
      {"crossing the largest past strain", {2, -1, 1.5, -3, 4, -0.5, 6, -6}},
  };
  for (const auto& h : hs) {
    const auto c = compare_on_path<50>(G0, TMAX, 50, 1e-2, 1e2, h.path);
    INFO(h.name << ": T " << c.max_T_err << " Wd " << c.max_Wd_err << " Ee " << c.max_Ee_err);
    CHECK(c.max_T_err < 4e-3);
    CHECK(c.max_Wd_err < 0.03);
    CHECK(c.max_Ee_err < 0.03);
    CHECK(c.identity_err < 1e-12);
  }
}
