// Circular slip and countermeasures (docs/slip.md, "Countermeasures"): improved ground counts with
// its own strength where a slip surface cuts it (and --cut forces circles through it); piles and
// walls are structures that are either never crossed (barriers) or crossed and not counted, and the
// results name them.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "io/case.hpp"
#include "io/json.hpp"
#include "slip/circular.hpp"
#include "tests/test_util.hpp"
#include "verification/slip/run_slip.hpp"

using namespace ryudo;
using namespace ryudo::slip;
namespace fs = std::filesystem;
constexpr double kDeg = M_PI / 180;

namespace {
Layer layer(const std::string& name, std::vector<Vec2> p, double gamma, double phi_deg, double c) {
  Layer L;
  L.name = name;
  L.polygon = std::move(p);
  L.unit_weight = gamma;
  L.phi = phi_deg * kDeg;
  L.c = c;
  return L;
}

// A 6 m fill (φ 30°, c 5 kPa) on a 10 m soft clay (c 20 kPa); in front of the toe (x = 20) the clay
// is improved over x = 5..15 (c = c_dmm).
Section dike(double c_dmm) {
  Section s;
  s.name = "dike with improved ground";
  s.layers = {layer("clay_front", {{0, 0}, {5, 0}, {5, 10}, {0, 10}}, 16e3, 0, 20e3),
              layer("DMM", {{5, 0}, {15, 0}, {15, 10}, {5, 10}}, 16e3, 0, c_dmm),
              layer("clay", {{15, 0}, {60, 0}, {60, 10}, {15, 10}}, 16e3, 0, 20e3),
              layer("fill", {{20, 10}, {60, 10}, {60, 16}, {35, 16}}, 18e3, 30, 5e3)};
  s.improved = {"DMM"};
  return s;
}

SearchOptions box() {
  SearchOptions so;
  so.xc_min = 15, so.xc_max = 50, so.yc_min = 17, so.yc_max = 45, so.yt_min = 0.5, so.yt_max = 14;
  so.nx = so.ny = so.nt = 12;
  return so;
}

bool cuts(const Result& r, const Section& s, const std::string& name, bool* improved = nullptr) {
  for (const auto& c : layer_cuts(r, s))
    if (c.layer == name) {
      if (improved) *improved = c.improved;
      return c.length > 0;
    }
  return false;
}

}  // namespace

TEST_CASE("improved ground counts with its strength; --cut forces circles through it", "[slip][countermeasure]") {
  Options o;
  o.kh = 0.18;
  const Section s = dike(200e3);
  Analyzer a(s);
  const auto free = search(a, o, box());
  REQUIRE(free.critical.valid);
  Options forced = o;
  forced.must_cut = {"DMM"};
  const auto f1 = search(a, forced, box());
  REQUIRE(f1.critical.valid);
  bool improved = false;
  CHECK(cuts(f1.critical, s, "DMM", &improved));
  CHECK(improved);
  CHECK(f1.critical.Fs >= free.critical.Fs - 1e-9);
  INFO("free " << free.critical.Fs << " forced " << f1.critical.Fs);
  // the improved ground's strength enters the forced circle: twice c, a higher Fs
  const Section s2 = dike(400e3);
  Analyzer a2(s2);
  const auto f2 = search(a2, forced, box());
  REQUIRE(f2.critical.valid);
  CHECK(f2.critical.Fs > f1.critical.Fs + 1e-3);
  // with the 'improvement' as weak as the clay, the forced circle is weaker than with it
  Analyzer a0(dike(20e3));
  const auto f0 = search(a0, forced, box());
  REQUIRE(f0.critical.valid);
  CHECK(f0.critical.Fs < f1.critical.Fs);
  // a prefix pattern is the same as the name here; an unknown layer is bad input
  forced.must_cut = {"DM*"};
  CHECK(search(a, forced, box()).critical.Fs == Approx(f1.critical.Fs).epsilon(1e-12));
  forced.must_cut = {"nope"};
  CHECK_THROWS_AS(search(a, forced, box()), InputError);
  CHECK(layer_matches("DMM_*", "DMM_L3"));
  CHECK_FALSE(layer_matches("DMM_*", "L3_sand"));
  CHECK_FALSE(layer_matches("DMM", "DMM_L3"));
}

TEST_CASE("structures: crossed and not counted, or barriers; apply_structures", "[slip][countermeasure]") {
  Options o;
  o.kh = 0.18;
  Section s = dike(200e3);
  // a pile through the slope at x = 27 (ground there 10 + 6·7/15 = 12.8 m) to the base
  s.structures.push_back({"pile p", {{27, 12.8}, {27, 0}}, false});
  Analyzer ign(s);
  const auto ri = search(ign, o, box());
  REQUIRE(ri.critical.valid);
  const auto x = crossings(ri.critical, s.structures);
  REQUIRE(x.size() == 1);  // the critical slope circle crosses the pile, which counts for nothing
  CHECK(x[0].name == "pile p");
  CHECK(x[0].at.x == Approx(27));
  CHECK_THAT(crossings_text(x), Catch::Contains("pile p at (27.00,"));

  Section sw = s;
  apply_structures(sw, "walls");  // a pile is not a wall: it stays a structure
  CHECK(sw.barriers.empty());
  CHECK(sw.structures.size() == 1);
  Section sb = s;
  apply_structures(sb, "barrier");
  CHECK(sb.structures.empty());
  REQUIRE(sb.barriers.size() == 1);
  Analyzer bar(sb);
  const auto rb = search(bar, o, box());
  REQUIRE(rb.critical.valid);
  CHECK(crossings(rb.critical, {sb.barriers[0]}).empty());
  CHECK(rb.critical.Fs > ri.critical.Fs);  // a pile that may not be crossed: the upper bound
  Section swall = s;
  swall.structures[0].wall = true;
  apply_structures(swall, "walls");
  CHECK(swall.barriers.size() == 1);
  CHECK_THROWS_AS(apply_structures(s, "sometimes"), InputError);
}

