// io::read_specimen and io::read_layer_material (io/specimen.cpp): the element-test files read by io only,
// every bad key refused with the file, the key, its line and what was expected; keys left out absent.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/specimen.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace {

const char* kSpecimen = R"([specimen]
width_m = 12.0
height_m = 10
radius_m = 0.3
unit_weight_N_per_m3 = 19e3
sigma_v_Pa = 98e3
[material]
law = "iwan_dry"
kn_N_per_m = 2e8
iwan = "closed"
negative_u = true
rolling_friction = 0.2
)";

std::string write(const std::string& name, const std::string& text) {
  const fs::path d = fs::temp_directory_path() / "ryudo_specimen_file_test";
  fs::create_directories(d);
  std::ofstream(d / name) << text;
  return (d / name).string();
}

std::string message(const std::string& file) {
  try {
    (void)ryudo::io::read_specimen(file);
  } catch (const ryudo::InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("read_specimen: values typed, keys left out absent", "[specimen_file]") {
  const auto f = ryudo::io::read_specimen(write("ok.toml", kSpecimen));
  CHECK(f.width_m == 12.0);
  CHECK(f.height_m == 10.0);  // an integer reads as a number
  CHECK(f.sigma_v_Pa == 98e3);
  CHECK_FALSE(f.porosity);
  CHECK_FALSE(f.periodic_x);
  CHECK(f.law == "iwan_dry");
  CHECK(f.rolling_friction == 0.2);
  CHECK(f.law_keys.kn_N_per_m == 2e8);
  CHECK_FALSE(f.law_keys.G_Pa);
  CHECK(f.law_keys.iwan == std::string("closed"));
  CHECK_FALSE(f.law_keys.m_v);
  CHECK(f.law_keys.negative_u == true);
  CHECK_FALSE(f.law_keys.shear_cap);
  CHECK_FALSE(f.has_test);
  const auto g = ryudo::io::read_specimen(write("test.toml", std::string(kSpecimen) + "[test]\ncsr = [0.1, 0.2]\ng_fit_window = [1e-5, 1e-4]\n"));
  CHECK(g.has_test);
  CHECK(g.csr == std::vector<double>{0.1, 0.2});
  CHECK_FALSE(g.radii_m);
  CHECK(g.g_fit_window == std::vector<double>{1e-5, 1e-4});
}

TEST_CASE("read_specimen: bad input names file, key, line and what was expected", "[specimen_file]") {
  const std::string base(kSpecimen);
  auto has = [](const std::string& m, const std::string& part) {
    INFO(m);
    CHECK(m.find(part) != std::string::npos);
  };
  const auto unknown = write("unknown.toml", "[specimen]\nwidth = 1\n");
  has(message(unknown), unknown);
  has(message(unknown), "specimen.width (line 2): unknown key; expected one of width_m");
  has(message(write("missing.toml", "[specimen]\nwidth_m = 1\n")), "specimen.height_m: missing; expected a number");
  has(message(write("nonum.toml", "[specimen]\nwidth_m = \"12\"\n")), "specimen.width_m (line 2): not a number");
  has(message(write("nomat.toml", base.substr(0, base.find("[material]")))), "material: missing table; expected [material]");
  // a law that is not a string was taken as iwan_sand before the reading moved into io
  const auto at = base.find("law = \"iwan_dry\"");
  has(message(write("lawnum.toml", base.substr(0, at) + "law = 3" + base.substr(at + 16))),
      "material.law (line 8): not a string; expected a law name");
  std::string p = base;
  p.insert(p.find("[material]"), "periodic_x = 1\n");
  has(message(write("periodic1.toml", p)), "specimen.periodic_x (line 7): not a boolean; expected true or false");
  has(message(write("window.toml", base + "[test]\ng_fit_window = [1e-4, 1e-5]\n")), "test.g_fit_window: 2 values; expected [lo, hi]");
  has(message(write("cycles.toml", base + "[test]\nmax_cycles = 0\n")), "test.max_cycles: 0; expected ≥ 1");
  has(message(write("measure.toml", base + "[test]\ng_measure = \"cycles\"\n")), "test.g_measure (line 14): \"cycles\"");
  has(message(write("csr.toml", base + "[test]\ncsr = [0.1, \"a\"]\n")), "test.csr (line 14): not a list of numbers");
  has(message(write("syntax.toml", "[specimen\n")), "line 1");
  // the law's keys by name and type (dem::make_law refused these after the whole file was read, without the line)
  has(message(write("lawkey.toml", base + "G = 5e7\n")), "material.G (line 13): unknown key for law iwan_dry; expected one of rolling_friction, kn_N_per_m");
  has(message(write("lawnum2.toml", base + "G_Pa = \"5e7\"\n")), "material.G_Pa (line 13): not a number");
  has(message(write("lawopt.toml", base + "m_v = 1\n")), "material.m_v (line 13): not a string");
  has(message(write("lawflag.toml", base + "shear_cap = \"false\"\n")), "material.shear_cap (line 13): not a boolean; expected true or false");
}

TEST_CASE("read_layer_material: the case's table with group and law replaced", "[specimen_file]") {
  const auto file = write("case.toml", "[materials.sand]\ngroup = \"dike\"\nlaw = \"iwan_sand\"\nradius_m = 0.3\nG_Pa = 5e7\niwan = \"closed\"\n");
  const auto m = ryudo::io::read_layer_material(file, "sand", "box", "iwan_dry");
  CHECK(m.radius_m == 0.3);
  CHECK(m.G_Pa == 5e7);
  CHECK_FALSE(m.porosity);
  CHECK(m.iwan == std::string("closed"));
  CHECK(m.toml.find("group = 'box'") != std::string::npos);
  CHECK(m.toml.find("law = 'iwan_dry'") != std::string::npos);
  CHECK(m.toml.find("dike") == std::string::npos);
  try {
    (void)ryudo::io::read_layer_material(file, "clay", "box", "iwan_dry");
    FAIL("no error");
  } catch (const ryudo::InputError& e) {
    CHECK(std::string(e.what()).find("materials.clay: no such material") != std::string::npos);
  }
}

TEST_CASE("read_element_material: the first material or the one named, typed; bad keys named", "[specimen_file]") {
  const auto file = write("params.toml", R"([materials.clay]
G_Pa = 1e7
K_Pa = 2e7
tau_max_Pa = 3e4
sigma_ini_Pa = 5e4
[materials.sand]
G_Pa = 7e7
K_Pa = 9e7
tau_max_Pa = 5e4
sigma_ini_Pa = 9.8e4
alpha = 0.14
negative_u = true
m_v = "bulk"
)");
  const auto first = ryudo::io::read_element_material(file, "");
  CHECK(first.name == "clay");
  CHECK(first.G_Pa == 1e7);
  CHECK_FALSE(first.alpha);
  const auto sand = ryudo::io::read_element_material(file, "sand");
  CHECK(sand.sigma_ini_Pa == 9.8e4);
  CHECK(sand.alpha == 0.14);
  CHECK(sand.negative_u == true);
  CHECK(sand.m_v == std::string("bulk"));
  CHECK_FALSE(sand.kn_N_per_m);
  auto error = [](const std::string& f, const std::string& name) -> std::string {
    try {
      (void)ryudo::io::read_element_material(f, name);
    } catch (const ryudo::InputError& e) {
      return e.what();
    }
    return "";
  };
  CHECK(error(file, "silt").find("materials.silt: no such material; expected one of: clay sand") != std::string::npos);
  // the material's name in the message also when none was asked for (it read "materials..K_Pa" before)
  CHECK(error(write("p1.toml", "[materials.a]\nG_Pa = 1e7\n"), "").find("materials.a.K_Pa: missing; expected a number") !=
        std::string::npos);
  CHECK(error(write("p2.toml", "[materials.a]\nG_Pa = 1e7\nK_Pa = 2e7\ntau_max_Pa = 3e4\nsigma_ini_Pa = 5e4\nm_v = 1\n"), "")
            .find("materials.a.m_v (line 6): not a string") != std::string::npos);
  CHECK(error(write("p3.toml", "[materials.a]\nG_Pa = 1e7\nK_Pa = 2e7\ntau_max_Pa = 3e4\nsigma_ini_Pa = 5e4\nkn_N_per_m = \"x\"\n"), "")
            .find("materials.a.kn_N_per_m (line 6): not a number") != std::string::npos);
  CHECK(error(write("p4.toml", "x = 1\n"), "").find("materials: no [materials.*] tables") != std::string::npos);
}
