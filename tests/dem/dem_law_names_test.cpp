// The effective-stress law names of dem/law_names.hpp (read by io/ and coupling/ without linking the
// core) against the law registry: every name it lists is an available registry row, and a registry row
// is flagged effective-stress exactly when the law it makes is an Iwan law (closed or discrete form).
#include <catch2/catch.hpp>

#include <cstdio>
#include <map>
#include <string>

#include "dem/law_names.hpp"
#include "dem/laws.hpp"

using namespace ryudo::dem;

namespace {
// Values every registry law accepts for its own keys (the Iwan ones a sand contact's).
const std::map<std::string, double> kValues = {
    {"kn", 1e6}, {"kt", 5e5}, {"mu", 0.5}, {"kn_N_per_m", 5e7}, {"kt_N_per_m", 4e7}, {"friction_deg", 20.0},
    {"G_Pa", 5e7}, {"K_Pa", 1e8}, {"tau_max_Pa", 25e3}, {"sigma_ini_Pa", 50e3}, {"alpha", 0.02}, {"beta", 0.1}};

std::map<std::string, double> values_for(const LawInfo& row) {
  std::map<std::string, double> v;
  for (const char* k : row.keys)
    if (kValues.count(k)) v[k] = kValues.at(k);
  return v;
}
}  // namespace

TEST_CASE("law names: the effective-stress names are the registry's Iwan laws", "[dem][laws]") {
  static_assert(is_effective_stress_law("iwan_sand") && is_effective_stress_law("iwan_clay") &&
                is_effective_stress_law("iwan_dry"));
  static_assert(!is_effective_stress_law("linear") && !is_effective_stress_law("iwan_") &&
                !is_effective_stress_law("iwan_sandy") && !is_effective_stress_law(""));
  int flagged = 0, rows = 0;
  for (const LawInfo& row : law_registry()) {
    ++rows;
    INFO(row.name);
    if (!row.available) {
      CHECK_FALSE(row.effective_stress());
      continue;
    }
    const LawKind k = kind_of(make_law(row.name, values_for(row)));
    const bool iwan = k == LawKind::iwan_closed || k == LawKind::iwan_discrete;
    std::printf("law %-12s effective_stress %d, makes an Iwan law %d\n", row.name, row.effective_stress(), iwan);
    CHECK(row.effective_stress() == iwan);
    flagged += row.effective_stress();
  }
  for (std::string_view n : kEffectiveStressLaws) {
    bool listed = false;
    for (const LawInfo& row : law_registry()) listed = listed || (n == row.name && row.available);
    INFO(std::string(n));
    CHECK(listed);
  }
  CHECK(flagged == static_cast<int>(std::size(kEffectiveStressLaws)));
  CHECK(rows >= flagged + 2);
}
