// The peak of a sampled moment profile (verification/pile_dem/peak.hpp): the node of max |M| and the
// vertex of the parabola through it and its neighbours, as `ryudo verify pile-dem` reports M_max and its depth.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "verification/chang/chang.hpp"
#include "verification/pile_dem/peak.hpp"

using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;
using ryudo::verification::peak_of;

TEST_CASE("peak_of: a parabola sampled off its vertex is recovered exactly, on a uneven grid and with either sign") {
  for (double sign : {1.0, -1.0}) {
    const std::vector<double> z{0.0, 0.3, 0.7, 1.0, 1.5};
    std::vector<double> M;
    for (double x : z) M.push_back(sign * (50.0 - 20.0 * (x - 0.62) * (x - 0.62)));
    const auto p = peak_of(z, M);
    CHECK(p.k == 2);
    CHECK(p.z_node == 0.7);
    CHECK_THAT(p.z, WithinAbs(0.62, 1e-12));
    CHECK_THAT(p.M, WithinAbs(sign * 50.0, 1e-12));
    CHECK(std::fabs(p.M) >= std::fabs(p.M_node));
  }
}

TEST_CASE("peak_of: a peak at the first or last sample stays at the node") {
  const std::vector<double> z{0.0, 0.5, 1.0};
  auto p = peak_of(z, {3.0, 2.0, 1.0});
  CHECK(p.k == 0);
  CHECK(p.z == 0.0);
  CHECK(p.M == 3.0);
  p = peak_of(z, {1.0, 2.0, 3.0});
  CHECK(p.k == 2);
  CHECK(p.z == 1.0);
}

TEST_CASE("peak_of: Chang's moment sampled every 0.303 m gives its depth of M_max to a few per cent; the node alone does not") {
  ryudo::verification::chang::Pile pp;
  pp.EI = 2.06e11 * 1.49e-4; pp.kh = 1.35e8; pp.B = 0.30; pp.H = 1e5; pp.h = 0.152;
  pp.head = ryudo::verification::chang::Head::Free;
  const ryudo::verification::chang::FinitePile c(pp, 10.0 - pp.h, ryudo::verification::chang::Tip::Free);
  const auto e = c.max_abs_moment();
  double worst_node = 0, worst_vertex = 0;
  for (double off = 0.0; off < 0.303; off += 0.0303) {  // every phase of the grid against the peak
    std::vector<double> z, M;
    for (double x = off; x < 5.0; x += 0.303) z.push_back(x), M.push_back(c.M(x));
    const auto p = peak_of(z, M);
    worst_node = std::max(worst_node, std::fabs(p.z_node / e.x - 1));
    worst_vertex = std::max(worst_vertex, std::fabs(p.z / e.x - 1));
    CHECK_THAT(p.M, WithinRel(e.M, 0.01));
  }
  CHECK(worst_vertex < 0.05);
  CHECK(worst_node > 0.10);  // the grid alone: up to half a spacing (0.15 m of 0.90 m)
}
