// The Yodo-gawa case geometries: every layer of Table 3 is one physical surface with the area of the
// sections.md vertex tables, and the base and side walls close the model without gaps (a gap lets discs
// leak out of the model).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "io/case.hpp"
#include "io/geometry.hpp"
#include "tests/test_util.hpp"

namespace {

struct Span {
  double lo, hi;
};

// Union of the wall segments lying on the vertical line x = x_side, as sorted, merged y-intervals.
std::vector<Span> wall_cover(const ryudo::io::Geometry& g, const std::vector<std::string>& walls, double x_side) {
  std::vector<Span> s;
  for (const auto& w : walls)
    for (const auto& pl : g.curves.at(w))
      for (size_t k = 1; k < pl.size(); ++k)
        if (std::fabs(pl[k - 1].x - x_side) < 1e-9 && std::fabs(pl[k].x - x_side) < 1e-9)
          s.push_back({std::min(pl[k - 1].y, pl[k].y), std::max(pl[k - 1].y, pl[k].y)});
  std::sort(s.begin(), s.end(), [](Span a, Span b) { return a.lo < b.lo; });
  std::vector<Span> m;
  for (auto x : s)
    if (!m.empty() && x.lo <= m.back().hi + 1e-9) m.back().hi = std::max(m.back().hi, x.hi);
    else m.push_back(x);
  return m;
}

// Highest point of the regions on the vertical line x = x_side (the ground at that side wall).
double ground_at(const ryudo::io::Geometry& g, double x_side) {
  double top = -1e300;
  for (const auto& r : g.regions)
    for (const auto& l : r.loops)
      for (auto p : l)
        if (std::fabs(p.x - x_side) < 1e-9) top = std::max(top, p.y);
  return top;
}

void check_case(const std::string& dir, const std::map<std::string, double>& areas) {
  auto cs = ryudo::io::CaseFile::load(ryudo::test::source(dir + "/case.toml"));
  auto g = ryudo::io::load_geometry(cs.file("geometry.file"));
  // every material's group exists and has the area of the vertex table
  for (const auto& [name, area] : areas) {
    INFO(dir << ": " << name);
    const auto* r = g.region(name);
    REQUIRE(r != nullptr);
    CHECK(r->area() == Approx(area).epsilon(1e-9));
  }
  CHECK(g.regions.size() == areas.size());
  const auto walls = cs.strs("geometry.walls");
  REQUIRE(cs.str("geometry.base") == walls.front());
  // the base spans the model's width
  {
    std::vector<Span> s;
    for (const auto& pl : g.curves.at(cs.str("geometry.base")))
      for (size_t k = 1; k < pl.size(); ++k) {
        CHECK(std::fabs(pl[k].y - g.lo.y) < 1e-9);
        s.push_back({std::min(pl[k - 1].x, pl[k].x), std::max(pl[k - 1].x, pl[k].x)});
      }
    REQUIRE(s.size() == 1);
    CHECK(s[0].lo == Approx(g.lo.x));
    CHECK(s[0].hi == Approx(g.hi.x));
  }
  // each side wall is one gap-free span from the base to above the highest point of the model
  for (double xs : {g.lo.x, g.hi.x}) {
    INFO(dir << ": side wall at x = " << xs);
    auto cover = wall_cover(g, walls, xs);
    REQUIRE(cover.size() == 1);
    CHECK(cover[0].lo == Approx(g.lo.y));
    CHECK(cover[0].hi >= ground_at(g, xs));
    CHECK(cover[0].hi > g.hi.y);
  }
  // water table at G.L. = the embankment base
  CHECK(cs.num("geometry.water_level_m") == 37.0);
}

}  // namespace

TEST_CASE("Yodo-gawa damaged section: Table 3 layers with the sections.md areas, closed walls", "[cases]") {
  check_case("cases/yodogawa_damaged", {{"No6_bearing", 500.0},
                                        {"No5_sand", 500.0},
                                        {"No4_clay", 1700.0},
                                        {"No3_sand", 500.0},
                                        {"No2_sand", 401.0},
                                        {"No1_embankment", (30.8 + 6.0) / 2 * 6.2}});  // no parapet notch
}

TEST_CASE("Yodo-gawa non-damaged section: Table 3 layers with the sections.md areas, closed walls", "[cases]") {
  check_case("cases/yodogawa_nondamaged", {{"No7_bearing", 500.0},
                                           {"No6_sand", 700.0},
                                           {"No5_clay", 1500.0},
                                           {"No4_sand", 500.0},
                                           {"No3_clay", 200.0},
                                           {"No2_sand", 277.75},
                                           {"No1_embankment", 129.75}});
}

TEST_CASE("Reduced Yodo-gawa section: the full section's layers cut to x = 20-82 m, y >= 24 m", "[cases]") {
  check_case("cases/yodogawa_reduced", {{"No4_clay_top", 62.0 * 3.0},
                                        {"No3_sand", 62.0 * 5.0},
                                        {"No2_sand", 62.0 * 5.0 - 10.0 * 3.0 - 6.0 * 3.0 / 2},
                                        {"No1_embankment", (30.8 + 6.0) / 2 * 6.2}});
}
