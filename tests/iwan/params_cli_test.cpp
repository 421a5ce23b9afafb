// `ryudo params` (Figure 6 chain vs Table 8), `ryudo element` and `ryudo verify element|params`
// through the program, including bad inputs (exit 2).
#include <catch2/catch.hpp>
#include <sys/wait.h>
#include <toml++/toml.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "tests/test_util.hpp"
#include "verification/params/layer_params.hpp"

using namespace ryudo::verification::params;
namespace fs = std::filesystem;

namespace {
using ryudo::test::run_ryudo;
const fs::path out = "test_out/iwan";
std::string src(const std::string& rel) { return (fs::path(RYUDO_SOURCE_DIR) / rel).string(); }
}  // namespace

TEST_CASE("Figure 6 chain reproduces Table 8 within 0.5 % (G, K, K_n) and τ_f", "[params]") {
  for (const auto& row : table8()) {
    const Derived d = derive(row.layer);
    INFO(row.layer.name);
    CHECK(std::fabs(d.G / row.G - 1) < 5e-3);
    CHECK(std::fabs(d.K / row.K - 1) < 5e-3);
    CHECK(std::fabs(d.Kn / row.Kn - 1) < 5e-3);
    CHECK(std::fabs(kn_from_moduli(row.K, row.G, 0.16) / row.Kn - 1) < 3e-4);
    CHECK(std::fabs(bulk_from_shear(row.G, 0.45) / row.K - 1) < 3e-4);
    CHECK(std::fabs(d.tau_f - row.tau_f) < 0.08e3);
  }
  CHECK(derive(table8()[0].layer).law == "iwan_dry");
  CHECK(derive(table8()[1].layer).law == "iwan_sand");
  CHECK(derive(table8()[3].layer).law == "iwan_clay");
}

TEST_CASE("the example layer file gives the embedded Table 8 inputs", "[params]") {
  const auto layers = read_layers(src("verification/params/table8_layers.toml"));
  REQUIRE(layers.size() == table8().size());
  for (std::size_t i = 0; i < layers.size(); ++i) {
    const Derived a = derive(layers[i]), b = derive(table8()[i].layer);
    CHECK(layers[i].name == table8()[i].layer.name);
    CHECK(a.G == Approx(b.G).epsilon(1e-14));
    CHECK(a.Kn == Approx(b.Kn).epsilon(1e-14));
    CHECK(a.tau_f == Approx(b.tau_f).epsilon(1e-14));
    CHECK(a.law == b.law);
  }
}

