// Circular slip: geometry of circles and slices, closed forms, Bishop vs Fellenius, k_h, Δu,
// water, barriers, and bad input.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.hpp"
#include "slip/circular.hpp"
#include "verification/slip/sections.hpp"

using namespace ryudo;
using namespace ryudo::slip;
namespace ref = ryudo::verification::slipref;
constexpr double kDeg = M_PI / 180;

namespace {
Section block(double w, double h, double gamma, double phi, double c) {
  Section s;
  s.name = "block";
  Layer L;
  L.name = "soil";
  L.polygon = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  L.unit_weight = gamma;
  L.phi = phi;
  L.c = c;
  s.layers = {L};
  return s;
}
}  // namespace

TEST_CASE("outline of a section: top, bottom and the water table", "[slip][geometry]") {
  Analyzer a(ref::acads_1a());
  CHECK(a.top(25) == Approx(25));
  CHECK(a.top(40) == Approx(30));
  CHECK(a.top(60) == Approx(35));
  CHECK(a.bottom(40) == Approx(20));
  CHECK(std::isnan(a.top(10)));
  CHECK(a.x_min() == 20);
  CHECK(a.x_max() == 70);
  CHECK(a.water_table(40) == -std::numeric_limits<double>::infinity());
}

TEST_CASE("slice weights sum to the weight of the slip mass", "[slip][geometry]") {
  // A level block cut by a circle centred on its surface: the mass is a half disc, W = γ π R² / 2.
  Analyzer a(block(100, 30, 20e3, 30 * kDeg, 10e3));
  Options o;
  o.slices = 2000;
  o.kh = 0.1;  // a symmetric mass on level ground has no driving moment without k_h
  const Circle c{50, 30, 10};
  auto r = a.evaluate(c, o);
  // centre on the surface: the arc ends at the centre's level, so this circle is rejected ...
  CHECK_FALSE(r.valid);
  // ... and one with the centre 1 mm higher is fine.
  auto r2 = a.evaluate({50, 30.001, 10.001}, o);
  REQUIRE(r2.valid);
  double W = 0;
  for (auto& q : r2.slices) W += q.W;
  const double R = 10.001, h = 0.001, half = std::acos(h / R);
  const double seg = 0.5 * R * R * (2 * half - std::sin(2 * half));
  CHECK(W == Approx(20e3 * seg).epsilon(1e-5));
}

TEST_CASE("dry cohesionless slope: a large shallow circle gives tan(phi)/tan(beta)", "[slip][closed]") {
  const double beta = std::atan(0.5), phi = 30 * kDeg;
  Analyzer a(ref::infinite_slope(beta, phi));
  Options o;
  o.min_depth = 0.1;
  double prev_err = 1;
  for (double d : {3.0, 1.5, 0.5}) {  // the error falls as the circle flattens
    const double fs = a.evaluate_or_throw(ref::shallow_circle(beta, 500, 600, d), o).Fs;
    const double err = std::fabs(fs / (std::tan(phi) / std::tan(beta)) - 1);
    CHECK(err < prev_err);
    prev_err = err;
  }
  CHECK(prev_err < 2e-4);
  o.kh = 0.18;
  const double fs = a.evaluate_or_throw(ref::shallow_circle(beta, 500, 600, 0.5), o).Fs;
  const double expect = (std::cos(beta) - 0.18 * std::sin(beta)) * std::tan(phi) / (std::sin(beta) + 0.18 * std::cos(beta));
  CHECK(fs == Approx(expect).epsilon(1e-3));
}

TEST_CASE("sliding direction: a mirrored section gives the same Fs", "[slip][direction]") {
  Section s = ref::acads_1a(), m = s;
  for (auto& v : m.layers[0].polygon) v.x = 90 - v.x;
  Analyzer a(s), b(m);
  Options o;
  o.kh = 0.1;
  const Circle c{31.959, 47.827, 22.910};
  auto r1 = a.evaluate(c, o);
  auto r2 = b.evaluate({90 - c.xc, c.yc, c.R}, o);
  REQUIRE(r1.valid);
  REQUIRE(r2.valid);
  CHECK(r1.direction == +1);
  CHECK(r2.direction == -1);
  CHECK(r2.Fs == Approx(r1.Fs).epsilon(1e-9));
  o.direction = Direction::toward_plus_x;  // the mass cannot slide up the slope
  CHECK_FALSE(a.evaluate(c, o).valid);
}

