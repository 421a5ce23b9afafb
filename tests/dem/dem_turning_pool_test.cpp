// The closed form's pooled turning points in the DEM (contact::ClosedStatePooled, Model::Impl::OverflowPool): a shaken
// effective-stress box whose stacks pass 4 points must step the same after a copy of the model (the copy's states get
// blocks of their own: stepping the copy leaves the original's state as it was), after its state is written and read
// back (the points past the fourth travel with the state), and on 2 threads (each thread's own free list) as on 1;
// every state holding more than 4 points holds a block, and a block is never held by two states.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>

#include "dem/laws.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "dem/state_hash.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

// the base walls shaken from t0 with a period of 150 steps and a decaying amplitude: loops inside loops, so the stacks
// grow past 4 points
std::function<void(Model&)> shake_from(double t0, double dt) {
  return [t0, dt](Model& mm) {
    const double s = (mm.time() - t0) / dt;
    const double vx = 0.1 * std::exp(-s / 1500.0) * std::sin(2 * M_PI * s / 150.0);  // each cycle inside the last
    mm.set_wall_group_velocity(0, {vx, 0});
  };
}

// threads > 1: the model steps on that many threads from the settling on (each thread's arena its own blocks)
Model shaken_box(double& t0, int threads = 1) {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {6, 0}, {6, 2}, {0, 2}};
  PackParams pp;
  pp.seed = 7;
  pp.kn = 5e7;
  pp.max_rescales = 2;
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {7, 0}, 2, 0});
  m.add_wall({{0, -1}, {0, 5}, 2, 0});
  m.add_wall({{6, -1}, {6, 5}, 2, 0});
  const std::map<std::string, double> v = {{"kn_N_per_m", 5e7}, {"friction_deg", 35.0}, {"G_Pa", 2e7},
                                           {"K_Pa", 1e8},        {"tau_max_Pa", 14e3},  {"sigma_ini_Pa", 20e3},
                                           {"alpha", 0.5},       {"beta", 1.0}};
  m.set_default_law(make_law("iwan_sand", v, {{"iwan", "closed"}, {"shear_update", "slip_area"}}));
  m.set_default_rolling_friction(0.1);
  m.set_gravity({0, -9.81});
  m.set_threads(threads);
  m.set_parallel_min_discs(0);
  m.set_local_damping(0.7);
  m.step(1200);
  m.set_local_damping(0.0);
  m.store_fb0();
  t0 = m.time();
  m.set_pre_force_hook(shake_from(t0, m.dt()));
  m.step(3000);
  return m;
}

// exact: the step gives a block back once a stack is inline again (or its contact's history is deleted), so after
// the model's own steps the blocks held are the stacks past 4 points, no more (a stale block would count here)
void check_blocks(const Model& m, const char* where, bool exact = true) {
  const Model::MemoryUse u = m.memory_use();
  const EffectiveStressSummary es = m.effective_stress_summary();
  std::printf("%s: %zu effective-stress contacts, %zu with more than 4 turning points (max %d); blocks held %zu of %zu; "
              "free-list reallocations in the pass %zu\n",
              where, es.contacts, es.turning_points_over_4, es.max_turning_points, u.overflow_held, u.overflow_blocks,
              u.overflow_put_reallocations);
  CHECK(u.overflow_held >= es.turning_points_over_4);  // a stack past 4 points always has its block
  if (exact) CHECK(u.overflow_held == es.turning_points_over_4);
  CHECK(u.overflow_held <= u.overflow_blocks);
  // a block given back in the pass never enlarges its thread's free list (no heap allocation in the time loop), also
  // when the thread takes back blocks that another thread's arena allocated (contacts change threads at a rebuild)
  CHECK(u.overflow_put_reallocations == 0);
}

}  // namespace

