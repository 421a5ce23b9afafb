// The element cut from a settled column (coupling::build_specimen, preparation "column": calibrate --case's and verify
// ground's element) stands at the σ'v it is built for: after the build, the contacts' own vertical stress (Love–Weber,
// dem::stress_profile) in a 2 m band about the element's mid-height is σ_v within 10 %, and the servo's reading
// (Specimen::sigma_v_now) is σ_v within the consolidation tolerance. The platen is every disc above the cut, held by the
// servo; its discs' unbalanced force holds their own weight, and a reading that sums it with the contact forces drives the
// platen down until the specimen carries σ_v plus the platen's weight: on e10c853 No.2 239.5 and 256.7 kPa (seeds 1, 2)
// against 134.1 (+79 %, +91 %), No.1 (dry, a short column) 66.3 against 55.8 kPa (+19 %), which this test refuses; with the
// platen's contact force 131.1, 140.1 and 55.9 kPa. 10 %: one 2 m band of a 24 m element holds ≈ 140 discs, whose stress
// scatters by a few per cent from seed to seed. Layers of cases/yodogawa_damaged on the contacts of its ground.toml.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include "coupling/simple_shear.hpp"
#include "dem/settle.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"
#include "verification/ground/layer_water.hpp"

using namespace ryudo;

namespace {
void check_layer(const std::string& name, std::uint64_t seed) {
  const std::string cs = test::source("cases/yodogawa_damaged/case.toml").string();
  const auto lm = io::read_layer_material(cs, name, "box", "iwan_dry");
  const auto em = io::read_element_material(cs, name);
  const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
  verification::element::CalibrationSet set;
  for (const auto& e : g.entries)
    if (e.material == name)
      for (const auto& v : e.set)
        if (v.key != "alpha" && v.key != "beta" && v.key != "gamma_tv") set.emplace_back(v.key, v.value);
  coupling::SimpleShearSpec sp = verification::element::case_element(lm, "column_stress_test", em.sigma_ini_Pa, 24.0, set);
  sp.submerged = verification::ground::layer_water(cs, name).submerged;
  sp.seed = seed;
  coupling::Specimen S = coupling::build_specimen(sp);
  const double y_mid = 0.5 * (S.y_base + S.y_platen0);
  const auto bands = dem::stress_profile(S.model, 2.0, 0.0, sp.width, y_mid - 1.0, y_mid + 1.0);
  REQUIRE(bands.size() == 1);
  const double s_contacts = bands[0].syy;
  INFO(name << " seed " << seed << ": contacts' sigma'v at mid-height " << s_contacts << " Pa (" << bands[0].discs << " discs), servo "
            << S.sigma_v_now() << " Pa, target " << sp.sigma_v << " Pa, submerged " << sp.submerged);
  CHECK(std::fabs(S.sigma_v_now() / sp.sigma_v - 1.0) <= sp.consolidation_tolerance);
  CHECK(std::fabs(s_contacts / sp.sigma_v - 1.0) <= 0.10);
}
}  // namespace

TEST_CASE("the cut column element carries sigma_v at mid-height, not sigma_v plus the platen's weight", "[calibrate]") {
  check_layer("No2_sand", 1);
  check_layer("No2_sand", 2);
  check_layer("No1_embankment", 1);
}
