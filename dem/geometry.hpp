#pragma once
// Contact geometry and the rolling spring shared by the kernels and the measures: the kinematics
// of a disc pair from their packed records, the nearest point of a wall segment, the rolling
// moment with its plastic cap. Not a public header.
#include <cmath>

#include "dem/model_impl.hpp"

namespace ryudo::dem::detail {

struct Kin {
  double nx, ny, delta, vn, vtx, vty;
  double rinv;  // 1 / centre distance
  bool touch;
};

// Per: the model is periodic in x and sh is the pair's image shift (else sh is not read).
template <bool Per = false>
inline Kin pair_kin(const DiscPack& a, const DiscPack& b, double sh = 0.0) {
  Kin k;
  double dx = a.x - b.x;
  if constexpr (Per) dx += sh;
  const double dy = a.y - b.y;
  const double rsq = dx * dx + dy * dy;
  const double radsum = a.r + b.r;
  k.touch = rsq < radsum * radsum;
  const double rr = std::sqrt(rsq);
  const double rinv = 1.0 / rr;
  k.rinv = rinv;
  k.nx = dx * rinv;
  k.ny = dy * rinv;
  k.delta = radsum - rr;
  const double dvx = a.vx - b.vx, dvy = a.vy - b.vy;
  k.vn = dvx * k.nx + dvy * k.ny;
  const double W = a.r * a.w + b.r * b.w;
  k.vtx = (dvx - k.vn * k.nx) + k.ny * W;
  k.vty = (dvy - k.vn * k.ny) - k.nx * W;
  return k;
}

inline bool wall_geom(const Wall& wl, double cx, double cy, double& dx, double& dy, double& dist) {
  const double ex = wl.b.x - wl.a.x, ey = wl.b.y - wl.a.y;
  double t = ((cx - wl.a.x) * ex + (cy - wl.a.y) * ey) / (ex * ex + ey * ey);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  dx = cx - (wl.a.x + t * ex);
  dy = cy - (wl.a.y + t * ey);
  dist = std::sqrt(dx * dx + dy * dy);
  return true;
}


// Rolling spring with a plastic cap: M_r <- M_r - k_r (w_i - w_j) dt, |M_r| <= cap * max(F_n, 0).
inline double rolling_moment(double mr0, double kr, double cap, double fn, double dw, double dt) {
  const double c = cap * (fn > 0.0 ? fn : 0.0);
  double mr = mr0 - kr * dw * dt;
  mr = mr > c ? c : mr;
  mr = mr < -c ? -c : mr;
  return mr;
}

// rolling_moment, and the energy its cap dissipated this step added to `er` when `e3` (the energy
// accounting of the kernels): one update for every rolling rule, which differ only in k_r and the
// force under the cap.
inline double rolling_update(double mr0, double kr, double cap, double fn, double dw, double dt, bool e3, double& er) {
  const double mr = rolling_moment(mr0, kr, cap, fn, dw, dt);
  if (e3 && kr > 0) er += std::fabs(mr) * std::fabs(mr0 - kr * dw * dt - mr) / kr;
  return mr;
}

}  // namespace ryudo::dem::detail
