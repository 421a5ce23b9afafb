// The contact store's carry-over (save_scan, save_sort, save_copy) and forgetting every contact's history.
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

// The states are large records (696 bytes for the closed-form Iwan): the candidates to carry are
// listed as (key, slot) pairs, sorted, and each record is copied once, into its sorted place (keys are
// unique, so this is the order std::sort of the records gave). In three phases so that the parallel
// step's threads share the scan and the copies (rebuild's phases): save_scan(t, nt) lists thread t's
// share of each group's pairs, save_sort (one thread) sorts each group's list and carries the wall
// contacts (few), save_copy(t, nt) copies thread t's share of the sorted records.
namespace {
constexpr std::uint32_t kFlip = 1u << 31;  // the candidate's i has the larger id
}

void StepKernels::save_scan(int t, int nt) {
  I.for_groups_indexed([&](int k, auto& g) {
    auto& order = I.rb_order[static_cast<std::size_t>(t) * kLawKinds + k];
    order.clear();
    const std::size_t np = g.pi.size();
    const std::size_t lo = np * t / nt, hi = np * (t + 1) / nt;
    for (std::size_t p = lo; p < hi; ++p) {
      const double mr = g.rolling ? g.mr[p] : 0.0;
      if (!g.st[p].active() && g.fb0[p] == 0.0 && mr == 0.0) continue;
      int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
      const bool flip = a > b;
      if (flip) std::swap(a, b);
      order.push_back({key_of(a, b), static_cast<std::uint32_t>(p) | (flip ? kFlip : 0u)});
    }
  });
}

