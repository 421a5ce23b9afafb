#pragma once
// The contact kernels: one pass over a block of candidate pairs (or disc-wall candidates) of one
// contact group, templated on the law (no per-contact dispatch). The linear and bench laws use the
// compacted, vectorised three-pass kernel; the effective-stress laws a one-pass scalar kernel. Used
// by the step (step.cpp) only. Not a public header.
#include <algorithm>
#include <cstdint>
#include <cmath>
#include <type_traits>
#include <vector>

#include "dem/geometry.hpp"
#include "dem/model_impl.hpp"

namespace ryudo::dem::detail {

// A contact's history deleted (lost, or not yet formed): a pooled state's overflow block goes back to this thread's
// free list first (contact::ClosedStatePooled::forget), instead of waiting for the next rebuild's sweep.
template <class St>
inline void forget_state(St& S) {
  if constexpr (requires { S.es.iwan; }) contact::forget_overflow(S.es.iwan);
  S = St{};
}

// Effective-stress groups: the same pass, one contact at a time (the Iwan step is not vectorised).
// flatten: the law's eval and the Iwan/pore step are inlined into the loop (one call per contact
// otherwise; measured: callgrind instruction counts in docs/dem.md). Scatter (the serial step):
// each contact's forces go straight to the discs' totals in pair order, the same additions in the
// same order as the block scatter they replace (a candidate not touching adds +0 there, which
// leaves every total as it is: a total that starts at +0 never becomes -0); else to the block's
// output slots (the parallel gather reads them).
template <class Law, bool Commit, bool Per = false, bool Scatter = false>
[[gnu::flatten]] inline double pair_pass_es(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b, int e,
                           double* __restrict ofx, double* __restrict ofy, double* __restrict oti,
                           double* __restrict otj, double* e3, double* __restrict fx = nullptr,
                           double* __restrict fy = nullptr, double* __restrict tq = nullptr) {
  double ov = -kInf, er = 0;
  const auto* params = g.params.data();
  for (int p = b; p < e; ++p) {
    const int i = g.pi[p], j = g.pj[p];
    const DiscPack& di = P[i];
    const DiscPack& dj = P[j];
    const int o = p - b;
    auto& S = g.st[p];
    double dx = di.x - dj.x;
    if constexpr (Per) dx += g.psh[p];
    const double dy = di.y - dj.y, rs = di.r + dj.r;
    if (dx * dx + dy * dy >= rs * rs) {  // lost (or not yet formed): history deleted
      if constexpr (Commit) if (S.active()) forget_state(S);
      if constexpr (Commit) if (g.rolling) g.mr[p] = 0.0;
      if constexpr (!Scatter) { ofx[o] = 0; ofy[o] = 0; oti[o] = 0; otj[o] = 0; }
      g.fn[p] = 0; g.ft[p] = 0;
      continue;
    }
    const Kin k = pair_kin<Per>(di, dj, Per ? g.psh[p] : 0.0);
    const auto& C = g.coef[p];
    double fn, ftx, fty;
    Law::eval(params[C.law], C, S, Commit, k.nx, k.ny, k.delta, k.vtx, k.vty, dt, rs - k.delta, fn, ftx, fty);
    const double ox = fn * k.nx + ftx;
    const double oy = fn * k.ny + fty;
    const double tor = k.nx * fty - k.ny * ftx;
    double ti = di.r * tor;
    double tj = dj.r * tor;
    if (g.rolling) {
      double kr0 = g.rkr[p];  // k_t Rbar^2, or the Iwan stiffness times Rbar^2 (set_rolling_stiffness)
      if (g.rolling_iwan && C.shaking && kr0 > 0) {
        const double rb = di.r * dj.r / (di.r + dj.r);
        kr0 = Law::iwan_stiffness(params[C.law], S, fn, rs - k.delta) * (rb * rb);
      }
      // the effective rule: r F^n caps M_r and r scales k_r; r = 1 otherwise (x * 1.0 == x: the total rule's arithmetic)
      const double rr = g.rolling_effective ? Law::rolling_r(S) : 1.0;
      const double mr = rolling_update(g.mr[p], rr * kr0, g.rcap[p], rr * fn, di.w - dj.w, dt, e3, er);
      if constexpr (Commit) g.mr[p] = mr;
      ti -= mr;
      tj += mr;
    }
    if constexpr (Scatter) {
      fx[i] += ox; fy[i] += oy; tq[i] -= ti;
      fx[j] -= ox; fy[j] -= oy; tq[j] -= tj;
    } else {
      ofx[o] = ox; ofy[o] = oy; oti[o] = ti; otj[o] = tj;
    }
    g.fn[p] = fn;
    g.ft[p] = fty * k.nx - ftx * k.ny;
    const double rmin = di.r < dj.r ? di.r : dj.r;
    ov = std::max(ov, k.delta - lim * rmin);
  }
  if (e3) { e3[0] = 0; e3[1] = 0; e3[2] = er; }
  return ov;
}

// The effective-stress states are large records (256 bytes for the closed-form Iwan, whose
// 4 inline turning points come last; 696 bytes before DEM state version 3) read in pair order once a step; the first read of each (the
// touching test's history deletion, or the fast-path check and the Iwan update) waited for memory.
// Pass A of a block requests the leading lines of the next block's states (the static-stage
// spring and mode, the pore state, the Iwan scalars: up to 4 lines), which a block's work (~20,000
// instructions) gives time to arrive. A prefetch changes no result.
template <class State>
inline void prefetch_state_lead(const State* s) {
  constexpr std::size_t kLead = sizeof(State) < 3 * 64 ? sizeof(State) : 3 * 64;
  const char* c = reinterpret_cast<const char*>(s);
  __builtin_prefetch(c, 1, 3);
  if constexpr (kLead > 64) __builtin_prefetch(c + 64, 1, 3);
  if constexpr (kLead > 128) __builtin_prefetch(c + 128, 1, 3);
  __builtin_prefetch(c + kLead - 1, 1, 3);
}

// The committing effective-stress pass in stages over a block [b, e) of candidates: one contact's
// update is a long chain of dependent divisions, square roots and a log1p, so a one-pass loop runs
// at the chain's latency. Stages over the block let the chains of neighbouring contacts overlap:
//  A. the touching test and the kinematics (candidates not touching: history deleted, as above);
//  B. the normal force; a contact on the law's fast path (Law::staged: shaking, with a valid state)
//     gets its strain increment and the Iwan update (Shear::iwan_commit), any other contact (static
//     stage, formed this step) the law's eval() in one go;
//     (shear_update = slip_area on the closed form, Law::staged_slip: the Iwan step in place, Shear::slip_iwan_commit,
//     keeping what it overwrote);
//  C. the pore-pressure law and the shear force (Shear::pore_commit) of the fast-path contacts; for the slip_area ones
//     the rest of eval()'s body in place (Shear::slip_pore_commit: S, the shear cap, the pore law, the force), bit for
//     bit eval()'s (its strain increment divides by d_c as eval() does);
//  D. in pair order: forces, rolling spring, outputs or scatter, fn/ft, the overlap.
// Each contact gets the operations of the one-pass kernel (the law's eval split where it is a
// sequence already: eval = normal_force, shear_strain_increment, iwan_commit, pore_commit) with one
// exception: a fast-path contact's strain increment multiplies by the kinematics' 1/centre distance
// (shear_strain_increment_inv) where eval divides by d_c = R_i + R_j − δ, so the two kernels agree to
// rounding, not bit for bit (the committing step always runs this one; pair_pass_es evaluates forces
// without committing). Everything that several contacts share (disc totals, the energy sum, the
// overlap maximum) is done in pair order in D.
template <class Law, bool Per = false, bool Scatter = false, bool Own = false>
[[gnu::flatten]] inline double pair_pass_es_staged(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim,
                                                   int b, int e, double* __restrict ofx, double* __restrict ofy,
                                                   double* __restrict oti, double* __restrict otj, double* e3,
                                                   double* __restrict fx, double* __restrict fy, double* __restrict tq,
                                                   const std::uint8_t* __restrict own = nullptr) {
  using Shear = typename Law::Shear;
  alignas(64) int T_p[kBlock], F_k[kBlock];
  alignas(64) double T_nx[kBlock], T_ny[kBlock], T_delta[kBlock], T_vtx[kBlock], T_vty[kBlock], T_dc[kBlock];
  alignas(64) double T_ri[kBlock];  // 1 / centre distance (the fast path's strain increment)
  alignas(64) double T_fn[kBlock], T_ftx[kBlock], T_fty[kBlock];
  alignas(64) double T_rr[kBlock];  // r = 1 − u/σ_ini after the step (the rolling spring's effective rule)
  alignas(64) double F_dW[kBlock], F_dWd[kBlock];
  typename Shear::Committed F_c[kBlock];
  // slip_area contacts (Law::staged_slip): the Iwan step of B in place, with what it overwrote, finished in C
  constexpr int kSlipBlock = Law::kStagedSlip ? kBlock : 1;
  alignas(64) int G_k[kSlipBlock];
  alignas(64) double G_dg[kSlipBlock];
  typename Shear::SlipCommitted G_c[kSlipBlock];
  int ns = 0;
  const auto* params = g.params.data();
  // A, branch-free (the touching test is data-dependent and mispredicted): every candidate's
  // kinematics into the next slot, which only a touching candidate keeps; zero outputs (D writes
  // the touching ones); the candidates not touching listed for their history deletion
  alignas(64) int U_p[kBlock];
  int nt = 0, nu = 0;
  const int np = static_cast<int>(g.st.size());
  for (int p = b; p < e; ++p) {
    if (p + kBlock < np) prefetch_state_lead(&g.st[p + kBlock]);  // the next block's
    const int i = g.pi[p], j = g.pj[p];
    const DiscPack& di = P[i];
    const DiscPack& dj = P[j];
    double dx = di.x - dj.x;
    if constexpr (Per) dx += g.psh[p];
    const double dy = di.y - dj.y, rs = di.r + dj.r;
    const bool touch = !(dx * dx + dy * dy >= rs * rs);
    const Kin k = pair_kin<Per>(di, dj, Per ? g.psh[p] : 0.0);
    T_p[nt] = p;
    T_nx[nt] = k.nx; T_ny[nt] = k.ny; T_delta[nt] = k.delta; T_vtx[nt] = k.vtx; T_vty[nt] = k.vty;
    T_dc[nt] = rs - k.delta;
    T_ri[nt] = k.rinv;
    U_p[nu] = p;
    nt += touch;
    nu += !touch;
    if constexpr (!Scatter) { const int o = p - b; ofx[o] = 0; ofy[o] = 0; oti[o] = 0; otj[o] = 0; }
    g.fn[p] = 0; g.ft[p] = 0;
  }
  for (int u = 0; u < nu; ++u) {  // lost (or not yet formed): history deleted
    const int p = U_p[u];
    auto& S = g.st[p];
    if (S.active()) forget_state(S);
    if (g.rolling) g.mr[p] = 0.0;
  }
  // B
  int nf = 0;
  for (int k = 0; k < nt; ++k) {
    const int p = T_p[k];
    const auto& C = g.coef[p];
    auto& S = g.st[p];
    if (Law::staged(C, S)) {
      T_fn[k] = Law::normal_force(C, T_delta[k]);
      const double dg = Law::shear_strain_increment_inv(T_nx[k], T_ny[k], T_vtx[k], T_vty[k], dt, T_ri[k]);
      F_c[nf] = Shear::iwan_commit(params[C.law].es, S.es, dg, F_dW[nf], F_dWd[nf]);
      F_k[nf++] = k;
    } else if (Law::kStagedSlip && Law::staged_slip(params[C.law], C, S)) {  // eval()'s slip_area body, first part
      T_fn[k] = Law::normal_force(C, T_delta[k]);
      const double dg = Law::shear_strain_increment(T_nx[k], T_ny[k], T_vtx[k], T_vty[k], dt, T_dc[k]);  // as eval()
      if constexpr (Law::kStagedSlip) {
        G_c[ns] = Shear::slip_iwan_commit(params[C.law].es, S.es, dg);
        G_dg[ns] = dg;
        G_k[ns++] = k;
      }
    } else {
      Law::eval(params[C.law], C, S, true, T_nx[k], T_ny[k], T_delta[k], T_vtx[k], T_vty[k], dt, T_dc[k], T_fn[k],
                T_ftx[k], T_fty[k]);
      T_rr[k] = Law::rolling_r(S);
    }
  }
  // C
  for (int q = 0; q < nf; ++q) {
    const int k = F_k[q], p = T_p[k];
    const auto& C = g.coef[p];
    const double Fs = Shear::pore_commit(params[C.law].es, g.st[p].es, F_c[q], F_dW[q], F_dWd[q], T_fn[k], &T_rr[k]);
    const double tx = -T_ny[k], ty = T_nx[k];
    T_ftx[k] = -Fs * tx;
    T_fty[k] = -Fs * ty;
  }
  // C, slip_area: the rest of eval()'s body (S, the shear cap, the pore law, the force; the commit)
  if constexpr (Law::kStagedSlip) {
    for (int q = 0; q < ns; ++q) {
      const int k = G_k[q], p = T_p[k];
      const auto& C = g.coef[p];
      auto& S = g.st[p];
      const double Fs = Shear::slip_pore_commit(params[C.law].es, S.es, G_c[q], G_dg[q], T_fn[k], &T_rr[k]);
      const double tx = -T_ny[k], ty = T_nx[k];
      T_ftx[k] = -Fs * tx;
      T_fty[k] = -Fs * ty;
    }
  }
  // D
  double ov = -kInf, er = 0;
  for (int k = 0; k < nt; ++k) {
    const int p = T_p[k];
    const int i = g.pi[p], j = g.pj[p];
    const DiscPack& di = P[i];
    const DiscPack& dj = P[j];
    const auto& S = g.st[p];
    const auto& C = g.coef[p];
    const double nx = T_nx[k], ny = T_ny[k], fn = T_fn[k], ftx = T_ftx[k], fty = T_fty[k];
    const double ox = fn * nx + ftx;
    const double oy = fn * ny + fty;
    const double tor = nx * fty - ny * ftx;
    double ti = di.r * tor;
    double tj = dj.r * tor;
    if (g.rolling) {
      double kr0 = g.rkr[p];
      if (g.rolling_iwan && C.shaking && kr0 > 0) {
        const double rb = di.r * dj.r / (di.r + dj.r);
        kr0 = Law::iwan_stiffness(params[C.law], S, fn, T_dc[k]) * (rb * rb);
      }
      // the effective rule: r F^n caps M_r and r scales k_r; r = 1 otherwise (x * 1.0 == x: the total rule's arithmetic)
      const double rr = g.rolling_effective ? T_rr[k] : 1.0;  // = Law::rolling_r(S)
      const double mr = rolling_update(g.mr[p], rr * kr0, g.rcap[p], rr * fn, di.w - dj.w, dt, e3, er);
      g.mr[p] = mr;
      ti -= mr;
      tj += mr;
    }
    if constexpr (Scatter) {
      fx[i] += ox; fy[i] += oy; tq[i] -= ti;
      fx[j] -= ox; fy[j] -= oy; tq[j] -= tj;
    } else {
      const int o = p - b;
      ofx[o] = ox; ofy[o] = oy; oti[o] = ti; otj[o] = tj;
      if constexpr (Own) {  // the parallel step: also straight to the totals of this thread's interior discs
        if (own[i]) { fx[i] += ox; fy[i] += oy; tq[i] -= ti; }
        if (own[j]) { fx[j] -= ox; fy[j] -= oy; tq[j] -= tj; }
      }
    }
    g.fn[p] = fn;
    g.ft[p] = fty * nx - ftx * ny;
    const double rmin = di.r < dj.r ? di.r : dj.r;
    ov = std::max(ov, T_delta[k] - lim * rmin);
  }
  if (e3) { e3[0] = 0; e3[1] = 0; e3[2] = er; }
  return ov;
}

template <class Law, bool Commit>
[[gnu::flatten]] inline double wall_pass_es(Group<Law>& g, const std::vector<Wall>& walls, const std::vector<Vec2>& wall_v,
                           const double* x, const double* y, const double* vx, const double* vy, const double* w,
                           const double* r, double dt, double lim, int b, int e, double* ofx, double* ofy,
                           double* otq, double* opow, double* e3) {
  double ov = -kInf, er = 0;
  const auto* params = g.params.data();
  for (int p = b; p < e; ++p) {
    const int i = g.wi[p];
    const Wall& wl = walls[g.ww[p]];
    double dx, dy, dist;
    wall_geom(wl, x[i], y[i], dx, dy, dist);
    const int o = p - b;
    auto& S = g.wst[p];
    if (!(dist < r[i])) {
      if constexpr (Commit) if (S.active()) forget_state(S);
      if constexpr (Commit) if (g.rolling) g.wmr[p] = 0.0;
      ofx[o] = 0; ofy[o] = 0; otq[o] = 0; opow[o] = 0; g.wfn[p] = 0; g.wft[p] = 0;
      continue;
    }
    const double rinv = 1.0 / dist;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = r[i] - dist;
    const Vec2 vw = wall_v[wl.group];
    const double dvx = vx[i] - vw.x, dvy = vy[i] - vw.y;
    const double vn = dvx * nx + dvy * ny;
    const double W = r[i] * w[i];
    const double vtx = (dvx - vn * nx) + ny * W, vty = (dvy - vn * ny) - nx * W;
    const auto& C = g.wcoef[p];
    double fn, ftx, fty;
    Law::eval(params[C.law], C, S, Commit, nx, ny, delta, vtx, vty, dt, 2.0 * r[i], fn, ftx, fty);
    ofx[o] = fn * nx + ftx;
    ofy[o] = fn * ny + fty;
    otq[o] = r[i] * (nx * fty - ny * ftx);
    if (g.rolling) {
      const double rr = g.rolling_effective ? Law::rolling_r(S) : 1.0;
      double kr0 = g.wrkr[p];  // k_t R^2, or the Iwan stiffness times R^2 (set_rolling_stiffness)
      if (g.rolling_iwan && C.shaking && kr0 > 0) kr0 = Law::iwan_stiffness(params[C.law], S, fn, 2.0 * r[i]) * (r[i] * r[i]);
      const double mr = rolling_update(g.wmr[p], rr * kr0, g.wrcap[p], rr * fn, w[i], dt, e3, er);
      if constexpr (Commit) g.wmr[p] = mr;
      otq[o] -= mr;
    }
    opow[o] = ofx[o] * vw.x + ofy[o] * vw.y;
    g.wfn[p] = fn;
    g.wft[p] = fty * nx - ftx * ny;
    ov = std::max(ov, delta - lim * r[i]);
  }
  if (e3) { e3[0] = 0; e3[1] = 0; e3[2] = er; }
  return ov;
}

// The compacted pair pass of the linear and bench laws over candidates [b, e) of one block:
//  1. scalar and branch-free: the touching test (the same expression as the early exit it
//     replaces), the touching candidates' kinematic inputs, coefficients, states and rolling
//     springs copied into structure-of-arrays scratch (a slot per touching pair, in pair order);
//     candidates not touching get their history deleted and zero force;
//  2. the kinematics, the law and the forces over the touching pairs only, branch-free on
//     contiguous arrays, so the compiler vectorises it (with -fno-math-errno);
//  3. scalar: states and forces stored, the energy terms summed in pair order, and the forces
//     either scattered to the discs (Scatter) or written to the block's output slots (zero for
//     candidates not touching; the threaded gather reads them).
// Arithmetic is term for term the old one-pass kernel's, and a non-touching candidate's zero
// contribution is skipped in the scatter (x + 0 == x for every sum that starts at +0), so forces,
// states and energies are bit-identical.
template <class Law>
struct PairScratch {
  using Coef = typename Law::Coef;
  using State = typename Law::State;
  // both are plain structs of doubles (read and written field by field through double*)
  static_assert(std::is_trivially_copyable_v<Coef> && sizeof(Coef) % sizeof(double) == 0 && alignof(Coef) == alignof(double));
  static_assert(std::is_trivially_copyable_v<State> && sizeof(State) % sizeof(double) == 0 && alignof(State) == alignof(double));
  static constexpr int NC = sizeof(Coef) / sizeof(double), NS = sizeof(State) / sizeof(double);
};

template <class Law, bool Commit, bool Roll, bool En, bool Scatter, bool Per = false, bool Own = false>
[[gnu::flatten]] inline double pair_pass_c(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b,
                                           int e, double* __restrict ofx, double* __restrict ofy,
                                           double* __restrict oti, double* __restrict otj, double* __restrict fx,
                                           double* __restrict fy, double* __restrict tq, double* e3,
                                           const std::uint8_t* __restrict own = nullptr) {
  using Coef = typename Law::Coef;
  using State = typename Law::State;
  using Scr = PairScratch<Law>;
  constexpr int NC = Scr::NC, NS = Scr::NS;
  alignas(64) int T_idx[kBlock];
  alignas(64) double T_dx[kBlock], T_dy[kBlock], T_rs[kBlock], T_dvx[kBlock], T_dvy[kBlock], T_W[kBlock], T_ri[kBlock],
      T_rj[kBlock];
  alignas(64) double T_c[NC][kBlock], T_s0[NS][kBlock], T_s1[NS][kBlock];
  alignas(64) double T_dw[kBlock], T_mr0[kBlock], T_rk[kBlock], T_rc[kBlock], T_mr1[kBlock];
  alignas(64) double T_ofx[kBlock], T_ofy[kBlock], T_oti[kBlock], T_otj[kBlock], T_fn[kBlock], T_ft[kBlock];
  alignas(64) double T_es[kBlock], T_ed[kBlock], T_er[kBlock];
  const int* __restrict I = g.pi.data();
  const int* __restrict J = g.pj.data();
  const Coef* __restrict C = g.coef.data();
  State* __restrict S = g.st.data();
  double* __restrict FN = g.fn.data();
  double* __restrict FT = g.ft.data();
  double* __restrict MR = g.mr.data();
  const double* __restrict RK = g.rkr.data();
  const double* __restrict RC = g.rcap.data();
  // 1. touching test and compaction
  int nt = 0;
  for (int p = b; p < e; ++p) {
    const DiscPack& di = P[I[p]];
    const DiscPack& dj = P[J[p]];
    double dx = di.x - dj.x;
    if constexpr (Per) dx += g.psh[p];
    const double dy = di.y - dj.y, rs = di.r + dj.r;
    const bool touch = !(dx * dx + dy * dy >= rs * rs);
    T_idx[nt] = p;
    T_dx[nt] = dx; T_dy[nt] = dy; T_rs[nt] = rs;
    T_dvx[nt] = di.vx - dj.vx; T_dvy[nt] = di.vy - dj.vy;
    T_W[nt] = di.r * di.w + dj.r * dj.w;
    T_ri[nt] = di.r; T_rj[nt] = dj.r;
    const double* cv = reinterpret_cast<const double*>(&C[p]);
    const double* sv = reinterpret_cast<const double*>(&S[p]);
#pragma GCC unroll 16
    for (int f = 0; f < NC; ++f) T_c[f][nt] = cv[f];
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) T_s0[f][nt] = sv[f];
    if constexpr (Roll) { T_dw[nt] = di.w - dj.w; T_mr0[nt] = MR[p]; T_rk[nt] = RK[p]; T_rc[nt] = RC[p]; }
    nt += touch;
    if constexpr (Commit) S[p] = State{};
    if constexpr (Commit && Roll) MR[p] = 0.0;
    FN[p] = 0; FT[p] = 0;
  }
  // 2. the touching pairs
  alignas(64) double exc[kBlock];
  for (int k = 0; k < nt; ++k) {
    const double dx = T_dx[k], dy = T_dy[k];
    const double rsq = dx * dx + dy * dy;
    const double radsum = T_rs[k];
    const double rr = std::sqrt(rsq);
    const double rinv = 1.0 / rr;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = radsum - rr;
    const double dvx = T_dvx[k], dvy = T_dvy[k];
    const double vn = dvx * nx + dvy * ny;
    const double W = T_W[k];
    const double vtx = (dvx - vn * nx) + ny * W;
    const double vty = (dvy - vn * ny) - nx * W;
    Coef c;
    State s;
    double* cv = reinterpret_cast<double*>(&c);
    double* sv = reinterpret_cast<double*>(&s);
#pragma GCC unroll 16
    for (int f = 0; f < NC; ++f) cv[f] = T_c[f][k];
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) sv[f] = T_s0[f][k];
    double fn, ftx, fty;
    Law::eval(c, s, nx, ny, delta, vn, vtx, vty, dt, fn, ftx, fty);
    if constexpr (En && std::is_same_v<Law, LinearLaw>) {
      // slider: k_t s_new . (s_trial - s_new); dashpots: -(f_n - k_n delta) v_n dt, c_t |v_t|^2 dt while sticking
      double qx = T_s0[0][k] + vtx * dt, qy = T_s0[1][k] + vty * dt;
      const double rq = qx * nx + qy * ny;
      qx -= rq * nx;
      qy -= rq * ny;
      const double dsx = qx - s.sx, dsy = qy - s.sy;
      const bool stick = dsx == 0.0 && dsy == 0.0;
      T_es[k] = c.kt * (s.sx * dsx + s.sy * dsy);
      T_ed[k] = -(fn - c.kn * delta) * vn * dt + (stick ? c.ct * (vtx * vtx + vty * vty) * dt : 0.0);
    }
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) T_s1[f][k] = sv[f];
    double ti = T_ri[k] * (nx * fty - ny * ftx);
    double tj = T_rj[k] * (nx * fty - ny * ftx);
    T_ofx[k] = fn * nx + ftx;
    T_ofy[k] = fn * ny + fty;
    if constexpr (Roll) {
      const double mr = rolling_moment(T_mr0[k], T_rk[k], T_rc[k], fn, T_dw[k], dt);
      if constexpr (En) {
        const double tr = T_mr0[k] - T_rk[k] * T_dw[k] * dt;
        T_er[k] = T_rk[k] > 0.0 ? std::fabs(mr) * std::fabs(tr - mr) / (T_rk[k] > 0.0 ? T_rk[k] : 1.0) : 0.0;
      }
      T_mr1[k] = mr;
      ti -= mr;  // the scatter subtracts oti from tq[i]: +M_r on i
      tj += mr;  // and otj from tq[j]: -M_r on j
    }
    T_oti[k] = ti;
    T_otj[k] = tj;
    T_fn[k] = fn;
    T_ft[k] = fty * nx - ftx * ny;
    const double rmin = T_ri[k] < T_rj[k] ? T_ri[k] : T_rj[k];
    exc[k] = delta - lim * rmin;
  }
  double ov = -kInf;
  for (int k = 0; k < nt; ++k) ov = ov > exc[k] ? ov : exc[k];
  // 3. store, sum, scatter
  if constexpr (!Scatter) {
    for (int o = 0; o < e - b; ++o) { ofx[o] = 0; ofy[o] = 0; oti[o] = 0; otj[o] = 0; }
  }
  double es = 0, ed = 0, er = 0;
  for (int k = 0; k < nt; ++k) {
    const int p = T_idx[k];
    if constexpr (Commit) {
      double* sv = reinterpret_cast<double*>(&S[p]);
#pragma GCC unroll 16
      for (int f = 0; f < NS; ++f) sv[f] = T_s1[f][k];
    }
    if constexpr (Commit && Roll) MR[p] = T_mr1[k];
    FN[p] = T_fn[k];
    FT[p] = T_ft[k];
    if constexpr (En) {
      if constexpr (std::is_same_v<Law, LinearLaw>) { es += T_es[k]; ed += T_ed[k]; }
      if constexpr (Roll) er += T_er[k];
    }
    if constexpr (Scatter) {
      const int i = I[p], j = J[p];
      fx[i] += T_ofx[k]; fy[i] += T_ofy[k]; tq[i] -= T_oti[k];
      fx[j] -= T_ofx[k]; fy[j] -= T_ofy[k]; tq[j] -= T_otj[k];
    } else {
      const int o = p - b;
      ofx[o] = T_ofx[k]; ofy[o] = T_ofy[k]; oti[o] = T_oti[k]; otj[o] = T_otj[k];
      if constexpr (Own) {  // the parallel step: also straight to the totals of this thread's interior discs
        const int i = I[p], j = J[p];
        if (own[i]) { fx[i] += T_ofx[k]; fy[i] += T_ofy[k]; tq[i] -= T_oti[k]; }
        if (own[j]) { fx[j] -= T_ofx[k]; fy[j] -= T_ofy[k]; tq[j] -= T_otj[k]; }
      }
    }
  }
  if constexpr (En) { e3[0] = es; e3[1] = ed; e3[2] = er; }
  return ov;
}

