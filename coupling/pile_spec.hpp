#pragma once
// A pile of a case as a typed spec ([piles.<name>]), read once when the run is planned (Plan::piles,
// coupling/plan.cpp) and validated against the geometry there, before any work.
#include <string>
#include <vector>

#include "beam/section.hpp"
#include "beam/steel.hpp"
#include "core/vec2.hpp"

namespace ryudo::coupling {

struct Plan;

struct PileSpec {
  std::string name;
  std::vector<Vec2> axis;        // head first
  double proxy_radius = 0;       // m
  double E = 0, density = 7850;
  // Per metre of wall (pile_section): A = 0 when not given (the beam then takes a solid wall of the
  // proxy width for its axial stiffness and mass, and the steel check counts bending alone); Z = 0: no
  // steel check.
  beam::Section section;
  int elements = 0;              // 0: one element per proxy spacing
  bool head_fixed = false;       // head rotation held
  std::string tip = "free";      // free (axial support only), pinned, fixed
  double head_load = 0;          // N/m, +x, at the head node
  beam::Grade grade = beam::Grade::SKY400;
  double trench_fill_radius = 0.3;  // smallest fill disc / R̄ of the soil (0: the slot stays open); install = "slot" only
  // "packed": the proxies are fixed discs while the soil is packed (radius expansion) and settled, so the
  // soil is packed around the pile and no disc is absorbed; "slot": the proxies are placed in the settled
  // soil, the overlapping discs absorbed and the slot filled (trench_fill_radius)
  std::string install = "slot";
};

// The pile specs of a case, validated against the plan's geometry and materials (coupling/piles.cpp).
std::vector<PileSpec> read_piles(const Plan& plan);

}  // namespace ryudo::coupling