TEST_CASE("pooled turning points: copy, checkpoint and threads step alike", "[dem][iwan][memory]") {
  double t0 = 0;
  Model a = shaken_box(t0);
  a.set_threads(1);
  const EffectiveStressSummary es0 = a.effective_stress_summary();
  std::printf("stacks: mean %.2f max %d, more than 4 points in %zu of %zu\n", es0.mean_turning_points, es0.max_turning_points,
              es0.turning_points_over_4, es0.contacts);
  REQUIRE(es0.turning_points_over_4 > 20);  // the overflow blocks are in use, or the test shows nothing
  check_blocks(a, "after 3000 shaking steps");

  Model b = a;  // a copy: its states get blocks of their own
  const std::string a_before = a.write_state();
  b.step(600);
  CHECK(a.write_state() == a_before);  // stepping the copy did not touch the original's turning points

  Model c;
  c.set_quiet(true);
  c.read_state(a_before, "a");
  CHECK(c.write_state() == a_before);
  c.set_pre_force_hook(shake_from(t0, a.dt()));

  Model d = a;
  d.set_threads(2);
  d.set_parallel_min_discs(0);

  a.step(600);
  c.step(600);
  d.step(600);
  const auto h = state_hash(a);
  CHECK(state_hash(b) == h);
  CHECK(state_hash(c) == h);
  CHECK(state_hash(d) == h);
  CHECK(c.write_state() == a.write_state());
  // the 2-thread model's state is the 1-thread one's up to the bonds section (whose per-disc gather lists, as the
  // contacts' later on, only threads build): the discs, walls, laws and contact states with their turning points
  const std::string sd = d.write_state(), sa = a.write_state();
  const std::string bonds_tag = std::string("\x05\0\0\0", 4) + "bonds";
  const std::size_t cut = sa.rfind(bonds_tag);
  REQUIRE(cut != std::string::npos);
  CHECK(sd.compare(0, cut, sa, 0, cut) == 0);
  check_blocks(a, "after 600 more");
  check_blocks(d, "the same on 2 threads");
  a.step(600);
  d.step(600);
  check_blocks(a, "after 600 more");
  check_blocks(d, "the same on 2 threads");
  CHECK(state_hash(d) == state_hash(a));

  // the deep stacks pass (two cycles larger than every cycle before wipe the loops inside them, Masing's memory rule):
  // once fewer than half of the blocks are held, a rebuild's sweep moves the held blocks of the chunks past the first
  // ones into those and frees the rest. On 2 threads from the start (e) the stacks of thread 1's contacts hold blocks
  // of thread 1's arena, all of whose chunks go: their held blocks move. A copy made before the phase (blocks of its
  // own, another pool's history), the 2-thread copy d and e step to the same state: a moved block whose points did not
  // go with it would not
  double t0e = 0;
  Model e = shaken_box(t0e, 2);
  REQUIRE(t0e == t0);
  e.set_threads(2);  // a rebuild where a's set_threads(1) made one
  e.step(1200);
  Model f = a;
  const std::size_t blocks_before = a.memory_use().overflow_blocks, blocks_before_d = d.memory_use().overflow_blocks;
  const double t1 = a.time(), dt = a.dt();
  auto big = [t1, dt](Model& mm) {
    const double s = (mm.time() - t1) / dt;
    mm.set_wall_group_velocity(0, {s < 300 ? 0.3 * std::sin(2 * M_PI * s / 150.0) : 0.0, 0});
  };
  a.set_pre_force_hook(big);
  f.set_pre_force_hook(big);
  d.set_pre_force_hook(big);
  e.set_pre_force_hook(big);
  const std::size_t blocks_before_e = e.memory_use().overflow_blocks;
  // a rebuild every 10 steps through the two cycles (set_threads forces one), so that a sweep runs while the stacks
  // are being wiped and many are still held; the same for every model
  auto push = [](Model& m, int nt) {
    for (int k = 0; k < 30; ++k) {
      m.set_threads(nt);
      m.step(10);
    }
    m.step(900);
  };
  push(a, 1);
  push(f, 1);
  push(d, 2);
  push(e, 2);
  check_blocks(a, "after two large cycles and 900 steps at rest");
  check_blocks(d, "the same on 2 threads (a copy)");
  check_blocks(e, "the same on 2 threads from the start");
  const Model::MemoryUse ua = a.memory_use(), ud = d.memory_use(), ue = e.memory_use();
  std::printf("blocks allocated before the push / after, held blocks moved: 1 thread %zu / %zu, %zu; 2 threads (copy) "
              "%zu / %zu, %zu; 2 threads from the start %zu / %zu, %zu\n",
              blocks_before, ua.overflow_blocks, ua.overflow_moved, blocks_before_d, ud.overflow_blocks,
              ud.overflow_moved, blocks_before_e, ue.overflow_blocks, ue.overflow_moved);
  CHECK(ua.overflow_blocks < blocks_before);  // chunks freed
  CHECK(ud.overflow_blocks < blocks_before_d);
  CHECK(ue.overflow_blocks < blocks_before_e);
  REQUIRE(ue.overflow_moved > 0);  // held blocks moved: the comparisons below test their copy
  CHECK(state_hash(f) == state_hash(a));
  CHECK(f.write_state() == a.write_state());
  const std::string sa2 = a.write_state();
  const std::size_t cut2 = sa2.rfind(bonds_tag);
  REQUIRE(cut2 != std::string::npos);
  for (const Model* m2 : {&d, &e}) {
    CHECK(state_hash(*m2) == state_hash(a));
    const std::string s2 = m2->write_state();
    CHECK(s2.compare(0, cut2, sa2, 0, cut2) == 0);  // every contact state with its turning points
  }
}
