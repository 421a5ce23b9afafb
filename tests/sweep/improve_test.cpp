// Improved ground built into a settled state (#21 item 2; coupling/improve.cpp, `kind = "improve"`): on the tiny
// box of tests/sweep/improve_tiny.toml the discs whose centres lie inside the polygon in the settled state, and only
// those, take the material DMM after install; the bonds the summary counts join DMM discs only and hold through the
// shake; a run killed after a shake checkpoint and resumed ends with the same outputs; a run branched from the
// settled checkpoint with another zone improves the other discs. Bad improve modifiers exit 2 naming the file and the
// key before anything is packed.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <csignal>
#include <filesystem>
#include <set>

#include "core/atomic_file.hpp"
#include "coupling/improve.hpp"
#include "dem/model.hpp"
#include "io/checkpoint.hpp"
#include "tests/reliability/resume_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

const std::string kCase = test::source("tests/sweep/improve_tiny.toml").string();
const std::vector<Vec2> kZone = {{1.0, 0.0}, {2.0, 0.0}, {2.0, 0.6}, {1.0, 0.6}};  // the case's polygon

dem::Model model_of(const fs::path& cp) {
  const io::Checkpoint c = io::read_checkpoint(cp);
  dem::Model m;
  m.read_state(c.sections.at("model"), cp.string());
  return m;
}
// Free soil discs (stable ids) whose centres lie inside `zone`.
std::set<int> inside(const dem::Model& m, const std::vector<Vec2>& zone) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k)
    if (!(m.flags()[k] & dem::kFixed) && coupling::polygon_contains(zone, {m.x()[k], m.y()[k]})) s.insert(m.id(k));
  return s;
}
std::set<int> with_material(const dem::Model& m, int mat) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k)
    if (m.material()[k] == mat) s.insert(m.id(k));
  return s;
}
constexpr int kDMM = 1;  // materials in file order: sand 0, DMM 1

}  // namespace