// e3: nullptr, or three sums for this block (slider, dashpot, rolling dissipation, J/m) when the
// energy is tracked. Forces into the block's output slots (ofx...), or, with fx != nullptr,
// scattered to the discs' totals; with fx and own != nullptr (the parallel step) into the slots and
// also to the totals of the discs with own[disc] != 0 (a touching pair's i, then its j, in pair
// order, as the serial scatter adds them).
template <class Law, bool Commit>
inline double pair_pass(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b, int e,
                        double* __restrict ofx, double* __restrict ofy, double* __restrict oti, double* __restrict otj,
                        double* e3 = nullptr, double* fx = nullptr, double* fy = nullptr, double* tq = nullptr,
                        const std::uint8_t* own = nullptr) {
  if constexpr (is_effective_stress<Law>::value) {
    if constexpr (Commit) {  // the step's committing pass: staged
      if (fx && own) {
        if (!g.psh.empty()) return pair_pass_es_staged<Law, true, false, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq, own);
        return pair_pass_es_staged<Law, false, false, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq, own);
      }
      if (fx) {
        if (!g.psh.empty()) return pair_pass_es_staged<Law, true, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
        return pair_pass_es_staged<Law, false, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
      }
      if (!g.psh.empty()) return pair_pass_es_staged<Law, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
      return pair_pass_es_staged<Law, false>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
    }
    if (fx) {
      if (!g.psh.empty()) return pair_pass_es<Law, Commit, true, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
      return pair_pass_es<Law, Commit, false, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3, fx, fy, tq);
    }
    if (!g.psh.empty()) return pair_pass_es<Law, Commit, true>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3);
    return pair_pass_es<Law, Commit>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3);
  } else {
    // every combination of rolling (R), energy (E), the serial scatter (SC), the parallel step's own
    // discs (OW) and, when periodic in x, the image shift (PER)
#define RYUDO_PASS(R, E, SC, PER, OW) \
  pair_pass_c<Law, Commit, R, E, SC, PER, OW>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, fx, fy, tq, e3, own)
