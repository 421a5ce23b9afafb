#include <catch2/catch.hpp>

#include <cmath>

#include "beam/beam.hpp"
#include "beam/section.hpp"
#include "core/error.hpp"
#include "verification/chang/beam_checks.hpp"
#include "verification/chang/chang.hpp"
#include "verification/chang/chang_fe.hpp"

using namespace ryudo;
using namespace ryudo::beam;
using Catch::Matchers::WithinRel;

TEST_CASE("cantilever with a tip load is exact with one element, on any axis") {
  for (double dir : {0.0, -M_PI / 2, 2.1}) {
    const auto c = verification::cantilever(1e5, 10, kTable5_EI, 1, dir);
    CHECK_THAT(c.w_tip, WithinRel(c.w_exact, 1e-12));
    CHECK_THAT(c.theta_tip, WithinRel(c.theta_exact, 1e-12));
    CHECK_THAT(c.M_root, WithinRel(c.M_root_exact, 1e-12));
    CHECK_THAT(c.V_root, WithinRel(c.V_exact, 1e-12));
  }
  // and with several elements the nodal values stay exact
  const auto c = verification::cantilever(1e5, 10, kTable5_EI, 7, 0.3);
  CHECK_THAT(c.w_tip, WithinRel(c.w_exact, 1e-11));
}

TEST_CASE("uniform consistent Winkler matrix is (k l/420) x the consistent-mass pattern") {
  const double l = 0.7, k = 9e6;
  Beam b({{0, 0}, {l, 0}}, {1e9, 1e6, 0});
  b.set_lateral_springs(0, k, k);
  Beam b0({{0, 0}, {l, 0}}, {1e9, 1e6, 0});
  const Eigen::Matrix<double, 6, 6> d = b.local_stiffness(0) - b0.local_stiffness(0);
  const double c = k * l / 420;
  CHECK_THAT(d(1, 1), WithinRel(156 * c, 1e-13));
  CHECK_THAT(d(1, 2), WithinRel(22 * l * c, 1e-13));
  CHECK_THAT(d(1, 4), WithinRel(54 * c, 1e-13));
  CHECK_THAT(d(1, 5), WithinRel(-13 * l * c, 1e-13));
  CHECK_THAT(d(2, 2), WithinRel(4 * l * l * c, 1e-13));
  CHECK_THAT(d(2, 5), WithinRel(-3 * l * l * c, 1e-13));
  CHECK(std::fabs(d(0, 0)) < 1e-9);
}

TEST_CASE("rigid-body motions produce no force; mass matrix carries the beam mass") {
  Beam b(straight_nodes({1, 2}, {4, -2}, 6), {1e9, 1e7, 455.});
  const SpMat K = b.stiffness(), M = b.mass();
  Vec tx = Vec::Zero(b.num_dofs()), rot = Vec::Zero(b.num_dofs());
  for (size_t i = 0; i < b.num_nodes(); ++i) {
    tx[Beam::dof(i, Dof::X)] = 1;
    const Vec2 p = b.nodes()[i];
    rot[Beam::dof(i, Dof::X)] = -p.y;  // small rotation about the origin
    rot[Beam::dof(i, Dof::Y)] = p.x;
    rot[Beam::dof(i, Dof::R)] = 1;
  }
  CHECK((K * tx).norm() < 1e-6 * K.norm());
  CHECK((K * rot).norm() < 1e-6 * K.norm());
  for (MatrixKind mk : {MatrixKind::Consistent, MatrixKind::Lumped}) {
    b.set_mass_kind(mk);
    CHECK_THAT(tx.dot(b.mass() * tx), WithinRel(455. * b.total_length(), 1e-12));
  }
}

