// A disc on an inclined wall. Rotation locked: it sticks for tan(theta) < mu and slides above with
// a = g (sin theta - mu cos theta). Free: it rolls at (2/3) g sin theta while tan(theta) <= 3 mu,
// and slides at g (sin theta - mu cos theta) above.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/model.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double G = 9.81, R = 0.3, RHO = 2650.0, KN = 1.0e8, MU = 0.5;

struct Fit {
  double a = 0, v_end = 0;
};

// Distance along the slope s(t) fitted with s0 + v0 t + a t^2/2 over [t0, t1] (least squares).
Fit run(double theta, bool locked, double t1 = 2.0) {
  Model m;
  const Vec2 t{std::cos(theta), -std::sin(theta)}, n{std::sin(theta), std::cos(theta)};
  m.add_wall({t * -100.0, t * 100.0, 1, 0});
  const double mass = RHO * M_PI * R * R;
  const double d0 = mass * G * std::cos(theta) / KN;  // static overlap
  const Vec2 c = n * (R - d0);
  Disc d{c.x, c.y, R, RHO};
  d.flags = locked ? kNoRotation : 0;
  const int id = m.add_disc(d);
  m.set_default_law(LinearLaw::Params{KN, KN, MU, 0.3, 0.3});
  m.set_gravity({0, -G});
  const double dt = m.dt();
  std::vector<double> ts, ss;
  const double t0 = 0.2;
  while (m.time() < t1) {
    m.step(1);
    if (m.time() >= t0) {
      const Disc q = m.disc(id);
      ts.push_back(m.time());
      ss.push_back(q.x * t.x + q.y * t.y);
    }
  }
  (void)dt;
  // normal equations for [1, t, t^2/2]
  double A[3][3] = {}, b[3] = {};
  for (std::size_t k = 0; k < ts.size(); ++k) {
    const double tt = ts[k] - t0, f[3] = {1.0, tt, 0.5 * tt * tt};
    for (int i = 0; i < 3; ++i) {
      b[i] += f[i] * ss[k];
      for (int j = 0; j < 3; ++j) A[i][j] += f[i] * f[j];
    }
  }
  for (int i = 0; i < 3; ++i)
    for (int k = i + 1; k < 3; ++k) {
      const double f = A[k][i] / A[i][i];
      for (int j = 0; j < 3; ++j) A[k][j] -= f * A[i][j];
      b[k] -= f * b[i];
    }
  double x[3];
  for (int i = 2; i >= 0; --i) {
    x[i] = b[i];
    for (int j = i + 1; j < 3; ++j) x[i] -= A[i][j] * x[j];
    x[i] /= A[i][i];
  }
  const Disc q = m.disc(id);
  return {x[2], q.vx * t.x + q.vy * t.y};
}

void row(const char* what, double measured, double reference, double tol) {
  const double err = std::fabs(measured - reference) / std::fabs(reference);
  std::printf("%-52s measured %.6g reference %.6g rel_error %.3e tolerance %.3g %s\n", what, measured, reference, err,
              tol, err <= tol ? "PASS" : "FAIL");
  CHECK(err <= tol);
}

}  // namespace

TEST_CASE("rotation locked: sticks below tan(theta) = mu, slides above", "[dem][incline]") {
  {
    const double theta = std::atan(0.8 * MU);
    const Fit f = run(theta, true);
    // sticking: the acceleration along the slope is zero up to the elastic creep of the spring
    const double scale = G * std::sin(theta);
    std::printf("%-52s measured %.3e reference 0 abs_error %.3e tolerance %.3g (x g sin theta) %s\n",
                "locked, tan = 0.8 mu: a (m/s^2)", f.a, std::fabs(f.a), 1e-3, std::fabs(f.a) <= 1e-3 * scale ? "PASS" : "FAIL");
    CHECK(std::fabs(f.a) <= 1e-3 * scale);
    CHECK(std::fabs(f.v_end) <= 1e-3);
  }
  for (double ratio : {1.5, 3.0}) {
    const double theta = std::atan(ratio * MU);
    const Fit f = run(theta, true);
    char what[80];
    std::snprintf(what, sizeof what, "locked, tan = %.1f mu: a (m/s^2)", ratio);
    row(what, f.a, G * (std::sin(theta) - MU * std::cos(theta)), 0.01);
  }
}

TEST_CASE("free disc: rolls at 2/3 g sin(theta) up to tan(theta) = 3 mu, slides above", "[dem][incline]") {
  for (double ratio : {0.5, 1.0, 2.0, 2.8}) {
    const double theta = std::atan(ratio * MU);
    const Fit f = run(theta, false);
    char what[80];
    std::snprintf(what, sizeof what, "free, tan = %.1f mu (rolls): a (m/s^2)", ratio);
    row(what, f.a, 2.0 / 3.0 * G * std::sin(theta), 0.01);
  }
  for (double ratio : {3.3, 4.0}) {
    const double theta = std::atan(ratio * MU);
    const Fit f = run(theta, false);
    char what[80];
    std::snprintf(what, sizeof what, "free, tan = %.1f mu (slides): a (m/s^2)", ratio);
    row(what, f.a, G * (std::sin(theta) - MU * std::cos(theta)), 0.01);
  }
}
