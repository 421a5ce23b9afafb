// Two-disc normal impact: undamped contact duration, restitution with a dashpot that may pull
// (hooke_bench) against exp(-pi zeta / sqrt(1 - zeta^2)), and with the no-tension linear law
// against a finely integrated reference of the same clipped equation.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "dem/model.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

struct Impact {
  double t_contact = 0, e = 0;
};

constexpr double R = 0.3, RHO = 2650.0, KN = 4.0e8, V0 = 1.0;

// Runs a head-on collision of two equal discs; crossing times of the overlap interpolated within
// the step.
Impact run(const LawParams& law, double dt_factor) {
  Model m;
  const int a = m.add_disc({0.0, 0.0, R, RHO, 0, 0, 0, V0, 0.0});
  const int b = m.add_disc({2 * R + 0.01, 0.0, R, RHO, 0, 0, 0, -V0, 0.0});
  m.set_default_law(law);
  m.set_dt_factor(dt_factor);
  const double dt = m.dt();
  auto overlap = [&]() {
    const Disc p = m.disc(a), q = m.disc(b);
    return 2 * R - std::hypot(q.x - p.x, q.y - p.y);
  };
  double prev = overlap(), t_in = -1, t_out = -1;
  for (long k = 0; k < 200000 && t_out < 0; ++k) {
    m.step(1);
    const double d = overlap();
    if (t_in < 0 && prev <= 0 && d > 0) t_in = m.time() - dt * d / (d - prev);
    if (t_in >= 0 && prev > 0 && d <= 0) t_out = m.time() - dt * d / (d - prev);
    prev = d;
  }
  m.step(5);
  const double vrel = m.disc(b).vx - m.disc(a).vx;
  return {t_out - t_in, vrel / (2 * V0)};
}

void row(const char* what, double measured, double reference, double tol) {
  const double err = std::fabs(measured - reference) / std::fabs(reference);
  std::printf("%-46s measured %.6g reference %.6g rel_error %.3e tolerance %.3g %s\n", what, measured, reference, err,
              tol, err <= tol ? "PASS" : "FAIL");
  CHECK(err <= tol);
}

// Reference for the no-tension law: m* x'' = -max(0, k x + c x'), x = overlap, RK4 with a step of
// 1e-5 of the undamped duration.
double clipped_restitution(double meff, double k, double c, double v0) {
  const double h = 1e-5 * M_PI * std::sqrt(meff / k);
  double x = 0, v = v0;
  auto acc = [&](double xx, double vv) { return xx > 0 ? -std::max(0.0, k * xx + c * vv) / meff : 0.0; };
  bool entered = false;
  for (long s = 0; s < 10000000; ++s) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (x > 0) entered = true;
    if (entered && x <= 0) break;
  }
  return -v / v0;
}

}  // namespace

TEST_CASE("undamped two-disc impact lasts pi sqrt(m*/k)", "[dem][impact]") {
  const double m = RHO * M_PI * R * R, meff = 0.5 * m;
  const double ref = M_PI * std::sqrt(meff / KN);
  for (double fs : {0.2, 0.1}) {
    const Impact r = run(LinearLaw::Params{KN, KN, 0.5, 0.0, 0.0}, fs);
    char what[80];
    std::snprintf(what, sizeof what, "linear, undamped, f_s = %.2f: t_c (s)", fs);
    row(what, r.t_contact, ref, 0.01);
    std::snprintf(what, sizeof what, "linear, undamped, f_s = %.2f: e", fs);
    row(what, r.e, 1.0, 0.01);
  }
}

TEST_CASE("restitution with a dashpot that may pull (hooke_bench)", "[dem][impact]") {
  const double m = RHO * M_PI * R * R, meff = 0.5 * m;
  const double gamma_n = 400.0;
  const double zeta = gamma_n * meff / (2 * std::sqrt(meff * KN));
  const double ref = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  std::printf("zeta = %.4f\n", zeta);
  const Impact r = run(HookeBenchLaw::Params{KN, KN, 0.5, gamma_n, 0.0}, 0.1);
  row("hooke_bench, gamma_n = 400/s, f_s = 0.1: e", r.e, ref, 0.02);
  const double td = M_PI / (std::sqrt(KN / meff) * std::sqrt(1 - zeta * zeta));
  // information only: the dashpot sees the half-step velocity, so the damped duration carries an
  // O(dt) error (about 1.4 % at f_s = 0.1); the issue checks t_c on the undamped case
  std::printf("INFO hooke_bench t_c %.6g s, pi/omega_d %.6g s, rel_error %.3e\n", r.t_contact, td,
              std::fabs(r.t_contact - td) / td);
}

TEST_CASE("restitution of the no-tension linear law against its computed reference", "[dem][impact]") {
  const double m = RHO * M_PI * R * R, meff = 0.5 * m;
  const double zeta = 0.2;
  const double c = 2 * zeta * std::sqrt(meff * KN);
  const double ref = clipped_restitution(meff, KN, c, 2 * V0);
  const double pull = std::exp(-M_PI * zeta / std::sqrt(1 - zeta * zeta));
  std::printf("no-tension reference e = %.6f (a dashpot that may pull: %.6f)\n", ref, pull);
  const Impact r = run(LinearLaw::Params{KN, KN, 0.5, zeta, 0.0}, 0.1);
  row("linear (no tension), zeta_n = 0.2, f_s = 0.1: e", r.e, ref, 0.02);
  CHECK(ref > pull);
}
