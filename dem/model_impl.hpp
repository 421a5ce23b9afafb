#pragma once
// Internals of ryudo::dem::Model shared by its translation units (model.cpp and the state
// serialization): the contact groups, one per law kind, and Model::Impl. Not a public header.
#include <algorithm>
#include <cstdint>
#include <exception>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "dem/model.hpp"

namespace ryudo::dem {
namespace detail {

constexpr int kBlock = 64;  // pairs per block: fixed, so any thread split computes the same blocks
constexpr double kInf = std::numeric_limits<double>::infinity();

inline std::uint64_t key_of(int a, int b) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) | static_cast<std::uint32_t>(b);
}

inline std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x0000ffff;
  v = (v | (v << 8)) & 0x00ff00ff;
  v = (v | (v << 4)) & 0x0f0f0f0f;
  v = (v | (v << 2)) & 0x33333333;
  v = (v | (v << 1)) & 0x55555555;
  return v;
}
inline std::uint32_t morton(std::uint32_t cx, std::uint32_t cy) { return spread_bits(cx) | (spread_bits(cy) << 1); }

template <class Law>
struct Saved {
  std::uint64_t key;
  typename Law::State st;
  double fb0;
  double mr;  // rolling moment on the lower-id disc (0 without rolling resistance)
};

// One contact array per law kind.
template <class Law>
struct Group {
  using LawT = Law;
  using Params = typename Law::Params;
  using Coef = typename Law::Coef;
  using State = typename Law::State;
  std::vector<Params> params;  // table indexed by the material-pair entry
  // disc-disc candidate pairs
  std::vector<int> pi, pj;
  std::vector<Coef> coef;
  std::vector<State> st;
  std::vector<double> fn, ft, fb0;
  // disc-wall candidates
  std::vector<int> wi, ww;
  std::vector<Coef> wcoef;
  std::vector<State> wst;
  std::vector<double> wfn, wft, wfb0;
  // rolling resistance, parallel to pi / wi: k_r = k_t Rbar^2 (N m/rad per metre), cap factor
  // mu_r Rbar (m; |M_r| <= cap * F_n), and the state M_r (N m/m, the moment on disc i; committed
  // with the contact state, carried across rebuilds in Saved::mr)
  bool rolling = false;  // some contact of this group has mu_r > 0 (else the passes skip it)
  bool rolling_effective = false;  // effective-stress laws: cap and k_r scaled by r (set by the step from Impl)
  bool rolling_iwan = false;       // effective-stress laws, shaking: k_r from the Iwan stiffness (likewise)
  std::vector<double> rkr, rcap, mr;
  std::vector<double> wrkr, wrcap, wmr;
  // periodic boundary in x: the image shift of each candidate pair (x_i - x_j + psh = the pair's
  // centre-line x), parallel to pi; empty when the model is not periodic
  std::vector<double> psh;
  // carried state across rebuilds
  std::vector<Saved<Law>> saved, wsaved;
  void clear_lists() {
    pi.clear(); pj.clear(); coef.clear(); st.clear(); fn.clear(); ft.clear(); fb0.clear(); psh.clear();
    wi.clear(); ww.clear(); wcoef.clear(); wst.clear(); wfn.clear(); wft.clear(); wfb0.clear();
    rkr.clear(); rcap.clear(); mr.clear(); wrkr.clear(); wrcap.clear(); wmr.clear();
  }
};

template <class Law>
const Saved<Law>* find_saved(const std::vector<Saved<Law>>& v, std::uint64_t key) {
  auto it = std::lower_bound(v.begin(), v.end(), key, [](const Saved<Law>& s, std::uint64_t k) { return s.key < k; });
  return (it != v.end() && it->key == key) ? &*it : nullptr;
}

