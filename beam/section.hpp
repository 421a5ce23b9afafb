#pragma once
// Pile sections: a steel pipe from D and t (one pile), piles at a spacing converted to per metre of
// wall (the 2-D plane-strain model works per metre), or per-metre values given directly (the
// paper's Table 6). Z = I/(D/2) throughout.
#include <string>

namespace ryudo::beam {

struct Section {
  double A = 0;  // m² (per pile) or m²/m (per metre of wall)
  double I = 0;  // m⁴ or m⁴/m
  double Z = 0;  // m³ or m³/m (elastic section modulus)
  double D = 0;  // outer diameter, m (0 where not known)
  bool per_metre = false;
  std::string label;
};

// One plain steel pipe: A = π/4 (D² − d²), I = π/64 (D⁴ − d⁴), Z = I/(D/2), d = D − 2t.
// `where` names the input in errors: "--" for command-line options (--t), else a prefix
// ("piles[0]" → piles[0].t). D > 0, 0 < t ≤ D/2.
Section pipe_section(double D, double t, const std::string& where = "section");
// Piles at a centre-to-centre spacing (m) → per metre of wall: A, I, Z divided by the spacing.
Section per_metre(const Section& pile, double spacing, const std::string& where = "section");
// Per-metre values given directly; Z from I and D when Z ≤ 0 is passed (Z = I/(D/2)).
Section per_metre_values(double A, double I, double D, double Z = 0, const std::string& where = "section");
// Direct A and Z (the pile-check command's --A --Z).
Section section_AZ(double A, double Z, const std::string& where = "section");

// The paper's Table 5 (Chang comparison) and Table 6 (Naka-gawa pipe pile), per metre.
constexpr double kSteelE = 2.06e11;        // Pa
constexpr double kSteelDensity = 7850.0;   // kg/m³
Section table6_section();  // A = 5.79e-2 m²/m, I = 5.69e-3 m⁴/m, D = 1.0 m, Z = 1.138e-2 m³/m
constexpr double kTable5_I = 1.49e-4;      // m⁴/m
constexpr double kTable5_EI = kSteelE * kTable5_I;  // 3.0694e7 N·m²/m

}  // namespace ryudo::beam
