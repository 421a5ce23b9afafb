// `ryudo slip`: the three section sources (case file, section file, built-in) agree, the
// outputs are written, and bad input exits 2 with a message that names the problem.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;

namespace {
using ryudo::test::Run;
using ryudo::test::run_ryudo;


double json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)"))) return std::stod(m[1]);
  return -1e300;
}

const fs::path kOut = fs::path("test_out") / "slip_cli";
const std::string kSrc = RYUDO_SOURCE_DIR;
}  // namespace

TEST_CASE("ryudo slip: built-in section, written section file and re-read give the same Fs", "[slip][cli]") {
  fs::remove_all(kOut);
  fs::create_directories(kOut);
  const std::string sec = (kOut / "nakagawa.toml").string();
  auto w = run_ryudo("slip --builtin nakagawa_existing --write-section " + sec);
  REQUIRE(w.rc == 0);
  REQUIRE(fs::exists(sec));
  auto a = run_ryudo("-q slip --builtin nakagawa_existing --out " + (kOut / "a").string());
  INFO(a.output);
  REQUIRE(a.rc == 0);
  auto b = run_ryudo("-q slip --section " + sec + " --out " + (kOut / "b").string());
  INFO(b.output);
  REQUIRE(b.rc == 0);
  const std::string ja = ryudo::test::slurp(kOut / "a" / "nakagawa_existing" / "slip" / "slip.json");
  const std::string jb = ryudo::test::slurp(kOut / "b" / "nakagawa_existing" / "slip" / "slip.json");
  for (const char* k : {"fs_kh", "fs_du", "fs_kh_xc_m", "fs_du_R_m"}) {
    INFO(k);
    CHECK(json_number(jb, k) == Approx(json_number(ja, k)).epsilon(1e-9));
  }
  CHECK(json_number(ja, "fs_kh") > 0.5);
  CHECK(json_number(ja, "fs_kh") < 1.0);
  for (const char* f : {"section.csv", "centres_kh.csv", "centres_du.csv", "slices_kh.csv", "slices_du.csv", "report.md"})
    CHECK(fs::exists(kOut / "a" / "nakagawa_existing" / "slip" / f));
}

TEST_CASE("ryudo slip CASE.toml: the case's gmsh geometry and materials", "[slip][cli]") {
  const std::string out = (kOut / "case").string();
  auto r = run_ryudo("slip " + kSrc + "/tests/slip/dike_case.toml --method bishop --settlement 1.5 --out " + out);
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::string j = ryudo::test::slurp(fs::path(out) / "slip_small_dike" / "slip" / "slip.json");
  CHECK(json_number(j, "fs_kh") > 0);
  CHECK(json_number(j, "H_m") == 3.0);
  CHECK(json_number(j, "crest_settlement_over_H") == Approx(0.5));
  CHECK_THAT(j, Catch::Contains("\"table4_fs_du_class\": \"0.6 < Fs <= 0.8\""));
  CHECK_THAT(j, Catch::Contains("\"method\": \"bishop\""));
  // a DEM settlement of 0.5H under the interval rule, printed with the rule
  CHECK_THAT(r.output, Catch::Contains("interval rule"));
}