// Bonds (Model::bond_pairs): their own arrays, in creation order (never reordered), between stable
// disc ids; slots refreshed at every neighbour-list rebuild. State per bond: fn (normal force on i
// along n, compression > 0, tension < 0), fs (shear force on i along perp(n)), mom (moment on i),
// broken, e_break (strain energy released when it broke).
struct Bonds {
  std::vector<int> id_i, id_j;               // stable disc ids, id_i < id_j
  std::vector<int> si, sj;                   // slots (refreshed at each rebuild)
  std::vector<double> kn, ks, km;            // kbar_n A, kbar_s A (N/m per metre), kbar_n I (N m/rad per metre)
  std::vector<double> area, inertia, rb;     // A = 2 Rb (m^2 per metre), I = (2 Rb)^3 / 12 (m^4 per metre), Rb (m)
  std::vector<double> tensile, shear;        // strengths (Pa); infinity: unbreakable
  std::vector<double> fn, fs, mom, e_break;  // state (committed each step)
  std::vector<std::uint8_t> broken;
  std::vector<std::uint64_t> keys;           // sorted key_of(id_i, id_j) of every bond (intact or not)
  // per-step outputs: force on i (on j: minus), torque added to i and to j
  std::vector<double> ofx, ofy, oti, otj;
  std::vector<int> csr_begin, csr;           // per-disc gather for threads: (bond << 1) | role
  std::size_t size() const { return id_i.size(); }
};

// A contact state whose closed-form Iwan keeps its turning points past the first four in a pooled
// overflow block (contact::ClosedStatePooled).
template <class S>
concept PooledState = requires(S s) { s.es.iwan.ovf; };

// The overflow blocks of the model's pooled states: one arena per thread of the step, so that a
// thread's pass takes blocks from its own free list (the step sets contact::overflow_arena for each
// thread, ArenaScope). The free lists are refilled at every neighbour-list rebuild (sweep_overflow):
// a block stays with its contact while the stack holds more than 4 points; a stack back at 4 or
// fewer gives its block back there; the free blocks are shared out evenly between the threads. The
// pass gives a block back as well, into its thread's free list, once a contact's step is final and
// leaves the stack at 4 points or fewer, or its history is deleted (contact::ClosedStatePooled::shed,
// forget); so between rebuilds the blocks held are the stacks past 4 points. A pass allocates only
// when its thread's free list is empty (a new chunk: the warm-up); a give-back never allocates: a
// thread's list holds at most the blocks that existed when the threads' contacts were last dealt
// out (its share of the free ones and those its contacts hold) plus its own arena's new chunks, so
// every list is reserved to the model's total block count at each step() call and at each sweep
// (ready, reserve_free), and a new chunk adds its blocks to its own list's capacity
// (OverflowArena::grow). When the blocks held fall below half of those allocated (a transient of deep
// stacks has passed: the start of the shake), the sweep moves the held blocks into the first chunks
// and frees the others (Impl::compact_overflow). A copy of the pool is empty: Model's copy gives the
// copied states blocks of their own (Impl::rehome_overflow).
struct OverflowPool {
  std::vector<std::unique_ptr<contact::OverflowArena>> arenas;  // per thread; stable addresses
  std::uint64_t epoch = 0;                                      // the last sweep's mark
  std::vector<contact::TurningOverflow*> scratch;               // the sweep's free blocks
  std::vector<contact::TurningOverflow**> holders;              // the sweep's held blocks (the states' pointers)
  std::size_t moved = 0;                                        // held blocks the sweeps have moved (compact_overflow)
  OverflowPool() = default;
  OverflowPool(const OverflowPool&) {}
  OverflowPool& operator=(const OverflowPool&) {
    arenas.clear();
    epoch = 0;
    moved = 0;
    return *this;
  }
  OverflowPool(OverflowPool&&) noexcept = default;
  OverflowPool& operator=(OverflowPool&&) noexcept = default;
  // arenas for threads 0 ... nt − 1 (serially, before the threads use them)
  void ensure(int nt) {
    while (static_cast<int>(arenas.size()) < nt) arenas.push_back(std::make_unique<contact::OverflowArena>());
  }
  contact::OverflowArena* arena(int t) { return arenas[static_cast<std::size_t>(t)].get(); }
  // every arena's free list can take every block of the model (capacity only; serially)
  void reserve_free() {
    const std::size_t n = blocks();
    for (auto& a : arenas) a->reserve_free(n);
  }
  // arenas for threads 0 ... nt − 1, their free lists reserved (before a step's threads use them); thread 0's
  contact::OverflowArena* ready(int nt) {
    ensure(nt);
    reserve_free();
    return arena(0);
  }
  // put() calls of every arena that enlarged a free list (0 unless a capacity above falls short)
  std::size_t put_reallocations() const {
    std::size_t n = 0;
    for (const auto& a : arenas) n += a->put_reallocations();
    return n;
  }
  std::size_t blocks() const {
    std::size_t n = 0;
    for (const auto& a : arenas) n += a->blocks();
    return n;
  }
};

