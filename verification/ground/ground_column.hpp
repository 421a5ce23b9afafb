#pragma once
// The in-situ check of a layer's ground (issue #20 item 6, docs/effective-stress.md §10.3): a settled
// column of the layer on a rigid rough base, shaken at small amplitude by a broadband motion; its
// surface/base transfer function against the first mode of a 1-D shear beam with the G(z) the law
// implies at the column's stresses.
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace ryudo::verification::ground {

// Natural frequencies [Hz] of a 1-D shear beam fixed at its base (z = H, depth from the free top
// z = 0), G(z) and ρ(z) given at n_el element mid-depths (G_of(z) callable through the vectors:
// G[i], rho[i] of element i, elements of equal length H/n_el from the top). Linear elements,
// consistent mass, the generalised symmetric eigenproblem (Eigen). Returns the lowest `modes`.
std::vector<double> shear_beam_frequencies(const std::vector<double>& G, const std::vector<double>& rho, double H,
                                           int modes = 3);

// A band-limited random acceleration [m/s²]: a flat amplitude spectrum between f_lo and f_hi with
// random phases (seeded), scaled to the root-mean-square `rms`, sampled at dt, length T, with
// 1 s cosine tapers at both ends.
std::vector<double> broadband_motion(double f_lo, double f_hi, double rms, double dt, double T, std::uint64_t seed);

// The H1 transfer-function estimate |S_xy/S_xx| of output y on input x (equal sampling dt) by Welch's
// method: Hann segments of `segment_s`, 50 % overlap. Returns (frequencies, |H|).
struct Spectrum {
  std::vector<double> f, H;
  double df = 0;
  int segments = 0;
};
Spectrum transfer_function(const std::vector<double>& x, const std::vector<double>& y, double dt, double segment_s);

// The complex H1 estimate S_xy(f)/S_xx(f) of output y on input x at the frequency f itself (not the nearest bin): the same
// Welch segments and Hann window as transfer_function, each segment's Fourier coefficient at f by a direct sum. With
// velocities, the ratio of two such values is the ratio of the displacements' complex amplitudes at f.
std::complex<double> transfer_at(const std::vector<double>& x, const std::vector<double>& y, double dt, double segment_s, double f);

// The frequency of the largest |H| in [f_lo, f_hi], refined by a parabola through the peak and its two
// neighbours (in bins); 0 if the band is empty.
double peak_frequency(const Spectrum& s, double f_lo, double f_hi);

}  // namespace ryudo::verification::ground
