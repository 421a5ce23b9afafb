// DEM state serialization: N steps straight equal N/2 steps, write_state, read_state into a fresh
// Model, N/2 steps, bit for bit, for every contact-law kind (linear, hooke_bench, iwan_sand closed
// and discrete after store_fb0 and shaking), with 1 and 2 threads; a truncated or incompatible
// state is refused and leaves the model untouched.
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


// The four-law bed of tests/test_util.hpp, settled, with a rough base following wall group 0.
Model settled(int threads) {
  Model m;
  test::pack_four_law_bed(m, threads);  // tests/test_util.hpp
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  m.step(1500);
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

}  // namespace

TEST_CASE("N steps straight equal N/2, write, read into a fresh model, N/2 (every law kind, 1 and 2 threads)",
          "[reliability][state]") {
  const long N = 1600;
  for (int threads : {1, 2}) {
    Model straight = settled(threads);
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
    CHECK(fresh.write_state() == blob);  // read then written again: the same bytes
    shake_hook(fresh);
    fresh.step(N / 2);
    const auto es = straight.effective_stress_summary();
    std::size_t kinds[4] = {0, 0, 0, 0};
    for (const auto& c : straight.contacts()) {
      const int mi = straight.material()[straight.slot(c.id_i)];
      const int mj = c.id_j >= 0 ? straight.material()[straight.slot(c.id_j)] : 4;
      if (mi == mj && mi < 4) ++kinds[mi];
    }
    const long d = compare(straight, fresh);
    std::printf("resume, %d thread(s): %zu discs, contacts linear %zu hooke %zu iwan closed %zu iwan discrete %zu, "
                "u_ratio max %.3g, rebuilds %ld; values differing straight vs resumed: measured %ld reference 0 %s\n",
                threads, straight.size(), kinds[0], kinds[1], kinds[2], kinds[3], es.max_ratio, straight.rebuilds(), d,
                d == 0 ? "PASS" : "FAIL");
    // every law kind is present in numbers at the end (a precondition, not a tolerance: the closed-form
    // Iwan region keeps 10 contacts since the slip band of docs/effective-stress.md §9.2)
    CHECK(kinds[0] >= 8);
    CHECK(kinds[1] >= 8);
    CHECK(kinds[2] >= 8);
    CHECK(kinds[3] >= 8);
    CHECK(es.max_ratio > 1e-4);  // the pore pressure did build up
    CHECK(straight.rebuilds() > half.rebuilds());
    CHECK(d == 0);
  }
}

TEST_CASE("a state resumed under another thread count continues bit-identically", "[reliability][state]") {
  Model a = settled(1);
  shake_hook(a);
  a.step(400);
  const std::string blob = a.write_state();
  a.step(400);
  Model b;
  b.set_threads(2);
  b.set_parallel_min_discs(0);  // the parallel path at any size (what is compared)
  b.read_state(blob, "state");
  shake_hook(b);
  b.step(400);
  const long d = compare(a, b);
  std::printf("1 thread to 400 steps, 2 threads after resume: values differing measured %ld reference 0\n", d);
  CHECK(d == 0);
}

TEST_CASE("a truncated, altered or incompatible DEM state is refused and leaves the model untouched",
          "[reliability][state]") {
  Model a = settled(1);
  shake_hook(a);
  a.step(200);
  const std::string blob = a.write_state();
  Model target = settled(1);
  const std::string before = target.write_state();
  std::mt19937 rng(7);
  int tried = 0, refused = 0;
  for (std::size_t cut = 0; cut < blob.size(); cut += 1 + rng() % (blob.size() / 300 + 1)) {
    ++tried;
    try {
      target.read_state(blob.substr(0, cut), "cut");
    } catch (const InputError& e) {
      ++refused;
    }
  }
  // extra bytes
  CHECK_THROWS_AS(target.read_state(blob + "x", "long"), InputError);
  std::printf("DEM state of %zu bytes truncated at %d offsets: refused %d\n", blob.size(), tried, refused);
  CHECK(tried > 250);
  CHECK(refused == tried);
  CHECK(target.write_state() == before);
  // another version (1: the states before PoreState::Ev_ref; 2: the closed form's 32 inline turning points; 4: a later
  // one), another law table
  for (const char ver : {'\x01', '\x02', '\x04'}) {
    std::string v = blob;
    REQUIRE(v[8] == 3);
    v[8] = ver;
    try {
      target.read_state(v, "v");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find(std::string("DEM state version ") + char('0' + ver) + " is not this program's") !=
            std::string::npos);
    }
  }
  std::string t = blob;
  const auto at = t.find(";linear:");
  REQUIRE(at != std::string::npos);
  t[at + 1] = 'L';
  try {
    target.read_state(t, "table");
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("another contact-law table") != std::string::npos);
  }
  CHECK(target.write_state() == before);
  // in the checkpoint container every flipped byte is caught by a checksum
  io::Checkpoint cp;
  cp.program_version = "test";
  cp.law_table = Model::state_signature();
  cp.sections["model"] = blob;
  const auto p = std::filesystem::path("test_out/reliability/state.bin");
  io::write_checkpoint(p, cp);
  const std::string whole = read_file(p);
  int flips = 0;
  for (int k = 0; k < 300; ++k) {
    std::string bad = whole;
    bad[rng() % bad.size()] ^= static_cast<char>(1 + rng() % 255);
    try {
      io::parse_checkpoint(bad, "flipped", Model::state_signature());
    } catch (const InputError&) {
      ++flips;
    }
  }
  std::printf("checkpoint of %zu bytes with one byte flipped, 300 tries: refused %d\n", whole.size(), flips);
  CHECK(flips == 300);
  for (std::size_t cut = 0; cut < whole.size(); cut += 1 + rng() % 997)
    CHECK_THROWS_AS(io::parse_checkpoint(whole.substr(0, cut), "cut", Model::state_signature()), InputError);
  const auto back = io::read_checkpoint(p, Model::state_signature());
  Model c;
  c.read_state(back.sections.at("model"), p.string());
  CHECK(compare(a, c) == 0);
}
