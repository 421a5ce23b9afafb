// verification::element::case_element / case_cyclic_element (calibrate --case's element): the layer's keys, the
// calibration's values on top, the sand law's keys for the cyclic test; a layer that is not sand is refused naming its law key.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/ground.hpp"
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"

using namespace ryudo;
using namespace ryudo::verification::element;

TEST_CASE("the case element: layer keys, the calibration's values applied, the sand law for the cyclic test", "[calibrate]") {
  const std::string cs = test::source("cases/yodogawa_damaged/case.toml").string();
  const auto lm = io::read_layer_material(cs, "No2_sand", "box", "iwan_dry");
  const auto em = io::read_element_material(cs, "No2_sand");
  const CalibrationSet set = {{"contact_G_factor", 1.5}, {"rolling_friction", 0.0}, {"tan_phi_max", 0.25}};
  const auto d = case_element(lm, "t", em.sigma_ini_Pa, 24.0, set);
  CHECK(d.law == "iwan_dry");
  CHECK(d.preparation == "column");
  CHECK(d.width == 24.0);
  CHECK(d.height == 6.0);
  CHECK(d.sigma_v == 134.1e3);
  CHECK(d.rolling_friction == 0.0);  // the case's 0.2 replaced
  CHECK(*d.material.contact_G_factor == 1.5);
  CHECK(*d.material.tan_phi_max == 0.25);
  CHECK(*d.material.kn == 593.0e6);
  const auto c = case_cyclic_element(lm, em, "t", 24.0, set, 0.2, 2.0, 60);
  CHECK(c.spec.law == "iwan_sand");
  CHECK(*c.spec.material.alpha == 0.2);
  CHECK(*c.spec.material.beta == 0.6);
  CHECK(*c.spec.material.K == 568.69e6);
  CHECK(*c.spec.material.contact_G_factor == 1.5);
  CHECK(c.spec.rolling_friction == 0.0);
  CHECK(c.frequency == 2.0);
  CHECK(c.max_cycles == 60);
  CHECK_THROWS_AS(case_element(lm, "t", em.sigma_ini_Pa, 24.0, {{"G_Pa", 1e8}}), InputError);  // not a contact parameter
  const auto clay = io::read_element_material(cs, "No4_clay");
  const auto clm = io::read_layer_material(cs, "No4_clay", "box", "iwan_dry");
  try {
    (void)case_cyclic_element(clm, clay, "t", 24.0, {}, 0.2, 2.0, 60);
    FAIL("a clay layer was accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("materials.No4_clay.law") != std::string::npos);
  }
}

TEST_CASE("a ground entry's N_L_seeds: written, read back, checked", "[calibrate]") {
  const std::string head =
      "format = 1\n[[calibration]]\nmaterial = \"No2_sand\"\nlaw = \"iwan_sand\"\nradius_m = 0.3\nseeds = [1, 2, 3]\ncommit = \"x\"\n"
      "date = \"2026-12-24\"\n[calibration.set]\ncontact_G_factor = 1.5\nalpha = 0.27\n[calibration.target]\nG_Pa = 5.883e7\n"
      "tau_max_Pa = 87100\nR_L20 = 0.191\nN_L = 20\n[calibration.achieved]\nG_Pa = 5.8e7\nG_se_Pa = 3e6\ntau_max_Pa = 85000\n"
      "tau_max_se_Pa = 2400\nN_L = 19.5\nN_L_se = 1.8\n";
  const auto g = io::parse_ground(head + "N_L_censored = 4\nN_L_seeds = [1, 2, 3, 4, 5]\n", "g.toml");
  REQUIRE(g.entries.size() == 1);
  CHECK(g.entries[0].N_L_seeds == std::vector<long long>{1, 2, 3, 4, 5});
  const auto back = io::parse_ground(io::ground_toml(g), "back.toml");
  CHECK(back.entries[0].N_L_seeds == g.entries[0].N_L_seeds);
  CHECK(io::parse_ground(head, "g.toml").entries[0].N_L_seeds.empty());  // absent: the entry's seeds
  CHECK(io::ground_toml(io::parse_ground(head, "g.toml")).find("N_L_seeds") == std::string::npos);
  auto refused = [&](const std::string& tail, const std::string& what) {
    try {
      (void)io::parse_ground(head + tail, "g.toml");
    } catch (const InputError& e) {
      return std::string(e.what()).find(what) != std::string::npos;
    }
    return false;
  };
  CHECK(refused("N_L_seeds = [1, 2, 2]\n", "N_L_seeds"));
  CHECK(refused("N_L_seeds = []\n", "N_L_seeds"));
  CHECK(refused("N_L_censored = 4\n", "N_L_censored"));  // more than the 3 seeds of N_L
}

TEST_CASE("the element of a case's layer takes the case's K_s (materials.*.ks_N_per_m) as the law's static kt", "[calibrate]") {
  const auto dir = std::filesystem::temp_directory_path() / "case_element_ks";
  std::filesystem::create_directories(dir);
  const std::string text = test::slurp(test::source("cases/yodogawa_damaged/case.toml").string());
  const std::string key = "kn_N_per_m = 593.0e6\n";
  REQUIRE(text.find(key) != std::string::npos);
  std::string with = text;
  with.insert(with.find(key) + key.size(), "ks_N_per_m = 296.5e6\n");
  const auto f = (dir / "case.toml").string();
  {
    std::ofstream(f) << with;
  }
  const auto lm = io::read_layer_material(f, "No2_sand", "box", "iwan_dry");
  REQUIRE(lm.ks_N_per_m.has_value());
  CHECK(*lm.ks_N_per_m == 296.5e6);
  CHECK(*case_element(lm, "t", 134.1e3, 24.0, {}).material.kt == 296.5e6);
  CHECK(*io::read_element_material(f, "No2_sand").ks_N_per_m == 296.5e6);
  // without the key the law's default (kt = kn) stays
  const auto plain = io::read_layer_material(test::source("cases/yodogawa_damaged/case.toml").string(), "No2_sand", "box", "iwan_dry");
  CHECK_FALSE(case_element(plain, "t", 134.1e3, 24.0, {}).material.kt.has_value());
}