// contact::overflow_arena set to `a` for this scope (restored after it).
using ArenaScope = contact::OverflowArenaScope;

struct LawRef {
  int kind = -1;
  int index = -1;
};

// The disc state one pair reads, packed into one cache line so a pair touches two lines.
struct alignas(64) DiscPack {
  double x, y, vx, vy, w, r, pad0, pad1;
};

}  // namespace detail

using namespace detail;

template <class List>
struct GroupTuple;
template <class... L>
struct GroupTuple<LawList<L...>> {
  using type = std::tuple<Group<L>...>;
};

struct Model::Impl {
  // one contact group per law of LawTypes, in LawKind order
  GroupTuple<LawTypes>::type groups;
  template <class F>
  void for_groups(F&& f) { std::apply([&](auto&... g) { (f(g), ...); }, groups); }
  template <class F>
  void for_groups(F&& f) const { std::apply([&](const auto&... g) { (f(g), ...); }, groups); }
  template <class F>
  void for_es_groups(F&& f) {
    for_groups([&](auto& g) { if constexpr (is_effective_stress<typename std::decay_t<decltype(g)>::LawT>::value) f(g); });
  }
  template <class F>
  void for_es_groups(F&& f) const {
    for_groups([&](const auto& g) { if constexpr (is_effective_stress<typename std::decay_t<decltype(g)>::LawT>::value) f(g); });
  }
  // f(group of law kind k)
  template <class F>
  void with_kind(int k, F&& f) {
    int i = 0;
    for_groups([&](auto& g) { if (i++ == k) f(g); });
  }
  // f(k, group) for each group, k its kind
  template <class F>
  void for_groups_indexed(F&& f) {
    int i = 0;
    for_groups([&](auto& g) { f(i++, g); });
  }
  Bonds bonds;
  OverflowPool ovf;  // the closed form's pooled turning points
  // After the fill of a rebuild (one thread): every block a pooled state of the lists holds with more
  // than 4 points is marked, the other states' blocks are let go, and the unmarked blocks become the
  // free lists of threads 0 ... nt − 1, evenly. The carried states are dead by then (cleared here).
  void sweep_overflow(int nt);
  void compact_overflow();  // part of sweep_overflow: frees the chunks a transient of deep stacks left
  // After a copy of the Impl (Model's copy): each pooled state holding a block gets a block of this
  // pool with the same points (thread 0's arena); the carried states are cleared.
  void rehome_overflow();
  // energy accounting (set_energy_tracking): cumulative J/m, and per-block partial sums for the
  // deterministic reduction of the parallel step (3 per pair/wall block: slider, dashpot, rolling;
  // 1 per disc chunk: local damping)
  bool energy_on = false;
  double e_slider = 0, e_dashpot = 0, e_rolling = 0, e_damp = 0;
  std::vector<double> eblk, wblk, dchunk;
  bool shaking = false;          // store_fb0() called: effective-stress laws active
  std::vector<double> disc_ru;   // per stable id: u/sigma_ini at the last list build (formed())