TEST_CASE("a point load inside an element gives exact nodal deflections (simply supported)") {
  const double L = 10, EI = 3e7, P = 2e4, a = 3.3;
  Beam b(straight_nodes({0, 0}, {L, 0}, 5), {1e9, EI, 0});
  b.fix(0, Dof::X);
  b.fix(0, Dof::Y);
  b.fix(5, Dof::Y);
  b.add_point_load(a, {0, -P});
  const Vec u = solve_static(b);
  const double bb = L - a;
  for (size_t i = 1; i < 5; ++i) {
    const double x = b.nodes()[i].x;
    // downward deflection of a simply supported beam under P at a (x ≤ a and x ≥ a branches)
    const double y = x <= a ? P * bb * x * (L * L - bb * bb - x * x) / (6 * EI * L)
                            : P * a * (L - x) * (L * L - a * a - (L - x) * (L - x)) / (6 * EI * L);
    CHECK_THAT(-u[Beam::dof(i, Dof::Y)], WithinRel(y, 1e-11));
  }
  // the recovered moment at an interior node equals the statics (end forces are exact)
  const Profile p = recover(b, u);
  const double x2 = b.nodes()[2].x;  // 4.0 > a
  // sagging: w (along n = +y) has w'' > 0, so M = EI w'' = +P a (L − x)/L
  CHECK_THAT(p.M_end[2], WithinRel(P * a * (L - x2) / L, 1e-10));
  CHECK_THAT(p.M_end[1], WithinRel(P * (L - a) * b.nodes()[1].x / L, 1e-10));
}

TEST_CASE("a prescribed support settlement moves a statically determinate beam rigidly") {
  Beam b(straight_nodes({0, 0}, {6, 0}, 6), {1e9, 1e7, 0});
  b.fix(0, Dof::X);
  b.fix(0, Dof::Y);
  b.fix(6, Dof::Y, -0.03);
  const Vec u = solve_static(b);
  const Profile p = recover(b, u);
  for (size_t i = 0; i < 7; ++i) {
    CHECK(std::fabs(p.w[i] - (-0.03 * i / 6.0)) < 1e-12);
    CHECK(std::fabs(p.M[i]) < 1e-6);
  }
}

TEST_CASE("a mechanism is refused with a clear input error") {
  Beam b(straight_nodes({0, 0}, {6, 0}, 3), {1e9, 1e7, 0});
  b.fix(0, Dof::Y);  // no axial restraint, one lateral support: free to rotate
  CHECK_THROWS_AS(StaticSolver(b), InputError);
}

TEST_CASE("Newmark with damping settles on the static solution; undamped conserves energy") {
  using namespace verification::chang;
  Pile p;
  p.EI = kTable5_EI;
  p.kh = 3e7;
  p.B = 0.3;
  p.H = 1e5;
  const FinitePile an(p, 10, Tip::Free);
  Beam b(straight_nodes({0, 0}, {0, -10}, 40), {kSteelE * 5.79e-2, p.EI, 455.});
  b.set_lateral_springs([&](double) { return p.kh * p.B; });
  b.fix(40, Dof::Y);
  b.set_load(0, Dof::X, p.H);
  const Vec us = solve_static(b);
  NewmarkOptions o;
  o.dt = 2e-3;
  o.rayleigh_mass = 60;         // damps the lowest modes (ζ ≈ 0.2 at ω ≈ 140 rad/s)
  o.rayleigh_stiffness = 2e-3;  // and the high ones, which average acceleration does not damp
  Newmark nm(b, o);
  for (int k = 0; k < 2000; ++k) nm.step();
  CHECK_THAT(nm.u()[Beam::dof(0, Dof::X)], WithinRel(us[Beam::dof(0, Dof::X)], 1e-9));
  CHECK_THAT(us[Beam::dof(0, Dof::X)], WithinRel(an.y_head(), 2e-5));  // 40 elements
  // undamped free vibration from the static shape: E = const
  NewmarkOptions o2;
  o2.dt = 1e-3;
  Newmark fv(b, o2);
  fv.initialize(us, Vec::Zero(b.num_dofs()), Vec::Zero(b.num_dofs()));
  const double e0 = fv.strain_energy();
  double drift = 0;
  for (int k = 0; k < 500; ++k) {
    fv.step(Vec::Zero(b.num_dofs()));
    drift = std::max(drift, std::fabs((fv.strain_energy() + fv.kinetic_energy()) / e0 - 1));
  }
  CHECK(drift < 1e-10);
}

