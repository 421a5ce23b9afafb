#include "verification/ground/ground_column.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>

namespace ryudo::verification::ground {

namespace {
constexpr double kPi = 3.14159265358979323846;

// a plain radix-2 FFT (in place; n a power of two)
void fft(std::vector<std::complex<double>>& a) {
  const std::size_t n = a.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(a[i], a[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double ang = -2.0 * kPi / static_cast<double>(len);
    const std::complex<double> wl(std::cos(ang), std::sin(ang));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0, 0.0);
      for (std::size_t k = 0; k < len / 2; ++k) {
        const auto u = a[i + k], v = a[i + k + len / 2] * w;
        a[i + k] = u + v;
        a[i + k + len / 2] = u - v;
        w *= wl;
      }
    }
  }
}
}  // namespace

std::vector<double> shear_beam_frequencies(const std::vector<double>& G, const std::vector<double>& rho, double H, int modes) {
  const int ne = static_cast<int>(G.size());
  if (ne < 2 || rho.size() != G.size() || !(H > 0)) throw std::invalid_argument("shear_beam_frequencies: bad profile");
  // nodes 0 (top, free) … ne (base, fixed): unknowns 0 … ne − 1
  const double h = H / ne;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(ne, ne), M = Eigen::MatrixXd::Zero(ne, ne);
  for (int e = 0; e < ne; ++e) {
    const double k = G[e] / h, m = rho[e] * h / 6.0;
    const int a = e, b = e + 1;  // b == ne is the fixed base
    K(a, a) += k;
    M(a, a) += 2 * m;
    if (b < ne) {
      K(b, b) += k;
      K(a, b) -= k;
      K(b, a) -= k;
      M(b, b) += 2 * m;
      M(a, b) += m;
      M(b, a) += m;
    }
  }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(K, M);
  if (es.info() != Eigen::Success) throw std::runtime_error("shear_beam_frequencies: eigen solver failed");
  std::vector<double> f;
  for (int i = 0; i < std::min(modes, ne); ++i) f.push_back(std::sqrt(std::max(0.0, es.eigenvalues()(i))) / (2.0 * kPi));
  return f;
}

std::vector<double> broadband_motion(double f_lo, double f_hi, double rms, double dt, double T, std::uint64_t seed) {
  const std::size_t n = static_cast<std::size_t>(std::llround(T / dt));
  std::size_t N = 1;
  while (N < n) N <<= 1;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ph(0.0, 2.0 * kPi);
  std::vector<std::complex<double>> a(N, 0.0);
  const double df = 1.0 / (N * dt);
  for (std::size_t k = 1; k < N / 2; ++k) {
    const double f = k * df;
    const double p = ph(rng);
    if (f < f_lo || f > f_hi) continue;
    a[k] = std::polar(1.0, p);
    a[N - k] = std::conj(a[k]);
  }
  fft(a);  // the inverse up to scale and sign of time, which a random phase does not care about
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i * dt;
    double w = 1.0;
    if (t < 1.0) w = 0.5 * (1 - std::cos(kPi * t));
    if (T - t < 1.0) w = 0.5 * (1 - std::cos(kPi * std::max(0.0, T - t)));
    x[i] = a[i].real() * w;
  }
  double ss = 0;
  for (double v : x) ss += v * v;
  const double s = rms / std::sqrt(ss / n);
  for (double& v : x) v *= s;
  return x;
}

Spectrum transfer_function(const std::vector<double>& x, const std::vector<double>& y, double dt, double segment_s) {
  Spectrum s;
  std::size_t L = 1;
  while (L * dt < segment_s) L <<= 1;
  if (x.size() != y.size() || x.size() < L) throw std::invalid_argument("transfer_function: records shorter than a segment");
  std::vector<double> win(L);
  for (std::size_t i = 0; i < L; ++i) win[i] = 0.5 * (1 - std::cos(2 * kPi * i / (L - 1)));
  std::vector<std::complex<double>> Sxy(L / 2, 0.0);
  std::vector<double> Sxx(L / 2, 0.0);
  for (std::size_t st = 0; st + L <= x.size(); st += L / 2) {
    std::vector<std::complex<double>> X(L), Y(L);
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < L; ++i) mx += x[st + i], my += y[st + i];
    mx /= L, my /= L;
    for (std::size_t i = 0; i < L; ++i) X[i] = (x[st + i] - mx) * win[i], Y[i] = (y[st + i] - my) * win[i];
    fft(X);
    fft(Y);
    for (std::size_t k = 0; k < L / 2; ++k) {
      Sxy[k] += std::conj(X[k]) * Y[k];
      Sxx[k] += std::norm(X[k]);
    }
    ++s.segments;
  }
  s.df = 1.0 / (L * dt);
  for (std::size_t k = 1; k < L / 2; ++k) {
    s.f.push_back(k * s.df);
    s.H.push_back(Sxx[k] > 0 ? std::abs(Sxy[k]) / Sxx[k] : 0.0);
  }
  return s;
}

std::complex<double> transfer_at(const std::vector<double>& x, const std::vector<double>& y, double dt, double segment_s, double f) {
  std::size_t L = 1;
  while (L * dt < segment_s) L <<= 1;
  if (x.size() != y.size() || x.size() < L) throw std::invalid_argument("transfer_at: records shorter than a segment");
  std::vector<std::complex<double>> e(L);
  std::vector<double> win(L);
  for (std::size_t i = 0; i < L; ++i) {
    win[i] = 0.5 * (1 - std::cos(2 * kPi * i / (L - 1)));
    e[i] = std::polar(1.0, -2.0 * kPi * f * dt * static_cast<double>(i));
  }
  std::complex<double> Sxy = 0.0;
  double Sxx = 0;
  for (std::size_t st = 0; st + L <= x.size(); st += L / 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < L; ++i) mx += x[st + i], my += y[st + i];
    mx /= L, my /= L;
    std::complex<double> X = 0.0, Y = 0.0;
    for (std::size_t i = 0; i < L; ++i) {
      X += (x[st + i] - mx) * win[i] * e[i];
      Y += (y[st + i] - my) * win[i] * e[i];
    }
    Sxy += std::conj(X) * Y;
    Sxx += std::norm(X);
  }
  return Sxx > 0 ? Sxy / Sxx : std::complex<double>(0.0, 0.0);
}

double peak_frequency(const Spectrum& s, double f_lo, double f_hi) {
  int best = -1;
  for (std::size_t k = 0; k < s.f.size(); ++k)
    if (s.f[k] >= f_lo && s.f[k] <= f_hi && (best < 0 || s.H[k] > s.H[best])) best = static_cast<int>(k);
  if (best < 0) return 0.0;
  if (best == 0 || best + 1 >= static_cast<int>(s.f.size())) return s.f[best];
  const double a = s.H[best - 1], b = s.H[best], c = s.H[best + 1];
  const double den = a - 2 * b + c;
  const double d = den != 0 ? 0.5 * (a - c) / den : 0.0;
  return s.f[best] + std::clamp(d, -0.5, 0.5) * s.df;
}

}  // namespace ryudo::verification::ground
