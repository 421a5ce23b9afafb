#pragma once
// The names of the contact laws a case file may use that are effective-stress laws: linear normal
// spring, Iwan shear and a pore-pressure law (iwan_sand), or none (iwan_clay, iwan_dry). Header-only,
// so that io/ and coupling/ can ask without linking the DEM core. law_registry() (laws.cpp) reads its
// rows' flag, LawInfo::effective_stress(), from here; dem_law_names_test checks that the two agree.
#include <string_view>

namespace ryudo::dem {

inline constexpr std::string_view kEffectiveStressLaws[] = {"iwan_sand", "iwan_clay", "iwan_dry"};

// Is `law` the name of an effective-stress law? False for any other name, known or not.
constexpr bool is_effective_stress_law(std::string_view law) {
  for (std::string_view n : kEffectiveStressLaws)
    if (law == n) return true;
  return false;
}

}  // namespace ryudo::dem
