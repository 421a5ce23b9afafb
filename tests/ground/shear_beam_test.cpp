// The independent reference of `ryudo verify ground`: the 1-D shear-beam eigenvalues against closed
// forms, and the transfer-function estimate against a linear system with a known resonance.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <vector>

#include "verification/ground/ground_column.hpp"

using namespace ryudo::verification::ground;

namespace {
// The base velocity vb and the absolute velocity vm of a mass on a spring–dashpot (ω0, ζ) over a base
// driven by the acceleration record a (step dt; semi-implicit Euler on 20 substeps a step).
void oscillator_response(const std::vector<double>& a, double dt, double w0, double zeta, std::vector<double>& vb,
                         std::vector<double>& vm) {
  vb.assign(a.size(), 0.0);
  vm.assign(a.size(), 0.0);
  double v = 0, x = 0, xb = 0, vbase = 0;
  const int sub = 20;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int s = 0; s < sub; ++s) {
      const double h = dt / sub;
      vbase += a[i] * h;
      xb += vbase * h;
      const double acc = -w0 * w0 * (x - xb) - 2 * zeta * w0 * (v - vbase);
      v += acc * h;
      x += v * h;
    }
    vb[i] = vbase;
    vm[i] = v;
  }
}
}  // namespace

TEST_CASE("shear beam: uniform G gives f_n = (2n − 1) Vs/4H; G ∝ depth gives j_0,n/(4π) √(G_H/ρ)/H") {
  const double H = 9.0, rho = 1937.0, G = 58.83e6;
  const int ne = 400;
  std::vector<double> Gu(ne, G), r(ne, rho), Gl(ne);
  for (int e = 0; e < ne; ++e) Gl[e] = G * (e + 0.5) / ne;  // depth from the top
  const auto fu = shear_beam_frequencies(Gu, r, H, 3);
  const double Vs = std::sqrt(G / rho);
  for (int n = 1; n <= 3; ++n) CHECK(fu[n - 1] == Approx((2 * n - 1) * Vs / (4 * H)).epsilon(1e-4));
  const auto fl = shear_beam_frequencies(Gl, r, H, 2);
  const double pi = 3.14159265358979323846;
  CHECK(fl[0] == Approx(2.404825557695773 / (4 * pi) * Vs / H).epsilon(2e-3));
  CHECK(fl[1] == Approx(5.520078110286311 / (4 * pi) * Vs / H).epsilon(2e-3));
  // a wrong profile must not pass: uniform vs linear differ by 23 %
  CHECK(std::fabs(fl[0] / fu[0] - 1) > 0.2);
}

TEST_CASE("transfer function of a base-excited oscillator peaks at its natural frequency") {
  const double dt = 0.002, T = 120.0, f0 = 3.7, zeta = 0.03, w0 = 2 * 3.14159265358979323846 * f0;
  const auto a = broadband_motion(0.5, 20.0, 0.05, dt, T, 7);
  std::vector<double> vb, vm;
  oscillator_response(a, dt, w0, zeta, vb, vm);
  const auto sp = transfer_function(vb, vm, dt, 8.0);
  CHECK(sp.segments >= 20);
  CHECK(sp.df == Approx(1.0 / (4096 * dt)));
  const double fp = peak_frequency(sp, 0.5, 20.0);
  CHECK(fp == Approx(f0 * std::sqrt(1 - 2 * zeta * zeta)).epsilon(0.01));
  // the amplitude below the resonance: |H| = √(1 + (2ζr)²)/√((1 − r²)² + (2ζr)²), r = f/f0
  double h1 = 0, f1 = 0;
  for (std::size_t k = 0; k < sp.f.size(); ++k)
    if (std::fabs(sp.f[k] - 1.5) < 0.5 * sp.df) h1 = sp.H[k], f1 = sp.f[k];
  const double rr = f1 / f0, q = 2 * zeta * rr;
  CHECK(h1 == Approx(std::sqrt(1 + q * q) / std::sqrt((1 - rr * rr) * (1 - rr * rr) + q * q)).epsilon(0.02));
}

TEST_CASE("transfer_at gives the complex transfer of a base-excited oscillator at a frequency between the bins") {
  // the same oscillator as above: the absolute velocity of the mass over the base velocity is
  // H(r) = (1 + 2iζr)/(1 − r² + 2iζr), r = f/f0 (amplitude and phase: the mode shape of verify ground's column uses both)
  const double dt = 0.002, T = 120.0, f0 = 3.7, zeta = 0.03, w0 = 2 * 3.14159265358979323846 * f0;
  const auto a = broadband_motion(0.5, 20.0, 0.05, dt, T, 7);
  std::vector<double> vb, vm;
  oscillator_response(a, dt, w0, zeta, vb, vm);
  for (double f : {1.5, 2.345, 5.9}) {
    const std::complex<double> r(f / f0, 0.0), i2z(0.0, 2 * zeta * f / f0);
    const std::complex<double> Hx = (1.0 + i2z) / (1.0 - r * r + i2z);
    const std::complex<double> Hm = transfer_at(vb, vm, dt, 8.0, f);
    INFO("f " << f << " measured " << Hm << " exact " << Hx);
    CHECK(std::abs(Hm - Hx) <= 0.03 * std::abs(Hx));
    // the input against itself is 1 exactly
    CHECK(std::abs(transfer_at(vb, vb, dt, 8.0, f) - 1.0) < 1e-12);
  }
  // above the resonance the response lags by nearly π: the sign of the phase is resolved (a conjugated estimate fails this)
  CHECK(std::imag(transfer_at(vb, vm, dt, 8.0, 4.2)) < 0);
}
