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
#include <map>
#include <regex>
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

dem::Model model_of(const fs::path& cp) {
  const io::Checkpoint c = io::read_checkpoint(cp);
  dem::Model m;
  m.read_state(c.sections.at("model"), cp.string());
  return m;
}
// Free soil discs (stable ids) whose centres lie in the axis-aligned rectangle [x0, x1) × [y0, y1) (review finding 14:
// an oracle independent of coupling::polygon_contains; half-open as the even-odd rule is on the left/bottom and
// right/top edges of a rectangle, whichever way round its corners are listed).
struct Rect {
  double x0, y0, x1, y1;
  std::vector<Vec2> ccw() const { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
  std::vector<Vec2> cw() const { return {{x0, y0}, {x0, y1}, {x1, y1}, {x1, y0}}; }
  std::string toml(bool clockwise = false) const {
    std::string s;
    for (Vec2 p : clockwise ? cw() : ccw()) s += fmt::format("{}[{:.17g}, {:.17g}]", s.empty() ? "" : ", ", p.x, p.y);
    return "[" + s + "]";
  }
};
const Rect kZone{1.0, 0.0, 2.0, 0.6};  // the case's polygon
std::set<int> inside(const dem::Model& m, const Rect& r) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k) {
    const double x = m.x()[k], y = m.y()[k];
    if (!(m.flags()[k] & dem::kFixed) && r.x0 <= x && x < r.x1 && r.y0 <= y && y < r.y1) s.insert(m.id(k));
  }
  return s;
}
// The rough base the shake fixes (stages.shake.rough_base = "fixed"): every disc whose lowest point lies within 2 r_max
// of the base (y = 0 in the box), r_max = radius_m × the radius range's upper end (0.05 m × 1.167), in the state
// before the improve install (the settled state: the tiny box has no piles). Written here from that rule.
std::set<int> rough_base(const dem::Model& settled) {
  std::set<int> s;
  for (size_t k = 0; k < settled.size(); ++k)
    if (settled.y()[k] - settled.radius()[k] <= 2 * 0.05 * 1.167) s.insert(settled.id(k));
  return s;
}
std::set<int> fixed_discs(const dem::Model& m) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k)
    if (m.flags()[k] & dem::kFixed) s.insert(m.id(k));
  return s;
}
// The discs a zone improves: those inside it, less the rough base's (they stay host soil).
std::set<int> improved(const dem::Model& settled, const Rect& r) {
  std::set<int> s = inside(settled, r);
  for (int id : rough_base(settled)) s.erase(id);
  return s;
}
std::set<int> free_discs(const dem::Model& m) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k)
    if (!(m.flags()[k] & dem::kFixed)) s.insert(m.id(k));
  return s;
}
std::set<int> with_material(const dem::Model& m, int mat) {
  std::set<int> s;
  for (size_t k = 0; k < m.size(); ++k)
    if (m.material()[k] == mat) s.insert(m.id(k));
  return s;
}
constexpr int kDMM = 1;  // materials in file order: sand 0, DMM 1

// A case file written for a test: the text of the case `base` with the part from the line `from` up to the line `to`
// (table headers; `to` empty: to the end) replaced by `insert`; `from` empty: `insert` goes in before `to` (`to` empty
// too: at the end). Returns `path`.
std::string case_variant(const std::string& path, const std::string& base, const std::string& from, const std::string& to,
                         const std::string& insert) {
  const std::string text = read_file(base);
  size_t at = from.empty() ? std::string::npos : text.find(from);
  if (!from.empty()) REQUIRE(at != std::string::npos);
  size_t end = to.empty() ? text.size() : text.find(to, at == std::string::npos ? 0 : at);
  REQUIRE(end != std::string::npos);
  if (from.empty()) at = end;
  fs::create_directories(fs::path(path).parent_path());
  write_file_atomic(path, text.substr(0, at) + insert + text.substr(end));
  return path;
}
// The pile box of tests/reliability/pile_resume.toml with an improved material DMM and a zone `polygon` of it in place of
// the part [from, to) (as case_variant), written to `path`.
const std::string kPileBox = test::source("tests/reliability/pile_resume.toml").string();
std::string pile_box_zone(const std::string& path, const std::string& from, const std::string& polygon, const std::string& before = "") {
  return case_variant(path, kPileBox, from, "[outputs]",
                      before +
                          "[materials.DMM]\ngroup = \"\"\nunit_weight_N_per_m3 = 17700.0\nradius_m = 0.30\nkn_N_per_m = 7.2e8\n"
                          "ks_N_per_m = 7.2e8\nfriction_deg = 35.0\ndamping_ratio = 0.1\n"
                          "[modifiers.dmm]\nkind = \"improve\"\npolygon = " + polygon + "\nmaterial = \"DMM\"\n");
}

}  // namespace

