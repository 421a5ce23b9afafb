// The radius-study case files (cases/yodogawa_radius): the three differ only in run.name and the disc
// radius (the 2-D contact stiffnesses do not depend on R, README.md), and the 15 cm and 30 cm cases pack,
// settle and shake on the same small strip (test_strip.geo) with a disc count and a time step that follow
// the radius: discs ∝ R⁻², dt ∝ R (same K_n, disc mass ∝ R²).
#include <catch2/catch.hpp>

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using ryudo::test::json_key;
using ryudo::test::run_ryudo;
using ryudo::test::slurp;

namespace {
// The case text without its first line (the header names R), with run.name and radius_m values blanked.
std::string normalised(const std::string& text, const std::string& name, const std::string& radius, int* radius_lines) {
  std::istringstream in(text);
  std::string line, out;
  std::getline(in, line);  // header
  *radius_lines = 0;
  while (std::getline(in, line)) {
    if (line == "name = \"" + name + "\"") line = "name = NAME";
    if (line == "radius_m = " + radius) {
      line = "radius_m = R";
      ++*radius_lines;
    }
    out += line + "\n";
  }
  return out;
}
}  // namespace

TEST_CASE("radius-study case files differ only in the radius", "[report][radius]") {
  struct C {
    const char* file;
    const char* name;
    const char* radius;
  };
  const std::vector<C> cs = {{"case_R30.toml", "yodogawa_radius_R30", "0.30"},
                             {"case_R15.toml", "yodogawa_radius_R15", "0.15"},
                             {"case_R7p5.toml", "yodogawa_radius_R7p5", "0.075"}};
  std::vector<std::string> texts;
  for (const auto& c : cs) {
    const std::string t = slurp(ryudo::test::source(std::string("cases/yodogawa_radius/") + c.file));
    REQUIRE(!t.empty());
    int n = 0;
    texts.push_back(normalised(t, c.name, c.radius, &n));
    INFO(c.file);
    CHECK(n == 4);  // every material at this radius
  }
  CHECK(texts[1] == texts[0]);
  CHECK(texts[2] == texts[0]);
}

TEST_CASE("radius-study cases run on a strip: discs ~ R^-2, dt ~ R", "[report][radius]") {
  const std::string out = "test_out/radius_cases";
  double discs[2], dt[2];
  int k = 0;
  for (const char* r : {"R30", "R15"}) {
    const std::string c = ryudo::test::source(std::string("cases/yodogawa_radius/case_") + r + ".toml").string();
    auto run = run_ryudo("-q run " + c + " --out " + out + " --threads 1 --t-end 0.1 --set geometry.file=test_strip.geo" +
                         " --set \"outputs.crest=[1.0, 5.0]\" --set outputs.slip=false --set outputs.vtu_interval_s=0" +
                         // the case's 6.2 m embankment height is taller than the 4 m strip (refused: io/case_checks.cpp)
                         " --set outputs.H_m=2.0" +
                         // the 30 cm strip (≈ 70 discs) stalls at a ratio of 1.2e-3: the strip checks the scaling only
                         " --set stages.settle.tolerance=5e-3 --set stages.settle.t_max_s=20");
    INFO(run.output);
    REQUIRE(run.rc == 0);
    const std::string sum = slurp(fs::path(out) / (std::string("yodogawa_radius_") + r) / "summary.json");
    INFO(sum);
    discs[k] = json_key(sum, "discs");
    dt[k] = json_key(sum, "dt_s");
    CHECK(json_key(sum, "settle_unbalanced_ratio") <= 5e-3);
    CHECK(json_key(sum, "shake_duration_s") == Approx(0.1).margin(1e-9));
    ++k;
  }
  // Halving R: four times the discs on the same area (±10 %: packing at the walls and the achieved porosity
  // differ). The packed dt is not compared here: it follows ρ_d of the porosity achieved per region, which on
  // this ≈ 70-disc strip lies 0.05 above the full domain's (measured 0.522 for 15/30 cm; 0.492 and 0.501 for
  // the full domains 15/30 and 7.5/15 cm); the nominal dt of `ryudo info` is compared below.
  INFO("discs " << discs[0] << " -> " << discs[1] << ", packed dt " << dt[0] << " -> " << dt[1]);
  CHECK(discs[1] / discs[0] == Approx(4.0).epsilon(0.10));
}

TEST_CASE("radius-study cases: the same contact stiffness, dt proportional to R", "[report][radius]") {
  // `ryudo info`: dt = 0.2 sqrt(m_min / k_max) from the nominal packing (R_min = 0.833 R̄, target porosity)
  std::vector<double> dt, kmax;
  for (const char* r : {"R30", "R15", "R7p5"}) {
    auto info = run_ryudo("info " + ryudo::test::source(std::string("cases/yodogawa_radius/case_") + r + ".toml").string());
    INFO(info.output);
    REQUIRE(info.rc == 0);
    const auto i = info.output.find("\ndt = ");
    const auto k = info.output.find("k_max ");
    REQUIRE(i != std::string::npos);
    REQUIRE(k != std::string::npos);
    dt.push_back(std::stod(info.output.substr(i + 6)));
    kmax.push_back(std::stod(info.output.substr(k + 6)));
  }
  INFO("dt " << dt[0] << " " << dt[1] << " " << dt[2] << ", k_max " << kmax[0] << " " << kmax[1] << " " << kmax[2]);
  CHECK(kmax[1] == Approx(kmax[0]).epsilon(1e-6));  // K_n does not depend on R (2-D, README.md)
  CHECK(kmax[2] == Approx(kmax[0]).epsilon(1e-6));
  CHECK(dt[1] / dt[0] == Approx(0.5).epsilon(1e-3));  // disc mass ∝ R² at the same K_n: dt ∝ R
  CHECK(dt[2] / dt[1] == Approx(0.5).epsilon(1e-3));
}
