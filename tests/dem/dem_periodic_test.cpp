// The periodic boundary in x (Model::set_periodic_x): a chain of discs rolling across the seam keeps
// its contacts and moves as the same chain on an unbounded base; a settled strip without side walls
// carries the same stresses beside the seam as in its middle; a colliding cloud conserves its
// momentum across the seam; 1 and 2 threads and a checkpoint round trip are bit-identical.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>
#include <random>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "dem/settle.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double kKn = 1e7;

// three discs in a row on a base wall, touching, rolling at 2 m/s; the front one (material 2) has
// more rolling resistance on the base, so the two behind push it: the contacts stay closed while the
// chain crosses x = 2; periodic on [0, 2]
Model chain(bool periodic) {
  Model m;
  m.set_quiet(true);
  const double R = 0.1;
  for (int k = 0; k < 3; ++k) m.add_disc({1.55 + k * 0.19999, R - 1e-4, R, 2000.0, k == 2 ? 2 : 0, 0, 0, 2.0, 0.0, -20.0});
  m.add_wall({{-1, 0}, {periodic ? 3.0 : 6.0, 0}, 1, 0});
  m.set_default_law(LinearLaw::Params{kKn, kKn, 0.5, 0.05, 0.0});
  m.set_default_rolling_friction(0.02);
  m.set_rolling_friction(2, 1, 0.3);
  m.set_gravity({0, -9.81});
  if (periodic) m.set_periodic_x(0.0, 2.0);
  return m;
}

double wrap(double x, double L) { return x - L * std::floor(x / L); }

}  // namespace

TEST_CASE("periodic x: a chain crossing the seam keeps its contacts", "[dem][periodic]") {
  Model p = chain(true), r = chain(false);
  const double L = 2.0;
  int seam_steps = 0, contact_steps = 0;
  double max_dx = 0, max_dfn = 0;
  for (int k = 0; k < 4000; ++k) {
    p.step(1);
    r.step(1);
    const auto cp = p.contacts(), cr = r.contacts();
    REQUIRE(cp.size() == cr.size());
    std::map<std::pair<int, int>, double> fr;  // the reference's contacts by (lower id, higher id or wall)
    for (const auto& c : cr) fr[{c.id_j < 0 ? c.id_i : std::min(c.id_i, c.id_j), c.id_j < 0 ? c.id_j : std::max(c.id_i, c.id_j)}] = c.fn;
    for (std::size_t c = 0; c < cp.size(); ++c) {
      const auto key = cp[c].id_j < 0 ? std::make_pair(cp[c].id_i, cp[c].id_j)
                                      : std::make_pair(std::min(cp[c].id_i, cp[c].id_j), std::max(cp[c].id_i, cp[c].id_j));
      REQUIRE(fr.count(key) == 1);
      max_dfn = std::max(max_dfn, std::fabs(cp[c].fn - fr[key]) / std::max(1.0, std::fabs(fr[key])));
      if (cp[c].id_j >= 0) {
        ++contact_steps;
        const double xi = p.x()[p.slot(cp[c].id_i)], xj = p.x()[p.slot(cp[c].id_j)];
        if (std::fabs(xi - xj) > 0.5 * L) ++seam_steps;  // the pair straddles the seam
      }
    }
    for (int id = 0; id < 3; ++id) {
      const double xp = p.x()[p.slot(id)], xr = r.x()[r.slot(id)];
      max_dx = std::max(max_dx, std::fabs(wrap(xp, L) - wrap(xr, L)));
      max_dx = std::max(max_dx, std::fabs(p.y()[p.slot(id)] - r.y()[r.slot(id)]));
    }
  }
  double xmin = 1e9, xmax = -1e9;
  for (int id = 0; id < 3; ++id) { xmin = std::min(xmin, p.x()[p.slot(id)]); xmax = std::max(xmax, p.x()[p.slot(id)]); }
  std::printf("chain across the seam: %d contact-steps, %d of them across the seam; periodic vs unbounded: max position "
              "difference %.3e m (tolerance 1e-9), max normal force difference %.3e (relative, tolerance 1e-6); "
              "reference travelled to x = %.3f m, periodic discs in [%.3f, %.3f] m\n",
              contact_steps, seam_steps, max_dx, max_dfn, r.x()[r.slot(0)], xmin, xmax);
  CHECK(seam_steps > 100);
  CHECK(r.x()[r.slot(0)] > 2.5);  // the whole chain has crossed x = L
  CHECK(max_dx < 1e-9);
  CHECK(max_dfn < 1e-6);
  CHECK(xmin >= -0.1);  // wrapped back into the period (up to half a skin)
  CHECK(xmax < L + 0.1);

  // a checkpoint mid-run continues bit-identically
  Model a = chain(true);
  a.step(1500);
  Model b;
  b.set_quiet(true);
  b.read_state(a.write_state(), "periodic state");
  CHECK(b.periodic_x());
  a.step(1500);
  b.step(1500);
  for (int id = 0; id < 3; ++id) {
    CHECK(a.x()[a.slot(id)] == b.x()[b.slot(id)]);
    CHECK(a.vx()[a.slot(id)] == b.vx()[b.slot(id)]);
  }
}

