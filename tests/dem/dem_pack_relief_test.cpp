// Packing with the stress-relief servo: 2,000+ discs in a box, mean/max overlap bounds met,
// porosity reported.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>

#include "dem/pack.hpp"

using namespace ryudo::dem;

TEST_CASE("pack with stress relief", "[dem][pack]") {
  Model m;
  PackRegion reg;
  reg.r_mean = 0.1;
  reg.porosity = 0.16;
  PackParams pp;
  pp.seed = 42;
  pp.kn = 5e7;
  pp.mean_overlap = 2e-4;
  pp.max_overlap = 5e-3;
  const PackResult pr = pack_box(m, 0, 0, 20, 5, reg, pp);
  const auto& r = pr.regions[0];
  std::printf("discs %zu porosity %.4f target %.4f overlap/R mean %.3e (bound 2e-4) max %.3e (bound 5e-3)\n",
              m.size(), r.porosity, r.porosity_target, r.overlap_mean, r.overlap_max);
  REQUIRE(m.size() >= 2000);
  CHECK(r.overlap_mean <= 2e-4);
  CHECK(r.overlap_max <= 5e-3);
}

// A disc the packing squeezes out through the outer walls is left out (PackResult::escaped): the 48 m column of
// verify ground's surcharged No.3 sand (seed 1, the specimen's packer settings) lost disc 2999 through the right wall,
// and in the periodic box that disc reappeared across the seam inside another one (0.76 R_min overlap at step 1).
TEST_CASE("pack: a disc squeezed out of the walls is left out", "[dem][pack]") {
  Model m;
  m.set_quiet(true);
  PackRegion reg;
  reg.id = 1;
  reg.r_mean = 0.3;
  reg.porosity = 0.16;
  reg.rho_t = 1987.7675840978593;
  PackParams pp;
  pp.seed = 1;
  pp.kn = 8.51e8;
  pp.tolerance = 0.005;
  pp.mean_overlap = 2e-4;
  pp.max_overlap = 5e-3;
  const double W = 48.0, H = 21.617131062951497;
  const PackResult pr = pack_box(m, 0, 0, W, H, reg, pp);
  long outside = 0;
  for (std::size_t s = 0; s < m.size(); ++s)
    if (!(m.x()[s] > 0 && m.x()[s] < W && m.y()[s] > 0 && m.y()[s] < H)) ++outside;
  // the largest disc-disc overlap once the box is periodic in x (what the specimen does next)
  m.set_periodic_x(0.0, W);
  m.set_default_law(LinearLaw::Params{pp.kn, pp.kn, 0.0, 0.0, 0.0});
  m.step(1);
  double worst = 0;
  for (const auto& c : m.contacts())
    if (c.id_j >= 0) worst = std::max(worst, c.overlap / (pp.r_lo * reg.r_mean));
  std::printf("discs %zu, squeezed out and left out: measured %d reference 1; centres outside the box: measured %ld reference 0; "
              "largest overlap in the periodic box: measured %.3e R_min (limit 0.5)\n",
              m.size(), pr.escaped, outside, worst);
  CHECK(pr.escaped == 1);
  CHECK(outside == 0);
  CHECK(worst < 0.5);
}