TEST_CASE("simply supported beam: Newmark + FFT frequencies of modes 1-3 within 0.5 %") {
  const auto fv = verification::ss_free_vibration(20, 22, 100);
  REQUIRE(fv.f_newmark.size() == 3);
  CHECK(fv.periods_mode1 >= 20);
  for (int m = 0; m < 3; ++m) {
    CHECK_THAT(fv.f_newmark[m], WithinRel(fv.f_exact[m], 5e-3));
    CHECK_THAT(fv.f_newmark[m], WithinRel(fv.f_eigen[m], 5e-3));
    CHECK_THAT(fv.f_eigen[m], WithinRel(fv.f_exact[m], 5e-4));
  }
  // the period elongation of average acceleration, ≈ (ωΔt)²/12 for mode 3 at Δt = T₃/100
  const double el = std::pow(2 * M_PI / 100, 2) / 12;
  CHECK_THAT(fv.f_eigen[2] / fv.f_newmark[2] - 1, WithinRel(el, 0.1));
}

TEST_CASE("Hermite interpolation of the deflection between nodes and the Chang FE rates") {
  using namespace verification::chang;
  Pile p;
  p.EI = kTable5_EI;
  p.kh = 3e7;
  p.B = 0.3;
  p.H = 1e5;
  const FinitePile an(p, 10, Tip::Free);
  double prev_y = 0, prev_m = 0;
  for (int n : {20, 40, 80}) {
    const FeResult fe = solve_fe_n(p, 10, Tip::Free, n);
    double ey = 0, my = 0, em = 0, mm = 0;
    for (size_t i = 0; i < fe.x.size(); ++i) {
      ey = std::max(ey, std::fabs(fe.profile.w[i] - an.y(fe.x[i])));
      my = std::max(my, std::fabs(an.y(fe.x[i])));
      em = std::max(em, std::fabs(fe.profile.M[i] - an.M(fe.x[i])));
      mm = std::max(mm, std::fabs(an.M(fe.x[i])));
    }
    ey /= my;
    em /= mm;
    if (prev_y > 0) {
      CHECK(std::log2(prev_y / ey) == Approx(4.0).margin(0.4));
      CHECK(std::log2(prev_m / em) == Approx(2.0).margin(0.2));
    }
    prev_y = ey;
    prev_m = em;
  }
  const FeResult fe = solve_fe(p, 10, Tip::Free, 0.125);
  CHECK(fe.elements == 80);
  CHECK_THAT(fe.y_head(), WithinRel(an.y_head(), 1e-5));
  CHECK_THAT(fe.nodal_max().M, WithinRel(an.first_extremum().M, 1e-3));
  CHECK_THAT(fe.nodal_max(false, true).M, WithinRel(an.first_extremum().M, 1e-4));
  // deflection between nodes from the Hermite interpolation
  Beam b(straight_nodes({0, 0}, {0, -10}, 80), {1e9, p.EI, 0});
  b.set_lateral_springs([&](double) { return p.kh * p.B; });
  b.fix(80, Dof::Y);
  b.set_load(0, Dof::X, p.H);
  const Vec u = solve_static(b);
  for (double s : {0.0625, 1.3, 4.71}) {
    const auto ps = b.point_state(u, s);
    CHECK_THAT(ps.displacement.x, WithinRel(an.y(s), 1e-4));
    CHECK_THAT(ps.rotation, WithinRel(an.theta(s), 1e-3));
  }
}

TEST_CASE("Newmark follows a prescribed support motion (rigid translation once damped out)") {
  Beam b(straight_nodes({0, 0}, {5, 0}, 10), {kSteelE * 5.79e-2, kSteelE * 5.69e-3, 455.});
  b.fix(0, Dof::X);
  b.fix(0, Dof::Y);
  b.fix(0, Dof::R);
  NewmarkOptions o;
  o.dt = 1e-3;
  o.rayleigh_mass = 40;
  o.rayleigh_stiffness = 1e-3;
  Newmark nm(b, o);
  const int n = 3000;
  for (int k = 1; k <= n; ++k) {
    // a smooth ramp of the support to 0.01 m over the first 0.5 s, then held
    const double t = std::min(1.0, k * o.dt / 0.5);
    b.set_prescribed(0, Dof::Y, 0.01 * (t * t * (3 - 2 * t)));
    nm.step(Vec::Zero(b.num_dofs()));
  }
  for (size_t i = 0; i < b.num_nodes(); ++i) {
    CHECK(nm.u()[Beam::dof(i, Dof::Y)] == Approx(0.01).epsilon(1e-6));
    CHECK(std::fabs(nm.u()[Beam::dof(i, Dof::R)]) < 1e-8);
  }
  CHECK_THROWS_AS(b.set_prescribed(3, Dof::Y, 0.0), InputError);  // not a fixed DOF
}