#define RYUDO_PASS_RE(SC, PER, OW)                                                                      \
  (e3 ? (g.rolling ? RYUDO_PASS(true, true, SC, PER, OW) : RYUDO_PASS(false, true, SC, PER, OW))        \
      : (g.rolling ? RYUDO_PASS(true, false, SC, PER, OW) : RYUDO_PASS(false, false, SC, PER, OW)))
    if (!g.psh.empty()) {
      if (fx && own) return RYUDO_PASS_RE(false, true, true);
      if (fx) return RYUDO_PASS_RE(true, true, false);
      return RYUDO_PASS_RE(false, true, false);
    }
    if (fx && own) return RYUDO_PASS_RE(false, false, true);
    if (fx) return RYUDO_PASS_RE(true, false, false);
    return RYUDO_PASS_RE(false, false, false);
#undef RYUDO_PASS_RE
#undef RYUDO_PASS
  }
}

template <class Law, bool Commit>
inline double wall_pass(Group<Law>& g, const std::vector<Wall>& walls, const std::vector<Vec2>& wall_v,
                        const double* x, const double* y, const double* vx, const double* vy, const double* w,
                        const double* r, const double* m, double dt, double lim, int b, int e, double* ofx,
                        double* ofy, double* otq, double* opow, double* e3 = nullptr) {
  if constexpr (is_effective_stress<Law>::value) {
    (void)m;
    return wall_pass_es<Law, Commit>(g, walls, wall_v, x, y, vx, vy, w, r, dt, lim, b, e, ofx, ofy, otq, opow, e3);
  } else {
  double ov = -kInf, es = 0, ed = 0, er = 0;
  for (int p = b; p < e; ++p) {
    const int i = g.wi[p];
    const Wall& wl = walls[g.ww[p]];
    double dx, dy, dist;
    wall_geom(wl, x[i], y[i], dx, dy, dist);
    const bool touch = dist < r[i];
    const double rinv = 1.0 / dist;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = r[i] - dist;
    const Vec2 vw = wall_v[wl.group];
    const double dvx = vx[i] - vw.x, dvy = vy[i] - vw.y;
    const double vn = dvx * nx + dvy * ny;
    const double W = r[i] * w[i];
    const double vtx = (dvx - vn * nx) + ny * W, vty = (dvy - vn * ny) - nx * W;
    typename Law::State s = g.wst[p];
    double fn = 0, ftx = 0, fty = 0;
    if (touch) Law::eval(g.wcoef[p], s, nx, ny, delta, vn, vtx, vty, dt, fn, ftx, fty);
    if constexpr (std::is_same_v<Law, LinearLaw>)
      if (e3 && touch) {
        const auto& c = g.wcoef[p];
        double qx = g.wst[p].sx + vtx * dt, qy = g.wst[p].sy + vty * dt;
        const double rq = qx * nx + qy * ny;
        qx -= rq * nx;
        qy -= rq * ny;
        const double dsx = qx - s.sx, dsy = qy - s.sy;
        es += c.kt * (s.sx * dsx + s.sy * dsy);
        ed += -(fn - c.kn * delta) * vn * dt + (dsx == 0.0 && dsy == 0.0 ? c.ct * (vtx * vtx + vty * vty) * dt : 0.0);
      }
    if constexpr (Commit) g.wst[p] = s.masked(touch);
    const int o = p - b;
    ofx[o] = fn * nx + ftx;
    ofy[o] = fn * ny + fty;
    otq[o] = r[i] * (nx * fty - ny * ftx);
    if (g.rolling) {
      const double mr = touch ? rolling_moment(g.wmr[p], g.wrkr[p], g.wrcap[p], fn, w[i], dt) : 0.0;
      if (e3 && touch && g.wrkr[p] > 0) er += std::fabs(mr) * std::fabs(g.wmr[p] - g.wrkr[p] * w[i] * dt - mr) / g.wrkr[p];
      if constexpr (Commit) g.wmr[p] = mr;
      otq[o] -= mr;
    }
    opow[o] = ofx[o] * vw.x + ofy[o] * vw.y;
    g.wfn[p] = fn;
    g.wft[p] = fty * nx - ftx * ny;
    if (touch) ov = std::max(ov, delta - lim * r[i]);
    (void)m;
  }
  if (e3) { e3[0] = es; e3[1] = ed; e3[2] = er; }
  return ov;
  }
}

}  // namespace ryudo::dem::detail
