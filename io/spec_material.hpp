#pragma once
// The materials of a case as typed specs, read once from the validated case (io::CaseFile: every
// key checked against the schema with its file, line, unit and range) in file order. The plan, the
// stages and the law factory take these; no module looks a material key up by string.
#include <optional>
#include <string>
#include <vector>

#include "io/case.hpp"

namespace ryudo::io {

struct MaterialSpec {
  std::string name, group, law;           // law: linear | hooke_bench | iwan_sand | iwan_clay | iwan_dry | bonded
  std::string where;                      // "materials.<name>" (errors, the law factory's context)
  double unit_weight = 0;                 // γ_t, N/m³
  double radius = 0, r_lo = 0, r_hi = 0;  // R̄ (m) and the radius range as fractions of R̄
  double porosity = 0;
  double kn = 0;                          // N/m
  std::optional<double> ks;               // N/m; absent: kn
  double friction_deg = 0, damping_ratio = 0, rolling_friction = 0;
  long priority = 0;
  // options whose only value today is the default (checked by the plan)
  std::string initial_shear, sigma_ini_source;
  // the effective-stress law (law = iwan_*): the numbers given (absent: the law's default) and options
  std::optional<double> G, K, K_pp, tau_max, sigma_ini, alpha, beta, iwan_elements, r_min, tan_phi_max, gamma_tv,
      contact_G_factor;
  bool kn_given = false, friction_given = false;
  std::string iwan, m_v, energy, clay_area, contact_area, shear_update, eq10_energy;
  bool negative_u = false, shear_cap = false;
  // the circular-slip method's strength (ryudo slip, the run's slip block; absent: not given) and R_L20
  std::optional<double> phi_deg, c_Pa, R_L20;
  // law = bonded: the bonds made at the end of settling (absent: the material's kn; unbreakable)
  std::optional<double> bond_kn, bond_ks, bond_tensile, bond_shear;
};

// Every [materials.<name>] of the case, in file order.
std::vector<MaterialSpec> read_materials(const CaseFile& cs);

}  // namespace ryudo::io