TEST_CASE("polygon helpers: inside, self-intersection, area", "[sweep][improve]") {
  CHECK(coupling::polygon_contains(kZone.ccw(), {1.5, 0.3}));
  CHECK(!coupling::polygon_contains(kZone.ccw(), {2.5, 0.3}));
  CHECK(!coupling::polygon_contains(kZone.ccw(), {1.5, 0.7}));
  CHECK(coupling::polygon_area(kZone.ccw()) == Approx(0.6));
  CHECK(coupling::polygon_area(kZone.cw()) == Approx(-0.6));
  CHECK(!coupling::polygon_self_intersects(kZone.ccw()));
  // on the edges: in on the left and bottom, out on the right and top, either way round (as the oracle inside())
  for (const auto& poly : {kZone.ccw(), kZone.cw()}) {
    CHECK(coupling::polygon_contains(poly, {1.0, 0.3}));
    CHECK(!coupling::polygon_contains(poly, {2.0, 0.3}));
    CHECK(coupling::polygon_contains(poly, {1.5, 0.0}));
    CHECK(!coupling::polygon_contains(poly, {1.5, 0.6}));
  }
  std::size_t a = 9, b = 9;
  CHECK(coupling::polygon_self_intersects({{0, 0}, {1, 1}, {1, 0}, {0, 1}}, &a, &b));  // a bow tie
  CHECK(a == 0);
  CHECK(b == 2);
  CHECK(coupling::polygon_self_intersects({{0, 0}, {2, 0}, {1, 0}, {1, 1}}));  // folds back on itself
  CHECK(!coupling::polygon_self_intersects({{0, 0}, {2, 0}, {2, 1}, {1, 0.5}, {0, 1}}));  // concave, simple
  // review finding 10: a fold-back written in decimals (0.1, 0.2, 0.3 are not exactly collinear in binary)
  CHECK(coupling::polygon_self_intersects({{0.3, 0.1}, {0.7, 0.5}, {0.6, 0.4}, {0.3, 0.9}}));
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
  const std::set<int> zone = improved(settled, kZone);
  REQUIRE(zone.size() > 20);
  const dem::Model shaken = model_of(straight / "checkpoint_shake_00003.bin");
  CHECK(with_material(shaken, kDMM) == zone);
  // and every other free disc kept its settled material (sand)
  std::set<int> rest = free_discs(settled);
  for (int id : zone) rest.erase(id);
  CHECK(with_material(shaken, 0) == rest);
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
  const Rect other{0.2, 0.0, 0.8, 0.4};
  auto o = test::run_ryudo("run " + kCase + " --out test_out/improve_other --threads 1 --set 'modifiers.dmm.polygon=" + other.toml() + "' --from " +
                           (straight / "checkpoint_settle.bin").string());
  INFO(o.output);
  REQUIRE(o.rc == 0);
  const std::set<int> zone2 = improved(settled, other);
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
  // the rest at install ended because the section came back to rest (the unbalanced ratio of the settled state or
  // the settle's tolerance 2e-3), not at its cap stages.load.t_max_s / 2 = 5 s (review finding 14: "> 0.1 s" held by
  // construction)
  for (const auto* sm : {&sum, &so}) {
    const double target = std::max(2e-3, std::stod(sm->at("settle_unbalanced_ratio")));
    CHECK(std::stod(sm->at("improved_relax_unbalanced_ratio")) < target);
    CHECK(std::stod(sm->at("improved_relax_s")) < 5.0);
  }

  // review finding 14: a clockwise polygon improves the same discs; a disc centre on a zone's edge is inside on its
  // left (and bottom) edge and outside on its right (and top) edge: each branch's DMM discs equal the half-open
  // rectangle oracle. The disc: the free disc nearest (1.5, 0.3); zones 0.3 m wide either side of its centre.
  auto branch = [&](const std::string& tag, const std::string& poly) {
    const std::string out = "test_out/improve_" + tag;
    fs::remove_all(out);
    auto rr = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --t-end 0.01 --set 'modifiers.dmm.polygon=" + poly +
                              "' --from " + (straight / "checkpoint_settle.bin").string());
    INFO(rr.output);
    REQUIRE(rr.rc == 0);
    return with_material(model_of(fs::path(out) / "improve_tiny" / "checkpoint_shake.bin"), kDMM);
  };
  CHECK(branch("cw", kZone.toml(true)) == zone);
  size_t near = 0;
  for (size_t k = 0; k < settled.size(); ++k)
    if (!(settled.flags()[k] & dem::kFixed) &&
        norm(Vec2{settled.x()[k], settled.y()[k]} - Vec2{1.5, 0.3}) < norm(Vec2{settled.x()[near], settled.y()[near]} - Vec2{1.5, 0.3}))
      near = k;
  const double xc = settled.x()[near], yc = settled.y()[near];
  const Rect left{xc - 0.3, yc - 0.2, xc, yc + 0.2}, right{xc, yc - 0.2, xc + 0.3, yc + 0.2};
  const std::set<int> in_right = branch("edge_right", right.toml(true)), in_left = branch("edge_left", left.toml());
  CHECK(in_right == improved(settled, right));
  CHECK(in_left == improved(settled, left));
  CHECK(in_right.count(settled.id(near)) == 1);  // on the zone's left edge
  CHECK(in_left.count(settled.id(near)) == 0);   // on its right edge
}

