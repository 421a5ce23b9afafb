// Measures of the model's state: the contact list, contact count, kinetic and stored energies, the
// unbalanced-force ratio, the per-disc pore-pressure ratio and the effective-stress summary.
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
#include "dem/geometry.hpp"
#include "dem/step_kernels.hpp"

namespace ryudo::dem {

namespace {
template <class V>
std::size_t held(const V& v) {
  return v.capacity() * sizeof(typename V::value_type);
}
template <class... V>
std::size_t held_all(const V&... v) {
  return (held(v) + ...);
}
}  // namespace

Model::MemoryUse Model::memory_use() const {
  const Impl& I = *impl_;
  MemoryUse u;
  u.discs = held_all(x_, y_, vx_, vy_, w_, r_, m_, invm_, invI_, fx_, fy_, tq_, ux_, uy_, gscale_, x0_, y0_, uq_) +
            held_all(mat_, region_, id_, follow_, flags_, slot_of_id_) + held(I.pack);
  I.for_groups([&](const auto& g) {
    u.lists += held_all(g.pi, g.pj, g.coef, g.fn, g.ft, g.fb0, g.wi, g.ww, g.wcoef, g.wfn, g.wft, g.wfb0) +
               held_all(g.rkr, g.rcap, g.mr, g.wrkr, g.wrcap, g.wmr, g.psh);
    u.states += held_all(g.st, g.wst);
    u.carried += held_all(g.saved, g.wsaved);
    u.other += held(g.params);
    u.candidates += g.pi.size() + g.wi.size();
    u.carried_count += g.saved.size() + g.wsaved.size();
    using S = typename std::decay_t<decltype(g)>::State;
    if constexpr (PooledState<S>) {
      for (const S& s : g.st) u.overflow_held += s.es.iwan.ovf != nullptr;
      for (const S& s : g.wst) u.overflow_held += s.es.iwan.ovf != nullptr;
    }
  });
  u.overflow_blocks = I.ovf.blocks();
  u.overflow_put_reallocations = I.ovf.put_reallocations();
  u.overflow_moved = I.ovf.moved;
  u.overflow = u.overflow_blocks * sizeof(contact::TurningOverflow) + held(I.ovf.scratch) + held(I.ovf.holders) +
               I.ovf.arenas.size() * sizeof(contact::OverflowArena);
  for (const auto& a : I.ovf.arenas)
    u.overflow += a->free_list().capacity() * sizeof(contact::TurningOverflow*) + a->chunks() * 16;
  u.search = held_all(I.cell_begin, I.cell_end, I.order, I.csr_begin, I.csr, I.wcsr_begin, I.wcsr) +
             held_all(I.pfx, I.pfy, I.pti, I.ptj, I.wfx, I.wfy, I.wtq, I.wpow) +
             held_all(I.chunk_split, I.pair_split, I.wall_split, I.boundary, I.boundary_begin, I.interior,
                      I.thread_max) +
             held_all(I.rb_pairs, I.rb_walls, I.rb_poff, I.rb_woff, I.rb_rolling, I.rb_err, I.rb_wall_box, I.rb_order,
                      I.carry_order);
  for (const auto& v : I.rb_pairs) u.search += held(v);
  for (const auto& v : I.rb_walls) u.search += held(v);
  for (const auto& v : I.rb_order) u.search += held(v);
  const Bonds& B = I.bonds;
  u.bonds = held_all(B.id_i, B.id_j, B.si, B.sj, B.kn, B.ks, B.km, B.area, B.inertia, B.rb, B.tensile, B.shear) +
            held_all(B.fn, B.fs, B.mom, B.e_break, B.broken, B.keys, B.ofx, B.ofy, B.oti, B.otj, B.csr_begin, B.csr);
  u.other += held_all(I.eblk, I.wblk, I.dchunk, I.disc_ru, I.table, I.roll_table, I.kt_table, I.wall_disp_since) +
             held_all(walls_, wall_v_, wall_disp_);
  return u;
}

void Model::set_parallel_split(bool on) { impl_->split_on = on; }

Model::ParallelSplit Model::parallel_split() const {
  ParallelSplit p;
  if (impl_->split_nt == 0 || impl_->split_n != x_.size()) return p;
  p.threads = impl_->split_nt;
  p.boundary = impl_->boundary.size();
  p.interior = x_.size() - p.boundary;
  return p;
}

// Per stable id: F_b0-weighted mean u/sigma_ini over the disc's effective-stress contacts
// (theory.md §2.5), 0 for discs without such contacts.
void StepKernels::per_disc_ratio(std::vector<double>& out) const {
  const std::size_t nid = M.slot_of_id_.size();
  std::vector<double> num(nid, 0.0), den(nid, 0.0);
  I.for_es_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const auto& st = g.st[p];
      if (st.mode == 0) continue;
      const double w = st.es.pore.Fb0, v = st.es.pore.ratio() * w;
      const int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
      num[a] += v; den[a] += w; num[b] += v; den[b] += w;
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const auto& st = g.wst[p];
      if (st.mode == 0) continue;
      const double w = st.es.pore.Fb0;
      const int a = M.id_[g.wi[p]];
      num[a] += st.es.pore.ratio() * w; den[a] += w;
    }
  });
  out.assign(nid, 0.0);
  for (std::size_t k = 0; k < nid; ++k) out[k] = den[k] > 0 ? num[k] / den[k] : 0.0;
}

