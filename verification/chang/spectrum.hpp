#pragma once
// Peak frequencies of a sampled signal: mean removed, Hann window, zero-padded ×pad (GSL mixed-
// radix FFT), local maxima of |X| refined by a parabola through the log magnitudes of the peak
// bin and its neighbours.
#include <vector>

namespace ryudo::verification {

struct SpectralPeak {
  double frequency = 0;  // Hz
  double magnitude = 0;
};

// The n_peaks largest local maxima with frequency in [f_min, f_max], sorted by frequency.
std::vector<SpectralPeak> spectral_peaks(const std::vector<double>& signal, double dt, int n_peaks,
                                         double f_min, double f_max, int pad = 8);

}  // namespace ryudo::verification