TEST_CASE("polygon helpers: inside, self-intersection, area", "[sweep][improve]") {
  CHECK(coupling::polygon_contains(kZone, {1.5, 0.3}));
  CHECK(!coupling::polygon_contains(kZone, {2.5, 0.3}));
  CHECK(!coupling::polygon_contains(kZone, {1.5, 0.7}));
  CHECK(coupling::polygon_area(kZone) == Approx(0.6));
  CHECK(!coupling::polygon_self_intersects(kZone));
  std::size_t a = 9, b = 9;
  CHECK(coupling::polygon_self_intersects({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, &a, &b));  // a bow tie
  CHECK(a == 0);
  CHECK(b == 2);
  CHECK(coupling::polygon_self_intersects({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));  // folds back on itself
  CHECK(!coupling::polygon_self_intersects({{0, 0}, {2, 0}, {2, 1}, {1, 0.5}, {0, 1}}));  // concave, simple
}

TEST_CASE("a zone improved after settling holds: its discs take the DMM material, bonded; resume and branch agree",
          "[sweep][improve]") {
  fs::remove_all("test_out/improve_straight");
  auto s = test::run_ryudo("run " + kCase + " --out test_out/improve_straight --threads 1");
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const fs::path straight = "test_out/improve_straight/improve_tiny";
  CHECK(s.output.find("modifier dmm: improved ground") != std::string::npos);
  // before install nothing is DMM (the material has no packing region); after it exactly the discs inside
  const dem::Model settled = model_of(straight / "checkpoint_settle.bin");
  CHECK(with_material(settled, kDMM).empty());
  const std::set<int> zone = inside(settled, kZone);
  REQUIRE(zone.size() > 20);
  const dem::Model shaken = model_of(straight / "checkpoint_shake_00003.bin");
  CHECK(with_material(shaken, kDMM) == zone);
  // the bonds: as many as the summary says, each between two improved discs, none broken (strong bonds)
  const auto sum = test::summary(straight / "summary.json");
  REQUIRE(sum.count("improved_discs"));
  CHECK(std::stol(sum.at("improved_discs")) == static_cast<long>(zone.size()));
  const long nb = std::stol(sum.at("improved_bonds"));
  CHECK(nb > static_cast<long>(zone.size()));  // a connected zone: more bonds than discs
  const auto bonds = model_of(straight / "checkpoint_shake.bin").bonds();
  CHECK(static_cast<long>(bonds.size()) == nb);
  long joined = 0, intact = 0;
  for (const auto& bd : bonds) {
    joined += zone.count(bd.id_i) && zone.count(bd.id_j);
    intact += bd.intact;
  }
  CHECK(joined == nb);
  CHECK(intact == nb);
  CHECK(sum.at("improved_bonds_broken") == "0");
  double area = 0;
  for (size_t k = 0; k < settled.size(); ++k)
    if (zone.count(settled.id(k))) area += M_PI * settled.radius()[k] * settled.radius()[k];
  CHECK(std::stod(sum.at("improved_area_m2")) == Approx(area).epsilon(1e-9));
  const double tr = std::stod(sum.at("improved_tau_ratio_max"));
  CHECK(tr > 0);
  CHECK(tr < 1);

  // killed after a shake checkpoint and resumed: the same outputs byte for byte
  const std::string out = "test_out/improve_kill";
  fs::remove_all(out);
  const fs::path cp = fs::path(out) / "improve_tiny" / "checkpoint_shake_00002.bin";
  auto k = test::run_killed(fmt::format("run {} --out {} --threads 1", kCase, out), cp);
  INFO(k.output);
  CHECK(k.rc == 128 + SIGKILL);
  REQUIRE(fs::exists(cp));
  auto q = test::run_ryudo("resume " + cp.string() + " --threads 1");
  INFO(q.output);
  REQUIRE(q.rc == 0);
  int files = 0;
  const int d = test::compare_runs(straight, fs::path(out) / "improve_tiny", files);
  std::printf("improve resume after checkpoint_shake_00002.bin: %d files compared, differences measured %d reference 0\n", files, d);
  CHECK(d == 0);

  // two threads (the parallel path even for this small box): the same outputs
  auto t2 = test::run_ryudo("run " + kCase + " --out test_out/improve_t2 --threads 2 --set run.parallel_min_discs=0");
  INFO(t2.output);
  REQUIRE(t2.rc == 0);
  const int d2 = test::compare_runs(straight, "test_out/improve_t2/improve_tiny", files);
  std::printf("improve with 2 threads against 1: %d files compared, differences measured %d reference 0\n", files, d2);
  CHECK(d2 == 0);

  // branched from the settled checkpoint with the same zone: the same summary figures; with another zone: the
  // discs inside that zone are improved instead, from the same settled state
  auto b = test::run_ryudo("run " + kCase + " --out test_out/improve_branch --threads 1 --from " + (straight / "checkpoint_settle.bin").string());
  INFO(b.output);
  REQUIRE(b.rc == 0);
  const auto sb = test::summary("test_out/improve_branch/improve_tiny/summary.json");
  for (const char* key : {"improved_discs", "improved_bonds", "improved_area_m2", "improved_tau_ratio_max", "crest_settlement_m"})
    CHECK(sb.at(key) == sum.at(key));
  const std::vector<Vec2> other = {{0.2, 0.0}, {0.8, 0.0}, {0.8, 0.4}, {0.2, 0.4}};
  auto o = test::run_ryudo("run " + kCase + " --out test_out/improve_other --threads 1 --set 'modifiers.dmm.polygon=[[0.2, 0.0], [0.8, 0.0], [0.8, 0.4], [0.2, 0.4]]' --from " +
                           (straight / "checkpoint_settle.bin").string());
  INFO(o.output);
  REQUIRE(o.rc == 0);
  const std::set<int> zone2 = inside(settled, other);
  REQUIRE(!zone2.empty());
  CHECK(with_material(model_of("test_out/improve_other/improve_tiny/checkpoint_shake.bin"), kDMM) == zone2);
  CHECK(std::stol(test::summary("test_out/improve_other/improve_tiny/summary.json").at("improved_discs")) == static_cast<long>(zone2.size()));
  // switched off: no DMM disc, no bond; the rest at install still runs (the layout set's common protocol)
  auto f = test::run_ryudo("run " + kCase + " --out test_out/improve_off --threads 1 --set modifiers.dmm.enabled=false --from " +
                           (straight / "checkpoint_settle.bin").string());
  INFO(f.output);
  REQUIRE(f.rc == 0);
  CHECK(with_material(model_of("test_out/improve_off/improve_tiny/checkpoint_shake.bin"), kDMM).empty());
  const auto so = test::summary("test_out/improve_off/improve_tiny/summary.json");
  CHECK(so.at("improved_discs") == "0");
  CHECK(so.at("improved_bonds") == "0");
  CHECK(std::stod(so.at("improved_relax_s")) > 0.1);
  CHECK(std::stod(sum.at("improved_relax_s")) > 0.1);
}

TEST_CASE("bad improve modifiers exit 2 naming the file and the key, before any packing", "[sweep][improve]") {
  struct Bad {
    std::string set, key, words;
  };
  const std::vector<Bad> bad = {
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [2.0, 0.0]]'", "modifiers.dmm.polygon", "2 point(s)"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [2.0, 0.6], [2.0, 0.0], [1.0, 0.6]]'", "modifiers.dmm.polygon", "self-intersecting"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [5.0, 0.0], [5.0, 0.6], [1.0, 0.6]]'", "modifiers.dmm.polygon", "outside the model"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [1.5, 0.3], [2.0, 0.6]]'", "modifiers.dmm.polygon", "self-intersecting"},  // collinear
      {"modifiers.dmm.material='\"NOPE\"'", "modifiers.dmm.material", "no table [materials.NOPE]"},
      {"modifiers.dmm.material='\"sand\"'", "modifiers.dmm.material", "fills the region 'box'"},
      {"modifiers.dmm.band_m=0.5", "modifiers.dmm.band_m", "a key of the bond and scale_stiffness modifiers"},
      {"modifiers.dmm.group='\"box\"'", "modifiers.dmm.group", "both polygon and group"},
      {"modifiers.dmm.kind='\"bond\"'", "modifiers.dmm.polygon", "on a modifier of kind \"bond\""},
      {"modifiers.dmm.bond_shear_Pa=0", "modifiers.dmm.bond_shear_Pa", "a bond strength > 0 Pa"},
      {"materials.DMM.group='\"\"' --set modifiers.dmm.enabled=false --set modifiers.dmm.material='\"NOPE\"'", "modifiers.dmm.material",
       "no table [materials.NOPE]"},  // a switched-off zone is still checked
  };
  int n = 0;
  for (const auto& b : bad) {
    const std::string out = fmt::format("test_out/improve_bad{}", n++);
    fs::remove_all(out);
    auto r = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --set " + b.set);
    INFO(b.set << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("improve_tiny.toml") != std::string::npos);
    CHECK(r.output.find(b.key) != std::string::npos);
    CHECK(r.output.find(b.words) != std::string::npos);
    CHECK(r.output.find("packed region") == std::string::npos);
    CHECK(!fs::exists(fs::path(out) / "improve_tiny" / "checkpoint_pack.bin"));
  }
}