TEST_CASE("ryudo slip: bad input exits 2 and says what is wrong", "[slip][cli][errors]") {
  fs::create_directories(kOut);
  SECTION("kh outside [0, 1]") {
    auto r = run_ryudo("slip --builtin nakagawa_existing --kh 1.5 --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("[0, 1]"));
  }
  SECTION("kh below 0 (case file)") {
    auto r = run_ryudo("slip " + kSrc + "/tests/slip/dike_case.toml --kh -0.1 --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("--kh"));
    CHECK_THAT(r.output, Catch::Contains("[0, 1]"));
  }
  SECTION("a circle that leaves the section through its base (case file)") {
    auto r = run_ryudo("slip " + kSrc + "/tests/slip/dike_case.toml --circle 20 12 14 --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("leaves the section through its base"));
  }
  SECTION("a circle that leaves the section") {
    auto r = run_ryudo("slip --builtin nakagawa_existing --circle 50 60 80 --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("leaves the section"));
  }
  SECTION("a layer without strength (case file)") {
    std::string text = ryudo::test::slurp(kSrc + "/tests/slip/dike_case.toml");
    text = std::regex_replace(text, std::regex("phi_deg = 30.0\nc_Pa = 5000.0\n"), "");
    const fs::path dir = kOut / "nostrength";
    fs::create_directories(dir);
    fs::copy_file(kSrc + "/tests/slip/dike.geo", dir / "dike.geo", fs::copy_options::overwrite_existing);
    std::ofstream(dir / "case.toml") << text;
    auto r = run_ryudo("slip " + (dir / "case.toml").string() + " --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("materials.fill"));
    CHECK_THAT(r.output, Catch::Contains("without strength"));
  }
  SECTION("a layer without strength (section file)") {
    const fs::path f = kOut / "bad_section.toml";
    std::ofstream(f) << "name = \"bad\"\n[[layers]]\nname = \"fill\"\npolygon = [[0,0],[10,0],[10,2],[0,2]]\n"
                        "unit_weight_N_per_m3 = 18000.0\n";
    auto r = run_ryudo("slip --section " + f.string() + " --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("without strength"));
  }
  SECTION("an unknown key in a section file") {
    const fs::path f = kOut / "bad_key.toml";
    std::ofstream(f) << "name = \"bad\"\nwater_levle = 3.0\n";
    auto r = run_ryudo("slip --section " + f.string() + " --out " + kOut.string());
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains("water_levle"));
  }
  SECTION("two section sources") {
    auto r = run_ryudo("slip --builtin nakagawa_existing --section x.toml");
    CHECK(r.rc == 2);
  }
}

TEST_CASE("ryudo slip --du RUN_DIR: excess pore pressure from a DEM run", "[slip][cli][du]") {
  // A synthetic run folder: discs on a 0.5 m lattice with U/σ_ini = r, and a summary.json.
  auto make_run = [](const fs::path& dir, double r) {
    fs::create_directories(dir);
    std::ofstream f(dir / "slip_du_points.csv");
    f << "x_m,y_m,u_ratio\n";
    for (int i = 0; i <= 200; ++i)
      for (int j = 0; j <= 70; ++j) f << 0.5 * i << ',' << 0.5 * j << ',' << r << '\n';
    std::ofstream(dir / "summary.json") << "{\n  \"crest_settlement_m\": 3.29,\n  \"H_m\": 7.0\n}\n";
  };
  make_run(kOut / "run0", 0.0);
  make_run(kOut / "run5", 0.5);
  auto base = run_ryudo("-q slip --builtin nakagawa_existing --kh 0 --out " + (kOut / "kh0").string());
  auto r0 = run_ryudo("-q slip --builtin nakagawa_existing --du " + (kOut / "run0").string() + " --out " + (kOut / "du0").string());
  auto r5 = run_ryudo("-q slip --builtin nakagawa_existing --du " + (kOut / "run5").string() + " --out " + (kOut / "du5").string());
  INFO(base.output << r0.output << r5.output);
  REQUIRE(base.rc == 0);
  REQUIRE(r0.rc == 0);
  REQUIRE(r5.rc == 0);
  const std::string jb = ryudo::test::slurp(kOut / "kh0" / "nakagawa_existing" / "slip" / "slip.json");
  const std::string j0 = ryudo::test::slurp(kOut / "du0" / "nakagawa_existing" / "slip" / "slip.json");
  const std::string j5 = ryudo::test::slurp(kOut / "du5" / "nakagawa_existing" / "slip" / "slip.json");
  // U/σ_ini = 0 everywhere: Fs(Δu) is the static Fs (k_h = 0)
  CHECK(json_number(j0, "fs_du") == Approx(json_number(jb, "fs_kh")).epsilon(1e-9));
  CHECK(json_number(j5, "fs_du") < json_number(j0, "fs_du"));
  // the run's settlement 3.29 m = 0.47 H: the paper's 0.6 < Fs(Δu) <= 0.8
  CHECK(json_number(j5, "crest_settlement_over_H") == Approx(0.47));
  CHECK_THAT(j5, Catch::Contains("\"table4_fs_du_class\": \"0.6 < Fs <= 0.8\""));
  // a run folder without the points file is bad input that says how to make it
  fs::create_directories(kOut / "empty_run");
  auto e = run_ryudo("slip --builtin nakagawa_existing --du " + (kOut / "empty_run").string());
  CHECK(e.rc == 2);
  CHECK_THAT(e.output, Catch::Contains("du-from-run"));
}
