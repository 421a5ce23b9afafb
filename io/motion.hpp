#pragma once
// Ground motions: readers for the accelerogram formats in shared/data/ground_motions, summary
// measures (PGA, Arias intensity, D5-95, predominant frequency) and the processing chain that turns
// a record into the base motion of a shake stage (window, mean removal, baseline correction,
// scaling, polarity) with its provenance.
//
// Formats (docs/motions.md has examples):
//   at2       PEER AT2, 4 header lines. Line 4 holds NPTS and DT, either "NPTS=  5372, DT= .0100 SEC"
//             (new) or "4096    0.0100    NPTS, DT" (old). Values in free format, or in fixed
//             10-character fields when the header names a Fortran format such as 8F10.5.
//             Units from line 3 ("UNITS OF G", "(g)", "CM/S/S").
//   eqsig     line 1 a name, line 2 "NPTS dt", then one value a line; units are not in the file.
//   deepsoil  line 1 "NPTS dt", then "time accel" pairs (accel in g unless stated otherwise).
//   csv       "# key = value" comment lines (units, dt, component), an optional header row, then
//             either "time,accel[,...]" rows or one accel value a row (dt from the dt key).
//             Units from the units key or the accel column suffix (_m_per_s2, _gal, _g).
// Every check failure throws ryudo::InputError (exit 2) naming the file, the line, what was found
// and what was expected.
#include <filesystem>
#include <string>
#include <vector>