TEST_CASE("a sweep whose layout axis varies the zone branches from one settled state per seed", "[sweep][improve]") {
  const std::string sweep = test::source("tests/sweep/improve_layouts.toml").string();
  fs::remove_all("test_out/improve_sweep");
  auto p = test::run_ryudo("sweep plan " + sweep + " --out test_out/improve_sweep");
  INFO(p.output);
  REQUIRE(p.rc == 0);
  CHECK(p.output.find("6 run(s)") != std::string::npos);
  CHECK(p.output.find("settle runs: 2 (pack + settle), 4 row(s) branch") != std::string::npos);
  auto r = test::run_ryudo("sweep run " + sweep + " --out test_out/improve_sweep -j 2");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const fs::path d = "test_out/improve_sweep/improve_layouts";
  // the rows of one seed share the settled state: the branch rows ran `--from` their seed's settle row
  for (const char* row : {"improve_tiny-w05-s3", "improve_tiny-w05-s4", "improve_tiny-none-s3", "improve_tiny-none-s4"}) {
    const std::string j = test::slurp(d / row / "sweep_row.json");
    CHECK(j.find("\"mode\": \"branch\"") != std::string::npos);
    CHECK(test::summary(d / row / "summary.json").count("branched_from"));
  }
  for (int seed : {3, 4}) {
    const dem::Model settled = model_of(d / fmt::format("improve_tiny-w1-s{}", seed) / "checkpoint_settle.bin");
    const std::vector<Vec2> narrow = {{1.25, 0.0}, {1.75, 0.0}, {1.75, 0.6}, {1.25, 0.6}};
    const auto wide = test::summary(d / fmt::format("improve_tiny-w1-s{}", seed) / "summary.json");
    const auto thin = test::summary(d / fmt::format("improve_tiny-w05-s{}", seed) / "summary.json");
    CHECK(std::stol(wide.at("improved_discs")) == static_cast<long>(inside(settled, kZone).size()));
    CHECK(std::stol(thin.at("improved_discs")) == static_cast<long>(inside(settled, narrow).size()));
    CHECK(std::stol(thin.at("improved_discs")) < std::stol(wide.at("improved_discs")));
    CHECK(test::summary(d / fmt::format("improve_tiny-none-s{}", seed) / "summary.json").at("improved_discs") == "0");
  }
  // compare: the layouts of one seed are paired
  auto c = test::run_ryudo("compare " + d.string() + " -o test_out/improve_sweep/cmp");
  INFO(c.output);
  REQUIRE(c.rc == 0);
  const auto rows = test::csv_table(test::slurp("test_out/improve_sweep/cmp_diff.csv"));
  int paired = 0, crest = 0;
  for (const auto& row : rows)
    if (row.at("metric") == "crest_settlement_m") {
      ++crest;
      paired += row.at("pairing") == "paired";
    }
  CHECK(crest == 2);
  CHECK(paired == 2);
}
