#pragma once
// The 16 motion files of shared/data/ground_motions with the figures their PROVENANCE.md states
// (dt, NPTS, PGA in gal with its sign where stated, time of the PGA, D5-95, frequency of the largest
// raw Fourier amplitude). These are the references of the reader checks; units = the case's units
// where the file states none (eqsig: m/s², from its PROVENANCE).
#include <string>
#include <vector>

namespace ryudo::verification {

struct MotionRef {
  const char* path;        // relative to shared/data/ground_motions
  const char* units;       // "auto" or the units the case gives
  double dt_s;
  long npts;
  double pga_gal;          // PROVENANCE's gal figure
  int sign;                // +1 / -1, 0 where PROVENANCE does not state it
  double t_pga_s;
  double d5_95_s;
  double f_fas_raw_hz;
};

inline const std::vector<MotionRef>& motion_refs() {
  static const std::vector<MotionRef> r = {
      {"chino_hills_2008/RSN8883_14383980_13849090.AT2", "auto", 0.005, 16396, 93.8, +1, 28.04, 12.4, 5.66},
      {"chino_hills_2008/RSN8883_14383980_13849360.AT2", "auto", 0.005, 16396, 156.7, -1, 27.91, 7.2, 2.75},
      {"chino_hills_2008/RSN8884_14383980_13873090.AT2", "auto", 0.005, 16596, 255.5, 0, 28.62, 7.2, 2.80},
      {"chino_hills_2008/RSN8884_14383980_13873360.AT2", "auto", 0.005, 16596, 128.3, 0, 28.48, 11.2, 1.01},
      {"el_centro_1940/elCentro.AT2", "auto", 0.02, 1559, 312.7, -1, 2.02, 23.8, 2.15},
      {"el_centro_1940/RSN6_IMPVALL.I_I-ELC180.AT2", "auto", 0.01, 5372, 275.4, -1, 2.18, 24.2, 1.47},
      {"kobe_1995/NIS090.AT2", "auto", 0.01, 4096, 493.0, -1, 7.09, 11.2, 1.37},
      {"kocaeli_1999/RSN1162_KOCAELI_GYN000.AT2", "auto", 0.005, 5096, 134.7, +1, 6.75, 11.4, 4.55},
      {"kocaeli_1999/RSN1162_KOCAELI_GYN090.AT2", "auto", 0.005, 5096, 117.6, +1, 6.88, 10.4, 2.67},
      {"loma_prieta_1989/RSN738_LOMAP_NAS180.AT2", "auto", 0.005, 5919, 263.1, -1, 12.18, 5.0, 0.95},
      {"loma_prieta_1989/RSN738_LOMAP_NAS270.AT2", "auto", 0.005, 5916, 205.3, -1, 11.71, 5.5, 1.52},
      {"northridge_1994/Rinaldi318.AT2", "auto", 0.01, 1991, 463.2, +1, 4.22, 9.1, 3.27},
      {"northridge_1994/RSN1084_NORTHR_SCS052.AT2", "auto", 0.005, 8773, 611.0, +1, 4.71, 15.1, 0.87},
      {"northridge_1994/RSN1084_NORTHR_SCS142.AT2", "auto", 0.005, 8773, 905.6, -1, 7.00, 7.5, 0.64},
      {"chi_chi_1999_deepsoil_input/ChiChi.txt", "auto", 0.005, 11800, 179.3, +1, 17.88, 24.9, 0.70},
      {"eqsig_test_motion/test_motion_dt0p01.txt", "m/s2", 0.01, 4684, 141.0, -1, 14.05, 21.0, 0.49},
  };
  return r;
}

// The reader tolerance on the PGA: 0.5 % of PROVENANCE's gal figure (issue 7).
inline constexpr double kPgaRelTol = 5e-3;

}  // namespace ryudo::verification
