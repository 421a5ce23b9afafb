// 1, 2 and 3 threads give bit-identical positions after a shaking run (two laws, walls in motion,
// neighbour-list rebuilds with contact state carried over); on 2 and 3 threads the split has both
// interior discs (their contributions added in the passes) and boundary discs (gathered). run_until with a callback that changes
// the model between steps (damping, a disc's velocity, the skin, the time step) gives on 2 threads
// (one parallel region for the whole run) what the loop `step(1); callback` gives on 1 and 2 threads. A barrier that
// polls before it sleeps (Model::set_barrier_spin) gives the same bits.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include "dem/pack.hpp"
#include "dem/settle.hpp"

using namespace ryudo;
using namespace ryudo::dem;

TEST_CASE("1 and 2 threads: bit-identical after shaking", "[dem][threads]") {
  Model base;
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {10, 0}, {10, 2}, {0, 2}};
  PackRegion b = a;
  b.id = 2; b.material = 1;
  b.polygon = {{0, 2}, {10, 2}, {10, 4}, {0, 4}};
  PackParams pp;
  pp.seed = 3;
  pp.kn = 5e7;
  pp.max_rescales = 2;
  pack_regions(base, {a, b}, pp);
  base.add_wall({{-1, 0}, {11, 0}, 2, 0});
  base.add_wall({{0, -1}, {0, 8}, 2, 0});
  base.add_wall({{10, -1}, {10, 8}, 2, 0});
  base.set_law(0, 0, LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.1});
  base.set_law(1, 1, HookeBenchLaw::Params{5e7, 5e7, 0.5, 100.0, 50.0});
  base.set_law(0, 1, LinearLaw::Params{5e7, 5e7, 0.4, 0.1, 0.0});
  base.set_default_law(HookeBenchLaw::Params{5e7, 5e7, 0.5, 100.0, 50.0});
  base.set_gravity({0, -9.81});
  base.set_local_damping(0.7);
  base.step(2000);
  base.set_local_damping(0.0);
  base.fix_lowest_layer(0, 0.05);
  auto shake = [](Model& m, int threads, double spin_s = 0) {
    m.set_threads(threads);
    m.set_barrier_spin(spin_s);  // a speed setting: the same synchronisation, the same bits
    m.set_parallel_min_discs(0);  // the parallel path at any size (what is compared)
    const double t0 = m.time();
    m.set_pre_force_hook([t0](Model& mm) {
      const double t = mm.time() - t0, v = 0.5 * std::sin(2 * M_PI * 2.0 * t);
      mm.set_wall_group_velocity(0, {v, 0});
    });
    m.step(1500);
  };
  Model one = base;
  shake(one, 1);
  CHECK(one.rebuilds() > base.rebuilds() + 1);
  // (threads, barrier spin in s): the default wait, and 2 threads polling 50 µs before they sleep
  for (auto [threads, spin] : {std::pair{2, 0.0}, std::pair{3, 0.0}, std::pair{2, 50e-6}}) {
    Model two = base;
    shake(two, threads, spin);
    REQUIRE(one.size() == two.size());
    long differ = 0;
    double maxdiff = 0;
    for (std::size_t s = 0; s < one.size(); ++s) {
      const int id = one.id(s);
      const std::size_t t = two.slot(id);
      const double p1[3] = {one.x()[s], one.y()[s], one.omega()[s]}, p2[3] = {two.x()[t], two.y()[t], two.omega()[t]};
      if (std::memcmp(p1, p2, sizeof p1) != 0) ++differ;
      maxdiff = std::max({maxdiff, std::fabs(p1[0] - p2[0]), std::fabs(p1[1] - p2[1])});
    }
    const Model::ParallelSplit sp = two.parallel_split();
    std::printf("discs %zu, rebuilds %ld / %ld, base moved %.3f m; split on %d threads: %zu interior, %zu boundary discs; "
                "discs differing between 1 and %d threads (barrier spin %.0f us): measured %ld reference 0 (max |dx| %.3e m) %s\n",
                one.size(), one.rebuilds(), two.rebuilds(), std::fabs(one.wall_group_displacement(0).x), sp.threads,
                sp.interior, sp.boundary, threads, 1e6 * spin, differ, maxdiff, differ == 0 ? "PASS" : "FAIL");
    CHECK(sp.threads == threads);
    CHECK(sp.interior > 0);
    CHECK(sp.boundary > 0);
    CHECK(differ == 0);
    CHECK(one.boundary_work() == two.boundary_work());
    CHECK(one.kinetic_energy() == two.kinetic_energy());
  }
}

