// io::read_run_specs (io/spec_run.cpp): the [run], [walls], [stages.*], [outputs], [motion] and geometry wall keys of a
// validated case, typed: given values as given, left-out keys at their schema default or absent where the default
// depends on other keys (walls.kn: the largest material kn; walls.ks: walls.kn; base friction: walls.friction_deg).
#include <catch2/catch.hpp>

#include "io/case.hpp"
#include "io/spec_run.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("read_run_specs: defaults and absences", "[spec_run]") {
  const auto cs = io::CaseFile::load(test::source("tests/coupling/tiny.toml"));
  const io::RunSpecs s = io::read_run_specs(cs);
  CHECK(s.geometry.kind == "box");
  CHECK_FALSE(s.geometry.periodic_x);
  CHECK(s.run.seed == 3);
  CHECK(s.run.parallel_min_discs == 2000);
  CHECK_FALSE(s.run.dt_s);
  CHECK(s.run.dt_safety == 0.2);
  CHECK(s.run.rolling_cap_rule == "effective");
  CHECK_FALSE(s.walls.kn);
  CHECK(s.walls.kn_or(7e7) == 7e7);     // the largest material kn
  CHECK(s.walls.ks_or(7e7) == 7e7);     // = walls.kn
  CHECK_FALSE(s.walls.base_friction_deg);
  CHECK_FALSE(s.walls.rolling_friction);
  CHECK(s.stages.pack.placement == "stratified");  // the default since session 14 (docs/dem.md "Settling that scales")
  CHECK(s.stages.settle.iwan_equilibrium);
  CHECK_FALSE(s.stages.settle.iwan_tolerance);
  CHECK_FALSE(s.stages.load.enabled);
  CHECK(s.stages.shake.rough_base == "fixed");
  REQUIRE(s.outputs.crest);
  CHECK(s.outputs.crest->first == 1.0);
  CHECK(s.outputs.crest->second == 2.0);
  CHECK(s.outputs.H_m == 1.0);
  CHECK(s.motion.kind == "sine");
  CHECK(s.motion.polarity == 1);
  CHECK_FALSE(s.motion.cycles);
}

TEST_CASE("read_run_specs: given values reach the specs", "[spec_run]") {
  const auto cs = io::CaseFile::load(test::source("tests/coupling/tiny.toml"),
                                     {"walls.kn_N_per_m=3e8", "walls.ks_N_per_m=1e8", "walls.base_friction_deg=35",
                                      "walls.rolling_friction=0.1", "run.dt_s=1e-5", "run.rolling_cap_rule=total",
                                      "stages.settle.iwan_tolerance=5e-4", "stages.load.ramp_s=0.2",
                                      "stages.shake.rough_base=none", "stages.pack.placement=random",
                                      "outputs.checkpoint_interval_s=0.1", "motion.polarity=-1", "motion.cycles=2"});
  const io::RunSpecs s = io::read_run_specs(cs);
  CHECK(s.walls.kn_or(7e7) == 3e8);
  CHECK(s.walls.ks_or(3e8) == 1e8);
  CHECK(s.walls.base_friction_deg == 35.0);
  CHECK(s.walls.rolling_friction == 0.1);
  CHECK(s.run.dt_s == 1e-5);
  CHECK(s.run.rolling_cap_rule == "total");
  CHECK(s.stages.settle.iwan_tolerance == 5e-4);
  CHECK(s.stages.load.ramp_s == 0.2);
  CHECK(s.stages.shake.rough_base == "none");
  CHECK(s.stages.pack.placement == "random");
  CHECK(s.outputs.checkpoint_interval_s == 0.1);
  CHECK(s.motion.polarity == -1);
  CHECK(s.motion.cycles == 2.0);
}

TEST_CASE("read_geometry_spec: the box, the water table's forms, gravity, shake duration, ground file", "[spec_run]") {
  const auto tiny = test::source("tests/coupling/tiny.toml");
  const io::RunSpecs s = io::read_run_specs(io::CaseFile::load(tiny));
  CHECK(s.geometry.width_m == 3.0);
  CHECK(s.geometry.height_m == 1.0);
  CHECK(s.geometry.water_level_m == 0.5);
  CHECK_FALSE(s.geometry.water_table);
  CHECK_FALSE(s.geometry.water_table_curve);
  CHECK(s.run.gravity_m_per_s2 == 9.81);
  CHECK(s.stages.shake.duration_s == 0.3);
  CHECK_FALSE(s.ground_file);
  const auto t = io::read_run_specs(io::CaseFile::load(tiny, {"run.gravity_m_per_s2=9.8", "ground.file=ground.toml"}));
  CHECK(t.run.gravity_m_per_s2 == 9.8);
  CHECK(t.ground_file == std::string("ground.toml"));
  const auto g = io::read_geometry_spec(io::CaseFile::load(test::source("cases/nakagawa_pile/case.toml")));
  CHECK(g.kind == "gmsh");
  REQUIRE(g.water_table);
  REQUIRE(g.water_table->size() == 4);
  CHECK((*g.water_table)[2].x == 59.0);
  CHECK((*g.water_table)[2].y == 27.4);
  CHECK_FALSE(g.water_level_m);
  CHECK_FALSE(g.walls.empty());
  CHECK(g.base == "base");
}