std::vector<double> Model::u_ratio_by_id() const {
  std::vector<double> out;
  StepKernels K(const_cast<Model&>(*this), *impl_);
  K.per_disc_ratio(out);
  return out;
}

EffectiveStressSummary Model::effective_stress_summary() const {
  EffectiveStressSummary s;
  const std::vector<double> ru = u_ratio_by_id();
  std::vector<char> has(slot_of_id_.size(), 0);
  impl_->for_es_groups([&](const auto& g) {
    auto one = [&](const auto& st, int a, int b) {
      if (st.mode == 0) return;
      ++s.contacts;
      s.drops += st.es.iwan.drops;
      if constexpr (requires { st.es.iwan.n; }) {
        const int n = st.es.iwan.n;
        s.max_turning_points = std::max(s.max_turning_points, n);
        s.mean_turning_points += n;
        s.turning_points_over_4 += n > 4;
        s.turning_points_over_8 += n > 8;
      }
      s.max_contact_ratio = std::max(s.max_contact_ratio, st.es.pore.ratio());
      has[a] = 1;
      if (b >= 0) has[b] = 1;
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) one(g.st[p], id_[g.pi[p]], id_[g.pj[p]]);
    for (std::size_t p = 0; p < g.wi.size(); ++p) one(g.wst[p], id_[g.wi[p]], -1);
  });
  double sum = 0;
  for (std::size_t k = 0; k < ru.size(); ++k)
    if (has[k]) {
      ++s.discs;
      sum += ru[k];
      s.max_ratio = std::max(s.max_ratio, ru[k]);
    }
  s.mean_ratio = s.discs ? sum / s.discs : 0.0;
  s.mean_turning_points = s.contacts ? s.mean_turning_points / static_cast<double>(s.contacts) : 0.0;
  return s;
}

std::vector<ContactRecord> Model::contacts() const {
  // A read: with lists or forces out of date (a law, disc or damping changed since the last step)
  // the forces are evaluated on a copy, so that this model's force arrays, lists and slot order stay
  // as they were and every later step and read is what it would have been without this call.
  if (impl_->laws_dirty || impl_->list_dirty || !impl_->forces_valid) {
    Model probe(*this);
    probe.update_forces();
    return probe.contacts();
  }
  std::vector<ContactRecord> out;
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      double dx = x_[i] - x_[j];
      if (!g.psh.empty()) dx += g.psh[p];
      const double dy = y_[i] - y_[j], d = std::sqrt(dx * dx + dy * dy);
      if (!(d < r_[i] + r_[j])) continue;
      ContactRecord c;
      c.id_i = id_[i]; c.id_j = id_[j];
      c.nx = dx / d; c.ny = dy / d;
      c.overlap = r_[i] + r_[j] - d;
      const double arm = r_[i] - 0.5 * c.overlap;
      c.cx = x_[i] - arm * c.nx; c.cy = y_[i] - arm * c.ny;
      c.fn = g.fn[p]; c.ft = g.ft[p]; c.fb0 = g.fb0[p];
      c.mr = g.rolling ? g.mr[p] : 0.0;
      out.push_back(c);
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const int i = g.wi[p];
      double dx, dy, dist;
      wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
      if (!(dist < r_[i])) continue;
      ContactRecord c;
      c.id_i = id_[i]; c.id_j = -1 - g.ww[p];
      c.nx = dx / dist; c.ny = dy / dist;
      c.overlap = r_[i] - dist;
      c.cx = x_[i] - dist * c.nx; c.cy = y_[i] - dist * c.ny;
      c.fn = g.wfn[p]; c.ft = g.wft[p]; c.fb0 = g.wfb0[p];
      c.mr = g.rolling ? g.wmr[p] : 0.0;
      out.push_back(c);
    }
  });
  return out;
}