// The rough base was chosen at the shake's start, after the improve install: zone discs at the base became prescribed
// base discs (10 of 24 on the pile box) and their bonds tied the zone to the base. Now it is chosen before the install,
// in the host soil: the same discs with the zone on, switched off, and without any improve modifier (the zone of
// improve_tiny.toml reaches down to the base), none of them improved, and the zone's other discs all improved.
TEST_CASE("the rough base is the host soil's, the same with and without the zone", "[sweep][improve]") {
  const std::string out = "test_out/improve_base";
  fs::remove_all(out);
  auto on = test::run_ryudo("run " + kCase + " --out " + out + "/on --threads 1 --t-end 0.01");
  INFO(on.output);
  REQUIRE(on.rc == 0);
  const fs::path settle_cp = fs::path(out) / "on/improve_tiny/checkpoint_settle.bin";
  auto off = test::run_ryudo("run " + kCase + " --out " + out + "/off --threads 1 --t-end 0.01 --set modifiers.dmm.enabled=false --from " +
                             settle_cp.string());
  INFO(off.output);
  REQUIRE(off.rc == 0);
  // the case without its improve modifier (the DMM material left unused)
  case_variant(out + "/improve_none.toml", kCase, "[modifiers.dmm]", "[stages.settle]", "");
  auto none = test::run_ryudo("run " + out + "/improve_none.toml --out " + out + "/none --threads 1 --t-end 0.01 --from " + settle_cp.string());
  INFO(none.output);
  REQUIRE(none.rc == 0);
  const dem::Model settled = model_of(settle_cp);
  const std::set<int> base = rough_base(settled);
  REQUIRE(base.size() > 20);
  const dem::Model m_on = model_of(fs::path(out) / "on/improve_tiny/checkpoint_shake.bin");
  const std::set<int> f_on = fixed_discs(m_on), f_off = fixed_discs(model_of(fs::path(out) / "off/improve_tiny/checkpoint_shake.bin")),
                      f_none = fixed_discs(model_of(fs::path(out) / "none/improve_tiny/checkpoint_shake.bin"));
  CHECK(f_on == base);
  CHECK(f_off == base);
  CHECK(f_none == base);
  const std::set<int> dmm = with_material(m_on, kDMM);
  long dmm_fixed = 0;
  for (int id : dmm) dmm_fixed += f_on.count(id);
  std::printf("rough base: %zu disc(s) (zone on %zu, off %zu, no modifier %zu); zone discs in it measured %ld reference 0\n",
              base.size(), f_on.size(), f_off.size(), f_none.size(), dmm_fixed);
  CHECK(dmm_fixed == 0);
  const std::set<int> in_zone = inside(settled, kZone);
  long in_zone_base = 0;
  for (int id : in_zone) in_zone_base += base.count(id);
  REQUIRE(in_zone_base > 0);  // the zone reaches the base: the check can fail
  CHECK(dmm == improved(settled, kZone));
  const auto s_on = test::summary(fs::path(out) / "on/improve_tiny/summary.json");
  CHECK(std::stol(s_on.at("rough_base_discs")) == static_cast<long>(base.size()));
  CHECK(std::stol(s_on.at("improved_discs_skipped")) == in_zone_base);
  CHECK(test::summary(fs::path(out) / "none/improve_tiny/summary.json").at("rough_base_discs") == s_on.at("rough_base_discs"));
  CHECK(on.output.find(fmt::format("{} of the rough base (they stay host soil)", in_zone_base)) != std::string::npos);
}

// area_ratio < 1 (#21 item 5): pattern = "walls" improves vertical walls inside the zone. The tiny box's zone widened to
// x = 0.2-2.8 m (W = 2.6 m, y = 0-0.6 m), area_ratio 0.3, wall_width_m 0.25: the rule (docs/sweep.md) gives
// n = round(0.3 × 2.6 / 0.25) = 3 walls 0.3 × 2.6 / 3 = 0.26 m wide, one centred in each 2.6 / 3 m bay. Written here from
// that rule: the improved discs are exactly the zone's discs (less the rough base) whose centres lie in a wall, for
// five packing seeds. The achieved ratio (improved disc area / the zone's disc area) against the geometric one (0.3
// for a rectangle): the discs whose centres lie within R_max of one of the 2n wall edges are the only ones that can
// carry area across an edge, at most R_max × H per edge net, so |achieved - geometric| <= 2 n R_max / W = 0.135 here
// (R_max = 1.167 × 0.05 m), the bound the disc size allows per seed; the mean over the seeds is printed.
TEST_CASE("area_ratio < 1: walls of improved ground, the achieved ratio against the geometric one", "[sweep][improve]") {
  const Rect zone{0.2, 0.0, 2.8, 0.6};
  const double ratio = 0.3, W = zone.x1 - zone.x0, r_max = 1.167 * 0.05;
  const long n = 3;
  const double w = ratio * W / n, s = W / n;
  CHECK(std::lround(ratio * W / 0.25) == n);
  const auto in_wall = [&](double x) {
    for (long k = 0; k < n; ++k) {
      const double a = zone.x0 + k * s + 0.5 * (s - w);
      if (a <= x && x < a + w) return true;
    }
    return false;
  };
  const std::string walls = " --set 'modifiers.dmm.polygon=" + zone.toml() +
                            "' --set modifiers.dmm.area_ratio=0.3 --set 'modifiers.dmm.pattern=\"walls\"' --set modifiers.dmm.wall_width_m=0.25";
  std::vector<double> achieved;
  for (int seed : {3, 4, 5, 6, 7}) {
    const std::string out = fmt::format("test_out/improve_walls_s{}", seed);
    fs::remove_all(out);
    auto r = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --t-end 0.01 --set run.seed=" + std::to_string(seed) + walls);
    INFO(r.output);
    REQUIRE(r.rc == 0);
    const fs::path d = fs::path(out) / "improve_tiny";
    const dem::Model settled = model_of(d / "checkpoint_settle.bin");
    const std::set<int> zone_discs = improved(settled, zone);
    std::set<int> want;
    double a_all = 0, a_in = 0;
    for (size_t k = 0; k < settled.size(); ++k) {
      if (!zone_discs.count(settled.id(k))) continue;
      const double a = M_PI * settled.radius()[k] * settled.radius()[k];
      a_all += a;
      if (in_wall(settled.x()[k])) {
        want.insert(settled.id(k));
        a_in += a;
      }
    }
    REQUIRE(want.size() > 10);
    REQUIRE(want.size() < zone_discs.size() / 2);
    CHECK(with_material(model_of(d / "checkpoint_shake.bin"), kDMM) == want);
    const auto sum = test::summary(d / "summary.json");
    CHECK(std::stol(sum.at("improved_discs")) == static_cast<long>(want.size()));
    CHECK(std::stod(sum.at("improved.dmm.area_ratio_requested")) == 0.3);
    CHECK(std::stod(sum.at("improved.dmm.area_ratio_geometric")) == Approx(ratio).epsilon(1e-9));
    CHECK(std::stol(sum.at("improved.dmm.walls")) == n);
    CHECK(std::stod(sum.at("improved.dmm.wall_width_m")) == Approx(w).epsilon(1e-9));
    CHECK(std::stod(sum.at("improved.dmm.wall_spacing_m")) == Approx(s).epsilon(1e-9));
    const double ach = std::stod(sum.at("improved.dmm.area_ratio_achieved"));
    CHECK(ach == Approx(a_in / a_all).epsilon(1e-9));
    CHECK(std::fabs(ach - ratio) <= 2 * n * r_max / W);
    achieved.push_back(ach);
  }
  double mean = 0, sd = 0;
  for (double a : achieved) mean += a / achieved.size();
  for (double a : achieved) sd += (a - mean) * (a - mean) / (achieved.size() - 1);
  sd = std::sqrt(sd);
  std::printf("walls, area ratio 0.3 (geometric 0.3): achieved mean %.4f sd %.4f se %.4f over seeds 3-7 (", mean, sd,
              sd / std::sqrt(static_cast<double>(achieved.size())));
  for (double a : achieved) std::printf(" %.4f", a);
  std::printf(" ); bound per seed %.4f\n", 2 * n * r_max / W);
  // another polygon: a right triangle over the same x extent (height 0.6 (1 - (x - 0.2) / 2.6)): the same walls, and the
  // geometric ratio is the triangle's area inside them over its area, integrated here by hand
  {
    const std::string tri = "[[0.2, 0.0], [2.8, 0.0], [0.2, 0.6]]";
    auto t = test::run_ryudo("run " + kCase + " --out test_out/improve_walls_tri --threads 1 --t-end 0.01" + walls +
                             " --set 'modifiers.dmm.polygon=" + tri + "' --from test_out/improve_walls_s3/improve_tiny/checkpoint_settle.bin");
    INFO(t.output);
    REQUIRE(t.rc == 0);
    const auto H = [&](double x) { return 0.6 * (x - zone.x0) - 0.6 * (x - zone.x0) * (x - zone.x0) / (2 * W); };  // ∫ height
    double in = 0;
    for (long k = 0; k < n; ++k) {
      const double a = zone.x0 + k * s + 0.5 * (s - w);
      in += H(a + w) - H(a);
    }
    const auto st = test::summary("test_out/improve_walls_tri/improve_tiny/summary.json");
    CHECK(std::stod(st.at("improved.dmm.area_ratio_geometric")) == Approx(in / (0.5 * W * 0.6)).epsilon(1e-9));
    CHECK(std::stol(st.at("improved.dmm.walls")) == n);
  }
  // a resume after a shake checkpoint reads the walls back (state version 3): the summary keys survive
  const std::string out = "test_out/improve_walls_resume";
  fs::remove_all(out);
  auto k = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --t-end 0.25" + walls);
  INFO(k.output);
  REQUIRE(k.rc == 0);
  const fs::path cp = fs::path(out) / "improve_tiny" / "checkpoint_shake_00003.bin";  // t = 0.2 s
  REQUIRE(fs::exists(cp));
  const auto before = test::summary(fs::path(out) / "improve_tiny" / "summary.json");
  fs::remove(fs::path(out) / "improve_tiny" / "summary.json");
  auto q = test::run_ryudo("resume " + cp.string() + " --threads 1");
  INFO(q.output);
  REQUIRE(q.rc == 0);
  const auto after = test::summary(fs::path(out) / "improve_tiny" / "summary.json");
  for (const char* key : {"improved.dmm.area_ratio_achieved", "improved.dmm.area_ratio_geometric", "improved.dmm.walls",
                          "improved.dmm.wall_width_m", "improved_discs", "crest_settlement_m"})
    CHECK(after.at(key) == before.at(key));
}

