#include "io/spec_material.hpp"

namespace ryudo::io {

std::vector<MaterialSpec> read_materials(const CaseFile& cs) {
  std::vector<MaterialSpec> out;
  for (const auto& name : cs.table_names("materials")) {
    const std::string k = "materials." + name + ".";
    auto opt = [&](const char* key) -> std::optional<double> {
      if (cs.has(k + key)) return cs.num(k + key);
      return std::nullopt;
    };
    MaterialSpec m;
    m.name = name;
    m.where = "materials." + name;
    m.group = cs.str(k + "group");
    m.law = cs.str(k + "law");
    m.unit_weight = cs.num(k + "unit_weight_N_per_m3");
    m.radius = cs.num(k + "radius_m");
    const auto rr = cs.nums(k + "radius_range");
    m.r_lo = rr[0];
    m.r_hi = rr[1];
    m.porosity = cs.num(k + "porosity");
    m.kn = cs.num(k + "kn_N_per_m");
    m.ks = opt("ks_N_per_m");
    m.friction_deg = cs.num(k + "friction_deg");
    m.damping_ratio = cs.num(k + "damping_ratio");
    m.rolling_friction = cs.num(k + "rolling_friction");
    m.priority = cs.integer(k + "priority");
    m.initial_shear = cs.str(k + "initial_shear");
    m.sigma_ini_source = cs.str(k + "sigma_ini_source");
    m.kn_given = cs.has(k + "kn_N_per_m");
    m.friction_given = cs.has(k + "friction_deg");
    m.G = opt("G_Pa");
    m.K = opt("K_Pa");
    m.K_pp = opt("K_pp_Pa");
    m.tau_max = opt("tau_max_Pa");
    m.sigma_ini = opt("sigma_ini_Pa");
    m.alpha = opt("alpha");
    m.beta = opt("beta");
    m.phi_deg = opt("phi_deg");
    m.c_Pa = opt("c_Pa");
    m.R_L20 = opt("R_L20");
    m.iwan_elements = opt("iwan_elements");
    m.r_min = opt("r_min");
    m.tan_phi_max = opt("tan_phi_max");
    m.gamma_tv = opt("gamma_tv");
    m.contact_G_factor = opt("contact_G_factor");
    m.iwan = cs.str(k + "iwan");
    m.m_v = cs.str(k + "m_v");
    m.energy = cs.str(k + "energy");
    m.clay_area = cs.str(k + "clay_area");
    m.contact_area = cs.str(k + "contact_area");
    m.shear_update = cs.str(k + "shear_update");
    m.eq10_energy = cs.str(k + "eq10_energy");
    m.negative_u = cs.flag(k + "negative_u");
    m.shear_cap = cs.flag(k + "shear_cap");
    m.bond_kn = opt("bond_kn_N_per_m");
    m.bond_ks = opt("bond_ks_N_per_m");
    m.bond_tensile = opt("bond_tensile_Pa");
    m.bond_shear = opt("bond_shear_Pa");
    // a bonded material's strengths: > 0, or left out (unbreakable); refused here, before any work (it was
    // found only when the bonds were made, at the end of settling)
    if (m.law == "bonded" && m.bond_tensile && !(*m.bond_tensile > 0))
      cs.fail(k + "bond_tensile_Pa", "0", "a tensile strength > 0 Pa (leave it out: unbreakable)");
    if (m.law == "bonded" && m.bond_shear && !(*m.bond_shear > 0))
      cs.fail(k + "bond_shear_Pa", "0", "a shear strength > 0 Pa (leave it out: unbreakable)");
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace ryudo::io
