// Model::contacts() and the other measures are reads: a model stepped N times gives, bit for bit,
// the same discs, forces and energies whether or not contacts() was called before (or between) the
// steps, and whatever it reads afterwards (unbalanced forces). Checked on a freshly packed model, on
// one whose forces were invalidated by store_fb0() and a damping change (as a simple-shear specimen
// ends its build), periodic, and with a servo that reads the unbalanced forces before each step.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>

#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "dem/state_hash.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

std::uint64_t force_hash(const Model& m) {
  Fnv1a H;
  for (std::size_t id = 0; id < m.size(); ++id) {
    const std::size_t s = m.slot(static_cast<int>(id));
    H.add(m.unbalanced_fx()[s]); H.add(m.unbalanced_fy()[s]);
  }
  return H.h;
}

Model packed(bool periodic) {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {6, 0}, {6, 3}, {0, 3}};
  PackParams pp;
  pp.seed = 7;
  pp.kn = 5e7;
  pp.max_rescales = 2;
  if (periodic) m.set_periodic_x(0.0, 6.0);
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {7, 0}, 2, 0});
  if (!periodic) {
    m.add_wall({{0, -1}, {0, 5}, 2, 0});
    m.add_wall({{6, -1}, {6, 5}, 2, 0});
  }
  const std::map<std::string, double> v = {{"kn_N_per_m", 5e7}, {"friction_deg", 35.0}, {"G_Pa", 2e7},
                                           {"tau_max_Pa", 14e3}, {"sigma_ini_Pa", 20e3}};
  m.set_law(0, 0, make_law("iwan_dry", v));
  m.set_default_law(LinearLaw::Params{5e7, 5e7, 0.5, 0.05, 0.0});
  m.set_default_rolling_friction(0.1);
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  return m;
}

// n steps, each after a read of the unbalanced forces that sets the wall group's velocity (a servo)
void servo_steps(Model& m, int n) {
  for (int k = 0; k < n; ++k) {
    double fy = 0;
    for (std::size_t s = 0; s < m.size(); ++s) fy += m.unbalanced_fy()[s];
    m.set_wall_group_velocity(0, {1e-3 * std::tanh(fy * 1e-4), 0.0});
    m.step(1);
  }
}

void compare(const char* what, Model a, int threads, bool servo, bool touching = true) {
  a.set_threads(threads);
  a.set_parallel_min_discs(0);
  Model b = a;
  const std::size_t nc = b.contacts().size();  // the read under test
  if (servo) {
    servo_steps(a, 40);
    servo_steps(b, 40);
  } else {
    a.step(40);
    b.step(40);
  }
  (void)b.contacts();  // and once more between steps
  a.step(40);
  b.step(40);
  std::printf("%-28s threads %d servo %d: %zu contacts read; state %016llx / %016llx\n", what, threads, servo ? 1 : 0, nc,
              static_cast<unsigned long long>(state_hash(a)), static_cast<unsigned long long>(state_hash(b)));
  INFO(what << ", threads " << threads << ", servo " << servo);
  if (touching) CHECK(nc > 0);  // (a fresh packing's discs do not touch yet)
  CHECK(state_hash(a) == state_hash(b));
  CHECK(force_hash(a) == force_hash(b));
  CHECK(a.energy().slider == b.energy().slider);
  CHECK(a.rebuilds() == b.rebuilds());
}

}  // namespace

TEST_CASE("contacts() is a read: later steps are bit for bit those of a model never read", "[dem]") {
  for (bool periodic : {false, true}) {
    const Model fresh = packed(periodic);
    Model settled = fresh;
    settled.step(300);
    // as a specimen's build ends: the static stage closed, another damping (forces invalidated)
    Model built = settled;
    built.store_fb0();
    built.set_local_damping(0.05);
    // a law changed: the lists are rebuilt by the next step (or by a read)
    Model relawed = settled;
    relawed.set_default_rolling_friction(0.2);
    for (int threads : {1, 2})
      for (bool servo : {false, true}) {
        compare(periodic ? "fresh (periodic)" : "fresh", fresh, threads, servo, false);
        compare(periodic ? "settled (periodic)" : "settled", settled, threads, servo);
        compare(periodic ? "built (periodic)" : "built", built, threads, servo);
        compare(periodic ? "law changed (periodic)" : "law changed", relawed, threads, servo);
      }
  }
}
