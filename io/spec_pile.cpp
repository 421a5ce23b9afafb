#include "io/spec_pile.hpp"

namespace ryudo::io {

std::vector<PileKeys> read_pile_keys(const CaseFile& cs) {
  std::vector<PileKeys> v;
  for (const auto& name : cs.table_names("piles")) {
    const std::string k = "piles." + name + ".";
    auto opt = [&](const char* key) -> std::optional<double> {
      if (cs.has(k + key)) return cs.num(k + key);
      return std::nullopt;
    };
    PileKeys p;
    p.name = name;
    p.axis = cs.points(k + "axis");
    p.proxy_radius_m = cs.num(k + "proxy_radius_m");
    p.E_Pa = cs.num(k + "E_Pa");
    p.density_kg_per_m3 = cs.num(k + "density_kg_per_m3");
    p.elements = cs.integer(k + "elements");
    p.head = cs.str(k + "head");
    p.tip = cs.str(k + "tip");
    p.head_load_N_per_m = cs.num(k + "head_load_N_per_m");
    p.grade = cs.str(k + "grade");
    p.trench_fill_radius = cs.num(k + "trench_fill_radius");
    p.install = cs.str(k + "install");
    p.D_m = opt("D_m");
    p.t_m = opt("t_m");
    p.spacing_m = cs.num(k + "spacing_m", 1.0);
    p.I_m4_per_m = opt("I_m4_per_m");
    p.A_m2_per_m = opt("A_m2_per_m");
    p.Z_m3_per_m = opt("Z_m3_per_m");
    p.interface_friction_deg = opt("interface_friction_deg");
    v.push_back(std::move(p));
  }
  return v;
}

}  // namespace ryudo::io
