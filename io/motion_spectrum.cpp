#include "io/motion_spectrum.hpp"
#include "io/paths.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/error.hpp"
#include "io/motion.hpp"

namespace ryudo::io {

// theory.md §7: the Nigam–Jennings step matrices.
NigamJennings::NigamJennings(double period_s, double damping, double dt) {
  if (!(period_s > 0) || !(damping >= 0 && damping < 1) || !(dt > 0))
    throw InputError("", "spectrum", fmt::format("period {} s, damping {}, dt {} s", period_s, damping, dt),
                     "period > 0, 0 <= damping < 1, dt > 0");
  if (!(period_s >= kMinPeriod && period_s <= kMaxPeriod))
    throw InputError("", "spectrum", fmt::format("period {:g} s", period_s),
                     fmt::format("a period within [{:g}, {:g}] s", kMinPeriod, kMaxPeriod));
  zeta = damping;
  omega = 2.0 * M_PI / period_s;
  const double w = omega, z = damping;
  const double sq = std::sqrt(1.0 - z * z);
  const double wd = w * sq;
  const double E = std::exp(-z * w * dt), S = std::sin(wd * dt), C = std::cos(wd * dt);
  const double q = z / sq;
  const double t1 = (2.0 * z * z - 1.0) / (w * w * dt);
  const double t2 = 2.0 * z / (w * w * w * dt);
  a11 = E * (q * S + C);
  a12 = E * S / wd;
  a21 = -(w / sq) * E * S;
  a22 = E * (C - q * S);
  b11 = E * ((t1 + z / w) * S / wd + (t2 + 1.0 / (w * w)) * C) - t2;
  b12 = -E * (t1 * S / wd + t2 * C) - 1.0 / (w * w) + t2;
  b21 = E * ((t1 + z / w) * (C - q * S) - (t2 + 1.0 / (w * w)) * (wd * S + z * w * C)) + 1.0 / (w * w * dt);
  b22 = -E * (t1 * (C - q * S) - t2 * (wd * S + z * w * C)) - 1.0 / (w * w * dt);
}

SdofHistory sdof_response(const std::vector<double>& acc, double dt, double period_s, double damping) {
  const NigamJennings nj(period_s, damping, dt);
  SdofHistory h;
  const size_t n = acc.size();
  h.u.assign(n, 0.0);
  h.v.assign(n, 0.0);
  h.a_abs.assign(n, 0.0);
  const double c = 2.0 * nj.zeta * nj.omega, k = nj.omega * nj.omega;
  double u = 0, v = 0;
  for (size_t i = 0; i + 1 < n; ++i) {
    const double un = nj.a11 * u + nj.a12 * v + nj.b11 * acc[i] + nj.b12 * acc[i + 1];
    const double vn = nj.a21 * u + nj.a22 * v + nj.b21 * acc[i] + nj.b22 * acc[i + 1];
    u = un;
    v = vn;
    h.u[i + 1] = u;
    h.v[i + 1] = v;
    h.a_abs[i + 1] = -(c * v + k * u);
  }
  return h;
}

SpectrumPoint spectrum_point(const std::vector<double>& acc, double dt, double period_s, double damping) {
  const NigamJennings nj(period_s, damping, dt);
  const double c = 2.0 * nj.zeta * nj.omega, k = nj.omega * nj.omega;
  double u = 0, v = 0, sd = 0, sv = 0, sa = 0;
  for (size_t i = 0; i + 1 < acc.size(); ++i) {
    const double un = nj.a11 * u + nj.a12 * v + nj.b11 * acc[i] + nj.b12 * acc[i + 1];
    const double vn = nj.a21 * u + nj.a22 * v + nj.b21 * acc[i] + nj.b22 * acc[i + 1];
    u = un;
    v = vn;
    sd = std::max(sd, std::fabs(u));
    sv = std::max(sv, std::fabs(v));
    sa = std::max(sa, std::fabs(c * v + k * u));
  }
  if (!std::isfinite(sd) || !std::isfinite(sv) || !std::isfinite(sa))
    throw InputError("", "spectrum", fmt::format("a non-finite response at the period {:g} s", period_s),
                     "a finite record and period");
  SpectrumPoint p;
  p.period_s = period_s;
  p.sd_m = sd;
  p.sv_m_per_s = sv;
  p.psa_m_per_s2 = k * sd;
  p.sa_abs_m_per_s2 = sa;
  return p;
}

std::vector<SpectrumPoint> response_spectrum(const std::vector<double>& acc, double dt,
                                             const std::vector<double>& periods_s, double damping) {
  for (double T : periods_s) (void)NigamJennings(T, damping, dt);  // bad periods refused here, not inside the threads
  std::vector<SpectrumPoint> out(periods_s.size());
  std::vector<std::string> err(periods_s.size());  // an exception may not leave an OpenMP region
#pragma omp parallel for schedule(dynamic)
  for (long j = 0; j < long(periods_s.size()); ++j) {
    try {
      out[j] = spectrum_point(acc, dt, periods_s[j], damping);
    } catch (const InputError& e) {
      err[j] = e.what();
    }
  }
  for (const auto& e : err)
    if (!e.empty()) throw InputError(e);
  return out;
}

std::vector<double> rotd50_psa(const std::vector<double>& acc1, const std::vector<double>& acc2, double dt,
                               const std::vector<double>& periods_s, double damping, int angles) {
  const size_t n = std::min(acc1.size(), acc2.size());
  const std::vector<double> a1(acc1.begin(), acc1.begin() + long(n)), a2(acc2.begin(), acc2.begin() + long(n));
  for (double T : periods_s) (void)NigamJennings(T, damping, dt);  // bad periods refused here, not inside the threads
  std::vector<double> out(periods_s.size());
#pragma omp parallel for schedule(dynamic)
  for (long j = 0; j < long(periods_s.size()); ++j) {
    const auto h1 = sdof_response(a1, dt, periods_s[j], damping);
    const auto h2 = sdof_response(a2, dt, periods_s[j], damping);
    const double w = 2.0 * M_PI / periods_s[j];
    std::vector<double> peaks(static_cast<size_t>(angles));
    for (int k = 0; k < angles; ++k) {
      const double th = M_PI * double(k) / double(angles);
      const double c = std::cos(th), s = std::sin(th);
      double m = 0;
      for (size_t i = 0; i < n; ++i) m = std::max(m, std::fabs(c * h1.u[i] + s * h2.u[i]));
      peaks[size_t(k)] = w * w * m;
    }
    std::sort(peaks.begin(), peaks.end());
    // 50th percentile with linear interpolation between order statistics
    const double pos = 0.5 * double(angles - 1);
    const size_t lo = size_t(std::floor(pos));
    const double f = pos - double(lo);
    out[j] = lo + 1 < peaks.size() ? peaks[lo] * (1 - f) + peaks[lo + 1] * f : peaks[lo];
  }
  return out;
}

std::vector<double> log_periods(double t_min_s, double t_max_s, int n) {
  if (!(t_min_s > 0) || !(t_max_s > t_min_s) || n < 2)
    throw InputError("", "periods", fmt::format("{}..{} s with {} points", t_min_s, t_max_s, n),
                     "0 < t_min < t_max and at least 2 points");
  std::vector<double> p(static_cast<size_t>(n));
  const double l0 = std::log10(t_min_s), l1 = std::log10(t_max_s);
  for (int i = 0; i < n; ++i) p[size_t(i)] = std::pow(10.0, l0 + (l1 - l0) * double(i) / double(n - 1));
  p.front() = t_min_s;
  p.back() = t_max_s;
  return p;
}

std::string spectrum_csv(const std::vector<SpectrumPoint>& s, double damping, const std::string& comment_lines) {
  std::string out = comment_lines;
  out += fmt::format("# damping = {}\n", damping);
  out += "# psa = omega^2 * sd (pseudo-spectral acceleration, the published quantity); sa_abs = max |absolute "
         "acceleration|; sv = max |relative velocity|\n";
  out += "period_s,psa_m_per_s2,psa_g,sd_m,sv_m_per_s,sa_abs_m_per_s2\n";
  for (const auto& p : s)
    out += fmt::format("{:.6g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", p.period_s, p.psa_m_per_s2,
                       p.psa_m_per_s2 / kGravity, p.sd_m, p.sv_m_per_s, p.sa_abs_m_per_s2);
  return out;
}

#ifndef RYUDO_SOURCE_ROOT
#define RYUDO_SOURCE_ROOT "."
#endif
std::filesystem::path fig_spectra_script() {
  if (const auto d = install_data_dir(); !d.empty() && std::filesystem::exists(d / "tools" / "fig_spectra.py"))
    return d / "tools" / "fig_spectra.py";  // an installed ryudo: its own copy
  return std::filesystem::path(RYUDO_SOURCE_ROOT) / "tools" / "fig_spectra.py";
}

}  // namespace ryudo::io
