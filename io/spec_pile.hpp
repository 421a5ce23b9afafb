#pragma once
// The [piles.<name>] tables of a validated case as typed keys (io::CaseFile has checked each against the schema:
// type, unit, range), in file order, read once. coupling::read_piles turns them into the run's pile specs (the
// beam::Section from D_m, t_m, spacing_m or I, A, Z; the steel grade) and checks them against the geometry.
#include <optional>
#include <string>
#include <vector>

#include "core/vec2.hpp"
#include "io/case.hpp"

namespace ryudo::io {

struct PileKeys {
  std::string name;                 // the <name> of [piles.<name>]
  std::vector<Vec2> axis;           // head first
  double proxy_radius_m = 0, E_Pa = 0, density_kg_per_m3 = 0, head_load_N_per_m = 0, trench_fill_radius = 0;
  long elements = 0;
  std::string head, tip, install, grade;
  double spacing_m = 1.0;           // of a pipe (D_m, t_m) along the wall
  std::optional<double> D_m, t_m, I_m4_per_m, A_m2_per_m, Z_m3_per_m;
  std::optional<double> interface_friction_deg;  // absent: the soil's own friction
};

std::vector<PileKeys> read_pile_keys(const CaseFile& cs);

}  // namespace ryudo::io
