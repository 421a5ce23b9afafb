// Stratified start of the packing (PackParams::placement): the same number of discs as the random
// start, all inside the region, reproducible from the seed, and without the random start's density
// fluctuations across the region (the porosity of equal windows of the packed box spreads less), with radii still
// uniform on the range.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/model.hpp"
#include "dem/pack.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

struct Packed {
  Model m;
  PackResult res;
};

Packed pack(PackPlacement placement, std::uint64_t seed) {
  Packed p;
  p.m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.1; a.porosity = 0.16;
  a.polygon = {{0, 0}, {24, 0}, {24, 3}, {0, 3}};
  PackParams pp;
  pp.seed = seed;
  pp.kn = 2e8;
  pp.tolerance = 0.005;
  pp.mean_overlap = 2e-4;
  pp.max_overlap = 5e-3;
  pp.placement = placement;
  p.res = pack_regions(p.m, {a}, pp);
  return p;
}

// sd of the porosity of 8 windows 3 m wide (away from the box's walls by 2 R_max)
double window_spread(const Model& m) {
  std::vector<double> n;
  for (int k = 0; k < 8; ++k) {
    const double x0 = 3.0 * k, x1 = x0 + 3.0;
    n.push_back(measured_porosity(m, {{x0, 0.25}, {x1, 0.25}, {x1, 2.75}, {x0, 2.75}}, 0.0));
  }
  double mean = 0, var = 0;
  for (double v : n) mean += v / n.size();
  for (double v : n) var += (v - mean) * (v - mean) / (n.size() - 1);
  return std::sqrt(var);
}

}  // namespace

TEST_CASE("stratified placement: a valid, reproducible packing with a more even density", "[dem][pack]") {
  double spread_random = 0, spread_strat = 0;
  for (std::uint64_t seed : {1, 2, 3}) {
    const Packed r = pack(PackPlacement::random, seed);
    const Packed s = pack(PackPlacement::stratified, seed);
    const Packed s2 = pack(PackPlacement::stratified, seed);
    REQUIRE(s.m.size() == r.m.size());
    bool inside = true, same = true, differs = false;
    for (std::size_t k = 0; k < s.m.size(); ++k) {
      const double x = s.m.x()[k], y = s.m.y()[k], rr = s.m.radius()[k];
      inside = inside && x - rr > -1e-3 && x + rr < 24 + 1e-3 && y - rr > -1e-3 && y + rr < 3 + 1e-3;
      same = same && s.m.x()[k] == s2.m.x()[k] && s.m.y()[k] == s2.m.y()[k];
    }
    for (std::size_t k = 0; k < s.m.size() && !differs; ++k) differs = s.m.x()[k] != r.m.x()[k];
    CHECK(inside);
    CHECK(same);
    CHECK(differs);
    const double wr = window_spread(r.m), ws = window_spread(s.m);
    spread_random += wr / 3;
    spread_strat += ws / 3;
    std::printf("seed %llu: %zu discs; porosity random %.4f, stratified %.4f (target 0.16); window sd %.4f / %.4f\n",
                static_cast<unsigned long long>(seed), s.m.size(), r.res.regions[0].porosity,
                s.res.regions[0].porosity, wr, ws);
    CHECK(std::fabs(s.res.regions[0].porosity - 0.16) < 0.03);
    // the stratified radii (one from each of 8 slices of the range in every run of 8 cells) are still uniform on
    // [r_lo, r_hi] R: their spread / mean is the uniform law's (0.167/sqrt(3) = 0.0964; 3 %) and none leaves the range
    // but by the spread of the relief's strip factors (one factor per strip of ~100 R; they agree within 1 %)
    const auto& rg = s.res.regions[0];
    const double fspread = rg.strip_factor_max / rg.strip_factor_min;
    std::printf("  stratified relief: %d strips, factors %.6f to %.6f (spread %.4f %%, tolerance 1 %%)\n", rg.strips,
                rg.strip_factor_min, rg.strip_factor_max, 100 * (fspread - 1));
    CHECK(rg.strips == 2);  // 24 m / (100 x 0.1 m), rounded
    CHECK(fspread - 1 < 0.01);
    double rs = 0, rs2 = 0, rmin = 1e300, rmax = 0;
    for (double rr : s.m.radius()) rs += rr, rs2 += rr * rr, rmin = std::min(rmin, rr), rmax = std::max(rmax, rr);
    const double nr = static_cast<double>(s.m.size()), rmean = rs / nr, cv = std::sqrt(rs2 / nr - rmean * rmean) / rmean;
    const double cv_uniform = (1.167 - 0.833) / std::sqrt(12.0);
    std::printf("  stratified radii: spread/mean measured %.4f reference %.4f (uniform) error %.2f %% tolerance 3 %%; "
                "max/min %.4f (range 1.167/0.833 x strip factor spread = %.4f)\n", cv, cv_uniform,
                100 * std::fabs(cv / cv_uniform - 1), rmax / rmin, 1.167 / 0.833 * fspread);
    CHECK(std::fabs(cv / cv_uniform - 1) < 0.03);
    CHECK(rmax / rmin <= 1.167 / 0.833 * fspread * (1 + 1e-12));
  }
  std::printf("mean window sd: random %.4f, stratified %.4f\n", spread_random, spread_strat);
  CHECK(spread_strat < spread_random);
}