namespace ryudo::io {

inline constexpr double kGravity = 9.80665;  // m/s², the standard gravity used for g <-> m/s²
// Size guards: the smallest time step a record may have, the most samples a record (or a resampled
// motion) may hold (8 bytes each: 80 MB), the fewest samples a processed window may have.
inline constexpr double kMinMotionDt = 1e-5;              // s
inline constexpr unsigned long kMaxMotionSamples = 10'000'000;
inline constexpr unsigned long kMinMotionSamples = 32;
inline constexpr unsigned long kMaxMotionFileBytes = 256UL << 20;  // a motion file larger than this is refused

// A record as read: uniform dt, acceleration in m/s².
struct MotionRecord {
  std::filesystem::path file;
  std::string format;      // at2 | eqsig | deepsoil | csv
  std::string units;       // the file's units: m/s2 | gal | g
  std::string component;   // header line naming the station/component (or the name line)
  double dt = 0;           // s
  std::vector<double> acc; // m/s²
  double duration() const { return acc.empty() ? 0.0 : dt * double(acc.size() - 1); }
};

// format: "auto" | at2 | eqsig | deepsoil | csv; units: "auto" (the file's) | m/s2 | gal | g.
// The units are checked against the magnitude: a PGA outside 1e-3..50 m/s² is refused with a hint.
MotionRecord read_motion(const std::filesystem::path& file, const std::string& format = "auto",
                         const std::string& units = "auto");
// Parses text as if read from `file` (for tests and in-memory use).
MotionRecord parse_motion(const std::string& text, const std::filesystem::path& file,
                          const std::string& format = "auto", const std::string& units = "auto");
// Unit factor to m/s²; throws InputError for an unknown name (accepts m/s2, m/s^2, m/s², mps2, gal,
// cm/s2, g).
double units_to_m_per_s2(const std::string& units, const std::string& file = "");
std::string canonical_units(const std::string& units, const std::string& file = "");

// Summary measures of an acceleration series (m/s², uniform dt). Times are index-based (t_i = i dt).
struct MotionStats {
  double dt = 0, duration_s = 0;
  size_t npts = 0;
  double pga_m_per_s2 = 0;     // max |a|
  double pga_signed = 0;       // the sample with max |a| (sign kept)
  double t_pga_s = 0;
  double pgv_m_per_s = 0, pgd_m = 0;  // from the trapezoidal integrals of a (no correction)
  double arias_m_per_s = 0;    // I_a = π/(2g) ∫ a² dt
  double t5_s = 0, t95_s = 0, d5_95_s = 0;
  double f_peak_raw_hz = 0;    // frequency of the largest Fourier amplitude (DFT bins k/(N dt))
  double f_peak_smooth_hz = 0; // the same after a 0.2 Hz wide moving average of the amplitude
};
MotionStats motion_stats(const std::vector<double>& acc, double dt);
// Fourier amplitude |Σ a_i e^{-2πi k i / N}| dt of the N-point DFT at the bins k = 0..kmax (amp[0] = 0),
// by FFT (Bluestein's chirp transform with GSL's radix-2 FFT): O(N log N) for any N.
std::vector<double> fourier_amplitude(const std::vector<double>& acc, double dt, size_t kmax);
// Cumulative Arias intensity at each sample (m/s), trapezoidal.
std::vector<double> cumulative_arias(const std::vector<double>& acc, double dt);
// Start index of the window of n_window samples with the largest Arias intensity.
size_t max_arias_window_start(const std::vector<double>& acc, double dt, size_t n_window);

// What the shake stage asks for.
struct MotionSpec {
  std::filesystem::path file;
  std::string format = "auto";
  std::string units = "auto";
  double window_s = 25;                // s; 0 = whole record
  double window_start_s = -1;          // s; -1 = the window of maximum Arias intensity
  double scale_to_pga_m_per_s2 = 0;    // 0 = no scaling to a target peak
  double scale = 1;                    // plain factor (used when scale_to_pga_m_per_s2 == 0)
  int polarity = +1;                   // +1 or -1
  std::string baseline = "cubic";      // "cubic" | "none"
  double taper_s = 1.0;                // s; cosine taper length at each end of the window (cubic)
};

// Where a processed motion came from and what was done to it; written into results summaries.
struct MotionProvenance {
  std::string file, format, units, component;
  double source_dt_s = 0, source_duration_s = 0;
  size_t source_npts = 0;
  double source_pga_m_per_s2 = 0, source_pga_signed_m_per_s2 = 0;
  double window_start_s = 0, window_length_s = 0;
  std::string window_rule;             // "max_arias" | "given" | "whole_record"
  double window_arias_fraction = 0;    // Arias of the window / Arias of the record
  std::string baseline;
  double taper_s = 0;
  double drift_fit_c2 = 0, drift_fit_c3 = 0;  // displacement fit c2 t² + c3 t³ (m/s², m/s³)
  double residual_end_velocity_after_fit_m_per_s = 0, residual_end_displacement_after_fit_m = 0;
  double end_closure_peak_m_per_s2 = 0;        // peak of the end-condition correction
  double scale_factor = 1;
  std::string scale_rule;              // "target_pga" | "factor"
  double target_pga_m_per_s2 = 0;
  int polarity = 1;
  double pga_m_per_s2 = 0, pga_signed_m_per_s2 = 0, t_pga_s = 0;  // of the processed motion
  double pgv_m_per_s = 0, pgd_m = 0;
  double residual_end_velocity_m_per_s = 0, residual_end_displacement_m = 0;
  bool stand_in = false;               // set by the caller: the record stands in for another
  std::string stand_in_for;            // what it stands in for
};
// A flat JSON object (unit-suffixed keys), e.g. for summary.json under "motion".
std::string to_json(const MotionProvenance& p, int indent = 2);
// "# key = value" lines (for CSV headers and logs).
std::string to_comment_lines(const MotionProvenance& p);

// A processed base motion: uniform dt, t_i = i dt from 0 to duration(); a is piecewise linear, v and d
// are its exact integrals (v trapezoidal, d with the linear-acceleration rule), starting from rest.
class ProcessedMotion {
 public:
  double dt = 0;
  std::vector<double> acc, vel, disp;  // m/s², m/s, m
  MotionProvenance provenance;

  size_t size() const { return acc.size(); }
  double duration() const { return acc.empty() ? 0.0 : dt * double(acc.size() - 1); }
  // Values at any t: exact for the piecewise-linear acceleration; before 0 at rest, after the end
  // a = 0 and v, d held at their end values (≈ 0 after baseline correction).
  double accel_at(double t) const;
  double vel_at(double t) const;
  double disp_at(double t) const;
  // Samples at t = 0, step, 2 step, ... up to duration() (resampling to the DEM step).
  std::vector<double> resample_accel(double step) const;
};

ProcessedMotion process_motion(const MotionSpec& spec);
// The same chain on a record already read (spec.file/format/units are then only recorded).
ProcessedMotion process_record(const MotionRecord& rec, const MotionSpec& spec);
// Integrates a piecewise-linear acceleration from rest (v trapezoidal; d linear-acceleration rule).
void integrate_motion(const std::vector<double>& acc, double dt, std::vector<double>& vel,
                      std::vector<double>& disp);

// CSV of a processed motion: provenance comment lines, then time_s,accel_m_per_s2,vel_m_per_s,disp_m.
// Readable back by read_motion (format csv).
std::string motion_csv(const ProcessedMotion& m);

}  // namespace ryudo::io