// Bad area_ratio / pattern / wall_width_m: exit 2 naming the file and the key, before any packing.
TEST_CASE("bad walls keys exit 2 naming the file and the key", "[sweep][improve]") {
  struct Bad {
    std::string set, key, words;
  };
  const std::string wide = "'modifiers.dmm.polygon=[[0.2, 0.0], [2.8, 0.0], [2.8, 0.6], [0.2, 0.6]]' --set ";
  const std::vector<Bad> bad = {
      {"modifiers.dmm.area_ratio=0", "modifiers.dmm.area_ratio", "expected a number in (0, 1]"},
      {"modifiers.dmm.area_ratio=1.5", "modifiers.dmm.area_ratio", "out of range"},
      {"modifiers.dmm.area_ratio=0.3", "modifiers.dmm.area_ratio", "without pattern = \"walls\""},
      {"modifiers.dmm.wall_width_m=0.3", "modifiers.dmm.wall_width_m", "wall_width_m without pattern"},
      {"modifiers.dmm.pattern='\"walls\"' --set modifiers.dmm.area_ratio=0.3", "modifiers.dmm.wall_width_m", "missing key"},
      {"modifiers.dmm.pattern='\"grid\"'", "modifiers.dmm.pattern", "expected one of \"walls\""},
      {wide + "modifiers.dmm.pattern='\"walls\"' --set modifiers.dmm.area_ratio=0.3 --set modifiers.dmm.wall_width_m=0",
       "modifiers.dmm.wall_width_m", "a width > 0 m"},
      // 0.3 × 2.6 / 0.1 = 7.8: 8 walls 0.0975 m wide, less than 4 radius_m = 0.2 m
      {wide + "modifiers.dmm.pattern='\"walls\"' --set modifiers.dmm.area_ratio=0.3 --set modifiers.dmm.wall_width_m=0.1",
       "modifiers.dmm.wall_width_m", "narrower than two disc diameters"},
      // 0.9 × 2.6 / 0.5 = 4.68: 5 walls 0.468 m wide at 0.52 m: gaps 0.052 m
      {wide + "modifiers.dmm.pattern='\"walls\"' --set modifiers.dmm.area_ratio=0.9 --set modifiers.dmm.wall_width_m=0.5",
       "modifiers.dmm.area_ratio", "the gaps between the 5 wall(s)"},
  };
  int i = 0;
  for (const auto& b : bad) {
    const std::string out = fmt::format("test_out/improve_badwalls{}", i++);
    fs::remove_all(out);
    auto r = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --set " + b.set);
    INFO(b.set << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("improve_tiny.toml") != std::string::npos);
    CHECK(r.output.find(b.key) != std::string::npos);
    CHECK(r.output.find(b.words) != std::string::npos);
    CHECK(!fs::exists(fs::path(out) / "improve_tiny" / "checkpoint_pack.bin"));
  }
}

