#pragma once
// The [modifiers.<name>] tables of a validated case as typed keys, in file order: the keys the pile extension's
// scale_stiffness and bond modifiers and the slip's improved-ground list read (coupling/piles.cpp, verification/slip).
// An improve modifier carries its kind, enabled and group here; its zone keys are read by coupling/improve.cpp.
#include <optional>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace ryudo::io {

struct ModifierKeys {
  std::string name, kind;
  std::optional<bool> enabled;           // absent: on
  std::string group, pile;               // "": none
  bool group_given = false;
  // scale_stiffness and bond (not read for an improve modifier)
  double band_m = 0, depth_m = -1, factor = 1;  // depth −1: the pile length
  bool include_pile = true;
  std::optional<double> bond_tensile_Pa, bond_shear_Pa, bond_kn_N_per_m, bond_ks_N_per_m;  // bond only
  std::string pile_bond;                                                                     // bond only
};

std::vector<ModifierKeys> read_modifier_keys(const CaseFile& cs);

}  // namespace ryudo::io
