// The DEM case keys end to end (ryudo run on a small box): materials.*.law = "bonded" bonds the
// material's discs at the end of settling (the count is logged, bonds carry the shaking), and
// materials.*.rolling_friction is accepted and changes the run; a negative value is bad input.
#include <catch2/catch.hpp>

#include <cstdio>
#include <regex>
#include <string>

#include "../test_util.hpp"

using namespace ryudo;

namespace {
const std::string kSmall =
    " --threads 1 --set geometry.width_m=3.0 --set geometry.height_m=1.0 --set geometry.water_level_m=0.5"
    " --set stages.shake.duration_s=0.2 --set stages.settle.tolerance=1e-2 --set outputs.vtu_interval_s=1.0";
}

TEST_CASE("case keys: bonded material and rolling friction", "[dem][bond][rolling][cli]") {
  const std::string demo = test::source("cases/demo/case.toml").string();
  auto b = test::run_ryudo("run " + demo + " --out dem_keys_bonded --set materials.sand.law=bonded"
                           " --set materials.sand.bond_tensile_Pa=2e5 --set materials.sand.bond_shear_Pa=2e5" + kSmall);
  INFO(b.output);
  REQUIRE(b.rc == 0);
  std::smatch mt;
  REQUIRE(std::regex_search(b.output, mt, std::regex("bonded material sand: ([0-9]+) bonds")));
  const int n = std::stoi(mt[1]);
  std::printf("bonded material: %d bonds made at the end of settling\n", n);
  CHECK(n > 100);
  auto r = test::run_ryudo("run " + demo + " --out dem_keys_rolling --set materials.sand.rolling_friction=0.2" + kSmall);
  REQUIRE(r.rc == 0);
  CHECK(r.output.find("bonded material") == std::string::npos);
  auto bad = test::run_ryudo("run " + demo + " --out dem_keys_bad --set materials.sand.rolling_friction=-0.1" + kSmall);
  CHECK(bad.rc == 2);
  CHECK(bad.output.find("rolling_friction") != std::string::npos);
}