TEST_CASE("bad improve modifiers exit 2 naming the file and the key, before any packing", "[sweep][improve]") {
  struct Bad {
    std::string set, key, words;
  };
  const std::vector<Bad> bad = {
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [2.0, 0.0]]'", "modifiers.dmm.polygon", "2 point(s)"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [2.0, 0.6], [2.0, 0.0], [1.0, 0.6]]'", "modifiers.dmm.polygon", "self-intersecting"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [5.0, 0.0], [5.0, 0.6], [1.0, 0.6]]'", "modifiers.dmm.polygon", "outside the model"},
      {"'modifiers.dmm.polygon=[[1.0, 0.0], [1.5, 0.3], [2.0, 0.6]]'", "modifiers.dmm.polygon", "a polygon of no area"},  // collinear
      {"'modifiers.dmm.polygon=[[0.3, 0.1], [0.7, 0.5], [0.6, 0.4], [0.3, 0.9]]'", "modifiers.dmm.polygon", "self-intersecting"},  // folds back, in decimals
      {"modifiers.dmm.material='\"NOPE\"'", "modifiers.dmm.material", "no table [materials.NOPE]"},
      {"modifiers.dmm.material='\"sand\"'", "modifiers.dmm.material", "fills the region 'box'"},
      {"modifiers.dmm.band_m=0.5", "modifiers.dmm.band_m", "a key of the bond and scale_stiffness modifiers"},
      {"modifiers.dmm.group='\"box\"'", "modifiers.dmm.group", "both polygon and group"},
      {"modifiers.dmm.kind='\"bond\"'", "modifiers.dmm.polygon", "on a modifier of kind \"bond\""},
      {"modifiers.dmm.bond_shear_Pa=0", "modifiers.dmm.bond_shear_Pa", "a bond strength > 0 Pa"},
      // review finding 6: the improved material's radii are the host soil's
      {"materials.DMM.radius_m=0.06", "modifiers.dmm.material", "materials.DMM.radius_m = 0.06 m, but the zone lies in materials.sand"},
      {"'materials.DMM.radius_range=[0.9, 1.1]'", "modifiers.dmm.material", "materials.DMM.radius_range = [0.9, 1.1], but the zone lies in materials.sand"},
      // review finding 3: zones do not follow the periodic seam (also when switched off: a layout set switches it on)
      {"geometry.periodic_x=true", "modifiers.dmm.kind", "with geometry.periodic_x = true"},
      {"geometry.periodic_x=true --set modifiers.dmm.enabled=false", "modifiers.dmm.kind", "with geometry.periodic_x = true"},
      {"materials.DMM.group='\"\"' --set modifiers.dmm.enabled=false --set modifiers.dmm.material='\"NOPE\"'", "modifiers.dmm.material",
       "no table [materials.NOPE]"},  // a switched-off zone is still checked
  };
  // a bond modifier in a case without piles would do nothing (the pile extension applies it): refused
  {
    case_variant("test_out/improve_bond_nopile.toml", kCase, "[modifiers.dmm]", "[stages.settle]",
                 "[modifiers.dmm]\nkind = \"bond\"\ngroup = \"box\"\n");
    fs::remove_all("test_out/improve_bad_bond");
    auto r = test::run_ryudo("run test_out/improve_bond_nopile.toml --out test_out/improve_bad_bond --threads 1");
    INFO(r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("improve_bond_nopile.toml: modifiers.dmm.kind") != std::string::npos);
    CHECK(r.output.find("in a case without piles") != std::string::npos);
  }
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
    const Rect narrow{1.25, 0.0, 1.75, 0.6};
    const auto wide = test::summary(d / fmt::format("improve_tiny-w1-s{}", seed) / "summary.json");
    const auto thin = test::summary(d / fmt::format("improve_tiny-w05-s{}", seed) / "summary.json");
    CHECK(std::stol(wide.at("improved_discs")) == static_cast<long>(improved(settled, kZone).size()));
    CHECK(std::stol(thin.at("improved_discs")) == static_cast<long>(improved(settled, narrow).size()));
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

TEST_CASE("the Naka-gawa layouts as improve zones: one settle run per seed", "[sweep][improve][nakagawa]") {
  struct Want {
    const char* file;
    const char* rows;
    const char* settles;
  };
  for (const Want w : {Want{"cases/nakagawa_layouts/dmm_layouts_branch.toml", "66 run(s): 1 base case(s) × 11 layout × 2 input × 3 seed(s)",
                            "settle runs: 3 (pack + settle), 63 row(s) branch"},
                       Want{"cases/nakagawa_layouts/dmm_layouts_branch_reduced.toml",
                            "54 run(s): 1 base case(s) × 9 layout × 2 input × 3 seed(s)", "settle runs: 3 (pack + settle), 51 row(s) branch"},
                       Want{"cases/nakagawa_layouts/pilot_branch_reduced.toml", "24 run(s): 1 base case(s) × 4 layout × 2 input × 3 seed(s)",
                            "settle runs: 3 (pack + settle), 21 row(s) branch"}}) {
    fs::remove_all("test_out/improve_nakagawa_plan");
    auto p = test::run_ryudo(std::string("sweep plan ") + test::source(w.file).string() + " --out test_out/improve_nakagawa_plan");
    INFO(p.output);
    CHECK(p.rc == 0);
    CHECK(p.output.find(w.rows) != std::string::npos);
    CHECK(p.output.find(w.settles) != std::string::npos);
  }
}

