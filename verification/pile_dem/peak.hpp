#pragma once
// The peak of a sampled profile (the pile's moment at the beam nodes) and its position between the
// samples: used by `ryudo verify pile-dem` for M_max and its depth.
#include <cmath>
#include <cstddef>
#include <vector>

namespace ryudo::verification {

// The maximum of |M| over the beam nodes, and the vertex of the parabola through it and its two
// neighbours (the depth of M_max between nodes: the nodes are 0.303 m apart, a third of Chang's
// depth of M_max in Case 5 with seed 11, 0.90 m, so the node alone resolves that depth to ±17 %).
struct Peak {
  size_t k = 0;
  double M_node = 0, z_node = 0, M = 0, z = 0;
};
inline Peak peak_of(const std::vector<double>& z, const std::vector<double>& M) {
  Peak p;
  for (size_t i = 0; i < M.size(); ++i)
    if (std::fabs(M[i]) > std::fabs(M[p.k])) p.k = i;
  p.M_node = p.M = M[p.k];
  p.z_node = p.z = z[p.k];
  if (p.k > 0 && p.k + 1 < M.size()) {
    // |M| at three (possibly unequally spaced) depths: the vertex of the interpolating parabola
    const double z0 = z[p.k - 1], z1 = z[p.k], z2 = z[p.k + 1];
    const double f0 = std::fabs(M[p.k - 1]), f1 = std::fabs(M[p.k]), f2 = std::fabs(M[p.k + 1]);
    const double d01 = (f1 - f0) / (z1 - z0), d12 = (f2 - f1) / (z2 - z1), a = (d12 - d01) / (z2 - z0);
    if (a < 0) {
      const double zv = 0.5 * (z0 + z1) - d01 / (2 * a);  // where the derivative d01 + a (2z − z0 − z1) vanishes
      if (zv > z0 && zv < z2) {
        p.z = zv;
        p.M = std::copysign(f1 + d01 * (zv - z1) + a * (zv - z0) * (zv - z1), M[p.k]);
      }
    }
  }
  return p;
}


}  // namespace ryudo::verification
