#pragma once
// Sections built in code for the circular-slip verification and the side-by-side table:
// the reference slopes (closed forms, Taylor's chart, ACADS 1(a)) and the dike sections of
// sections.md (Yodo-gawa damaged and non-damaged, Naka-gawa existing) with the strengths of
// decisions.md G (sands φ = atan(τ_f/σ'_v), clays c = τ_f with φ = 0; Naka-gawa from Table 8).
#include <string>
#include <vector>

#include "slip/circular.hpp"

namespace ryudo::verification::slipref {

// A long planar slope at angle β (rad), dry, cohesionless, φ (rad), γ = 20 kN/m³: surface from
// (0, 0) to (1000 cos β·k, ...) i.e. y = x tan β for x in [0, 1000], base 100 m below the toe.
slip::Section infinite_slope(double beta, double phi);
// The circle through two points of that slope at distances s1 < s2 along the slope (m) from the
// toe, with sagitta (largest depth below the surface, measured normal to it) d (m).
slip::Circle shallow_circle(double beta, double s1, double s2, double d);

// A φ = 0 cut of height H = 10 m at angle β (rad) on a 20 m deep foundation of the same clay:
// ground at y = 20 for x < 50, face from (50, 20), crest at y = 30; c = 20 kPa, γ = 20 kN/m³.
slip::Section taylor_cut(double beta);
constexpr double kTaylorH = 10.0, kTaylorC = 20e3, kTaylorGamma = 20e3;

// ACADS referee slope EX1(a) (Giam & Donald 1989; geometry as in the Rocscience Slide
// verification manual, problem 1): surface (20, 25) → (30, 25) → (50, 35) → (70, 35), base
// y = 20; c' = 3.0 kPa, φ' = 19.6°, γ = 20.0 kN/m³, dry. Referee Fs = 1.00.
slip::Section acads_1a();
constexpr double kAcadsReferee = 1.00;

struct Dike {
  std::string name, description;
  slip::Section section;
  double H = 0;            // embankment height, m
  double crest_x = 0, crest_y = 0;  // crest centre, m
  slip::SearchOptions search;       // a centre box around the embankment
};
// sections.md §3.1, §3.2, §4.3 (existing, sheet pile as a barrier). `clay_phi` reads the
// Yodo-gawa clays with φ = atan(τ_f/σ'_v) = 38° instead of c = τ_f (the decisions.md switch).
Dike yodogawa_damaged(bool clay_phi = false);
Dike yodogawa_undamaged(bool clay_phi = false);
Dike nakagawa_existing();
std::vector<Dike> dikes();
// By name (yodogawa_damaged, yodogawa_undamaged, nakagawa_existing); throws InputError.
Dike dike(const std::string& name);

}  // namespace ryudo::verification::slipref