namespace {

Model small_bed() {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {6, 0}, {6, 2}, {0, 2}};
  PackParams pp;
  pp.seed = 4;
  pp.kn = 5e7;
  pp.max_rescales = 1;
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {7, 0}, 2, 0});
  m.add_wall({{0, -1}, {0, 5}, 2, 0});
  m.add_wall({{6, -1}, {6, 5}, 2, 0});
  m.set_default_law(LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.1});
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  m.step(500);
  return m;
}

// The callback: every step it reads the model; at given calls it changes the damping (forces out of
// date), a disc's velocity, the skin (a rebuild), the time step; it stops the run at stop_at (0: never).
struct Changes {
  int calls = 0, stop_at = 0;
  bool operator()(Model& m) {
    ++calls;
    if (calls == 40) m.set_local_damping(0.2);
    if (calls == 80) m.set_disc_velocity(m.id(0), {0.3, 0.1}, 1.0);
    if (calls == 120) m.set_skin(m.radius()[0] * 0.05);
    if (calls == 160) m.set_dt(0.9 * m.dt());
    return stop_at == 0 || calls < stop_at;
  }
};

std::vector<double> state_by_id(const Model& m) {
  std::vector<double> v;
  for (std::size_t id = 0; id < m.size(); ++id) {
    const std::size_t s = m.slot(static_cast<int>(id));
    for (double q : {m.x()[s], m.y()[s], m.vx()[s], m.vy()[s], m.omega()[s]}) v.push_back(q);
  }
  v.push_back(m.time());
  v.push_back(m.kinetic_energy());
  return v;
}

}  // namespace

TEST_CASE("run_until with a callback: 2 threads in one region = step(1) + callback on 1 and 2 threads", "[dem][threads]") {
  Model base = small_bed();
  for (int stop_at : {0, 150}) {
    const double t_end = base.time() + 220 * base.dt();
    auto by_loop = [&](int threads, long& steps, int& calls) {
      Model m = base;
      m.set_threads(threads);
      m.set_parallel_min_discs(0);
      Changes cb{0, stop_at};
      const double h = m.dt();
      steps = 0;
      while (m.time() < t_end - 0.5 * h) {  // run_until's loop, one step() call a step
        m.step(1);
        ++steps;
        if (!cb(m)) break;
      }
      calls = cb.calls;
      return state_by_id(m);
    };
    long s1 = 0, s2 = 0;
    int c1 = 0, c2 = 0;
    const auto ref1 = by_loop(1, s1, c1);
    const auto ref2 = by_loop(2, s2, c2);
    Model m = base;
    m.set_threads(2);
    m.set_parallel_min_discs(0);
    Changes cb{0, stop_at};
    const long steps = m.run_until(t_end, [&](Model& mm) { return cb(mm); });
    const auto got = state_by_id(m);
    INFO("stop_at " << stop_at << ": steps " << steps << " / " << s1 << ", callback calls " << cb.calls << " / " << c1);
    CHECK(s1 == s2);
    CHECK(ref1 == ref2);
    CHECK(steps == s1);
    CHECK(cb.calls == c1);
    CHECK(got == ref1);
    CHECK(m.rebuilds() > base.rebuilds());
  }
}
