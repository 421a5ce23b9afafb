#pragma once
// The section a circular-slip analysis works on, as plain data (no file reading here).
//
// Layers are polygons (vertex lists in m, either orientation, not self-intersecting, not
// overlapping) with a total unit weight γ (N/m³), a friction angle φ (rad) and a cohesion c (Pa).
// Pore pressure is hydrostatic below the water table polyline (u = γ_w·(y_wt(x) − y), ≥ 0;
// the table is extended level beyond its end points). Free river water (an explicit polygon,
// or by default the space between the ground and a water table above it) has weight γ_w and
// no strength, so its pressure on the submerged slope enters the moment sums (decisions.md G).
// Excess pore pressure for Fs(Δu) (theory.md §8.2), per slice base, in this order:
//   1. Section::excess_pressure, when set: Δu = f(base point, layer, σ'_v) in Pa;
//   2. Layer::du_ratio ≥ 0 (L_u): Δu = L_u·σ'_v below the water table;
//   3. Layer::R_L > 0 (liquefiable, below the water table): F_L = R_L / L with
//      L = r_d·k_hL·σ_v/σ'_v, r_d = 1 − 0.015 z (z: depth below the ground surface, m), and
//      L_u = 1 for F_L ≤ 1, F_L^−7 for F_L > 1 (theory.md §8.2 CHOICE, decisions.md G);
//   4. otherwise Δu = 0.
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "core/vec2.hpp"

namespace ryudo::slip {

struct Layer {
  std::string name;
  std::vector<Vec2> polygon;  // m, outer loop
  std::vector<std::vector<Vec2>> holes;  // inner loops, if any (even-odd rule)
  double unit_weight = std::numeric_limits<double>::quiet_NaN();  // γ_t, N/m³
  double phi = std::numeric_limits<double>::quiet_NaN();          // rad
  double c = std::numeric_limits<double>::quiet_NaN();            // Pa
  double du_ratio = -1;  // L_u (Δu = L_u·σ'_v below the water table); < 0: not given
  double R_L = 0;        // cyclic resistance ratio R_L(20) (c_w = 1); 0: not liquefiable
};

// Δu (Pa) at a slice base point in `layer`, given the effective vertical stress σ'_v (Pa) there.
using ExcessPressureFn = std::function<double(Vec2 base, const Layer& layer, double sigma_v_eff)>;

// A line no slip surface may cross (a sheet pile, a wall): circles that cut it are rejected.
struct Barrier {
  std::string name;
  std::vector<Vec2> line;  // polyline, m
  bool wall = false;       // a rigid wall of the DEM section (not a beam): see apply_structures
};

// Which structures a slip surface may cross (docs/slip.md, "Countermeasures"):
//   "walls" (default): walls (Barrier::wall, e.g. the sheet pile, a rigid wall in the DEM) are
//            barriers; piles stay Section::structures (crossed, not counted, reported);
//   "ignore": every structure may be crossed and counts for nothing (the lower bound);
//   "barrier": no structure may be crossed (the upper bound: a pile of unlimited strength).
// apply_structures(section, mode) moves the structures accordingly (declared below).

struct Section {
  std::string name;    // used in messages (a file name or a case name)
  std::vector<Layer> layers;
  std::vector<Vec2> water_table;        // polyline (x increasing); empty: dry section
  double unit_weight_water = 9.81e3;    // γ_w, N/m³
  std::vector<Vec2> river_water;        // polygon of free water; empty: see free_water_from_table
  // With no river_water polygon: free water fills every column from the soil surface up to the
  // water table where the table lies above the ground (the river channel).
  bool free_water_from_table = true;
  double kh_liquefaction = 0.18;        // k_h used for F_L (decisions.md G)
  ExcessPressureFn excess_pressure;     // optional
  std::vector<Barrier> barriers;        // optional
  // Structures the slip does not count (a pile, a sheet pile): circles may cross them and get no
  // resisting force from them; a result names the ones its slip surface crosses (crossings()).
  // Moving them into `barriers` gives the other bound (no circle may cross them).
  std::vector<Barrier> structures;
  // Layers that are ground improvement (e.g. DMM): counted with their own c, φ like any layer;
  // listed so that a result can say whether its slip surface cuts the improved ground.
  std::vector<std::string> improved;
};

// Throws ryudo::InputError naming the section, the layer and what is wrong (a layer without
// strength or unit weight, a degenerate polygon, a water table not increasing in x, ...).
void validate(const Section& s);

// Moves s.structures into s.barriers by `mode` (see Barrier); throws InputError for another mode.
void apply_structures(Section& s, const std::string& mode);

// Signed area (m², positive counter-clockwise).
double signed_area(const std::vector<Vec2>& poly);

}  // namespace ryudo::slip
