#pragma once
// Checks of a case that involve more than one key, run by CaseFile::parse before any work (so `ryudo
// info`, `schema --check`, `run` and `resume` refuse the same cases with exit 2): a run name that would
// leave --out, keys that must be positive, the keys each contact law needs, a crest window backwards
// or outside the model, a modifier naming a pile that does not exist, two materials in one region,
// and the unit-slip hints that compare a material's keys with each other (σ_ini against γ_t × depth,
// G against K and τ_max, K_s against K_n).
#include "io/case.hpp"

namespace ryudo::io {

struct Geometry;

void check_case(const CaseFile& c);

// The depth-dependent checks with the model's geometry (the crest window inside the model, σ_ini
// against γ_t × depth at the layer's mid-depth, region names of modifiers).
void check_case_geometry(const CaseFile& c, const Geometry& g);

}  // namespace ryudo::io
