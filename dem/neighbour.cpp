// Neighbour search: the cell grid and Morton renumbering of the discs, the half Verlet list of
// candidate pairs within R_i + R_j + skin, the disc-wall candidates, the packed disc records and the
// parallel gather (CSR) of the pair, wall and bond outputs.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"
#include "dem/contact_store.hpp"
#include "dem/geometry.hpp"

namespace ryudo::dem {

void StepKernels::reorder_and_grid(double cell) {
  const std::size_t n = M.x_.size();
  double xmin = kInf, ymin = kInf, xmax = -kInf, ymax = -kInf;
  for (std::size_t s = 0; s < n; ++s) {
    xmin = std::min(xmin, M.x_[s]); xmax = std::max(xmax, M.x_[s]);
    ymin = std::min(ymin, M.y_[s]); ymax = std::max(ymax, M.y_[s]);
  }
  if (!std::isfinite(xmin + xmax + ymin + ymax))
    throw UnstableError(fmt::format("dem: non-finite disc position at step {}, t = {:.6g} s", M.steps_, M.time_));
  const bool per = I.per_L > 0;
  if (per) { xmin = I.per_x0; xmax = I.per_x0 + I.per_L; }  // positions are wrapped into [x0, x0 + L)
  // keep the grid at most ~4 cells per disc
  double h = cell;
  while (((xmax - xmin) / h + 1) * ((ymax - ymin) / h + 1) > 4.0 * n + 1024) h *= 1.5;
  int ncx = static_cast<int>((xmax - xmin) / h) + 1;
  const int ncy = static_cast<int>((ymax - ymin) / h) + 1;
  double hx = h;
  if (per) {  // whole cells of at least h around the period
    ncx = static_cast<int>(I.per_L / h);
    if (ncx < 3)
      throw InputError("", "periodic_x", fmt::format("period L = {:.6g} m holds {} grid cell(s) of {:.6g} m", I.per_L, ncx, h),
                       fmt::format("L >= 3 (2 R_max + skin) = {:.6g} m", 3 * cell));
    hx = I.per_L / ncx;
  }
  grid_ = {xmin, ymin, h, ncx, ncy, hx};
  auto& ord = I.order;
  ord.resize(n);
  for (std::size_t s = 0; s < n; ++s) {
    const auto cx = static_cast<std::uint32_t>(std::clamp(static_cast<int>((M.x_[s] - xmin) / hx), 0, ncx - 1));
    const auto cy = static_cast<std::uint32_t>((M.y_[s] - ymin) / h);
    ord[s] = {morton(cx, cy), static_cast<int>(s)};
  }
  std::stable_sort(ord.begin(), ord.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  // permute every per-disc array
  std::vector<std::size_t> perm(n);
  for (std::size_t k = 0; k < n; ++k) perm[k] = static_cast<std::size_t>(ord[k].second);
  auto apply = [&](auto& v) {
    using T = typename std::decay_t<decltype(v)>::value_type;
    tmp_bytes_.resize(n * sizeof(T));
    T* t = reinterpret_cast<T*>(tmp_bytes_.data());
    for (std::size_t k = 0; k < n; ++k) t[k] = v[perm[k]];
    std::copy(t, t + n, v.begin());
  };
  apply(M.x_); apply(M.y_); apply(M.vx_); apply(M.vy_); apply(M.w_); apply(M.r_); apply(M.m_); apply(M.invm_);
  apply(M.invI_); apply(M.fx_); apply(M.fy_); apply(M.tq_); apply(M.ux_); apply(M.uy_); apply(M.gscale_);
  apply(M.mat_); apply(M.region_); apply(M.id_); apply(M.follow_); apply(M.flags_); apply(M.uq_);
  for (std::size_t s = 0; s < n; ++s) M.slot_of_id_[M.id_[s]] = s;
  I.cell_begin.assign(static_cast<std::size_t>(ncx) * ncy, 0);
  I.cell_end.assign(static_cast<std::size_t>(ncx) * ncy, 0);
  for (std::size_t s = 0; s < n; ++s) {
    const int c = cell_of(M.x_[s], M.y_[s]);
    if (s == 0 || cell_of(M.x_[s - 1], M.y_[s - 1]) != c) I.cell_begin[c] = static_cast<int>(s);
    I.cell_end[c] = static_cast<int>(s) + 1;
  }
}

int StepKernels::cell_of(double x, double y) const {
  int cx = static_cast<int>((x - grid_.x0) / grid_.hx), cy = static_cast<int>((y - grid_.y0) / grid_.h);
  cx = std::clamp(cx, 0, grid_.nx - 1);
  cy = std::clamp(cy, 0, grid_.ny - 1);
  return cy * grid_.nx + cx;
}

void StepKernels::rebuild() {
  rebuild_begin(1);
  save_scan(0, 1);
  save_sort(1);
  save_copy(0, 1);
  rebuild_grid();
  rebuild_search(0, 1);
  rebuild_place(1);
  rebuild_fill(0, 1);
  rebuild_end();
}

std::size_t StepKernels::disc_lo(int t, int nt) const {
  const std::size_t n = M.x_.size();
  const long long nchunks = static_cast<long long>((n + kBlock - 1) / kBlock);
  return std::min(n, static_cast<std::size_t>(nchunks * t / nt) * kBlock);
}

void StepKernels::rebuild_begin(int nt) {
  rb_sw_.reset();
  // per-thread scratch: grown, never shrunk (a one-thread rebuild between parallel ones keeps the
  // other threads' capacity); entries [t * kLawKinds + k] for t < nt are the ones used
  const std::size_t ns = static_cast<std::size_t>(nt) * kLawKinds;
  if (I.rb_pairs.size() < ns) I.rb_pairs.resize(ns);
  if (I.rb_walls.size() < ns) I.rb_walls.resize(ns);
  if (I.rb_order.size() < ns) I.rb_order.resize(ns);
  I.rb_err.assign(static_cast<std::size_t>(nt), nullptr);
  if (I.laws_dirty) build_law_table();
  const std::size_t n = M.x_.size();
  double rmax = 0, rmin = kInf;
  for (double r : M.r_) { rmax = std::max(rmax, r); rmin = std::min(rmin, r); }
  if (M.skin_ <= 0) M.skin_ = n ? 0.3 * rmin : 0.1;
  rb_rmax_ = rmax;
  rb_skin_ = M.skin_;
  if (I.shaking) per_disc_ratio(I.disc_ru);
}

void StepKernels::rebuild_grid() {
  const std::size_t n = M.x_.size();
  const double rmax = rb_rmax_;
  const bool per = I.per_L > 0;
  if (per)  // discs that left [x0, x0 + L) re-enter at the other side
    for (std::size_t s = 0; s < n; ++s) {
      double& x = M.x_[s];
      x -= I.per_L * std::floor((x - I.per_x0) / I.per_L);
      if (x >= I.per_x0 + I.per_L) x -= I.per_L;  // rounding at the upper end
      if (x < I.per_x0) x = I.per_x0;
    }
  if (n) reorder_and_grid(2 * rmax + M.skin_);
  I.rb_wall_box.resize(4 * M.walls_.size());
  for (std::size_t wk = 0; wk < M.walls_.size(); ++wk) {
    const Wall& wl = M.walls_[wk];
    double* bx = &I.rb_wall_box[4 * wk];
    bx[0] = std::min(wl.a.x, wl.b.x) - rmax - M.skin_; bx[1] = std::max(wl.a.x, wl.b.x) + rmax + M.skin_;
    bx[2] = std::min(wl.a.y, wl.b.y) - rmax - M.skin_; bx[3] = std::max(wl.a.y, wl.b.y) + rmax + M.skin_;
  }
}

void StepKernels::rebuild_search(int t, int nt) {
  auto& pc = I.rb_pairs;
  auto& wc = I.rb_walls;
  for (int k = 0; k < kLawKinds; ++k) {
    pc[static_cast<std::size_t>(t) * kLawKinds + k].clear();
    wc[static_cast<std::size_t>(t) * kLawKinds + k].clear();
  }
  I.rb_err[t] = nullptr;
  try {
    const std::size_t lo = disc_lo(t, nt), hi = disc_lo(t + 1, nt);
    const double skin = rb_skin_;
    const bool per = I.per_L > 0;
    auto add = [&](int i, int j, double sh) {
      const LawRef ref = law(M.mat_[i], M.mat_[j]);
      pc[static_cast<std::size_t>(t) * kLawKinds + ref.kind].push_back({i, j, ref.index, sh});
    };
    // disc-disc candidates: half list, j > i, within R_i + R_j + skin
    for (std::size_t s = lo; s < hi && per; ++s) {  // periodic in x: the grid wraps, shifts +-L
      const int i = static_cast<int>(s);
      const double xi = M.x_[s], yi = M.y_[s], ri = M.r_[s];
      int cx = static_cast<int>((xi - grid_.x0) / grid_.hx), cy = static_cast<int>((yi - grid_.y0) / grid_.h);
      cx = std::clamp(cx, 0, grid_.nx - 1); cy = std::clamp(cy, 0, grid_.ny - 1);
      for (int ny = std::max(0, cy - 1); ny <= std::min(grid_.ny - 1, cy + 1); ++ny)
        for (int ddx = -1; ddx <= 1; ++ddx) {
          int nx = cx + ddx;
          double sh = 0.0;  // x_i - (x_j's image) = x_i - x_j + sh
          if (nx < 0) { nx += grid_.nx; sh = I.per_L; }
          else if (nx >= grid_.nx) { nx -= grid_.nx; sh = -I.per_L; }
          const int c = ny * grid_.nx + nx;
          for (int j = std::max(I.cell_begin[c], i + 1); j < I.cell_end[c]; ++j) {
            const double dx = xi - M.x_[j] + sh, dy = yi - M.y_[j], cut = ri + M.r_[j] + skin;
            if (dx * dx + dy * dy >= cut * cut) continue;
            if ((M.flags_[s] & kFixed) && (M.flags_[j] & kFixed)) continue;
            add(i, j, sh);
          }
        }
    }
    for (std::size_t s = lo; s < hi && !per; ++s) {
      const int i = static_cast<int>(s);
      const double xi = M.x_[s], yi = M.y_[s], ri = M.r_[s];
      int cx = static_cast<int>((xi - grid_.x0) / grid_.h), cy = static_cast<int>((yi - grid_.y0) / grid_.h);
      cx = std::clamp(cx, 0, grid_.nx - 1); cy = std::clamp(cy, 0, grid_.ny - 1);
      for (int ny = std::max(0, cy - 1); ny <= std::min(grid_.ny - 1, cy + 1); ++ny)
        for (int nx = std::max(0, cx - 1); nx <= std::min(grid_.nx - 1, cx + 1); ++nx) {
          const int c = ny * grid_.nx + nx;
          for (int j = std::max(I.cell_begin[c], i + 1); j < I.cell_end[c]; ++j) {
            const double dx = xi - M.x_[j], dy = yi - M.y_[j], cut = ri + M.r_[j] + skin;
            if (dx * dx + dy * dy >= cut * cut) continue;
            if ((M.flags_[s] & kFixed) && (M.flags_[j] & kFixed)) continue;
            add(i, j, 0.0);
          }
        }
    }
    // disc-wall candidates, by disc and then wall (the order a stable sort by disc of the
    // wall-major scan gives)
    const std::size_t nwall = M.walls_.size();
    for (std::size_t s = lo; s < hi && nwall; ++s) {
      if (M.flags_[s] & kFixed) continue;
      for (std::size_t wk = 0; wk < nwall; ++wk) {
        const double* bx = &I.rb_wall_box[4 * wk];
        if (M.x_[s] < bx[0] || M.x_[s] > bx[1] || M.y_[s] < bx[2] || M.y_[s] > bx[3]) continue;
        double dx, dy, dist;
        wall_geom(M.walls_[wk], M.x_[s], M.y_[s], dx, dy, dist);
        if (dist >= M.r_[s] + skin) continue;
        const LawRef ref = law(M.mat_[s], M.walls_[wk].material);
        wc[static_cast<std::size_t>(t) * kLawKinds + ref.kind].push_back(
            {static_cast<int>(s), static_cast<int>(wk), ref.index});
      }
    }
  } catch (...) {
    I.rb_err[t] = std::current_exception();
  }
}

void StepKernels::rebuild_place(int nt) {
  for (int t = 0; t < nt; ++t)
    if (I.rb_err[t]) std::rethrow_exception(I.rb_err[t]);
  const int w = nt + 1;
  I.rb_poff.assign(static_cast<std::size_t>(kLawKinds) * w, 0);
  I.rb_woff.assign(static_cast<std::size_t>(kLawKinds) * w, 0);
  const bool per = I.per_L > 0;
  I.for_groups_indexed([&](int k, auto& g) {
    std::size_t* po = &I.rb_poff[static_cast<std::size_t>(k) * w];
    std::size_t* wo = &I.rb_woff[static_cast<std::size_t>(k) * w];
    for (int t = 0; t < nt; ++t) {
      po[t + 1] = po[t] + I.rb_pairs[static_cast<std::size_t>(t) * kLawKinds + k].size();
      wo[t + 1] = wo[t] + I.rb_walls[static_cast<std::size_t>(t) * kLawKinds + k].size();
    }
    // sized in place (the previous contents are overwritten by fill; the states to carry were copied
    // by save_copy): only a list that grows value-initializes its new entries
    const std::size_t np = po[nt], nw = wo[nt];
    g.pi.resize(np); g.pj.resize(np); g.coef.resize(np); g.st.resize(np); g.fn.resize(np); g.ft.resize(np);
    g.fb0.resize(np); g.rkr.resize(np); g.rcap.resize(np); g.mr.resize(np);
    if (per) g.psh.resize(np);
    else g.psh.clear();
    g.wi.resize(nw); g.ww.resize(nw); g.wcoef.resize(nw); g.wst.resize(nw); g.wfn.resize(nw); g.wft.resize(nw);
    g.wfb0.resize(nw); g.wrkr.resize(nw); g.wrcap.resize(nw); g.wmr.resize(nw);
  });
  I.pack.resize(M.x_.size());
  I.rb_rolling.assign(static_cast<std::size_t>(nt) * kLawKinds, 0);
}

void StepKernels::rebuild_fill(int t, int nt) {
  const int w = nt + 1;
  I.for_groups_indexed([&](int k, auto& g) {
    const auto& pc = I.rb_pairs[static_cast<std::size_t>(t) * kLawKinds + k];
    const auto& wc = I.rb_walls[static_cast<std::size_t>(t) * kLawKinds + k];
    const std::size_t po = I.rb_poff[static_cast<std::size_t>(k) * w + t];
    const std::size_t wo = I.rb_woff[static_cast<std::size_t>(k) * w + t];
    bool rolling = false;
    for (std::size_t q = 0; q < pc.size(); ++q) {
      const auto& c = pc[q];
      rolling = fill_pair(g, po + q, c.i, c.j, c.law, c.sh) || rolling;
    }
    for (std::size_t q = 0; q < wc.size(); ++q) {
      const auto& c = wc[q];
      rolling = fill_wall(g, wo + q, c.i, c.wk, c.law) || rolling;
    }
    I.rb_rolling[static_cast<std::size_t>(t) * kLawKinds + k] = rolling;
  });
  const std::size_t lo = disc_lo(t, nt), hi = disc_lo(t + 1, nt);
  for (std::size_t s = lo; s < hi; ++s) {
    M.x0_[s] = M.x_[s];
    M.y0_[s] = M.y_[s];
    I.pack[s] = {M.x_[s], M.y_[s], M.vx_[s], M.vy_[s], M.w_[s], M.r_[s], 0.0, 0.0};
  }
}

void StepKernels::rebuild_end() {
  const int nt = static_cast<int>(I.rb_rolling.size()) / kLawKinds;
  I.for_groups_indexed([&](int k, auto& g) {
    bool r = false;
    for (int t = 0; t < nt; ++t) r = r || I.rb_rolling[static_cast<std::size_t>(t) * kLawKinds + k];
    g.rolling = r;
  });
  for (auto& d : I.wall_disp_since) d = Vec2{};
  I.sweep_overflow(nt);
  {
    Bonds& B = I.bonds;
    for (std::size_t k = 0; k < B.size(); ++k) {
      B.si[k] = static_cast<int>(M.slot_of_id_[B.id_i[k]]);
      B.sj[k] = static_cast<int>(M.slot_of_id_[B.id_j[k]]);
    }
  }
  size_arrays();
  I.pack_dirty = false;
  if (M.threads_ > 1) build_csr();
  else clear_csr();  // a gather of an earlier list (another thread count) must not outlive it
  I.list_dirty = false;
  ++M.rebuilds_;
  M.times_.rebuild += rb_sw_.seconds();
}

void StepKernels::refresh_pack() {
  const std::size_t n = M.x_.size();
  I.pack.resize(n);
  for (std::size_t s = 0; s < n; ++s)
    I.pack[s] = {M.x_[s], M.y_[s], M.vx_[s], M.vy_[s], M.w_[s], M.r_[s], 0.0, 0.0};
  I.pack_dirty = false;
}

std::size_t StepKernels::total_pairs() const {
  std::size_t n = 0;
  I.for_groups([&](const auto& g) { n += g.pi.size(); });
  return n;
}

std::size_t StepKernels::total_walls() const {
  std::size_t n = 0;
  I.for_groups([&](const auto& g) { n += g.wi.size(); });
  return n;
}

void StepKernels::size_arrays() {
  const std::size_t np = total_pairs(), nw = total_walls();
  I.pfx.resize(np); I.pfy.resize(np); I.pti.resize(np); I.ptj.resize(np);
  I.wfx.resize(nw); I.wfy.resize(nw); I.wtq.resize(nw); I.wpow.resize(nw);
  const std::size_t nb = I.bonds.size();
  I.bonds.ofx.resize(nb); I.bonds.ofy.resize(nb); I.bonds.oti.resize(nb); I.bonds.otj.resize(nb);
}

void StepKernels::clear_csr() {
  I.csr_begin.clear(); I.csr.clear(); I.wcsr_begin.clear(); I.wcsr.clear();
  I.bonds.csr_begin.clear(); I.bonds.csr.clear();
  I.split_nt = 0;
}

void StepKernels::build_split(int nt) {
  const std::size_t n = M.x_.size();
  const int nchunks = static_cast<int>((n + kBlock - 1) / kBlock);
  const int w = nt + 1;
  I.chunk_split.resize(w);
  for (int t = 0; t <= nt; ++t) I.chunk_split[t] = static_cast<int>(static_cast<long long>(nchunks) * t / nt);
  I.pair_split.assign(static_cast<std::size_t>(kLawKinds) * w, 0);
  I.wall_split.assign(static_cast<std::size_t>(kLawKinds) * w, 0);
  I.interior.assign(n, 1);
  // the thread of a disc slot
  auto disc_thread = [&](int s) {
    const int c = s / kBlock;
    int t = 0;
    while (t + 1 < nt && c >= I.chunk_split[t + 1]) ++t;
    return t;
  };
  // blocks of a list sorted by disc: thread t's start at the block holding its first disc's first entry
  auto split_list = [&](const std::vector<int>& first, int* out) {
    const int m = static_cast<int>(first.size()), nb = (m + kBlock - 1) / kBlock;
    out[0] = 0;
    for (int t = 1; t < nt; ++t) {
      const int d = static_cast<int>(std::min<long long>(static_cast<long long>(I.chunk_split[t]) * kBlock, static_cast<long long>(n)));
      const int p = static_cast<int>(std::lower_bound(first.begin(), first.end(), d) - first.begin());
      out[t] = std::max(out[t - 1], p >= m ? nb : p / kBlock);
    }
    out[nt] = std::max(out[nt - 1], nb);
  };
  // a disc met in a block of another thread than its own is not interior
  auto mark = [&](const std::vector<int>& disc, const int* split) {
    int t = 0;
    for (std::size_t p = 0; p < disc.size(); ++p) {
      const int b = static_cast<int>(p / kBlock);
      while (t + 1 < nt && b >= split[t + 1]) ++t;
      if (disc_thread(disc[p]) != t) I.interior[disc[p]] = 0;
    }
  };
  I.for_groups_indexed([&](int k, const auto& g) {
    int* ps = &I.pair_split[static_cast<std::size_t>(k) * w];
    int* ws = &I.wall_split[static_cast<std::size_t>(k) * w];
    split_list(g.pi, ps);
    split_list(g.wi, ws);
    mark(g.pi, ps);
    mark(g.pj, ps);
    mark(g.wi, ws);
  });
  const Bonds& B = I.bonds;
  for (std::size_t k = 0; k < B.size(); ++k) { I.interior[B.si[k]] = 0; I.interior[B.sj[k]] = 0; }
  I.boundary.clear();
  I.boundary_begin.assign(w, 0);
  for (int t = 0; t < nt; ++t) {
    I.boundary_begin[t] = static_cast<int>(I.boundary.size());
    const std::size_t lo = static_cast<std::size_t>(I.chunk_split[t]) * kBlock;
    const std::size_t hi = std::min(n, static_cast<std::size_t>(I.chunk_split[t + 1]) * kBlock);
    for (std::size_t s = lo; s < hi; ++s)
      if (!I.interior[s]) I.boundary.push_back(static_cast<int>(s));
  }
  I.boundary_begin[nt] = static_cast<int>(I.boundary.size());
  I.split_nt = nt;
  I.split_n = n;
}

void StepKernels::build_csr() {
  const std::size_t n = M.x_.size();
  I.csr_begin.assign(n + 1, 0);
  I.wcsr_begin.assign(n + 1, 0);
  auto count = [&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) { ++I.csr_begin[g.pi[p] + 1]; ++I.csr_begin[g.pj[p] + 1]; }
    for (std::size_t p = 0; p < g.wi.size(); ++p) ++I.wcsr_begin[g.wi[p] + 1];
  };
  I.for_groups(count);
  for (std::size_t s = 0; s < n; ++s) { I.csr_begin[s + 1] += I.csr_begin[s]; I.wcsr_begin[s + 1] += I.wcsr_begin[s]; }
  I.csr.resize(I.csr_begin[n]);
  I.wcsr.resize(I.wcsr_begin[n]);
  std::vector<int> fill(I.csr_begin.begin(), I.csr_begin.end() - 1), wfill(I.wcsr_begin.begin(), I.wcsr_begin.end() - 1);
  int off = 0, woff = 0;
  auto put = [&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int gp = off + static_cast<int>(p);
      I.csr[fill[g.pi[p]]++] = gp << 1;
      I.csr[fill[g.pj[p]]++] = (gp << 1) | 1;
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) I.wcsr[wfill[g.wi[p]]++] = woff + static_cast<int>(p);
    off += static_cast<int>(g.pi.size());
    woff += static_cast<int>(g.wi.size());
  };
  I.for_groups(put);
  Bonds& B = I.bonds;
  B.csr_begin.assign(n + 1, 0);
  for (std::size_t k = 0; k < B.size(); ++k) { ++B.csr_begin[B.si[k] + 1]; ++B.csr_begin[B.sj[k] + 1]; }
  for (std::size_t s = 0; s < n; ++s) B.csr_begin[s + 1] += B.csr_begin[s];
  B.csr.resize(B.csr_begin[n]);
  std::vector<int> bfill(B.csr_begin.begin(), B.csr_begin.end() - 1);
  for (std::size_t k = 0; k < B.size(); ++k) {
    B.csr[bfill[B.si[k]]++] = static_cast<int>(k) << 1;
    B.csr[bfill[B.sj[k]]++] = (static_cast<int>(k) << 1) | 1;
  }
  build_split(M.threads_);
}

}  // namespace ryudo::dem