// The Naka-gawa (c) case with the sheet pile as a rigid wall (make_cases.py --sheet-pile rigid): the default case
// has it as a beam pile, which the slip method crosses and does not count, like the pipe pile.
TEST_CASE("ryudo slip on the Naka-gawa (c) case: the rule is printed, the DMM zone can be forced", "[slip][countermeasure][cli]") {
  using ryudo::test::run_ryudo;
  const std::string c = ryudo::test::source("cases/nakagawa_dmm_pile/case_rigid.toml").string();
  const fs::path out = fs::path("test_out") / "slip_countermeasure";
  fs::remove_all(out);
  auto num = [](const std::string& t, const std::string& k) {
    std::smatch m;
    return std::regex_search(t, m, std::regex("\"" + k + "\"\\s*:\\s*(-?[0-9.eE+-]+)")) ? std::stod(m[1]) : -1.0;
  };
  auto r = run_ryudo("slip " + c + " --out " + (out / "free").string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK_THAT(r.output, Catch::Contains("Improved ground (DMM_L5, DMM_L4, DMM_L3) counts"));
  CHECK_THAT(r.output, Catch::Contains("pile pipe NOT COUNTED"));
  CHECK_THAT(r.output, Catch::Contains("Barriers (no slip surface may cross them): wall sheet_pile"));
  const std::string jf = ryudo::test::slurp(out / "free" / "nakagawa_dmm_pile_rigid" / "slip" / "slip.json");
  auto f = run_ryudo("-q slip " + c + " --cut 'DMM_*' --out " + (out / "forced").string());
  INFO(f.output);
  REQUIRE(f.rc == 0);
  const std::string jc = ryudo::test::slurp(out / "forced" / "nakagawa_dmm_pile_rigid" / "slip" / "slip.json");
  CHECK_THAT(jc, Catch::Contains("\"fs_kh_cuts_improved_ground\": true"));
  CHECK(num(jc, "fs_kh") > num(jf, "fs_kh") + 0.1);
  auto bad = run_ryudo("slip " + c + " --cut DMM_L9 --out " + out.string());
  CHECK(bad.rc == 2);
  CHECK_THAT(bad.output, Catch::Contains("DMM_L9"));
  auto bad2 = run_ryudo("slip " + c + " --structures sometimes --out " + out.string());
  CHECK(bad2.rc == 2);
  CHECK_THAT(bad2.output, Catch::Contains("--structures"));
}

TEST_CASE("end of a dike run: the summary names the countermeasure rule, as ryudo slip does", "[slip][countermeasure][run]") {
  const auto cf = io::CaseFile::load(ryudo::test::source("cases/nakagawa_dmm_pile/case_rigid.toml"));
  const fs::path dir = fs::path("test_out") / "slip_countermeasure_run";
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "slip_du_points.csv");  // a run with no excess pore pressure
    f << "x_m,y_m,u_ratio\n";
    for (int i = 0; i <= 100; ++i)
      for (int k = 0; k <= 35; ++k) f << i << ',' << k << ",0\n";
  }
  io::JsonObject j;
  verification::sliprun::add_to_run_summary(cf, dir, j);
  const std::string t = j.dump();
  INFO(t);
  CHECK_THAT(t, Catch::Contains("barriers (never crossed): wall sheet_pile"));
  CHECK_THAT(t, Catch::Contains("crossed and not counted: pile pipe"));
  CHECK_THAT(t, Catch::Contains("improved ground counted with its c, phi: DMM_L5, DMM_L4, DMM_L3"));
  CHECK_THAT(t, Catch::Contains("\"slip_fs_kh_cuts\""));
  // the same section and rule as `ryudo slip CASE.toml` (Fellenius, kh 0.18, the walls as barriers): the
  // command's own Fs (another entry point: its section from the case file), and a direction that must
  // hold: without the seismic coefficient the same search finds a larger Fs
  auto num = [](const std::string& text, const std::string& k) {
    std::smatch m;
    return std::regex_search(text, m, std::regex("\"" + k + "\"\\s*:\\s*(-?[0-9.eE+-]+)")) ? std::stod(m[1]) : -1.0;
  };
  const double fs = num(t, "slip_fs_kh");
  const std::string c = ryudo::test::source("cases/nakagawa_dmm_pile/case_rigid.toml").string();
  auto r = ryudo::test::run_ryudo("-q slip " + c + " --kh 0.18 --method fellenius --out " + (dir / "cli").string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const double fs_cli = num(ryudo::test::slurp(dir / "cli" / "nakagawa_dmm_pile_rigid" / "slip" / "slip.json"), "fs_kh");
  auto r0 = ryudo::test::run_ryudo("-q slip " + c + " --kh 0 --method fellenius --out " + (dir / "cli0").string());
  REQUIRE(r0.rc == 0);
  const double fs0 = num(ryudo::test::slurp(dir / "cli0" / "nakagawa_dmm_pile_rigid" / "slip" / "slip.json"), "fs_kh");
  std::printf("Naka-gawa (c) Fs(kh 0.18): run summary %.6f, ryudo slip %.6f; Fs(kh 0) %.6f\n", fs, fs_cli, fs0);
  CHECK(fs > 0);
  CHECK(fs == Approx(fs_cli).epsilon(1e-9));
  CHECK(fs0 > fs);
}