void StepKernels::save_sort(int nt) {
  I.for_groups_indexed([&](int k, auto& g) {
    auto& order = I.rb_order[static_cast<std::size_t>(k)];  // thread 0's list takes the others'
    for (int t = 1; t < nt; ++t) {
      const auto& o = I.rb_order[static_cast<std::size_t>(t) * kLawKinds + k];
      order.insert(order.end(), o.begin(), o.end());
    }
    std::sort(order.begin(), order.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    g.saved.resize(order.size());
    auto& wo = I.carry_order;
    wo.clear();
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const double mr = g.rolling ? g.wmr[p] : 0.0;
      if (!g.wst[p].active() && g.wfb0[p] == 0.0 && mr == 0.0) continue;
      wo.push_back({key_of(M.id_[g.wi[p]], g.ww[p]), static_cast<std::uint32_t>(p)});
    }
    std::sort(wo.begin(), wo.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    g.wsaved.resize(wo.size());
    for (std::size_t q = 0; q < wo.size(); ++q) {
      const std::size_t p = wo[q].second;
      auto& sv = g.wsaved[q];
      sv.key = wo[q].first;
      sv.st = g.wst[p];
      sv.fb0 = g.wfb0[p];
      sv.mr = g.rolling ? g.wmr[p] : 0.0;
    }
  });
}

void StepKernels::save_copy(int t, int nt) {
  I.for_groups_indexed([&](int k, auto& g) {
    const auto& order = I.rb_order[static_cast<std::size_t>(k)];
    const std::size_t nk = order.size();
    const std::size_t lo = nk * t / nt, hi = nk * (t + 1) / nt;
    for (std::size_t q = lo; q < hi; ++q) {
      const std::size_t p = order[q].second & ~kFlip;
      const bool flip = (order[q].second & kFlip) != 0;
      const double mr = g.rolling ? g.mr[p] : 0.0;
      auto& sv = g.saved[q];
      sv.key = order[q].first;
      sv.st = flip ? g.st[p].flipped() : g.st[p];
      sv.fb0 = g.fb0[p];
      sv.mr = flip ? -mr : mr;
    }
  });
}

void Model::Impl::sweep_overflow(int nt) {
  constexpr int K = contact::kClosedInlinePoints;
  const std::uint64_t e = ++ovf.epoch;
  auto& held = ovf.holders;
  held.clear();
  for_groups([&](auto& g) {
    g.saved.clear();  // dead after the fill: their blocks are the lists' now (capacity kept)
    g.wsaved.clear();
    using S = typename std::decay_t<decltype(g)>::State;
    if constexpr (PooledState<S>) {
      auto mark = [&](std::vector<S>& v) {
        for (S& s : v) {
          auto& iw = s.es.iwan;
          if (!iw.ovf) continue;
          if (iw.n > K) {
            iw.ovf->mark = e;
            held.push_back(&iw.ovf);
          } else {
            iw.ovf = nullptr;
          }
        }
      };
      mark(g.st);
      mark(g.wst);
    }
  });
  if (ovf.arenas.empty()) return;
  ovf.ensure(nt);
  compact_overflow();
  auto& fr = ovf.scratch;
  fr.clear();
  for (auto& a : ovf.arenas) a->free_list().clear();
  ovf.reserve_free();  // the contacts have changed threads: any list may now take back any block
  for (auto& a : ovf.arenas) {
    a->for_blocks([&](contact::TurningOverflow* b) {
      if (b->mark != e) fr.push_back(b);
    });
  }
  const std::size_t nf = fr.size();
  for (int t = 0; t < nt; ++t) {
    auto& fl = ovf.arena(t)->free_list();
    fl.insert(fl.end(), fr.begin() + static_cast<std::ptrdiff_t>(nf * t / nt),
              fr.begin() + static_cast<std::ptrdiff_t>(nf * (t + 1) / nt));
  }
}

// Part of the sweep (the held blocks marked with the epoch and listed in ovf.holders; the free lists about to be
// rebuilt): when fewer than half of the blocks allocated are held, the chunks past the first ones (arena by arena,
// chunk by chunk) that hold the held blocks with a quarter to spare (at least 16 blocks) are freed. Each held block in
// them is first copied whole (the entries above n too, and the mark) into a free block of the chunks kept, and its
// state points there. The blocks' addresses change, their contents do not: no step reads an address.
void Model::Impl::compact_overflow() {
  const std::uint64_t e = ovf.epoch;
  const std::size_t H = ovf.holders.size(), total = ovf.blocks();
  const std::size_t keep = H + std::max<std::size_t>(H / 4, 16);
  if (2 * H >= total || keep >= total) return;
  // the first chunk not kept: arena a_cut, chunk k_cut (the chunks before it hold `keep` blocks or more)
  std::size_t cap = 0, a_cut = ovf.arenas.size(), k_cut = 0;
  for (std::size_t a = 0; a < ovf.arenas.size() && a_cut == ovf.arenas.size(); ++a) {
    const auto& ar = *ovf.arenas[a];
    for (std::size_t k = 0; k < ar.chunks(); ++k) {
      if (cap >= keep) {
        a_cut = a;
        k_cut = k;
        break;
      }
      cap += ar.chunk_blocks(k);
    }
  }
  if (a_cut == ovf.arenas.size()) return;  // every chunk is needed
  // the free blocks of the chunks kept, in chunk order
  auto& fr = ovf.scratch;
  fr.clear();
  for (std::size_t a = 0; a <= a_cut; ++a) {
    const auto& ar = *ovf.arenas[a];
    const std::size_t nk = a < a_cut ? ar.chunks() : k_cut;
    for (std::size_t k = 0; k < nk; ++k) {
      contact::TurningOverflow* b = ar.chunk_begin(k);
      for (std::size_t q = 0; q < ar.chunk_blocks(k); ++q)
        if (b[q].mark != e) fr.push_back(&b[q]);
    }
  }
  // is p in a chunk to be freed?
  auto released = [&](const contact::TurningOverflow* p) {
    const auto u = reinterpret_cast<std::uintptr_t>(p);
    for (std::size_t a = a_cut; a < ovf.arenas.size(); ++a) {
      const auto& ar = *ovf.arenas[a];
      for (std::size_t k = a == a_cut ? k_cut : 0; k < ar.chunks(); ++k) {
        const auto lo = reinterpret_cast<std::uintptr_t>(ar.chunk_begin(k));
        if (u >= lo && u < lo + ar.chunk_blocks(k) * sizeof(contact::TurningOverflow)) return true;
      }
    }
    return false;
  };
  // the held blocks of those chunks move into the free blocks kept (there are enough: the chunks kept hold keep ≥ H)
  std::size_t next = 0;
  for (contact::TurningOverflow** h : ovf.holders) {
    if (!released(*h)) continue;
    contact::TurningOverflow* to = fr[next++];
    *to = **h;  // every point and the mark
    *h = to;
    ++ovf.moved;
  }
  for (std::size_t a = a_cut; a < ovf.arenas.size(); ++a) {
    ovf.arenas[a]->free_list().clear();
    ovf.arenas[a]->release_from(a == a_cut ? k_cut : 0);
  }
}

void Model::Impl::rehome_overflow() {
  constexpr int K = contact::kClosedInlinePoints;
  ovf = OverflowPool{};
  for_groups([&](auto& g) {
    g.saved.clear();
    g.wsaved.clear();
    using S = typename std::decay_t<decltype(g)>::State;
    if constexpr (PooledState<S>) {
      auto copy = [&](std::vector<S>& v) {
        for (S& s : v) {
          auto& iw = s.es.iwan;
          if (!iw.ovf) continue;
          if (iw.n > K) {
            ovf.ensure(1);
            contact::TurningOverflow* b = ovf.arena(0)->get();
            std::copy(iw.ovf->p, iw.ovf->p + (contact::kClosedTurningPoints - K), b->p);
            iw.ovf = b;
          } else {
            iw.ovf = nullptr;
          }
        }
      };
      copy(g.st);
      copy(g.wst);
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
