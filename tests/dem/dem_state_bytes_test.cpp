// A model state's bytes depend on the state only: the effective-stress law parameters hold enums
// and bools, so the records have padding bytes, and whatever those bytes held (the stack or heap
// contents where the parameters were built) must not reach the checkpoint. Two models that differ
// only in the padding bytes of their law parameters write the same bytes, before and after
// stepping, and a state read back writes the same bytes again.
#include <catch2/catch.hpp>

#include <cstring>
#include <map>
#include <string>

#include "dem/laws.hpp"
#include "dem/model.hpp"
#include "dem/pack.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

const std::map<std::string, double> kSand = {
    {"kn_N_per_m", 5e7}, {"friction_deg", 20.0}, {"G_Pa", 5e7},    {"K_Pa", 1e8},
    {"tau_max_Pa", 25e3}, {"sigma_ini_Pa", 50e3}, {"alpha", 0.02}, {"beta", 0.0}};

Model box(const LawParams& law) {
  Model m;
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.15; a.porosity = 0.18;
  a.polygon = {{0, 0}, {3, 0}, {3, 1.5}, {0, 1.5}};
  PackParams pp;
  pp.seed = 5;
  pp.kn = 5e7;
  pp.max_rescales = 1;
  pack_regions(m, {a}, pp);
  m.add_wall({{-1, 0}, {4, 0}, 2, 0});
  m.add_wall({{0, -1}, {0, 3}, 2, 0});
  m.add_wall({{3, -1}, {3, 3}, 2, 0});
  m.set_default_law(law);
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  return m;
}

// offset of the first byte where two states differ, -1 if they are the same
long first_difference(const std::string& a, const std::string& b) {
  const std::size_t n = a.size() < b.size() ? a.size() : b.size();
  for (std::size_t k = 0; k < n; ++k)
    if (a[k] != b[k]) return static_cast<long>(k);
  return a.size() == b.size() ? -1 : static_cast<long>(n);
}

}  // namespace

#if defined(__has_builtin)
#if __has_builtin(__builtin_clear_padding)
#define RYUDO_TEST_CLEAR_PADDING 1
#endif
#endif

#ifdef RYUDO_TEST_CLEAR_PADDING
TEST_CASE("model state: the law parameters' padding bytes do not reach the state", "[dem][state]") {
  using P = IwanClosedLaw::Params;
  const P clean = std::get<P>(make_law("iwan_sand", kSand));
  // which bytes of P are padding: fill with 0xFF, clear the padding bits
  alignas(P) unsigned char mask[sizeof(P)];
  std::memset(mask, 0xFF, sizeof mask);
  __builtin_clear_padding(reinterpret_cast<P*>(mask));
  int padding = 0;
  for (unsigned char b : mask) padding += b != 0xFF;
  INFO("padding bytes in the effective-stress law parameters: " << padding);
  REQUIRE(padding > 0);  // otherwise the test shows nothing
  // the same parameters with 0xA5 in every padding byte
  alignas(P) unsigned char dirty[sizeof(P)];
  std::memcpy(dirty, &clean, sizeof(P));
  for (std::size_t k = 0; k < sizeof(P); ++k)
    if (mask[k] != 0xFF) dirty[k] = static_cast<unsigned char>((dirty[k] & mask[k]) | (0xA5 & ~mask[k]));
  P garbled;
  std::memcpy(static_cast<void*>(&garbled), dirty, sizeof(P));
  __builtin_clear_padding(&garbled);
  P cleared = clean;
  __builtin_clear_padding(&cleared);
  REQUIRE(std::memcmp(&garbled, &cleared, sizeof(P)) == 0);  // equal but for the padding
  std::memcpy(static_cast<void*>(&garbled), dirty, sizeof(P));

  Model a = box(LawParams(std::in_place_index<2>, clean));
  Model b = box(LawParams(std::in_place_index<2>, garbled));
  CHECK(first_difference(a.write_state(), b.write_state()) == -1);
  a.step(200);
  b.step(200);
  a.store_fb0();
  b.store_fb0();
  a.step(200);
  b.step(200);
  const std::string sa = a.write_state();
  CHECK(first_difference(sa, b.write_state()) == -1);
  Model c;
  c.set_quiet(true);
  c.read_state(sa, "state of a");
  CHECK(first_difference(c.write_state(), sa) == -1);
}
#endif