  std::map<std::pair<int, int>, LawParams> laws;
  std::optional<LawParams> default_law;
  std::vector<LawRef> table;  // nmat x nmat
  std::map<std::pair<int, int>, double> rolling;  // mu_r per material pair (set_rolling_friction)
  double default_rolling = 0;
  std::vector<double> roll_table;  // nmat x nmat: mu_r
  std::vector<double> kt_table;    // nmat x nmat: tangential stiffness of the pair's law (k_r = k_t Rbar^2)
  int nmat = 0;
  bool laws_dirty = true, list_dirty = true, forces_valid = false, dt_ready = false;
  // a disc's position or velocity set from outside the step (a hook): the packed copies are stale
  bool pack_dirty = true;
  // grid
  std::vector<int> cell_begin, cell_end;
  std::vector<std::pair<std::uint32_t, int>> order;
  // CSR for the parallel gather: entries are (global pair index << 1) | role (0: as i, 1: as j)
  std::vector<int> csr_begin, csr, wcsr_begin, wcsr;
  std::vector<double> pfx, pfy, pti, ptj, wfx, wfy, wtq, wpow;
  // The parallel step's split for split_nt threads over split_n discs (StepKernels::build_split, from
  // the lists and the CSR): thread t kick-drifts and finalizes the disc chunks [chunk_split[t],
  // chunk_split[t+1]) and runs, in group k, the pair blocks [pair_split[k (nt+1) + t], ... + t + 1)
  // and the wall blocks [wall_split[...]) whose first discs are its own (the lists are in disc order).
  // A disc whose every pair and wall contribution comes from its own thread's blocks (and that has no
  // bond) is interior: that thread adds the contributions to the disc's totals block by block, in
  // pair order, as the serial scatter does; the others (boundary[boundary_begin[t] ...]) are gathered
  // from the output slots after the passes. split_nt = 0: no split (the plain gather of every disc).
  int split_nt = 0;
  std::size_t split_n = 0;
  bool split_on = true;  // Model::set_parallel_split
  std::vector<int> chunk_split, pair_split, wall_split, boundary, boundary_begin;
  std::vector<std::uint8_t> interior;
  std::vector<double> thread_max;
  // the rebuild's per-thread scratch (StepKernels::rebuild_search/place/fill): candidates by
  // [thread * kLawKinds + law kind], each thread's first index in each group's lists
  // ([kind * (nt + 1) + thread]), whether its contacts have rolling resistance, its error
  struct PairCand { int i, j, law; double sh; };
  struct WallCand { int i, wk, law; };
  std::vector<std::vector<PairCand>> rb_pairs;
  std::vector<std::vector<WallCand>> rb_walls;
  std::vector<std::size_t> rb_poff, rb_woff;
  std::vector<std::uint8_t> rb_rolling;
  std::vector<std::exception_ptr> rb_err;
  std::vector<double> rb_wall_box;  // per wall: x0, x1, y0, y1 widened by R_max + skin
  // the carry-over's (key, candidate index | flip) lists by [thread * kLawKinds + law kind]
  // (StepKernels::save_scan; save_sort merges each group's into thread 0's entry and sorts it)
  std::vector<std::vector<std::pair<std::uint64_t, std::uint32_t>>> rb_order;
  std::vector<std::pair<std::uint64_t, std::uint32_t>> carry_order;  // save_sort's scratch (walls)
  std::vector<DiscPack> pack;
  std::vector<Vec2> wall_disp_since;  // per group, since the last rebuild
  double per_x0 = 0, per_L = 0;       // periodic boundary in x: [per_x0, per_x0 + per_L), per_L = 0: off
  bool rolling_effective = false;     // Model::set_rolling_cap_rule(effective)
  bool rolling_iwan = false;          // Model::set_rolling_stiffness(iwan)
  double max_overlap_excess = -kInf;
  int offenders = 0;

  LawRef law_for(int a, int b) const { return table[static_cast<std::size_t>(a) * nmat + b]; }
  double mu_r_for(int a, int b) const { return roll_table[static_cast<std::size_t>(a) * nmat + b]; }
  double kt_for(int a, int b) const { return kt_table[static_cast<std::size_t>(a) * nmat + b]; }
};

}  // namespace ryudo::dem
