#include "verification/chang/spectrum.hpp"

#include <gsl/gsl_fft_real.h>

#include <algorithm>
#include <cmath>

namespace ryudo::verification {

std::vector<SpectralPeak> spectral_peaks(const std::vector<double>& x, double dt, int n_peaks,
                                         double f_min, double f_max, int pad) {
  const size_t n = x.size();
  if (n < 8 || n_peaks < 1) return {};
  double mean = 0;
  for (double v : x) mean += v;
  mean /= static_cast<double>(n);
  const size_t nf = n * static_cast<size_t>(std::max(pad, 1));
  std::vector<double> buf(nf, 0.0);
  for (size_t i = 0; i < n; ++i) {
    const double w = 0.5 * (1 - std::cos(2 * M_PI * static_cast<double>(i) / static_cast<double>(n - 1)));
    buf[i] = (x[i] - mean) * w;
  }
  gsl_fft_real_wavetable* wt = gsl_fft_real_wavetable_alloc(nf);
  gsl_fft_real_workspace* ws = gsl_fft_real_workspace_alloc(nf);
  gsl_fft_real_transform(buf.data(), 1, nf, wt, ws);
  gsl_fft_real_workspace_free(ws);
  gsl_fft_real_wavetable_free(wt);
  // half-complex storage: buf[0] = DC, buf[2k−1], buf[2k] = Re, Im of bin k
  const size_t nb = nf / 2;
  std::vector<double> mag(nb + 1, 0.0);
  mag[0] = std::fabs(buf[0]);
  for (size_t k = 1; k < nb; ++k) mag[k] = std::hypot(buf[2 * k - 1], buf[2 * k]);
  if (nf % 2 == 0) mag[nb] = std::fabs(buf[nf - 1]);
  const double df = 1.0 / (static_cast<double>(nf) * dt);
  std::vector<SpectralPeak> peaks;
  for (size_t k = 1; k < nb; ++k) {
    if (!(mag[k] > mag[k - 1] && mag[k] >= mag[k + 1])) continue;
    const double f = static_cast<double>(k) * df;
    if (f < f_min || f > f_max) continue;
    const double a = std::log(mag[k - 1]), b = std::log(mag[k]), c = std::log(mag[k + 1]);
    const double den = a - 2 * b + c;
    const double delta = den != 0 ? 0.5 * (a - c) / den : 0.0;
    peaks.push_back({(static_cast<double>(k) + delta) * df, std::exp(b - 0.25 * (a - c) * delta)});
  }
  std::sort(peaks.begin(), peaks.end(), [](auto& p, auto& q) { return p.magnitude > q.magnitude; });
  if (peaks.size() > static_cast<size_t>(n_peaks)) peaks.resize(n_peaks);
  std::sort(peaks.begin(), peaks.end(), [](auto& p, auto& q) { return p.frequency < q.frequency; });
  return peaks;
}

}  // namespace ryudo::verification