TEST_CASE("periodic x: a settled strip without side walls has the same stresses at the seam as in the middle",
          "[dem][periodic]") {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.08; a.porosity = 0.18;
  a.polygon = {{0, 0}, {6, 0}, {6, 1.6}, {0, 1.6}};
  PackParams pp;
  pp.seed = 4;
  pp.kn = 5e7;
  pp.max_rescales = 2;
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {7, 0}, 1, 0});  // the base only: no side walls
  m.set_periodic_x(0.0, 6.0);
  m.set_default_law(LinearLaw::Params{5e7, 5e7, 0.5, 0.0, 0.0});
  m.set_default_rolling_friction(0.2);
  m.set_gravity({0, -9.81});
  SettleParams sp;
  sp.tolerance = 1e-3;
  sp.t_max = 20;
  const SettleResult sr = settle(m, sp);
  // wall contacts: the base only, and nothing at x = 0 or 6 beyond the discs' own contacts
  std::size_t wall_contacts = 0, seam_contacts = 0;
  for (const auto& c : m.contacts()) {
    if (c.id_j < 0) { ++wall_contacts; CHECK(std::fabs(c.ny - 1.0) < 1e-9); continue; }  // base: normal up
    if (std::fabs(m.x()[m.slot(c.id_i)] - m.x()[m.slot(c.id_j)]) > 3.0) ++seam_contacts;
  }
  // stresses beside the seam ([0, 1) and [5, 6)) and in the middle ([2.5, 3.5)), band 0.2-1.2 m
  auto band = [&](double xlo, double xhi) { return stress_profile(m, 1.0, xlo, xhi, 0.2, 1.2)[0]; };
  const StressBand left = band(0.0, 1.0), right = band(5.0, 6.0), mid = band(2.5, 3.5);
  std::printf("periodic strip: settled to %.2e in %.2f s; %zu base contacts, %zu disc contacts across the seam; "
              "sigma_yy left/middle/right %.0f / %.0f / %.0f Pa, sigma_xx %.0f / %.0f / %.0f Pa, K0 %.3f / %.3f / %.3f\n",
              sr.ratio, sr.time, wall_contacts, seam_contacts, left.syy, mid.syy, right.syy, left.sxx, mid.sxx, right.sxx,
              left.k0, mid.k0, right.k0);
  CHECK(seam_contacts >= 3);
  for (const StressBand* b : {&left, &right}) {
    CHECK(std::fabs(b->syy - mid.syy) < 0.15 * mid.syy);
    CHECK(std::fabs(b->sxx - mid.sxx) < 0.25 * mid.sxx);
  }
}

TEST_CASE("periodic x: momentum is conserved across the seam; 1 and 2 threads identical", "[dem][periodic][threads]") {
  auto cloud = [](int threads) {
    Model m;
    m.set_quiet(true);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int iy = 0; iy < 10; ++iy)
      for (int ix = 0; ix < 20; ++ix)
        m.add_disc({0.05 + 0.1 * ix + 0.01 * u(rng), 0.05 + 0.1 * iy + 0.01 * u(rng), 0.045 + 0.004 * u(rng), 2000.0, 0, 0, 0,
                    2.0 * u(rng), 2.0 * u(rng), 5.0 * u(rng)});
    m.set_default_law(LinearLaw::Params{kKn, kKn, 0.4, 0.1, 0.05});
    m.set_periodic_x(0.0, 2.0);
    m.set_threads(threads);
    m.set_parallel_min_discs(0);
    return m;
  };
  auto momentum = [](const Model& m) {
    double px = 0, py = 0, scale = 0;
    for (std::size_t s = 0; s < m.size(); ++s) {
      px += m.mass()[s] * m.vx()[s];
      py += m.mass()[s] * m.vy()[s];
      scale += m.mass()[s] * std::hypot(m.vx()[s], m.vy()[s]);
    }
    return std::vector<double>{px, py, scale};
  };
  Model a = cloud(1), b = cloud(2);
  const auto p0 = momentum(a);
  std::size_t seam = 0;
  for (int k = 0; k < 20; ++k) {
    a.step(100);
    for (const auto& c : a.contacts())
      if (c.id_j >= 0 && std::fabs(a.x()[a.slot(c.id_i)] - a.x()[a.slot(c.id_j)]) > 1.0) ++seam;
  }
  b.step(2000);
  const auto p1 = momentum(a);
  const double err = std::hypot(p1[0] - p0[0], p1[1] - p0[1]) / p0[2];
  std::printf("periodic cloud: 200 discs, 2000 steps, %zu contact samples across the seam, %ld rebuilds; momentum change "
              "|dP| / sum m|v| = %.2e (tolerance 1e-12)\n",
              seam, a.rebuilds(), err);
  CHECK(seam > 0);
  CHECK(err < 1e-12);
  bool same = true;
  for (std::size_t id = 0; id < a.size(); ++id) {
    const std::size_t sa = a.slot(static_cast<int>(id)), sb = b.slot(static_cast<int>(id));
    same = same && a.x()[sa] == b.x()[sb] && a.y()[sa] == b.y()[sb] && a.vx()[sa] == b.vx()[sb] && a.omega()[sa] == b.omega()[sb];
  }
  CHECK(same);
}

TEST_CASE("periodic x: bad settings are refused", "[dem][periodic]") {
  Model m;
  CHECK_THROWS_AS(m.set_periodic_x(1.0, 0.0), InputError);
  CHECK_THROWS_AS(m.set_periodic_x(0.0, std::nan("")), InputError);
  m.set_quiet(true);
  m.add_disc({0.1, 0.1, 0.1, 2000.0, 0, 0});
  m.set_default_law(LinearLaw::Params{kKn, kKn, 0.4, 0.0, 0.0});
  m.set_periodic_x(0.0, 0.5);  // under 3 cells of 2 R_max + skin = 0.23 m
  CHECK_THROWS_AS(m.step(1), InputError);
  m.set_periodic_x(0.0, 0.0);  // off again
  CHECK_NOTHROW(m.step(1));
}
