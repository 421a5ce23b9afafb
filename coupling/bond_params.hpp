#pragma once
// The parallel-bond parameters of the region modifiers: a bond modifier (coupling/piles.cpp) and an improve zone
// (coupling/improve.cpp) build them the same way from their keys.
#include "dem/model.hpp"

namespace ryudo::coupling {

// bond_kn / bond_ks: the modifier's bond_kn_N_per_m / bond_ks_N_per_m as a contact stiffness (N/m), <= 0 when left
// out (bond kn: the host material's kn `host_kn`; bond ks: the bond kn); `radius`: the host material's radius_m
// (stiffness per bond area k̄ = k / 2R̄, dem::bond_stiffness_per_area); tensile / shear: bond strengths (Pa), infinite
// when left out.
inline dem::BondParams bond_params(double bond_kn, double bond_ks, double host_kn, double radius, double tensile, double shear) {
  const double kn_c = bond_kn > 0 ? bond_kn : host_kn, ks_c = bond_ks > 0 ? bond_ks : kn_c;
  dem::BondParams bp;
  bp.kn_per_area = dem::bond_stiffness_per_area(kn_c, radius);
  bp.ks_per_area = dem::bond_stiffness_per_area(ks_c, radius);
  bp.tensile_Pa = tensile;
  bp.shear_Pa = shear;
  return bp;
}

}  // namespace ryudo::coupling
