#pragma once
// Linear SDOF response and response spectra by the Nigam–Jennings (1969) exact recursion for an
// acceleration that is linear within each step (theory.md §7):
//   ü + 2ζω u̇ + ω² u = −a_g(t),   [u, u̇]_{i+1} = A [u, u̇]_i + B [a_i, a_{i+1}]
// The published spectrum is the pseudo-spectral acceleration PSA = ω² S_d (S_d = max|u|); the peak
// absolute acceleration S_a = max|ü + a_g| = max|2ζω u̇ + ω² u| is a separate quantity.
#include <filesystem>
#include <string>
#include <vector>

namespace ryudo::io {

// Periods a response spectrum is computed for (s): outside, the Nigam–Jennings coefficients overflow
// (ω² for T → 0) or cancel to noise (1/ω³ for T → ∞); refused with the range.
inline constexpr double kMinPeriod = 1e-4, kMaxPeriod = 100.0;


// The step matrices of theory.md §7 for one (period, damping, dt).
struct NigamJennings {
  double a11, a12, a21, a22, b11, b12, b21, b22;
  double omega, zeta;
  NigamJennings(double period_s, double damping, double dt);
};

// Full response histories (relative displacement m, relative velocity m/s, absolute accel m/s²).
struct SdofHistory {
  std::vector<double> u, v, a_abs;
};
SdofHistory sdof_response(const std::vector<double>& acc, double dt, double period_s, double damping);

struct SpectrumPoint {
  double period_s = 0;
  double sd_m = 0;            // max |u|
  double sv_m_per_s = 0;      // max |u̇| (relative velocity)
  double psa_m_per_s2 = 0;    // ω² S_d
  double sa_abs_m_per_s2 = 0; // max |ü_abs|
};
SpectrumPoint spectrum_point(const std::vector<double>& acc, double dt, double period_s, double damping);
std::vector<SpectrumPoint> response_spectrum(const std::vector<double>& acc, double dt,
                                             const std::vector<double>& periods_s, double damping);

// RotD50 of PSA (Boore 2010): for each period, the median over rotation angles 0, 1, …, 179° of
// ω² max|u1 cos θ + u2 sin θ| (u1, u2 the responses of the two horizontal components, which must
// have the same dt; the shorter length is used). `angles` sets the number of angles in [0°, 180°).
std::vector<double> rotd50_psa(const std::vector<double>& acc1, const std::vector<double>& acc2,
                               double dt, const std::vector<double>& periods_s, double damping,
                               int angles = 180);

// n log-spaced periods from t_min to t_max inclusive.
std::vector<double> log_periods(double t_min_s = 0.01, double t_max_s = 10.0, int n = 121);
// The spectrum CSV: period_s, psa_m_per_s2, psa_g, sd_m, sv_m_per_s, sa_abs_m_per_s2
// (comment lines first, each starting with '#').
std::string spectrum_csv(const std::vector<SpectrumPoint>& s, double damping,
                         const std::string& comment_lines = "");

// The Python figure script for spectra: <source tree>/tools/fig_spectra.py.
std::filesystem::path fig_spectra_script();

}  // namespace ryudo::io
