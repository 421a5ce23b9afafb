#pragma once
// The prescribed base motion of the shake stage: acceleration, velocity and displacement of the
// base (and side walls) as functions of time, sampled on a uniform grid and interpolated.
#include <string>
#include <vector>

namespace ryudo::coupling {

struct BaseMotion {
  double dt = 0;                 // grid step (s)
  std::vector<double> acc, vel, disp;  // m/s², m/s, m on the grid t = k dt
  std::string description;       // provenance, one line
  std::string provenance_json;   // for a file motion: io::to_json of its provenance
  // provenance fields for summary.json
  std::string file;              // "" for a sine
  double window_start_s = 0, scale = 1;
  int polarity = 1;
  bool stand_in = false;
  double duration() const { return acc.empty() ? 0 : dt * static_cast<double>(acc.size() - 1); }
  double pga() const;
  double acc_at(double t) const { return interp(acc, t); }
  double vel_at(double t) const { return interp(vel, t); }
  double disp_at(double t) const { return interp(disp, t); }

 private:
  double interp(const std::vector<double>& v, double t) const;
};

// A sine of amplitude A (m/s²) and frequency f (Hz) for `duration` seconds, with a half-cycle
// cosine taper at each end, integrated (trapezoid) to velocity and displacement.
BaseMotion sine_motion(double amplitude, double frequency, double duration, double grid_dt);

// Integrates an acceleration history to velocity and displacement (trapezoid).
void integrate(BaseMotion& m);

}  // namespace ryudo::coupling
