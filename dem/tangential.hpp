#pragma once
#include <cmath>

namespace ryudo::dem {

// The incremental tangential spring with its Coulomb slider, written once for the linear law and
// the effective-stress laws' static stage: elongation s += v_t dt, projected on the tangent plane
// (normal n), trial force t = -k_t s; where |t| > fc (the slider's cap) t and s are scaled by
// fc/|t|. Branch-free (fc/|t| is evaluated unconditionally) so that the compacted kernel vectorises.
struct CoulombSpring {
  double tx, ty, sx, sy;  // force on i and elongation after the cap
  bool slip;
};
inline CoulombSpring coulomb_spring(double sx0, double sy0, double nx, double ny, double vtx, double vty, double dt,
                                    double kt, double fc) {
  double sx = sx0 + vtx * dt, sy = sy0 + vty * dt;
  const double rs = sx * nx + sy * ny;
  sx -= rs * nx;
  sy -= rs * ny;
  const double tx = -kt * sx, ty = -kt * sy;
  const double fs = std::sqrt(tx * tx + ty * ty);
  const bool slip = fs > fc;
  const double q = fc / fs;  // evaluated unconditionally: keeps the kernel branch-free
  const double ratio = slip ? q : 1.0;
  return {slip ? tx * ratio : tx, slip ? ty * ratio : ty, slip ? sx * ratio : sx, slip ? sy * ratio : sy, slip};
}

}  // namespace ryudo::dem
