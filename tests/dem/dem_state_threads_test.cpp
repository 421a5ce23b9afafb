// A state written by a model that has stepped on another thread count than the one that wrote the
// state it started from is read back: the parallel gather of an earlier neighbour list (built with
// 2 threads) must not outlive a list built with 1 thread (it named pairs the new list lacks, and
// read_state refused the checkpoint). The continuation is bit-identical to a straight run.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

Model box() {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.1; a.porosity = 0.18;
  a.polygon = {{0, 0}, {3, 0}, {3, 1.5}, {0, 1.5}};
  PackParams pp;
  pp.seed = 9;
  pp.kn = 5e7;
  pp.max_rescales = 1;
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {4, 0}, 1, 0});
  m.add_wall({{0, -1}, {0, 3}, 1, 0});
  m.add_wall({{3, -1}, {3, 3}, 1, 0});
  m.set_default_law(LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.0});
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.3);
  return m;
}

std::vector<double> positions(const Model& m) {
  std::vector<double> v;
  for (std::size_t id = 0; id < m.size(); ++id) {
    v.push_back(m.x()[m.slot(static_cast<int>(id))]);
    v.push_back(m.y()[m.slot(static_cast<int>(id))]);
  }
  return v;
}

}  // namespace

TEST_CASE("model state: written on 2 threads, stepped on 1, written and read again", "[dem][state][threads]") {
  Model a = box();
  a.set_threads(2);  // the list builds its parallel gather (whatever threads_used() is)
  a.step(300);
  const std::string s2 = a.write_state();
  Model b;
  b.set_quiet(true);
  b.read_state(s2, "2-thread state");  // b keeps 1 thread
  const long r0 = b.rebuilds();
  b.set_skin(b.radius()[0] * 0.02);  // a list rebuild on 1 thread, with fewer candidate pairs than the 2-thread list
  b.step(200);
  REQUIRE(b.rebuilds() > r0);
  const std::string s1 = b.write_state();
  Model c;
  c.set_quiet(true);
  REQUIRE_NOTHROW(c.read_state(s1, "1-thread state"));
  c.step(200);
  b.step(200);
  CHECK(positions(b) == positions(c));
}