// Review finding 1: the improve checks ran only after RunLoop had opened (and cleared) the output folder, so a typo in a
// polygon deleted an earlier run's results and then exited 2; `ryudo info` and `schema --check` accepted the zone.
TEST_CASE("a bad zone is refused before the output folder is touched, and by info and schema --check", "[sweep][improve]") {
  const fs::path dir = "test_out/improve_keep/improve_tiny";
  fs::remove_all("test_out/improve_keep");
  fs::create_directories(dir);
  write_file_atomic(dir / "summary.json", "{\"kept\": 1}\n");
  write_file_atomic(dir / "history.csv", "t\n0\n");
  const std::string bad = "--set 'modifiers.dmm.polygon=[[1.0, 0.0], [2.0, 0.6], [2.0, 0.0], [1.0, 0.6]]'";
  auto r = test::run_ryudo("run " + kCase + " --out test_out/improve_keep --threads 1 " + bad);
  INFO(r.output);
  CHECK(r.rc == 2);
  CHECK(r.output.find("modifiers.dmm.polygon") != std::string::npos);
  CHECK(test::slurp(dir / "summary.json") == "{\"kept\": 1}\n");
  CHECK(test::slurp(dir / "history.csv") == "t\n0\n");
  CHECK(!fs::exists(dir / "resolved.toml"));
  auto i = test::run_ryudo("info " + kCase + " " + bad);
  INFO(i.output);
  CHECK(i.rc == 2);
  CHECK(i.output.find("improve_tiny.toml: modifiers.dmm.polygon") != std::string::npos);
  CHECK(test::run_ryudo("info " + kCase).rc == 0);
  std::string text = read_file(kCase);
  const auto at = text.find("polygon = [[1.0, 0.0], [2.0, 0.0]");
  REQUIRE(at != std::string::npos);
  text.replace(at, std::string("polygon = [[1.0, 0.0], [2.0, 0.0]").size(), "polygon = [[1.0, 0.0], [9.0, 0.0]");
  write_file_atomic("test_out/improve_schema_bad.toml", text);
  auto c = test::run_ryudo("schema --check test_out/improve_schema_bad.toml");
  INFO(c.output);
  CHECK(c.rc == 2);
  CHECK(c.output.find("modifiers.dmm.polygon") != std::string::npos);
  CHECK(c.output.find("outside the model") != std::string::npos);
  CHECK(test::run_ryudo("schema --check " + kCase).rc == 0);
}

namespace {
// The small dike of tests/slip/dike.geo (foundation 40 × 6 m, a trapezoid embankment on it: the model's bounding box
// holds air above the foundation beside the embankment) with an improved material and one zone in the foundation.
std::string dike_case(const std::string& extra = "") {
  std::string text = read_file(test::source("tests/slip/dike_case.toml"));
  const std::string f = "file = \"dike.geo\"";
  text.replace(text.find(f), f.size(), "file = \"" + test::source("tests/slip/dike.geo").string() + "\"");
  text += "\n[materials.DMM]\ngroup = \"\"\nunit_weight_N_per_m3 = 19000.0\nradius_m = 0.2\nkn_N_per_m = 8e8\n"
          "[modifiers.dmm]\nkind = \"improve\"\npolygon = [[1.0, 0.0], [8.0, 0.0], [8.0, 4.0], [1.0, 4.0]]\nmaterial = \"DMM\"\n" + extra;
  fs::create_directories("test_out");
  const std::string path = "test_out/improve_dike.toml";
  write_file_atomic(path, text);
  return path;
}
}  // namespace

// Review finding 5: a zone touching the packed soil only along an edge holds no disc; it was accepted by the checks
// (edges that touch counted as overlapping) and refused only after packing and settling.
TEST_CASE("a zone sharing no area with the packed soil is refused by the checks", "[sweep][improve]") {
  const std::string c = dike_case();
  auto ok = test::run_ryudo("info " + c);
  INFO(ok.output);
  CHECK(ok.rc == 0);
  for (const char* poly : {"[[0.0, 6.0], [10.0, 6.0], [10.0, 9.0], [0.0, 9.0]]",   // on the foundation's top, in the air
                           "[[28.0, 6.0], [36.0, 6.0], [34.0, 9.0]]"}) {          // touches it along y = 6 m, and the slope's foot
    auto r = test::run_ryudo("info " + c + " --set 'modifiers.dmm.polygon=" + poly + "'");
    INFO(poly << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("improve_dike.toml: modifiers.dmm.polygon") != std::string::npos);
    CHECK(r.output.find("shares no area with any packed material region") != std::string::npos);
  }
  // half in the air, half in the foundation: accepted
  CHECK(test::run_ryudo("info " + c + " --set 'modifiers.dmm.polygon=[[0.0, 5.0], [10.0, 5.0], [10.0, 9.0], [0.0, 9.0]]'").rc == 0);
}

namespace {
// improve_tiny.toml with more tables appended (a second zone, a second improved material), written under test_out.
std::string tiny_with(const std::string& extra, const std::string& file = "test_out/improve_tiny2.toml") {
  return case_variant(file, kCase, "", "", "\n" + extra);
}
const std::string kDMM2 = "[materials.DMM2]\ngroup = \"\"\nunit_weight_N_per_m3 = 19000.0\nradius_m = 0.05\nkn_N_per_m = 3.0e8\n"
                          "friction_deg = 40.0\ndamping_ratio = 0.1\n";
}  // namespace

