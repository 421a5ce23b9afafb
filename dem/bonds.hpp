#pragma once
// The bonds' force update in the step (docs/dem.md "Bonds"): each bond's increments from the
// half-step velocities, its breakage test, and the serial scatter of its forces. Used by step.cpp.
// Not a public header.
#include <cmath>
#include <cstddef>

#include "dem/model_impl.hpp"

namespace ryudo::dem::detail {

// Bonds [lo, hi): forces from the committed state plus this step's increments (half-step
// velocities), into the bonds' output slots; with Commit the state is stored and a bond whose
// stress reaches a strength breaks (for good; no force from the step it breaks in).
template <bool Commit>
// L > 0: periodic in x with period L (the nearest image of j).
inline void bond_pass(Bonds& B, const DiscPack* __restrict P, double dt, std::size_t lo, std::size_t hi, double L = 0.0) {
  for (std::size_t k = lo; k < hi; ++k) {
    if (B.broken[k]) { B.ofx[k] = 0; B.ofy[k] = 0; B.oti[k] = 0; B.otj[k] = 0; continue; }
    const DiscPack& a = P[B.si[k]];
    const DiscPack& b = P[B.sj[k]];
    double dx = a.x - b.x;
    if (L > 0) dx -= L * std::round(dx / L);
    const double dy = a.y - b.y, d = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / d, ny = dy / d, tx = -ny, ty = nx;
    const double gap_half = 0.5 * (a.r + b.r - d);  // arms to the bond's centre: a_i + a_j = d
    const double ai = a.r - gap_half, aj = b.r - gap_half;
    const double dvx = a.vx - b.vx, dvy = a.vy - b.vy;
    const double vn = dvx * nx + dvy * ny;
    const double vt = dvx * tx + dvy * ty - (ai * a.w + aj * b.w);
    const double fn = B.fn[k] - B.kn[k] * vn * dt;
    const double fs = B.fs[k] - B.ks[k] * vt * dt;
    const double mo = B.mom[k] - B.km[k] * (a.w - b.w) * dt;
    if constexpr (Commit) {
      const double sigma = -fn / B.area[k] + std::fabs(mo) * B.rb[k] / B.inertia[k];
      const double tau = std::fabs(fs) / B.area[k];
      if (sigma >= B.tensile[k] || tau >= B.shear[k]) {
        B.broken[k] = 1;
        B.e_break[k] = 0.5 * fn * fn / B.kn[k] + (B.ks[k] > 0 ? 0.5 * fs * fs / B.ks[k] : 0.0) +
                       (B.km[k] > 0 ? 0.5 * mo * mo / B.km[k] : 0.0);
        B.fn[k] = 0; B.fs[k] = 0; B.mom[k] = 0;
        B.ofx[k] = 0; B.ofy[k] = 0; B.oti[k] = 0; B.otj[k] = 0;
        continue;
      }
      B.fn[k] = fn; B.fs[k] = fs; B.mom[k] = mo;
    }
    B.ofx[k] = fn * nx + fs * tx;
    B.ofy[k] = fn * ny + fs * ty;
    B.oti[k] = -ai * fs + mo;  // torque added to i: (-a_i n) x (fs t) + M
    B.otj[k] = -aj * fs - mo;  // to j: (a_j n) x (-fs t) - M
  }
}

inline void bond_scatter(const Bonds& B, double* fx, double* fy, double* tq) {
  for (std::size_t k = 0; k < B.size(); ++k) {
    const int i = B.si[k], j = B.sj[k];
    fx[i] += B.ofx[k]; fy[i] += B.ofy[k]; tq[i] += B.oti[k];
    fx[j] -= B.ofx[k]; fy[j] -= B.ofy[k]; tq[j] += B.otj[k];
  }
}

}  // namespace ryudo::dem::detail
