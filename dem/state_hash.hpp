#pragma once
// FNV-1a hashes of a model's disc state, for bit-for-bit comparisons (bench_dem_fingerprint and the
// dem tests): any change of a position, velocity or spin by one bit changes the hash.
#include <cstddef>
#include <cstdint>

#include "dem/model.hpp"

namespace ryudo::dem {

struct Fnv1a {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) { h ^= c[k]; h *= 1099511628211ull; }
  }
  void add(double v) { add(&v, sizeof v); }
};

// x, y, vx, vy, omega of every disc by stable id
inline std::uint64_t state_hash(const Model& m) {
  Fnv1a H;
  for (std::size_t id = 0; id < m.size(); ++id) {
    const std::size_t s = m.slot(static_cast<int>(id));
    H.add(m.x()[s]); H.add(m.y()[s]); H.add(m.vx()[s]); H.add(m.vy()[s]); H.add(m.omega()[s]);
  }
  return H.h;
}

}  // namespace ryudo::dem