// Review finding 2: two enabled zones sharing an area both took the discs there (a disc of zone 1 got zone 2's
// material but stayed bonded with zone 1's strengths, and was counted twice).
TEST_CASE("overlapping enabled zones are refused naming both; zones sharing an edge are not", "[sweep][improve]") {
  const std::string over = tiny_with(kDMM2 + "[modifiers.dmm2]\nkind = \"improve\"\npolygon = [[1.5, 0.2], [2.5, 0.2], [2.5, 0.8], [1.5, 0.8]]\n"
                                              "material = \"DMM2\"\n");
  auto r = test::run_ryudo("info " + over);
  INFO(r.output);
  CHECK(r.rc == 2);
  CHECK(r.output.find("improve_tiny2.toml: modifiers.dmm2.polygon") != std::string::npos);
  CHECK(r.output.find("overlaps the zone of modifiers.dmm.polygon") != std::string::npos);
  // inside the other (no edges crossing), the same polygon twice: refused too
  for (const char* poly : {"[[1.2, 0.1], [1.8, 0.1], [1.8, 0.5], [1.2, 0.5]]", "[[1.0, 0.0], [2.0, 0.0], [2.0, 0.6], [1.0, 0.6]]",
                           "[[1.0, 0.0], [1.0, 0.6], [2.0, 0.6], [2.0, 0.0]]"}) {
    auto q = test::run_ryudo("info " + over + " --set 'modifiers.dmm2.polygon=" + poly + "'");
    INFO(poly << "\n" << q.output);
    CHECK(q.rc == 2);
    CHECK(q.output.find("overlaps the zone of modifiers.dmm.polygon") != std::string::npos);
  }
  // one of them switched off (a layout set's alternative): accepted; sharing the edge x = 2 m: accepted
  CHECK(test::run_ryudo("info " + over + " --set modifiers.dmm2.enabled=false").rc == 0);
  CHECK(test::run_ryudo("info " + over + " --set 'modifiers.dmm2.polygon=[[2.0, 0.0], [2.5, 0.0], [2.5, 0.6], [2.0, 0.6]]'").rc == 0);
}

// Review finding 4: discs inside a zone that another modifier gave a material of its own (scale_stiffness copies near
// a pile) were left out silently. The small pile box of tests/reliability/pile_resume.toml with a scale_stiffness
// band and an improve zone over the whole band: every scaled copy is inside the zone and counted as skipped.
TEST_CASE("discs a scale_stiffness modifier took are left out of a zone, counted and logged", "[sweep][improve]") {
  pile_box_zone("test_out/improve_pile.toml", "[modifiers.band]", "[[1.5, 0.0], [4.5, 0.0], [4.5, 4.0], [1.5, 4.0]]",
                "[modifiers.band]\nkind = \"scale_stiffness\"\npile = \"pile\"\nband_m = 0.7\nfactor = 2.0\n");
  fs::remove_all("test_out/improve_pile");
  auto r = test::run_ryudo("run test_out/improve_pile.toml --out test_out/improve_pile --threads 1");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const fs::path d = "test_out/improve_pile/pile_resume";
  // the oracle: the discs the band scaled (the pile extension's own count in run.log: all inside the zone); every DMM
  // disc at the end
  const std::smatch mt = [&] {
    std::smatch x;
    static const std::regex re("modifier band: ([0-9]+) disc\\(s\\) near pile pile get");
    std::regex_search(r.output, x, re);
    return x;
  }();
  REQUIRE(mt.size() == 2);
  const long copies = std::stol(mt[1]);
  const dem::Model m = model_of(d / "checkpoint_shake.bin");
  long dmm = 0;
  for (size_t k = 0; k < m.size(); ++k) dmm += m.material()[k] == 1;
  REQUIRE(copies > 0);
  const auto sum = test::summary(d / "summary.json");
  REQUIRE(sum.count("improved_discs_skipped"));
  CHECK(std::stol(sum.at("improved_discs")) == dmm);
  // the run's breakdown: S left out, B of the rough base, F fixed, C scaled; C must be the band's own count, S = B + F + C
  // the summary's
  std::smatch w;
  REQUIRE(std::regex_search(r.output, w, std::regex("modifier dmm: ([0-9]+) disc\\(s\\) inside the zone are left out: ([0-9]+) of the rough "
                                                    "base \\([^)]*\\), ([0-9]+) fixed \\([^)]*\\), ([0-9]+) given")));
  CHECK(std::stol(w[4]) == copies);
  CHECK(std::stol(w[1]) == std::stol(w[2]) + std::stol(w[3]) + copies);
  // the zone reaches the base (y = 0): its base discs stay host soil, and no DMM disc is fixed at the end (the rough base
  // was chosen after the install before: 10 of the 24 DMM discs were)
  CHECK(std::stol(w[2]) > 0);
  long dmm_fixed = 0;
  for (size_t k = 0; k < m.size(); ++k) dmm_fixed += m.material()[k] == 1 && (m.flags()[k] & dem::kFixed);
  CHECK(dmm_fixed == 0);
  CHECK(std::stol(sum.at("improved_discs_skipped")) == std::stol(w[1]));
}

// Review finding 12: summary.json `bonds` / `bonds_broken` (the pile extension's) counted the improve zones' bonds too.
TEST_CASE("the pile's bonds summary counts the bond modifiers' bonds only, not an improve zone's", "[sweep][improve]") {
  pile_box_zone("test_out/improve_pile_bond.toml", "", "[[0.0, 0.0], [1.8, 0.0], [1.8, 3.0], [0.0, 3.0]]");
  fs::remove_all("test_out/improve_pile_bond");
  auto r = test::run_ryudo("run test_out/improve_pile_bond.toml --out test_out/improve_pile_bond --threads 1");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  std::smatch w;
  REQUIRE(std::regex_search(r.output, w, std::regex("modifier band: ([0-9]+) bond\\(s\\) among")));
  const auto sum = test::summary("test_out/improve_pile_bond/pile_resume/summary.json");
  const long pile_bonds = std::stol(w[1]), zone_bonds = std::stol(sum.at("improved_bonds"));
  REQUIRE(pile_bonds > 0);
  REQUIRE(zone_bonds > 0);
  CHECK(std::stol(sum.at("bonds")) == pile_bonds);
  const auto all = model_of("test_out/improve_pile_bond/pile_resume/checkpoint_shake.bin").bonds();
  CHECK(static_cast<long>(all.size()) == pile_bonds + zone_bonds);
  long broken = 0;
  for (long k = 0; k < pile_bonds; ++k) broken += !all[k].intact;
  CHECK(std::stol(sum.at("bonds_broken")) == broken);
}

