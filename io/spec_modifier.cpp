#include "io/spec_modifier.hpp"

namespace ryudo::io {

std::vector<ModifierKeys> read_modifier_keys(const CaseFile& cs) {
  std::vector<ModifierKeys> v;
  for (const auto& name : cs.table_names("modifiers")) {
    const std::string k = "modifiers." + name + ".";
    auto opt = [&](const char* key) -> std::optional<double> {
      if (cs.has(k + key)) return cs.num(k + key);
      return std::nullopt;
    };
    ModifierKeys m;
    m.name = name;
    m.kind = cs.str(k + "kind");
    if (cs.has(k + "enabled")) m.enabled = cs.flag(k + "enabled");
    m.group_given = cs.has(k + "group");
    m.group = cs.str(k + "group");
    m.include_pile = cs.flag(k + "include_pile");
    const bool improve = m.kind == "improve";
    for (const char* key : improve ? kPileModifierKeys : kImproveOnlyKeys)
      if (cs.has(k + key)) m.other_kind_keys.push_back(key);
    if (!improve) {
      m.pile = cs.str(k + "pile");
      m.band_m = cs.num(k + "band_m", 0.0);
      m.depth_m = cs.num(k + "depth_m", -1.0);
      m.factor = cs.num(k + "factor");
      if (m.kind == "bond") m.pile_bond = cs.str(k + "pile_bond");
    }
    if (m.kind == "bond" || improve) {
      m.bond_tensile_Pa = opt("bond_tensile_Pa");
      m.bond_shear_Pa = opt("bond_shear_Pa");
      m.bond_kn_N_per_m = opt("bond_kn_N_per_m");
      m.bond_ks_N_per_m = opt("bond_ks_N_per_m");
    }
    if (improve) {
      if (cs.has(k + "polygon")) m.polygon = cs.points(k + "polygon");
      if (cs.has(k + "material")) m.material = cs.str(k + "material");
      m.area_ratio = opt("area_ratio");
      m.wall_width_m = opt("wall_width_m");
      if (cs.has(k + "pattern")) m.pattern = cs.str(k + "pattern");
    }
    v.push_back(std::move(m));
  }
  return v;
}

}  // namespace ryudo::io