TEST_CASE("Bishop >= Fellenius and k_h lowers Fs", "[slip][methods]") {
  Analyzer a(ref::acads_1a());
  const Circle c{29.5, 53.7, 28.7};
  Options f, b;
  b.method = Method::bishop;
  const double ff = a.evaluate_or_throw(c, f).Fs, fb = a.evaluate_or_throw(c, b).Fs;
  CHECK(fb > ff);
  CHECK(fb == Approx(0.985).epsilon(0.01));  // the ACADS 1(a) critical circle region
  double prev = 1e9;
  for (double kh : {0.0, 0.05, 0.1, 0.2, 0.4}) {
    f.kh = kh;
    const double fs = a.evaluate_or_throw(c, f).Fs;
    CHECK(fs < prev);
    prev = fs;
  }
}

TEST_CASE("phi = 0: Bishop equals Fellenius and Fs = c L R / (W x)", "[slip][methods]") {
  Analyzer a(ref::taylor_cut(M_PI / 2));
  // 1 mm above the toe, so that the piece right of the toe is its own slip mass
  const Circle c{35.9, 42.09, std::hypot(14.1, 22.09) - 0.001};
  Options f, b;
  f.slices = b.slices = 400;
  b.method = Method::bishop;
  auto rf = a.evaluate_or_throw(c, f);
  auto rb = a.evaluate_or_throw(c, b);
  CHECK(rb.Fs == Approx(rf.Fs).epsilon(1e-12));
  // the toe circle of a vertical cut near Taylor's critical one: N_s ≈ 0.261
  CHECK(ref::kTaylorC / (rf.Fs * ref::kTaylorGamma * ref::kTaylorH) == Approx(0.261).epsilon(0.01));
}

TEST_CASE("excess pore pressure lowers Fs; L_u = 1 removes the friction of the layer", "[slip][du]") {
  Section s = block(100, 20, 19e3, 30 * kDeg, 0);
  s.layers[0].polygon = {{0, 0}, {100, 0}, {100, 25}, {60, 25}, {40, 15}, {0, 15}};
  s.water_table = {{0, 15}, {100, 15}};
  Options o;
  o.excess_pressure = true;
  const Circle c{45, 30, 16};
  Analyzer a0(s);
  const double fs0 = a0.evaluate_or_throw(c, o).Fs;
  s.layers[0].du_ratio = 0.5;
  const double fs5 = Analyzer(s).evaluate_or_throw(c, o).Fs;
  s.layers[0].du_ratio = 1.0;
  const double fs1 = Analyzer(s).evaluate_or_throw(c, o).Fs;
  CHECK(fs5 < fs0);
  CHECK(fs1 < fs5);
  // the part of the slip surface above the water table keeps its strength
  CHECK(fs1 > 0);
  // without the excess-pressure switch the ratio is ignored
  CHECK(Analyzer(s).evaluate_or_throw(c, Options{}).Fs == Approx(fs0));
  // a callback takes precedence (the ratio applies below the water table only)
  s.excess_pressure = [](Vec2 p, const Layer&, double sv) { return p.y < 15 ? 0.5 * sv : 0.0; };
  CHECK(Analyzer(s).evaluate_or_throw(c, o).Fs == Approx(fs5).epsilon(1e-12));
}

TEST_CASE("F_L route: L_u = 1 for F_L <= 1, F_L^-7 above", "[slip][du]") {
  Section s = block(100, 20, 19e3, 30 * kDeg, 0);
  s.layers[0].polygon = {{0, 0}, {100, 0}, {100, 25}, {60, 25}, {40, 15}, {0, 15}};
  s.water_table = {{0, 15}, {100, 15}};
  s.layers[0].R_L = 10.0;  // very resistant: F_L >> 1, Δu ≈ 0
  Options o;
  o.excess_pressure = true;
  const Circle c{45, 30, 16};
  const double fs_dry = Analyzer(s).evaluate_or_throw(c, Options{}).Fs;
  auto r = Analyzer(s).evaluate_or_throw(c, o);
  CHECK(r.Fs == Approx(fs_dry).epsilon(1e-6));
  bool any = false;
  for (auto& q : r.slices)
    if (std::isfinite(q.F_L)) {
      any = true;
      CHECK(q.F_L > 1);
      CHECK(q.du == Approx(std::pow(q.F_L, -7) * q.sigma_v_eff).margin(1e-9));
    }
  CHECK(any);
  s.layers[0].R_L = 0.01;  // liquefies everywhere below the table
  r = Analyzer(s).evaluate_or_throw(c, o);
  for (auto& q : r.slices)
    if (q.u > 0) CHECK(q.du == Approx(q.sigma_v_eff));
}