std::size_t Model::contact_count(bool include_walls) const {
  std::size_t n = 0;
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      double dx = x_[i] - x_[j];
      if (!g.psh.empty()) dx += g.psh[p];
      const double dy = y_[i] - y_[j], rs = r_[i] + r_[j];
      n += dx * dx + dy * dy < rs * rs;
    }
    if (include_walls)
      for (std::size_t p = 0; p < g.wi.size(); ++p) {
        const int i = g.wi[p];
        double dx, dy, dist;
        wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
        n += dist < r_[i];
      }
  });
  return n;
}

double Model::translational_kinetic_energy() const {
  double e = 0;
  for (std::size_t s = 0; s < x_.size(); ++s) e += 0.5 * m_[s] * (vx_[s] * vx_[s] + vy_[s] * vy_[s]);
  return e;
}

double Model::kinetic_energy() const {
  double e = translational_kinetic_energy();
  for (std::size_t s = 0; s < x_.size(); ++s) e += 0.5 * (1.0 / invI_[s]) * w_[s] * w_[s];
  return e;
}

EnergyTerms Model::energy() const {
  EnergyTerms e;
  e.slider = impl_->e_slider;
  e.dashpot = impl_->e_dashpot;
  e.rolling = impl_->e_rolling;
  e.local_damping = impl_->e_damp;
  e.kinetic = kinetic_energy();
  const Bonds& B = impl_->bonds;
  for (std::size_t k = 0; k < B.size(); ++k) {
    if (B.broken[k]) { e.bond_broken += B.e_break[k]; continue; }
    e.bond_strain += 0.5 * B.fn[k] * B.fn[k] / B.kn[k] + (B.ks[k] > 0 ? 0.5 * B.fs[k] * B.fs[k] / B.ks[k] : 0.0) +
                     (B.km[k] > 0 ? 0.5 * B.mom[k] * B.mom[k] / B.km[k] : 0.0);
  }
  impl_->for_groups([&](const auto& g) {
    using Law = typename std::decay_t<decltype(g)>::LawT;
    auto spring = [&](const auto& c, const auto& st, double delta) {
      double v = delta > 0 ? 0.5 * c.kn * delta * delta : 0.0;
      if constexpr (!is_effective_stress<Law>::value) v += 0.5 * c.kt * (st.sx * st.sx + st.sy * st.sy);
      return v;
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      double dx = x_[i] - x_[j];
      if (!g.psh.empty()) dx += g.psh[p];
      const double d = r_[i] + r_[j] - std::hypot(dx, y_[i] - y_[j]);
      if (d <= 0) continue;
      e.contact_strain += spring(g.coef[p], g.st[p], d);
      if (g.rolling && g.rkr[p] > 0) e.contact_strain += 0.5 * g.mr[p] * g.mr[p] / g.rkr[p];
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const int i = g.wi[p];
      double dx, dy, dist;
      wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
      if (!(dist < r_[i])) continue;
      e.contact_strain += spring(g.wcoef[p], g.wst[p], r_[i] - dist);
      if (g.rolling && g.wrkr[p] > 0) e.contact_strain += 0.5 * g.wmr[p] * g.wmr[p] / g.wrkr[p];
    }
  });
  return e;
}

double Model::unbalanced_ratio() const {
  double su = 0, sc = 0;
  std::size_t nu = 0, nc = 0;
  for (std::size_t s = 0; s < x_.size(); ++s)
    if (!(flags_[s] & kFixed)) { su += std::hypot(ux_[s], uy_[s]); ++nu; }
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p)
      if (g.fn[p] != 0.0 || g.ft[p] != 0.0) { sc += std::hypot(g.fn[p], g.ft[p]); ++nc; }
    for (std::size_t p = 0; p < g.wi.size(); ++p)
      if (g.wfn[p] != 0.0 || g.wft[p] != 0.0) { sc += std::hypot(g.wfn[p], g.wft[p]); ++nc; }
  });
  if (nu == 0) return 0;
  if (nc == 0 || sc == 0) return kInf;
  return (su / nu) / (sc / nc);
}

}  // namespace ryudo::dem
