#include "coupling/base_motion.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace ryudo::coupling {

double BaseMotion::pga() const {
  double p = 0;
  for (double a : acc) p = std::max(p, std::fabs(a));
  return p;
}

double BaseMotion::interp(const std::vector<double>& v, double t) const {
  if (v.empty()) return 0;
  if (t <= 0) return v.front();
  const double s = t / dt;
  const size_t k = static_cast<size_t>(s);
  if (k + 1 >= v.size()) return v.back();
  const double w = s - static_cast<double>(k);
  return v[k] + w * (v[k + 1] - v[k]);
}

void integrate(BaseMotion& m) {
  const size_t n = m.acc.size();
  m.vel.assign(n, 0.0);
  m.disp.assign(n, 0.0);
  for (size_t k = 1; k < n; ++k) {
    m.vel[k] = m.vel[k - 1] + 0.5 * m.dt * (m.acc[k - 1] + m.acc[k]);
    m.disp[k] = m.disp[k - 1] + 0.5 * m.dt * (m.vel[k - 1] + m.vel[k]);
  }
}

BaseMotion sine_motion(double A, double f, double duration, double grid_dt) {
  BaseMotion m;
  m.dt = grid_dt;
  const size_t n = static_cast<size_t>(std::ceil(duration / grid_dt)) + 1;
  const double ramp = std::min(0.5 / f, duration / 2);
  m.acc.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const double t = k * grid_dt;
    double w = 1.0;
    if (t < ramp) w = 0.5 * (1 - std::cos(M_PI * t / ramp));
    if (duration - t < ramp) w = 0.5 * (1 - std::cos(M_PI * std::max(0.0, duration - t) / ramp));
    m.acc[k] = A * w * std::sin(2 * M_PI * f * t);
  }
  integrate(m);
  m.description = fmt::format("sine {:g} m/s² at {:g} Hz for {:g} s (half-cycle cosine tapers)", A, f, duration);
  return m;
}

}  // namespace ryudo::coupling
