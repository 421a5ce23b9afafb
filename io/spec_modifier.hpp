#pragma once
// The [modifiers.<name>] tables of a validated case as typed keys, in file order: the keys the pile extension's
// scale_stiffness and bond modifiers, the improve zones (coupling/improve.cpp) and the slip's improved-ground list
// read (coupling/piles.cpp, verification/slip). io::CaseFile has checked each key against the schema (type, unit,
// range); the checks of one key against another and against the geometry are the readers' (errors name the key
// through CaseFile::fail).
#include <optional>
#include <string>
#include <vector>

#include "core/vec2.hpp"
#include "io/case.hpp"

namespace ryudo::io {

struct ModifierKeys {
  std::string name, kind;
  std::optional<bool> enabled;           // absent: on
  std::string group, pile;               // "": none
  bool group_given = false;
  // scale_stiffness and bond (not read for an improve modifier)
  double band_m = 0, depth_m = -1, factor = 1;  // depth −1: the pile length
  bool include_pile = true;                // every kind
  std::optional<double> bond_tensile_Pa, bond_shear_Pa, bond_kn_N_per_m, bond_ks_N_per_m;  // bond and improve
  std::string pile_bond;                                                                     // bond only
  // improve (not read for the other kinds): the zone (polygon, or group above), the material its discs take,
  // the improved share of the zone and its walls
  std::optional<std::vector<Vec2>> polygon;
  std::optional<std::string> material;
  std::optional<double> area_ratio, wall_width_m;
  std::string pattern;                     // "": the whole zone
  // The keys given on the table that another kind reads (an improve key on a bond or scale_stiffness modifier,
  // a bond/scale_stiffness key on an improve modifier), in the order of kImproveOnlyKeys / kPileModifierKeys.
  std::vector<std::string> other_kind_keys;
};

// The keys only an improve modifier reads, and the bond and scale_stiffness keys an improve modifier refuses.
inline constexpr const char* kImproveOnlyKeys[] = {"polygon", "material", "area_ratio", "pattern", "wall_width_m"};
inline constexpr const char* kPileModifierKeys[] = {"pile", "band_m", "depth_m", "factor", "pile_bond"};

std::vector<ModifierKeys> read_modifier_keys(const CaseFile& cs);

}  // namespace ryudo::io
