#pragma once
// The contact store: every candidate pair (and disc-wall candidate) of a group, its coefficients
// and committed state; at a neighbour-list rebuild the touching contacts' states, F_b0 and rolling
// moments are saved by stable ids (save_states) and carried into the new list (push_pair,
// push_wall: flipped when i and j swap). Not a public header.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "dem/step_kernels.hpp"

namespace ryudo::dem {

template <class G>
void StepKernels::push_pair(G& g, int i, int j, const LawRef& ref, double sh) {
  const double meff = M.m_[i] * M.m_[j] / (M.m_[i] + M.m_[j]);
  g.pi.push_back(i);
  g.pj.push_back(j);
  if (I.per_L > 0) g.psh.push_back(sh);
  g.coef.push_back(std::decay_t<decltype(g.coef[0])>{});
  using Law = typename G::LawT;
  g.coef.back() = Law::coef(g.params[ref.index], meff);
  if constexpr (is_effective_stress<Law>::value) {
    auto& c = g.coef.back();
    c.law = ref.index;
    c.shaking = I.shaking;
    c.ru_mean = I.shaking ? 0.5 * (I.disc_ru[M.id_[i]] + I.disc_ru[M.id_[j]]) : 0.0;
  }
  int a = M.id_[i], b = M.id_[j];
  bool flip = a > b;
  if (flip) std::swap(a, b);
  const auto* sv = find_saved(g.saved, key_of(a, b));
  typename Law::State st{};
  double fb0 = 0, mr = 0;
  if (sv) { st = flip ? sv->st.flipped() : sv->st; fb0 = sv->fb0; mr = flip ? -sv->mr : sv->mr; }
  g.st.push_back(st);
  g.fn.push_back(0); g.ft.push_back(0); g.fb0.push_back(fb0);
  const double mu_r = I.mu_r_for(M.mat_[i], M.mat_[j]);
  const double rbar = M.r_[i] * M.r_[j] / (M.r_[i] + M.r_[j]);
  g.rkr.push_back(mu_r > 0 ? I.kt_for(M.mat_[i], M.mat_[j]) * rbar * rbar : 0.0);
  g.rcap.push_back(mu_r * rbar);
  g.mr.push_back(mu_r > 0 ? mr : 0.0);
  g.rolling = g.rolling || mu_r > 0;
}

template <class G>
void StepKernels::push_wall(G& g, int i, int wk, const LawRef& ref) {
  using Law = typename G::LawT;
  g.wi.push_back(i);
  g.ww.push_back(wk);
  g.wcoef.push_back(Law::coef(g.params[ref.index], M.m_[i]));
  if constexpr (is_effective_stress<Law>::value) {
    auto& c = g.wcoef.back();
    c.law = ref.index;
    c.shaking = I.shaking;
    c.ru_mean = I.shaking ? I.disc_ru[M.id_[i]] : 0.0;
  }
  const auto* sv = find_saved(g.wsaved, key_of(M.id_[i], wk));
  g.wst.push_back(sv ? sv->st : typename Law::State{});
  g.wfn.push_back(0); g.wft.push_back(0); g.wfb0.push_back(sv ? sv->fb0 : 0.0);
  const double mu_r = I.mu_r_for(M.mat_[i], M.walls_[wk].material);
  const double rbar = M.r_[i];
  g.wrkr.push_back(mu_r > 0 ? I.kt_for(M.mat_[i], M.walls_[wk].material) * rbar * rbar : 0.0);
  g.wrcap.push_back(mu_r * rbar);
  g.wmr.push_back(mu_r > 0 && sv ? sv->mr : 0.0);
  g.rolling = g.rolling || mu_r > 0;
}

template <class G>
void StepKernels::sort_walls(G& g) {
  const std::size_t k = g.wi.size();
  std::vector<std::size_t> idx(k);
  for (std::size_t a = 0; a < k; ++a) idx[a] = a;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return g.wi[a] < g.wi[b]; });
  auto perm = [&](auto& v) {
    auto c = v;
    for (std::size_t a = 0; a < k; ++a) v[a] = c[idx[a]];
  };
  perm(g.wi); perm(g.ww); perm(g.wcoef); perm(g.wst); perm(g.wfn); perm(g.wft); perm(g.wfb0);
  perm(g.wrkr); perm(g.wrcap); perm(g.wmr);
}

}  // namespace ryudo::dem
