#pragma once
// The contact store: every candidate pair (and disc-wall candidate) of a group, its coefficients
// and committed state; at a neighbour-list rebuild the touching contacts' states, F_b0 and rolling
// moments are saved by stable ids (save_scan, save_sort, save_copy) and carried into the new list (fill_pair,
// fill_wall: flipped when i and j swap). Not a public header.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "dem/step_kernels.hpp"

namespace ryudo::dem {

// Candidate k of a group's pair list (its arrays sized by rebuild_place): every field written.
// Returns whether the pair has rolling resistance.
template <class G>
bool StepKernels::fill_pair(G& g, std::size_t k, int i, int j, int law_index, double sh) {
  using Law = typename G::LawT;
  const double meff = M.m_[i] * M.m_[j] / (M.m_[i] + M.m_[j]);
  g.pi[k] = i;
  g.pj[k] = j;
  if (I.per_L > 0) g.psh[k] = sh;
  auto& c = g.coef[k];
  c = Law::coef(g.params[law_index], meff);
  if constexpr (is_effective_stress<Law>::value) {
    c.law = law_index;
    c.shaking = I.shaking;
    c.ru_mean = I.shaking ? 0.5 * (I.disc_ru[M.id_[i]] + I.disc_ru[M.id_[j]]) : 0.0;
  }
  int a = M.id_[i], b = M.id_[j];
  bool flip = a > b;
  if (flip) std::swap(a, b);
  const auto* sv = find_saved(g.saved, key_of(a, b));
  double fb0 = 0, mr = 0;
  if (sv) { g.st[k] = flip ? sv->st.flipped() : sv->st; fb0 = sv->fb0; mr = flip ? -sv->mr : sv->mr; }
  else g.st[k] = typename Law::State{};
  g.fn[k] = 0; g.ft[k] = 0; g.fb0[k] = fb0;
  const double mu_r = I.mu_r_for(M.mat_[i], M.mat_[j]);
  const double rbar = M.r_[i] * M.r_[j] / (M.r_[i] + M.r_[j]);
  g.rkr[k] = mu_r > 0 ? I.kt_for(M.mat_[i], M.mat_[j]) * rbar * rbar : 0.0;
  g.rcap[k] = mu_r * rbar;
  g.mr[k] = mu_r > 0 ? mr : 0.0;
  return mu_r > 0;
}

// Disc-wall candidate k of a group's wall list, likewise.
template <class G>
bool StepKernels::fill_wall(G& g, std::size_t k, int i, int wk, int law_index) {
  using Law = typename G::LawT;
  g.wi[k] = i;
  g.ww[k] = wk;
  auto& c = g.wcoef[k];
  c = Law::coef(g.params[law_index], M.m_[i]);
  if constexpr (is_effective_stress<Law>::value) {
    c.law = law_index;
    c.shaking = I.shaking;
    c.ru_mean = I.shaking ? I.disc_ru[M.id_[i]] : 0.0;
  }
  const auto* sv = find_saved(g.wsaved, key_of(M.id_[i], wk));
  if (sv) g.wst[k] = sv->st;
  else g.wst[k] = typename Law::State{};
  g.wfn[k] = 0; g.wft[k] = 0; g.wfb0[k] = sv ? sv->fb0 : 0.0;
  const double mu_r = I.mu_r_for(M.mat_[i], M.walls_[wk].material);
  const double rbar = M.r_[i];
  g.wrkr[k] = mu_r > 0 ? I.kt_for(M.mat_[i], M.walls_[wk].material) * rbar * rbar : 0.0;
  g.wrcap[k] = mu_r * rbar;
  g.wmr[k] = mu_r > 0 && sv ? sv->mr : 0.0;
  return mu_r > 0;
}

}  // namespace ryudo::dem