// A pile inside improved ground: the treated soil grips it. The pile box of tests/reliability/pile_resume.toml (its bond
// band removed) with a zone over the pile (axis x = 3 m, y = 1.5-4 m): the zone's discs touching the proxies inside it
// are bonded to them (include_pile, default true); with include_pile = false, from the same settled state, the same
// soil–soil bonds and none to the pile.
TEST_CASE("a zone holding a pile bonds to its proxies (include_pile)", "[sweep][improve]") {
  pile_box_zone("test_out/improve_pile_in.toml", "[modifiers.band]", "[[1.5, 0.0], [4.5, 0.0], [4.5, 4.0], [1.5, 4.0]]");
  const std::string out = "test_out/improve_pile_in";
  fs::remove_all(out);
  auto on = test::run_ryudo("run test_out/improve_pile_in.toml --out " + out + "/on --threads 1");
  INFO(on.output);
  REQUIRE(on.rc == 0);
  const fs::path d_on = fs::path(out) / "on/pile_resume";
  auto off = test::run_ryudo("run test_out/improve_pile_in.toml --out " + out + "/off --threads 1 --set modifiers.dmm.include_pile=false --from " +
                             (d_on / "checkpoint_settle.bin").string());
  INFO(off.output);
  REQUIRE(off.rc == 0);
  const fs::path d_off = fs::path(out) / "off/pile_resume";
  constexpr int kDmm = 1;  // materials in file order (soil 0, DMM 1); the proxies' materials come after them
  const auto proxy_bonds = [&](const dem::Model& m, long& to_dmm, long& to_other) {
    to_dmm = to_other = 0;
    for (const auto& bd : m.bonds()) {
      const size_t i = m.slot(bd.id_i), j = m.slot(bd.id_j);
      const auto is_proxy = [&](size_t k) { return (m.flags()[k] & dem::kFixed) && m.material()[k] > kDmm; };
      if (is_proxy(i) == is_proxy(j)) continue;
      const size_t soil = is_proxy(i) ? j : i;
      (m.material()[soil] == kDmm ? to_dmm : to_other) += 1;
    }
  };
  const auto s_on = test::summary(d_on / "summary.json"), s_off = test::summary(d_off / "summary.json");
  REQUIRE(s_on.count("improved_pile_bonds"));
  const long pb = std::stol(s_on.at("improved_pile_bonds"));
  long to_dmm = 0, to_other = 0;
  proxy_bonds(model_of(d_on / "checkpoint_shake.bin"), to_dmm, to_other);
  std::printf("zone over the pile: %ld zone-proxy bond(s) (summary %ld), %ld to other discs; soil-soil %ld\n", to_dmm, pb, to_other,
              std::stol(s_on.at("improved_bonds")) - pb);
  CHECK(pb > 0);
  CHECK(to_dmm == pb);
  CHECK(to_other == 0);
  CHECK(on.output.find(fmt::format("{} of them to", pb)) != std::string::npos);
  CHECK(!s_off.count("improved_pile_bonds"));
  CHECK(std::stol(s_off.at("improved_bonds")) == std::stol(s_on.at("improved_bonds")) - pb);
  CHECK(s_off.at("improved_discs") == s_on.at("improved_discs"));
  proxy_bonds(model_of(d_off / "checkpoint_shake.bin"), to_dmm, to_other);
  CHECK(to_dmm + to_other == 0);
  // a pile along the zone's edge (the axis x = 3 m is the zone's right edge) does not lie inside it: not bonded, whichever
  // way its proxies moved while seating
  auto edge = test::run_ryudo("run test_out/improve_pile_in.toml --out " + out + "/edge --threads 1 --set "
                              "'modifiers.dmm.polygon=[[1.5, 0.0], [3.0, 0.0], [3.0, 4.0], [1.5, 4.0]]' --from " +
                              (d_on / "checkpoint_settle.bin").string());
  INFO(edge.output);
  REQUIRE(edge.rc == 0);
  CHECK(!test::summary(fs::path(out) / "edge/pile_resume/summary.json").count("improved_pile_bonds"));
  proxy_bonds(model_of(fs::path(out) / "edge/pile_resume/checkpoint_shake.bin"), to_dmm, to_other);
  CHECK(to_dmm + to_other == 0);
}

// Review finding 11: a resume compared only the number of zones in the checkpoint's ext.improve state, not their names.
TEST_CASE("a resume refuses an improve state whose zone names differ from the case's", "[sweep][improve]") {
  const std::string out = "test_out/improve_names";
  fs::remove_all(out);
  auto r = test::run_ryudo("run " + kCase + " --out " + out + " --threads 1 --t-end 0.3");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const fs::path cp = fs::path(out) / "improve_tiny" / "checkpoint_shake_00002.bin";
  REQUIRE(fs::exists(cp));
  io::Checkpoint c = io::read_checkpoint(cp);
  REQUIRE(c.sections.count("ext.improve"));
  std::string& st = c.sections.at("ext.improve");
  const auto at = st.find("dmm");
  REQUIRE(at != std::string::npos);
  st.replace(at, 3, "dmx");
  const fs::path bad = fs::path(out) / "improve_tiny" / "checkpoint_shake_renamed.bin";
  io::write_checkpoint(bad, c);
  auto q = test::run_ryudo("resume " + bad.string() + " --threads 1");
  INFO(q.output);
  CHECK(q.rc == 2);
  CHECK(q.output.find("improved zone 0 is modifiers.dmx") != std::string::npos);
  CHECK(q.output.find("modifiers.dmm, the case's enabled improve modifier 0") != std::string::npos);
}
