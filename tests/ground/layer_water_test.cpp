// verification::ground::layer_water on the damaged Yodo-gawa section: the embankment (No.1) lies above the water table
// (water_level_m 37 = G.L., its base), the sands, the clay and the bearing stratum below it; the element cut from a column of
// a layer settles under γ_t or the buoyant weight accordingly (docs/effective-stress.md §10.11). A material the case lacks
// is refused naming it.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.hpp"
#include "verification/ground/layer_water.hpp"

using namespace ryudo;

TEST_CASE("layer_water: No.1 above the water table, No.2 to No.6 below") {
  const std::string cf = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";
  const auto w1 = verification::ground::layer_water(cf, "No1_embankment");
  CHECK(w1.area_m2 > 100.0);
  CHECK(w1.share_below < 0.01);
  CHECK_FALSE(w1.submerged);
  for (const char* m : {"No2_sand", "No3_sand", "No4_clay", "No5_sand", "No6_bearing"}) {
    INFO(m);
    const auto w = verification::ground::layer_water(cf, m);
    CHECK(w.share_below > 0.99);
    CHECK(w.submerged);
  }
  CHECK_THROWS_AS(verification::ground::layer_water(cf, "No7_none"), InputError);
}
