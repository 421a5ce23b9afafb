// The contact store's carry-over (save_states) and forgetting every contact's history.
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

namespace ryudo::dem {

void StepKernels::save_states() {
  I.for_groups([&](auto& g) {
    using L = typename std::decay_t<decltype(g)>::Params;
    (void)sizeof(L);
    g.saved.clear();
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const double mr = g.rolling ? g.mr[p] : 0.0;
      if (!g.st[p].active() && g.fb0[p] == 0.0 && mr == 0.0) continue;
      int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
      auto st = g.st[p];
      const bool flip = a > b;
      if (flip) { std::swap(a, b); st = st.flipped(); }
      g.saved.push_back({key_of(a, b), st, g.fb0[p], flip ? -mr : mr});
    }
    std::sort(g.saved.begin(), g.saved.end(), [](const auto& u, const auto& v) { return u.key < v.key; });
    g.wsaved.clear();
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const double mr = g.rolling ? g.wmr[p] : 0.0;
      if (!g.wst[p].active() && g.wfb0[p] == 0.0 && mr == 0.0) continue;
      g.wsaved.push_back({key_of(M.id_[g.wi[p]], g.ww[p]), g.wst[p], g.wfb0[p], mr});
    }
    std::sort(g.wsaved.begin(), g.wsaved.end(), [](const auto& u, const auto& v) { return u.key < v.key; });
  });
}

void Model::clear_contact_state() {
  impl_->for_groups([](auto& g) {
    for (auto& s : g.st) s = {};
    for (auto& s : g.wst) s = {};
    std::fill(g.mr.begin(), g.mr.end(), 0.0);
    std::fill(g.wmr.begin(), g.wmr.end(), 0.0);
    std::fill(g.fb0.begin(), g.fb0.end(), 0.0);
    std::fill(g.wfb0.begin(), g.wfb0.end(), 0.0);
    g.saved.clear();
    g.wsaved.clear();
  });
  impl_->for_es_groups([](auto& g) {
    for (auto& c : g.coef) c.shaking = 0;
    for (auto& c : g.wcoef) c.shaking = 0;
  });
  impl_->shaking = false;
  impl_->forces_valid = false;
  impl_->dt_ready = false;
}

}  // namespace ryudo::dem