TEST_CASE("layer table errors name the file, key and line and what was expected", "[params]") {
  auto bad = [](const std::string& text) {
    try {
      parse_layers(text, "bad.toml");
    } catch (const ryudo::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = "[[layer]]\nname = \"s\"\nunit_weight_N_per_m3 = 18.6e3\nsigma_v_Pa = 1e5\nN = 9\n";
  CHECK(bad(base) .find("neither phi_deg nor c_Pa") != std::string::npos);
  CHECK(bad(base + "phi_deg = 30\nc_Pa = 1e4\n").find("both") != std::string::npos);
  std::string kn = bad("[[layer]]\nunit_weight_N_per_m3 = 18.6\nsigma_v_Pa = 1e5\nN = 9\nphi_deg = 30\n");
  CHECK(kn.find("bad.toml") != std::string::npos);
  CHECK(kn.find("layer[0].unit_weight_N_per_m3 (line 2)") != std::string::npos);
  CHECK(kn.find("kN/m³?") != std::string::npos);
  CHECK(bad(base + "phi_deg = 30\nsigma = 3\n").find("unknown key") != std::string::npos);
  CHECK(bad(base + "phi_deg = \"thirty\"\n").find("not a number") != std::string::npos);
  CHECK(bad("[[layer]]\nunit_weight_N_per_m3 = 18.6e3\nsigma_v_Pa = 154.1\nN = 9\nphi_deg = 30\n").find("kPa?") !=
        std::string::npos);
  CHECK(bad("x = [").find("bad.toml: line 1") != std::string::npos);
  CHECK(bad(base + "c_Pa = 5e4\nalpha = 0.1\n").find("only for sand") != std::string::npos);
}

TEST_CASE("ryudo params writes a TOML snippet that parses and carries the derived values", "[params][cli]") {
  const fs::path snip = out / "table8.toml";
  fs::remove(snip);
  const auto r = run_ryudo("params " + src("verification/params/table8_layers.toml") + " --out " + snip.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  auto t = toml::parse_file(snip.string());
  const double G = t["materials"]["sand_3"]["G_Pa"].value_or(0.0);
  CHECK(G == Approx(derive(table8()[2].layer).G).epsilon(1e-8));
  CHECK(t["materials"]["clay_4"]["law"].value_or(std::string()) == "iwan_clay");
  CHECK(t["materials"]["embankment_B"]["alpha"].value_or(0.0) == 0.07);
  const auto bad = run_ryudo("params " + src("tests/iwan/does_not_exist.toml"));
  CHECK(bad.rc == 2);
  CHECK(bad.output.find("file not found") != std::string::npos);
}

TEST_CASE("ryudo element: stress control writes the summary; bad input exits 2", "[element][cli]") {
  const auto r = run_ryudo("element --csr 0.2 --csr 0.3 --no-history --run t --out " + out.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::string s = ryudo::read_file(out / "element/t/summary.csv");
  CHECK(s.find("\n0.2,1,ru,21,") != std::string::npos);
  CHECK(s.find("\n0.3,1,ru,6.5,") != std::string::npos);
  CHECK(fs::exists(out / "element/t/cycles_csr0.200.csv"));
  const auto f = run_ryudo("element --csr 0.2 --reversal fixed-step --no-history --run f --out " + out.string());
  CHECK(ryudo::read_file(out / "element/f/summary.csv").find("\n0.2,1,ru,20.5,") != std::string::npos);
  CHECK(run_ryudo("element --csr 0.7 --out " + out.string()).rc == 2);          // above τ_max/σ_ini
  CHECK(run_ryudo("element --alpha -1 --out " + out.string()).rc == 2);         // invalid α
  CHECK(run_ryudo("element --control strain --path 1,x --out " + out.string()).rc == 2);
  CHECK(run_ryudo("element --reversal sometimes --out " + out.string()).rc == 2);
  // A material from a ryudo params snippet.
  const fs::path snip = out / "table8_el.toml";
  REQUIRE(run_ryudo("params " + src("verification/params/table8_layers.toml") + " --out " + snip.string()).rc == 0);
  const auto m = run_ryudo("element --material " + snip.string() + " --name sand_3 --csr 0.24 --no-history --out " +
                       out.string());
  INFO(m.output);
  CHECK(m.rc == 0);
  CHECK(fs::exists(out / "element/sand_3/summary.csv"));
  CHECK(run_ryudo("element --material " + snip.string() + " --name nothing --out " + out.string()).rc == 2);
}

TEST_CASE("ryudo element: strain control reproduces the §1.5 legs", "[element][cli]") {
  const auto r = run_ryudo("element --control strain --path 1,-1,1,0.5,10.5 --run s --out " + out.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::string legs = ryudo::read_file(out / "element/s/legs.csv");
  // Last leg: T = f(10.5 γ_r) = 53.869565 kPa.
  const auto last = legs.substr(legs.rfind('\n', legs.size() - 2) + 1);
  double T = 0;
  int step = 0, h = 0;
  double g = 0;
  REQUIRE(std::sscanf(last.c_str(), "%d,%d,%lf,%lf", &step, &h, &g, &T) == 4);
  CHECK(T / 1e3 == Approx(53.869565).epsilon(1e-6));
}

TEST_CASE("ryudo verify element and params pass", "[verify][cli]") {
  const auto e = run_ryudo("verify element --out " + out.string());
  INFO(e.output);
  CHECK(e.rc == 0);
  const auto p = run_ryudo("verify params --out " + out.string());
  INFO(p.output);
  CHECK(p.rc == 0);
  const std::string csv = ryudo::read_file(out / "verification/summary.csv");
  CHECK(csv.find("element/driver_exact,N_L exact default CSR 0.14 [abs],62.5,62.5") != std::string::npos);
  CHECK(csv.find("params/table8_sand_3") != std::string::npos);
}

TEST_CASE("tools/fig_element.py draws the loops and u/σ_ini vs N of a run", "[element][cli][tools]") {
  const auto r = run_ryudo("element --csr 0.3 --run fig --out " + out.string());
  REQUIRE(r.rc == 0);
  const fs::path png = out / "element/fig/png";
  fs::remove_all(png);
  const std::string cmd = "/usr/bin/python3 \"" + src("tools/fig_element.py") + "\" " + (out / "element/fig").string() +
                          " > /dev/null 2>&1";
  CHECK(std::system(cmd.c_str()) == 0);
  CHECK(fs::exists(png / "loops_csr0.300.png"));
  CHECK(fs::exists(png / "ru_vs_N.png"));
  CHECK(fs::exists(png / "sigma_eff_vs_N.png"));
  // A folder without results is refused with a message.
  const std::string bad = "/usr/bin/python3 \"" + src("tools/fig_element.py") + "\" " + out.string() + " > /dev/null 2>&1";
  CHECK(std::system(bad.c_str()) != 0);
}
