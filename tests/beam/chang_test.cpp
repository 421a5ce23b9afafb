#include <catch2/catch.hpp>

#include <cmath>

#include "beam/section.hpp"
#include "core/error.hpp"
#include "verification/chang/chang.hpp"
#include "verification/chang/reference.hpp"

using namespace ryudo::verification;
using namespace ryudo::verification::chang;
using Catch::Matchers::WithinRel;

static Pile table5(double B, Head hd, double h) {
  Pile p;
  p.EI = ryudo::beam::kTable5_EI;
  p.kh = 3e7;
  p.B = B;
  p.H = 1e5;
  p.h = h;
  p.head = hd;
  return p;
}

TEST_CASE("printed reference tolerance: 1e-6 at 7 digits, half a unit below") {
  CHECK(printed("0.5203341").rel_tol == 1e-6);
  CHECK(printed("6.195961e4").rel_tol == 1e-6);
  CHECK_THAT(printed("0.875677").rel_tol, WithinRel(0.5e-6 / 0.875677, 1e-9));
  CHECK_THAT(printed("2.2459e8").rel_tol, WithinRel(0.5e4 / 2.2459e8, 1e-9));
  CHECK_THAT(printed("-9.609211e4").value, WithinRel(-96092.11, 1e-15));
}

TEST_CASE("long pile, Table 5, k_h = 3e7, B = 0.30 m: theory.md 4.6 values") {
  const LongPile f0(table5(0.30, Head::Free, 0));
  CHECK_THAT(f0.b, WithinRel(0.5203341, 1e-6));
  CHECK_THAT(f0.y(0), WithinRel(1.156298e-2, 1e-6));
  CHECK_THAT(f0.first_extremum().M, WithinRel(6.195961e4, 1e-6));
  CHECK_THAT(f0.first_extremum().x, WithinRel(1.509411, 1e-6));
  CHECK_THAT(f0.first_extremum().M, WithinRel(0.322397 * 1e5 / f0.b, 2e-6));
  const LongPile f1(table5(0.30, Head::Free, 1));
  CHECK_THAT(f1.y_head(), WithinRel(3.094349e-2, 1e-6));
  CHECK_THAT(f1.first_extremum().M, WithinRel(1.384557e5, 1e-6));
  const LongPile x0(table5(0.30, Head::Fixed, 0));
  CHECK_THAT(x0.M_head(), WithinRel(-9.609211e4, 1e-6));
  CHECK_THAT(x0.first_extremum().x, WithinRel(3.018823, 1e-6));
  const LongPile x1(table5(0.30, Head::Fixed, 1));
  CHECK_THAT(x1.M(0), WithinRel(-4.609211e4, 1e-6));
  CHECK_THAT(x1.first_extremum().M, WithinRel(3.638279e4, 1e-6));
  // Q = dM/dx and M = EI θ' of the closed forms (central differences)
  const double d = 1e-4;
  for (double x : {0.3, 1.7, 4.0}) {
    CHECK_THAT((f1.M(x + d) - f1.M(x - d)) / (2 * d), WithinRel(f1.Q(x), 1e-6));
    CHECK_THAT(f1.p.EI * (f1.theta(x + d) - f1.theta(x - d)) / (2 * d), WithinRel(f1.M(x), 1e-6));
    CHECK_THAT((x1.M(x + d) - x1.M(x - d)) / (2 * d), WithinRel(x1.Q(x), 1e-6));
  }
}

TEST_CASE("finite-length Chang (GSL LU + Brent): theory.md 4.6 values and the boundary conditions") {
  const FinitePile p10(table5(0.30, Head::Free, 0), 10, Tip::Free);
  CHECK_THAT(p10.y(0), WithinRel(1.156535e-2, 1e-6));
  CHECK_THAT(p10.first_extremum().M, WithinRel(6.194126e4, 1e-6));
  CHECK_THAT(p10.first_extremum().x, WithinRel(1.508809, 1e-6));
  const FinitePile p3(table5(0.30, Head::Free, 0), 3, Tip::Free);
  CHECK_THAT(p3.y(0), WithinRel(1.562012e-2, 1e-6));
  CHECK_THAT(p3.first_extremum().M, WithinRel(4.287310e4, 1e-6));
  for (Tip tip : {Tip::Free, Tip::Pinned, Tip::Fixed})
    for (Head hd : {Head::Free, Head::Fixed}) {
      const FinitePile fp(table5(0.30, hd, 1.0), 6, tip);
      CHECK_THAT(fp.Q(-1.0), WithinRel(1e5, 1e-10));
      if (hd == Head::Free) CHECK(std::fabs(fp.M(-1.0)) < 1e-6);
      else CHECK(std::fabs(fp.theta(-1.0)) < 1e-14);
      if (tip == Tip::Free) CHECK(std::fabs(fp.M(6)) < 1e-6);
      if (tip != Tip::Free) CHECK(std::fabs(fp.y(6)) < 1e-14);
      if (tip == Tip::Fixed) CHECK(std::fabs(fp.theta(6)) < 1e-14);
      // continuity at the ground
      for (int dd = 0; dd < 4; ++dd) CHECK(fp.deriv(-1e-12, dd) == Approx(fp.deriv(0, dd)).epsilon(1e-8));
    }
}

TEST_CASE("finite-length solutions reduce to the long pile for beta L >= 10") {
  for (double B : {0.30, 1.0})
    for (Head hd : {Head::Free, Head::Fixed})
      for (double h : {0.0, 1.0})
        for (Tip tip : {Tip::Free, Tip::Pinned, Tip::Fixed}) {
          const Pile p = table5(B, hd, h);
          const LongPile lp(p);
          const double L = 10 / lp.b;
          const FinitePile fp(p, L, tip);
          CHECK_THAT(fp.y_head(), WithinRel(lp.y_head(), 1e-4));
          CHECK_THAT(fp.first_extremum().M, WithinRel(lp.first_extremum().M, 1e-4));
        }
  // and do not at beta L = 3
  const Pile p = table5(0.30, Head::Free, 0);
  const FinitePile shortp(p, 3 / p.beta(), Tip::Free);
  CHECK(std::fabs(shortp.y_head() / LongPile(p).y_head() - 1) > 1e-3);
}

TEST_CASE("JRA k_h by fixed-point iteration") {
  const double EI = ryudo::beam::kTable5_EI;
  const auto a1 = jra_kh(100e6, 1, EI, 0.30, 0.30);
  CHECK_THAT(a1.kh, WithinRel(1.982880e8, 1e-6));
  CHECK_THAT(a1.beta, WithinRel(0.8343073, 1e-6));
  CHECK_THAT(a1.BH, WithinRel(0.5996497, 1e-6));
  CHECK(a1.iterations < 30);
  const auto a2 = jra_kh(100e6, 2, EI, 0.30, 0.30);
  CHECK_THAT(a2.kh, WithinRel(4.260568e8, 1e-6));
  const auto c = jra_kh(100e6, 1, EI, 1.0, 1.0);
  CHECK_THAT(c.kh, WithinRel(1.364658e8, 1e-6));
  CHECK_THAT(c.beta, WithinRel(1.0267804, 1e-6));
  CHECK_THROWS_AS(jra_kh(-1, 1, EI, 1, 1), ryudo::InputError);
}
