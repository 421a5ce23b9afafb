// Pile installation "packed" (issue 6): the proxies are fixed discs while the soil is packed (radius
// expansion) and settled, so no soil disc is absorbed and no slot is filled; packing without fixed
// discs is unchanged (dem::PackParams::fixed empty).
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "../test_util.hpp"

using namespace ryudo;

namespace {
dem::PackRegion box_region() {
  dem::PackRegion rg;
  rg.polygon = {{0, 0}, {4, 0}, {4, 3}, {0, 3}};
  rg.r_mean = 0.1;
  rg.porosity = 0.18;
  return rg;
}
}  // namespace

TEST_CASE("packing around fixed discs: the soil is grown around them, they stay put") {
  dem::PackParams pp;
  pp.seed = 3;
  for (int k = 0; k < 10; ++k) {
    dem::Disc d;
    d.x = 2.0;
    d.y = 0.25 + 0.255 * k;
    d.r = 0.05;
    d.density = 2000;
    d.material = 5;
    d.flags = dem::kFixed | dem::kNoRotation;
    pp.fixed.push_back(d);
  }
  dem::Model m;
  const auto res = dem::pack_regions(m, {box_region()}, pp);
  REQUIRE(res.fixed_ids.size() == pp.fixed.size());
  double worst = -1e300;  // the largest overlap of a soil disc on a fixed disc, / its radius
  for (size_t k = 0; k < pp.fixed.size(); ++k) {
    const size_t fs = m.slot(res.fixed_ids[k]);
    CHECK(m.x()[fs] == pp.fixed[k].x);
    CHECK(m.y()[fs] == pp.fixed[k].y);
    CHECK((m.flags()[fs] & dem::kFixed));
    for (int id : res.disc_ids) {
      const size_t s = m.slot(id);
      const double ov = pp.fixed[k].r + m.radius()[s] - std::hypot(m.x()[s] - pp.fixed[k].x, m.y()[s] - pp.fixed[k].y);
      worst = std::max(worst, ov / m.radius()[s]);
    }
  }
  INFO("largest soil overlap on a fixed disc / R: " << worst);
  // a contact overlap like the packing's own (soil–soil max 5.3e-2 R here without relief); without the fixed
  // discs in the packing soil discs sit where they are (overlap ~ 1.5 R)
  CHECK(worst < 0.1);
  // the porosity excludes the fixed discs' area: within the packing tolerance of the one without them
  dem::Model m0;
  dem::PackParams p0 = pp;
  p0.fixed.clear();
  const auto r0 = dem::pack_regions(m0, {box_region()}, p0);
  CHECK(res.regions[0].porosity == Approx(r0.regions[0].porosity).margin(0.02));
  CHECK(res.disc_ids.size() < r0.disc_ids.size());  // fewer soil discs: the fixed discs take their area
}

TEST_CASE("install = packed: no disc absorbed, no slot filled, the soil around the proxies from the packing") {
  const auto c = test::source("cases/single_pile/reduced.toml").string();
  auto r = test::run_ryudo("run " + c + " --threads 1 --out pile_packed --set piles.pile.install=packed");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(r.output.find("0 soil disc(s) absorbed, 0 added in the trench") != std::string::npos);
  CHECK(r.output.find("installed (packed)") != std::string::npos);
  const auto s = test::slurp("pile_packed/single_pile_reduced/summary.json");
  CHECK(test::json_key(s, "pile_trench_discs_added") == 0);
  CHECK(std::fabs(test::json_key(s, "pile_energy_coupled_balance_rel")) < 0.02);
  CHECK(test::json_key(s, "pile_equilibrium_residual") < 1e-3);
  auto bad = test::run_ryudo("run " + c + " --threads 1 --out pile_packed_bad --set piles.pile.install=driven");
  CHECK(bad.rc == 2);
  CHECK(bad.output.find("piles.pile.install") != std::string::npos);
}