TEST_CASE("river water: weight without strength, pressure on the submerged slope", "[slip][water]") {
  // A submerged slope with the water level at the crest: buoyancy cancels and, without
  // excess pressure, Fs of a dry-like effective-stress slope is recovered only if the water's
  // weight is counted. Check that the water raises Fs against the same slope with u but no water.
  Section s;
  s.name = "submerged";
  Layer L;
  L.name = "sand";
  L.polygon = {{0, 0}, {100, 0}, {100, 20}, {60, 20}, {40, 10}, {0, 10}};
  L.unit_weight = 20e3;
  L.phi = 35 * kDeg;
  L.c = 5e3;
  s.layers = {L};
  s.water_table = {{0, 20}, {100, 20}};
  const Circle c{45, 28, 18.5};
  Options o;
  Analyzer with(s);
  s.free_water_from_table = false;
  Analyzer without(s);
  auto rw = with.evaluate_or_throw(c, o), rn = without.evaluate_or_throw(c, o);
  CHECK(with.top(20) == Approx(20));  // the water surface is the top
  CHECK(without.top(20) == Approx(10));
  CHECK(rw.Fs > rn.Fs);
  // an explicit water polygon equal to the automatic region gives the same Fs
  s.river_water = {{0, 10}, {40, 10}, {60, 20}, {0, 20}};
  CHECK(Analyzer(s).evaluate_or_throw(c, o).Fs == Approx(rw.Fs).epsilon(1e-9));
}

TEST_CASE("barrier: circles may not cross a sheet pile", "[slip][barrier]") {
  auto d = ref::nakagawa_existing();
  Analyzer a(d.section);
  Options o;
  auto r = a.evaluate({26, 31, 4}, o);
  CHECK_FALSE(r.valid);
  CHECK_THAT(r.reason, Catch::Contains("sheet_pile_existing"));
}

TEST_CASE("search finds Taylor's toe circle of a 60 degree cut", "[slip][search]") {
  Analyzer a(ref::taylor_cut(60 * kDeg));
  Options o;
  SearchOptions so;
  so.xc_min = 20;
  so.xc_max = 80;
  so.yc_min = 30.5;
  so.yc_max = 70;
  auto r = search(a, o, so);
  REQUIRE(r.critical.valid);
  CHECK(ref::kTaylorC / (r.critical.Fs * ref::kTaylorGamma * ref::kTaylorH) == Approx(0.191).epsilon(0.01));
  CHECK(r.xs.size() == 25);
  CHECK(r.fs_grid.size() == 25 * 20);
  double gmin = 1e9;
  for (double f : r.fs_grid) gmin = std::min(gmin, f);
  CHECK(r.critical.Fs <= gmin);  // refinement never loses the grid minimum
}

TEST_CASE("bad input gets a clear error", "[slip][errors]") {
  Analyzer a(ref::acads_1a());
  Options o;
  SECTION("a circle that leaves the section through its base") {
    try {
      a.evaluate_or_throw({40, 40, 30}, o);
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK_THAT(std::string(e.what()), Catch::Contains("leaves the section"));
      CHECK(e.code() == ExitCode::bad_input);
    }
  }
  SECTION("a circle that leaves the section through its side") {
    CHECK_THROWS_WITH(a.evaluate_or_throw({60, 60, 30}, o), Catch::Contains("leaves the section"));
  }
  SECTION("kh outside [0, 1]") {
    o.kh = 1.5;
    CHECK_THROWS_WITH(a.evaluate_or_throw({29.5, 53.7, 28.7}, o), Catch::Contains("[0, 1]"));
    o.kh = -0.1;
    CHECK_THROWS_AS(search(a, o), InputError);
  }
  SECTION("a layer without strength") {
    Section s = ref::acads_1a();
    s.layers[0].phi = std::numeric_limits<double>::quiet_NaN();
    CHECK_THROWS_WITH(Analyzer(s), Catch::Contains("without strength"));
  }
  SECTION("unit weight in kN/m3") {
    Section s = ref::acads_1a();
    s.layers[0].unit_weight = 20;
    CHECK_THROWS_WITH(Analyzer(s), Catch::Contains("kN/m³"));
  }
  SECTION("a water table not increasing in x") {
    Section s = ref::acads_1a();
    s.water_table = {{0, 1}, {0, 2}};
    CHECK_THROWS_WITH(Analyzer(s), Catch::Contains("water_table"));
  }
  SECTION("an unknown method") { CHECK_THROWS_AS(method_from_string("janbu"), InputError); }
}
