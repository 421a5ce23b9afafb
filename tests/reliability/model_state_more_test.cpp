// DEM state serialization with the state added beside the contact laws: rolling resistance per
// contact, bonds (some breaking while shaken) and the energy accounting; N steps straight equal
// N/2, write, read into a fresh Model, N/2, bit for bit, 1 and 2 threads.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"
#include "tests/test_util.hpp"
#include "io/checkpoint.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double kKn = test::kBedKn;

// The four-law bed of tests/test_util.hpp, settled, with a rough base following wall group 0.
Model settled(int threads) {
  Model m;
  test::pack_four_law_bed(m, threads);  // tests/test_util.hpp
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  m.set_default_rolling_friction(0.1);
  m.set_rolling_friction(2, 2, 0.05);
  m.set_energy_tracking(true);
  m.step(1500);
  BondParams bp;
  bp.kn_per_area = bond_stiffness_per_area(kKn, 0.12);
  bp.ks_per_area = 0.5 * bp.kn_per_area;
  bp.tensile_Pa = 2e4;
  bp.shear_Pa = 2e4;
  m.bond_pairs([&](int a, int b) { return m.material()[m.slot(a)] == 0 && m.material()[m.slot(b)] == 0; }, bp, 0.01);
  m.store_fb0();
  m.set_local_damping(0.0);
  m.fix_lowest_layer(0, 0.05);
  return m;
}

void shake_hook(Model& m) {
  m.set_pre_force_hook([](Model& mm) {
    const double v = 0.4 * std::sin(2 * M_PI * 3.0 * mm.time());
    mm.set_wall_group_velocity(0, {v, 0});
  });
}

template <class T>
long differ(const std::vector<T>& a, const std::vector<T>& b) {
  if (a.size() != b.size()) return static_cast<long>(std::max(a.size(), b.size()));
  long d = 0;
  for (std::size_t k = 0; k < a.size(); ++k) d += std::memcmp(&a[k], &b[k], sizeof(T)) != 0;
  return d;
}

// Counts differing values between two models (disc arrays in slot order, every contact record,
// pore pressures, scalars); 0 means bit-identical.
long compare(const Model& a, const Model& b) {
  long d = 0;
  d += differ(a.x(), b.x()) + differ(a.y(), b.y()) + differ(a.vx(), b.vx()) + differ(a.vy(), b.vy());
  d += differ(a.omega(), b.omega()) + differ(a.radius(), b.radius()) + differ(a.mass(), b.mass());
  d += differ(a.material(), b.material()) + differ(a.region(), b.region()) + differ(a.flags(), b.flags());
  d += differ(a.gravity_scale(), b.gravity_scale());
  d += differ(a.unbalanced_fx(), b.unbalanced_fx()) + differ(a.unbalanced_fy(), b.unbalanced_fy());
  for (std::size_t s = 0; s < a.size() && s < b.size(); ++s) d += a.id(s) != b.id(s);
  const auto ca = a.contacts(), cb = b.contacts();
  if (ca.size() != cb.size()) d += 1000000;
  for (std::size_t k = 0; k < ca.size() && k < cb.size(); ++k) {
    const auto &p = ca[k], &q = cb[k];
    const double u[] = {p.nx, p.ny, p.cx, p.cy, p.fn, p.ft, p.fb0, p.overlap};
    const double v[] = {q.nx, q.ny, q.cx, q.cy, q.fn, q.ft, q.fb0, q.overlap};
    d += p.id_i != q.id_i || p.id_j != q.id_j || std::memcmp(u, v, sizeof u) != 0;
  }
  d += differ(a.u_ratio_by_id(), b.u_ratio_by_id());
  const double sa[] = {a.time(), a.boundary_work(), a.kinetic_energy(), a.wall_group_displacement(0).x};
  const double sb[] = {b.time(), b.boundary_work(), b.kinetic_energy(), b.wall_group_displacement(0).x};
  d += std::memcmp(sa, sb, sizeof sa) != 0;
  d += a.steps_done() != b.steps_done();
  d += a.rebuilds() != b.rebuilds();
  return d;
}


long compare_more(const Model& a, const Model& b) {
  long d = compare(a, b);
  const auto ba = a.bonds(), bb = b.bonds();
  d += ba.size() != bb.size();
  for (std::size_t k = 0; k < ba.size() && k < bb.size(); ++k) {
    const double u[] = {ba[k].fn, ba[k].fs, ba[k].moment};
    const double v[] = {bb[k].fn, bb[k].fs, bb[k].moment};
    d += ba[k].intact != bb[k].intact || std::memcmp(u, v, sizeof u) != 0;
  }
  const auto ca = a.contacts(), cb = b.contacts();
  for (std::size_t k = 0; k < ca.size() && k < cb.size(); ++k) d += std::memcmp(&ca[k].mr, &cb[k].mr, sizeof(double)) != 0;
  const auto ea = a.energy(), eb = b.energy();
  const double x[] = {ea.slider, ea.dashpot, ea.rolling, ea.local_damping, ea.bond_broken, ea.contact_strain, ea.bond_strain};
  const double y[] = {eb.slider, eb.dashpot, eb.rolling, eb.local_damping, eb.bond_broken, eb.contact_strain, eb.bond_strain};
  d += std::memcmp(x, y, sizeof x) != 0;
  return d;
}

}  // namespace

TEST_CASE("resume with rolling resistance, bonds and energy tracking: bit-identical (1 and 2 threads)",
          "[reliability][state]") {
  const long N = 1600;
  for (int threads : {1, 2}) {
    Model straight = settled(threads);
    const std::size_t bonds0 = straight.bond_count(true);
    Model half = straight;
    shake_hook(straight);
    straight.step(N);
    shake_hook(half);
    half.step(N / 2);
    const std::string blob = half.write_state();
    Model fresh;
    fresh.set_quiet(true);
    fresh.set_threads(threads);
    fresh.set_parallel_min_discs(0);  // the parallel path at any size (what is compared)
    fresh.read_state(blob, "state");
    CHECK(fresh.write_state() == blob);
    shake_hook(fresh);
    fresh.step(N / 2);
    double mr = 0;
    for (const auto& c : straight.contacts()) mr = std::max(mr, std::fabs(c.mr));
    const long d = compare_more(straight, fresh);
    std::printf("resume with rolling and bonds, %d thread(s): bonds %zu, broken %zu, max |M_r| %.3g N m/m, "
                "rolling dissipation %.3g J/m; values differing straight vs resumed: measured %ld reference 0 %s\n",
                threads, bonds0, straight.bonds_broken(), mr, straight.energy().rolling, d, d == 0 ? "PASS" : "FAIL");
    CHECK(bonds0 > 5);
    CHECK(mr > 0);
    CHECK(d == 0);
  }
}
