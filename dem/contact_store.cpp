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

// The states are large records (688 bytes for the closed-form Iwan): the candidates to carry are
// sorted as (key, slot) pairs and each record is copied once, into its sorted place (keys are
// unique, so this is the order std::sort of the records gave).
void StepKernels::save_states() {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> order;  // key, candidate index (flip in the top bit)
  constexpr std::uint32_t kFlip = 1u << 31;
  I.for_groups([&](auto& g) {
    order.clear();
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const double mr = g.rolling ? g.mr[p] : 0.0;
      if (!g.st[p].active() && g.fb0[p] == 0.0 && mr == 0.0) continue;
      int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
      const bool flip = a > b;
      if (flip) std::swap(a, b);
      order.push_back({key_of(a, b), static_cast<std::uint32_t>(p) | (flip ? kFlip : 0u)});
    }
    std::sort(order.begin(), order.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    g.saved.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t p = order[k].second & ~kFlip;
      const bool flip = (order[k].second & kFlip) != 0;
      const double mr = g.rolling ? g.mr[p] : 0.0;
      auto& sv = g.saved[k];
      sv.key = order[k].first;
      sv.st = flip ? g.st[p].flipped() : g.st[p];
      sv.fb0 = g.fb0[p];
      sv.mr = flip ? -mr : mr;
    }
    order.clear();
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const double mr = g.rolling ? g.wmr[p] : 0.0;
      if (!g.wst[p].active() && g.wfb0[p] == 0.0 && mr == 0.0) continue;
      order.push_back({key_of(M.id_[g.wi[p]], g.ww[p]), static_cast<std::uint32_t>(p)});
    }
    std::sort(order.begin(), order.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    g.wsaved.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const std::size_t p = order[k].second;
      auto& sv = g.wsaved[k];
      sv.key = order[k].first;
      sv.st = g.wst[p];
      sv.fb0 = g.wfb0[p];
      sv.mr = g.rolling ? g.wmr[p] : 0.0;
    }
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
