// Packing with the stress-relief servo: 2,000+ discs in a box, mean/max overlap bounds met,
// porosity reported.
#include <catch2/catch.hpp>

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
