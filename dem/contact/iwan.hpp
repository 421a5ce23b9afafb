#pragma once
// Iwan parallel (spring–slider) shear models on the hyperbolic skeleton, as pure contact-law pieces.
//
// Equations (theory.md §1; paper eq. (1)):
//   skeleton        f(γ) = G0 γ / (1 + |γ|/γ_r),   γ_r = τ_max / G0                    [Pa]
//   Masing branch   T(γ) = T_0 + 2 f((γ − γ_0)/2) after a reversal at (γ_0, T_0)
//   energies        W = ∫ T dγ (shear work), W_d (slider slip work, ≥ 0, non-decreasing),
//                   E_e = W − W_d (stored elastic energy); all per unit volume [J/m³ = Pa]
//
// Two models, same interface (Params constant and validated once; State trivially copyable and
// fixed size; a pure `step(params, committed, kinematics, dt) -> Result{T, dW, dWd, trial}`, and
// `commit(State&, const Trial&)` that the loop calls once per step; `advanced()` = step + commit):
//   * IwanClosed      exact closed-form hyperbolic Masing model with a turning-point stack
//                     (theory.md §1.5); O(1) per step, one skeleton evaluation (Hyperbola::terms) per step. Stack:
//                     kTurningPoints points at most; on overflow the innermost pair is dropped and
//                     counted in State::drops. Its Trial is a delta (scalars + at most one new
//                     turning point), committed with `commit(state, trial)`. IwanClosed holds the
//                     stack inline; IwanClosedPooled (the DEM's) holds 4 points inline and the rest in
//                     a pooled overflow block, with the same arithmetic bit for bit.
//   * IwanDiscreteT<Cap>  M ≤ Cap Jenkins elements (linear spring G_i in series with a Coulomb
//                     slider τ_y,i) fitted to the hyperbola by interpolation at log-spaced
//                     breakpoints (theory.md §1.2, eq. (1) Δτ = ΔG·γ). IwanDiscrete = Cap 50.
//
// Kinematics: the engineering shear-strain increment Δγ of the step (theory.md eq. (7):
// Δγ = Δu^s / d_c). The models are rate independent; `dt` is accepted for the common contract.
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>
#include <type_traits>

#include "core/error.hpp"

namespace ryudo::dem::contact {

// The hyperbolic skeleton and its integrals (theory.md §1.5), x = |a|/γ_r, c = G0 γ_r²:
//   f(a) = G0 a/(1+x),  F(a) = ∫₀^a f = c[x − ln(1+x)],  D(a) = 2F − a f = c[2x − 2ln(1+x) − x²/(1+x)].
struct Hyperbola {
  double G0 = 0;       // small-strain shear modulus [Pa]
  double tau_max = 0;  // asymptotic strength [Pa]
  double gamma_r = 0;  // reference strain τ_max/G0 [-]
  double c = 0;        // G0 γ_r² [Pa]
  double inv_gamma_r = 0;  // 1/γ_r

  static Hyperbola make(double G0, double tau_max) {
    if (!(G0 > 0) || !std::isfinite(G0))
      throw InputError("", "iwan.G0", "G0 = " + std::to_string(G0) + " Pa", "a finite value > 0");
    if (!(tau_max > 0) || !std::isfinite(tau_max))
      throw InputError("", "iwan.tau_max", "tau_max = " + std::to_string(tau_max) + " Pa",
                       "a finite value > 0");
    Hyperbola h;
    h.G0 = G0;
    h.tau_max = tau_max;
    h.gamma_r = tau_max / G0;
    h.c = G0 * h.gamma_r * h.gamma_r;
    h.inv_gamma_r = 1.0 / h.gamma_r;
    return h;
  }
  double f(double a) const { return G0 * a / (1.0 + std::fabs(a) / gamma_r); }
  // Inverse of the skeleton for |T| < τ_max.
  double f_inverse(double T) const { return T / (G0 * (1.0 - std::fabs(T) / tau_max)); }

  struct Eval {
    double f, F, D;
  };
  // f(a), F(a), D(|a|) from skeleton_terms(|a|/γ_r) below: two divisions, no library call.
  Eval eval(double a) const {
    const double x = std::fabs(a) * inv_gamma_r;
    const Terms q = terms(x);
    return {G0 * a * q.inv1, c * q.g, c * q.d};
  }

  // For x ≥ 0: inv1 = 1/(1+x), g = x − ln(1+x) = F/c, d = 2g − x²/(1+x) = D/c, each to a few ulp
  // relative for every x (g ~ x²/2 and d ~ x³/3 as x → 0, where x − log1p(x) and 2x − 2 log1p(x) −
  // x²/(1+x) lose all their digits: relative error ~1e-16/x², so 1e-4 at x = 1e-6). Branch-free, so
  // it inlines and the contacts of a block overlap.
  //   1 + x = 2^k (1 + y), 1 + y ∈ [√2/2, √2) (k from the exponent of u = fl(1 + x));
  //   ln(1+x) = k ln 2 + ln(1+y) + e/u, e = x − (u − 1) the rounding of u (exact; 0 for k = 0,
  //   where y = x itself);
  //   ln(1+y) = 2 atanh t = 2t + 2t³ P(t²), t = y/(2+y) ∈ [−0.172, 0.172], P(z) = Σ z^j/(2j+3)
  //   (10 terms: the remainder is below 1e-17 of ln(1+y));
  //   k = 0: x − 2t = t x exactly, so g = t x − 2t³P and d = t x²/(1+x) − 4t³P, with no
  //   cancellation (g ≈ x²/2 − x³/3, d ≈ x³/2 − x³/6); k ≥ 1 (x ≥ √2 − 1): g = x − ln(1+x),
  //   d = 2g − x²/(1+x) (cancellation at most 10x there).
  struct Terms {
    double inv1, g, d;
  };
  static Terms terms(double x) {
    constexpr std::uint64_t kOneBits = 0x3ff0000000000000ULL;        // 1.0
    constexpr std::uint64_t kSqrtHalfBits = 0x3fe6a09e667f3bcdULL;   // √2/2
    constexpr double kLn2 = 0.69314718055994530942;
    const double u = 1.0 + x;
    // u's bits shifted so that the exponent field counts from √2/2: k = floor(log2(u/(√2/2)))
    const std::uint64_t bs = std::bit_cast<std::uint64_t>(u) + (kOneBits - kSqrtHalfBits);
    const int k = static_cast<int>(bs >> 52) - 1023;
    const double m = std::bit_cast<double>((bs & 0x000fffffffffffffULL) + kSqrtHalfBits);  // u / 2^k
    const bool k0 = k == 0;
    const double y = k0 ? x : m - 1.0;          // exact (Sterbenz)
    const double e = k0 ? 0.0 : x - (u - 1.0);  // exact
    const double t = y / (2.0 + y);
    const double inv1 = 1.0 / u;
    const double z = t * t;
    double P = 1.0 / 21;
    P = P * z + 1.0 / 19;
    P = P * z + 1.0 / 17;
    P = P * z + 1.0 / 15;
    P = P * z + 1.0 / 13;
    P = P * z + 1.0 / 11;
    P = P * z + 1.0 / 9;
    P = P * z + 1.0 / 7;
    P = P * z + 1.0 / 5;
    P = P * z + 1.0 / 3;
    const double t3P = t * z * P;
    const double l = static_cast<double>(k) * kLn2 + (2.0 * t + (2.0 * t3P + e * inv1));
    const double g_big = x - l;
    const double g = k0 ? t * x - 2.0 * t3P : g_big;
    const double d = k0 ? t * x * x * inv1 - 4.0 * t3P : 2.0 * g_big - x * x * inv1;
    return {inv1, g, d};
  }
  // Hysteretic damping of a symmetric Masing loop of amplitude γ_a (theory.md §1.3).
  static double masing_damping(double x) {
    constexpr double pi = 3.14159265358979323846;
    return (4.0 / pi) * (1.0 + 1.0 / x) * (1.0 - std::log1p(x) / x) - 2.0 / pi;
  }
};

struct IwanKinematics {
  double dgamma = 0;  // engineering shear-strain increment of this step [-]
};

// ---------------------------------------------------------------------------------------------
// The closed form's turning-point stack: kClosedTurningPoints points at most (a full stack drops its
// innermost pair). Two storages of the same stack, the same arithmetic (IwanClosedT below):
//   ClosedStateInline  every point inline in the state (576 B): a value type, for drivers and tests;
//   ClosedStatePooled  the first kClosedInlinePoints points inline and the rest in an overflow block
//                      (TurningOverflow) that the state points to, taken from an OverflowArena when a
//                      reversal pushes point kClosedInlinePoints (136 B a state): the DEM's contact
//                      states, where a stack holds 2-3 points on average and more than 4 in one
//                      contact in seven (docs/dem.md, Session 17).
// A pooled state's copy shares its overflow block: only one copy may be stepped (the DEM carries a
// state from list to list, never keeps two live copies; Model's copy gives the copy its own blocks).
inline constexpr int kClosedTurningPoints = 32;
inline constexpr int kClosedInlinePoints = 4;

struct TurningPoint {
  double gamma, T;
};

// The points kClosedInlinePoints ... kClosedTurningPoints − 1 of one pooled state; mark: the owner's
// sweep epoch (OverflowPool in dem/model_impl.hpp), 0 while in a free list or just handed out.
struct TurningOverflow {
  TurningPoint p[kClosedTurningPoints - kClosedInlinePoints];
  std::uint64_t mark = 0;
};

// Overflow blocks of one thread: a free list over chunks that never move (a block's address is
// stable while the arena lives). get() hands out a zeroed block; it allocates only when the free
// list is empty (a new chunk, half the arena's size or 64 blocks). Not thread-safe: one arena a thread.
// put() never allocates while the free list's capacity covers every block that can come back to it:
// grow() adds the new chunk's blocks to the capacity, and the owner reserves each thread's list to
// the model's total block count whenever blocks can change threads (Model::Impl's OverflowPool).
class OverflowArena {
 public:
  TurningOverflow* get() {
    if (free_.empty()) grow();
    TurningOverflow* b = free_.back();
    free_.pop_back();
    *b = TurningOverflow{};
    return b;
  }
  std::size_t blocks() const { return total_; }
  std::size_t chunks() const { return chunks_.size(); }
  // every block of the arena, in chunk order (the owner's sweep)
  template <class F>
  void for_blocks(F&& f) {
    for (auto& c : chunks_)
      for (std::size_t k = 0; k < c.n; ++k) f(&c.b[k]);
  }
  // b back into this arena's free list (a block the DEM's pass lets go: ClosedStatePooled::shed); b may come from
  // another thread's arena (the owner's sweep rebuilds every free list from its own chunks)
  void put(TurningOverflow* b) {
    if (free_.size() == free_.capacity()) [[unlikely]]
      ++reallocations_;  // the push_back below allocates: never while the owner's capacity holds
    free_.push_back(b);
  }
  std::vector<TurningOverflow*>& free_list() { return free_; }
  const std::vector<TurningOverflow*>& free_list() const { return free_; }
  // the free list can take n blocks without allocating (capacity only: its order and contents unchanged)
  void reserve_free(std::size_t n) { free_.reserve(n); }
  // put() calls that had to enlarge the free list (a heap allocation where the pass must not allocate)
  std::size_t put_reallocations() const { return reallocations_; }
  // chunk k: its first block and its block count (the owner's sweep)
  TurningOverflow* chunk_begin(std::size_t k) const { return chunks_[k].b.get(); }
  std::size_t chunk_blocks(std::size_t k) const { return chunks_[k].n; }
  // frees chunks k, k + 1, ... (the owner's sweep, once no state holds a block of theirs and no free list names one)
  void release_from(std::size_t k) {
    for (std::size_t c = k; c < chunks_.size(); ++c) total_ -= chunks_[c].n;
    chunks_.resize(k < chunks_.size() ? k : chunks_.size());
  }

 private:
  struct Chunk {
    std::unique_ptr<TurningOverflow[]> b;
    std::size_t n;
  };
  void grow() {
    const std::size_t n = total_ / 2 > 64 ? total_ / 2 : 64;
    chunks_.push_back({std::make_unique<TurningOverflow[]>(n), n});
    TurningOverflow* b = chunks_.back().b.get();
    free_.reserve(free_.capacity() + n);  // room for every block of the new chunk to come back as well
    for (std::size_t k = n; k-- > 0;) free_.push_back(&b[k]);
    total_ += n;
  }
  std::vector<Chunk> chunks_;
  std::vector<TurningOverflow*> free_;
  std::size_t total_ = 0;
  std::size_t reallocations_ = 0;
};

// The arena this thread's pooled states take their overflow blocks from (the DEM step sets it for
// each thread, dem::ArenaScope); none set: a per-thread arena that lives as long as the thread.
inline thread_local OverflowArena* overflow_arena = nullptr;
// overflow_arena set to `a` for this scope and restored after it, also when an exception leaves the scope (the DEM
// step's threads, a test's arena on the stack)
struct OverflowArenaScope {
  OverflowArena* prev;
  explicit OverflowArenaScope(OverflowArena* a) : prev(overflow_arena) { overflow_arena = a; }
  ~OverflowArenaScope() { overflow_arena = prev; }
  OverflowArenaScope(const OverflowArenaScope&) = delete;
  OverflowArenaScope& operator=(const OverflowArenaScope&) = delete;
};
inline TurningOverflow* new_overflow() {
  OverflowArena* a = overflow_arena;
  if (!a) {
    static thread_local OverflowArena fallback;
    a = &fallback;
  }
  return a->get();
}
// Gives b back to the arena set for this thread (the DEM step's, dem::ArenaScope); true if it did. Without one (a
// state stepped outside a model's step: drivers, tests) the block is kept: the fallback arena above must not take in a
// model's blocks, which that model's sweep would also hand out.
inline bool give_back_overflow(TurningOverflow* b) {
  OverflowArena* a = overflow_arena;
  if (!a) return false;
  a->put(b);
  return true;
}

// at(i): point i < n; peek(i): any i < kClosedTurningPoints (a pooled state without a block reads
// {0, 0} above its inline points, what a fresh block holds); slot(i): point i to write (a pooled
// state takes a block for i ≥ kClosedInlinePoints).
struct ClosedStateInline {
  double gamma = 0;     // current strain
  double T = 0;         // current Iwan stress [Pa]
  double W = 0;         // cumulative shear work [J/m³]
  double Wd = 0;        // cumulative dissipated energy [J/m³]
  double F_branch = 0;  // F(a) at the current position on the current branch (cache)
  double D_branch = 0;  // D(|a|) likewise
  std::int32_t n = 0;   // turning points on the stack
  std::int32_t dir = 0; // direction of the last step: +1, −1, 0 (none yet)
  std::uint32_t drops = 0;  // turning-point pairs dropped on stack overflow
  std::uint32_t pad_ = 0;   // explicit padding (always 0; see PoreState::pad_)
  TurningPoint stack[kClosedTurningPoints];
  double stored_energy() const { return W - Wd; }
  const TurningPoint& at(int i) const { return stack[i]; }
  TurningPoint peek(int i) const { return stack[i]; }
  TurningPoint& slot(int i) { return stack[i]; }
};

struct ClosedStatePooled {
  double gamma = 0;     // as ClosedStateInline
  double T = 0;
  double W = 0;
  double Wd = 0;
  double F_branch = 0;
  double D_branch = 0;
  std::int32_t n = 0;
  std::int32_t dir = 0;
  std::uint32_t drops = 0;
  std::uint32_t pad_ = 0;
  TurningPoint stack[kClosedInlinePoints];  // points 0 ... kClosedInlinePoints − 1
  TurningOverflow* ovf = nullptr;           // the rest; set whenever n > kClosedInlinePoints
  double stored_energy() const { return W - Wd; }
  const TurningPoint& at(int i) const { return i < kClosedInlinePoints ? stack[i] : ovf->p[i - kClosedInlinePoints]; }
  TurningPoint peek(int i) const {
    if (i < kClosedInlinePoints) return stack[i];
    return ovf ? ovf->p[i - kClosedInlinePoints] : TurningPoint{0.0, 0.0};
  }
  TurningPoint& slot(int i) {
    if (i < kClosedInlinePoints) return stack[i];
    if (!ovf) ovf = new_overflow();
    return ovf->p[i - kClosedInlinePoints];
  }
  // A step that is final (committed, not to be taken back) and leaves the stack inline again (n ≤ kClosedInlinePoints)
  // gives the block back (give_back_overflow; outside a model's step it is kept). Only the entries above n go with it,
  // which no step reads (at(i) for i < n); peek() then reads {0, 0} above the inline points, what a fresh block holds.
  void shed() {
    if (ovf && n <= kClosedInlinePoints && give_back_overflow(ovf)) ovf = nullptr;
  }
  // the state is about to be deleted (the contact's history): its block goes back as well
  void forget() {
    if (ovf && give_back_overflow(ovf)) ovf = nullptr;
  }
};

// shed() / forget() of a state that has them (the pooled one); a no-op for every other Iwan state
template <class S>
inline void shed_overflow(S& s) {
  if constexpr (requires { s.shed(); }) s.shed();
}
template <class S>
inline void forget_overflow(S& s) {
  if constexpr (requires { s.forget(); }) s.forget();
}

// The trial state as a delta on the committed one: the scalars, and at most one turning point
// pushed this step (every other stack entry of the trial is a committed entry). This keeps a
// step's memory traffic O(1) instead of copying the whole stack.
struct ClosedTrial {
  double gamma, T, W, Wd, F_branch, D_branch;
  std::int32_t n, dir;
  std::uint32_t drops;
  std::int32_t new_index;  // stack index of the point pushed this step, −1 if none
  TurningPoint new_point;
};

// Closed-form hyperbolic Masing model with a turning-point stack (theory.md §1.5), on either storage.
template <class StateT>
struct IwanClosedT {
  static constexpr int kTurningPoints = kClosedTurningPoints;
  static constexpr bool kClosedForm = true;
  static constexpr const char* name = "closed";

  using Params = Hyperbola;
  using TurningPoint = contact::TurningPoint;
  using State = StateT;
  using Kinematics = IwanKinematics;
  using Trial = ClosedTrial;
  struct Result {
    double T;    // Iwan stress after the step [Pa]
    double dW;   // shear work increment [J/m³]
    double dWd;  // dissipated energy increment [J/m³], ≥ 0
    Trial trial;
  };

  static void commit(State& s, const Trial& t) {
    s.gamma = t.gamma;
    s.T = t.T;
    s.W = t.W;
    s.Wd = t.Wd;
    s.F_branch = t.F_branch;
    s.D_branch = t.D_branch;
    s.n = t.n;
    s.dir = t.dir;
    s.drops = t.drops;
    if (t.new_index >= 0) s.slot(t.new_index) = t.new_point;
    shed_overflow(s);  // a commit is final (undo() is one too: the state it restores is the committed one)
  }

  // Moves the trial along the branch that starts at `top` (nullptr: the skeleton, along which |γ|
  // increases) to strain g2, with no closure in between. TS: Trial, or State (step_commit).
  template <class TS>
  static void advance(const Params& p, TS& t, const TurningPoint* top, double g2, double& dW, double& dWd) {
    if (!top) {
      const Hyperbola::Eval e = p.eval(g2);
      dW += e.F - t.F_branch;
      dWd += e.D - t.D_branch;
      t.T = e.f;
      t.F_branch = e.F;
      t.D_branch = e.D;
    } else {  // Masing branch: ΔW = T_0 Δγ + 4ΔF(a), ΔW_d = 2ΔD(|a|), a = (γ − γ_0)/2
      const Hyperbola::Eval e = p.eval(0.5 * (g2 - top->gamma));
      dW += top->T * (g2 - t.gamma) + 4.0 * (e.F - t.F_branch);
      dWd += 2.0 * (e.D - t.D_branch);
      t.T = top->T + 2.0 * e.f;
      t.F_branch = e.F;
      t.D_branch = e.D;
    }
    t.gamma = g2;
  }

  static Result step(const Params& p, const State& s, const Kinematics& k, double /*dt*/ = 0) {
    Result r{s.T, 0.0, 0.0, {s.gamma, s.T, s.W, s.Wd, s.F_branch, s.D_branch, s.n, s.dir, s.drops, -1, {0.0, 0.0}}};
    Trial& t = r.trial;
    const double dg = k.dgamma;
    if (dg == 0.0) return r;
    auto point = [&](int i) -> const TurningPoint* { return i == t.new_index ? &t.new_point : &s.at(i); };
    const int d = dg > 0 ? 1 : -1;
    if (t.dir != 0 && d != t.dir) {  // reversal: push the current point
      if (t.n == kTurningPoints) {   // full: drop the innermost unclosed pair
        t.n -= 2;
        ++t.drops;
      }
      t.new_index = t.n++;
      t.new_point = {t.gamma, t.T};
      t.F_branch = 0.0;
      t.D_branch = 0.0;
    }
    t.dir = d;
    const double target = t.gamma + dg;
    double dW = 0.0, dWd = 0.0;
    for (;;) {
      if (t.n > 0) {
        // Closure strain: the mirror point on the skeleton for the first reversal, else the
        // previous reversal point (Masing memory rules 3 and 4). A loop that returns exactly to
        // its closure strain is popped there (`>=`), so a periodic strain history keeps a bounded
        // stack; T and the energies are the same as with theory.md's strict `>`.
        const double gc = t.n == 1 ? -point(0)->gamma : point(t.n - 2)->gamma;
        if (d * (target - gc) >= 0.0 && d * (gc - t.gamma) >= 0.0) {
          advance(p, t, point(t.n - 1), gc, dW, dWd);
          t.n -= t.n == 1 ? 1 : 2;
          if (t.new_index >= t.n) t.new_index = -1;
          // Re-enter the continuing branch at γc.
          const TurningPoint* top = t.n > 0 ? point(t.n - 1) : nullptr;
          const Hyperbola::Eval e = p.eval(top ? 0.5 * (t.gamma - top->gamma) : t.gamma);
          t.F_branch = e.F;
          t.D_branch = e.D;
          t.T = top ? top->T + 2.0 * e.f : e.f;
          continue;
        }
      }
      advance(p, t, t.n > 0 ? point(t.n - 1) : nullptr, target, dW, dWd);
      break;
    }
    t.W += dW;
    t.Wd += dWd;
    r.T = t.T;
    r.dW = dW;
    r.dWd = dWd;
    return r;
  }

  // step + commit (for drivers and tests).
  static State advanced(const Params& p, State s, const Kinematics& k) {
    commit(s, step(p, s, k).trial);
    return s;
  }

  // commit(s, step(p, s, {dg}).trial) done in place, bit for bit (the same operations in the same
  // order, every byte of the state the same, the stack entries above n included): the DEM loop's
  // committing pass, which saves the trial's copies. dW, dWd: the step's energy increments.
  // A pooled state keeps its overflow block here even if the stack falls back inline: the step may
  // still be taken back (undo_point's record restores points past the fourth); the caller sheds it
  // once the step is final (EffectiveStressShear::iwan_commit, slip_pore_commit).
  static void step_commit(const Params& p, State& s, double dg, double& dW_out, double& dWd_out) {
    dW_out = 0.0;
    dWd_out = 0.0;
    if (dg == 0.0) return;
    const int d = dg > 0 ? 1 : -1;
    int pushed = -1;  // the stack index written this step (step(): Trial::new_index)
    TurningPoint under{0.0, 0.0};  // what it held, put back if the point is popped again (commit skips it)
    if (s.dir != 0 && d != s.dir) {
      if (s.n == kTurningPoints) {
        s.n -= 2;
        ++s.drops;
      }
      pushed = s.n++;
      TurningPoint& e = s.slot(pushed);
      under = e;
      e = {s.gamma, s.T};
      s.F_branch = 0.0;
      s.D_branch = 0.0;
    }
    s.dir = d;
    const double target = s.gamma + dg;
    double dW = 0.0, dWd = 0.0;
    for (;;) {
      if (s.n > 0) {
        const double gc = s.n == 1 ? -s.at(0).gamma : s.at(s.n - 2).gamma;
        if (d * (target - gc) >= 0.0 && d * (gc - s.gamma) >= 0.0) {
          advance(p, s, &s.at(s.n - 1), gc, dW, dWd);
          s.n -= s.n == 1 ? 1 : 2;
          if (pushed >= s.n) {
            s.slot(pushed) = under;
            pushed = -1;
          }
          const TurningPoint* top = s.n > 0 ? &s.at(s.n - 1) : nullptr;
          const Hyperbola::Eval e = p.eval(top ? 0.5 * (s.gamma - top->gamma) : s.gamma);
          s.F_branch = e.F;
          s.D_branch = e.D;
          s.T = top ? top->T + 2.0 * e.f : e.f;
          continue;
        }
      }
      advance(p, s, s.n > 0 ? &s.at(s.n - 1) : nullptr, target, dW, dWd);
      break;
    }
    s.W += dW;
    s.Wd += dWd;
    dW_out = dW;
    dWd_out = dWd;
  }

  // What step_commit(p, s, dg, ...) overwrites, so that the step can be taken back bit for bit (the slip_area form's shear
  // cap restarts the step from the committed state): the scalars, and the stack entry a reversal pushes into (step_commit
  // writes no other entry: the push, and the entry put back if the point is popped again).
  // It has a Trial's shape (new_index: the stack entry saved, −1 if the step pushes none), so taking the step back is a
  // commit() of it.
  using Undo = Trial;
  static Undo undo_point(const State& s, double dg) {
    Undo u{s.gamma, s.T, s.W, s.Wd, s.F_branch, s.D_branch, s.n, s.dir, s.drops, -1, {0.0, 0.0}};
    if (dg != 0.0 && s.dir != 0 && (dg > 0 ? 1 : -1) != s.dir) {
      u.new_index = s.n == kTurningPoints ? s.n - 2 : s.n;
      u.new_point = s.peek(u.new_index);
    }
    return u;
  }
  static void undo(State& s, const Undo& u) { commit(s, u); }

  // Virgin state at strain g0 on the skeleton with zero energies (a static initial shear).
  static State virgin_at(const Params& p, double g0) {
    State s;
    if (g0 != 0.0) s = advanced(p, s, {g0});
    s.W = s.Wd = 0.0;
    return s;
  }
};

// ---------------------------------------------------------------------------------------------
// Discrete Iwan model: M ≤ Cap Jenkins elements in parallel (theory.md §1.1–1.2).
enum class IwanScaling {
  none,       // interpolate the hyperbola at the breakpoints (recommended)
  exact_G0,   // multiply all G_i, τ_y,i by (1 + γ_1/γ_r) so that Σ G_i = G0 exactly
  tau_max,    // multiply all G_i, τ_y,i so that Σ τ_y,i = τ_max
};

template <int Cap>
struct IwanDiscreteT {
  static_assert(Cap >= 2, "at least two elements");
  static constexpr int kCapacity = Cap;
  static constexpr bool kClosedForm = false;
  static constexpr const char* name = "discrete";

  struct Params {
    Hyperbola skeleton;  // the target backbone
    int M = 0;
    double G[Cap] = {};      // element spring moduli [Pa]
    double tau_y[Cap] = {};  // element slider strengths [Pa]

    // Breakpoints γ_j log-spaced from g1_over_gr·γ_r to gM_over_gr·γ_r; interpolation of the
    // hyperbola: S_j = [f(γ_j) − f(γ_{j−1})]/(γ_j − γ_{j−1}), G_j = S_j − S_{j+1}, τ_y,j = G_j γ_j.
    static Params make(double G0, double tau_max, int M = Cap < 50 ? Cap : 50, double g1_over_gr = 1e-2,
                       double gM_over_gr = 1e2, IwanScaling scaling = IwanScaling::none) {
      Params p;
      p.skeleton = Hyperbola::make(G0, tau_max);
      if (M < 2 || M > Cap)
        throw InputError("", "iwan_elements", "M = " + std::to_string(M),
                         "2 ≤ M ≤ " + std::to_string(Cap));
      if (!(g1_over_gr > 0) || !(gM_over_gr > g1_over_gr))
        throw InputError("", "iwan breakpoints",
                         "γ_1/γ_r = " + std::to_string(g1_over_gr) + ", γ_M/γ_r = " + std::to_string(gM_over_gr),
                         "0 < γ_1 < γ_M");
      p.M = M;
      const double gr = p.skeleton.gamma_r;
      double g[Cap], S[Cap + 1];
      const double q = std::pow(gM_over_gr / g1_over_gr, 1.0 / (M - 1));
      for (int j = 0; j < M; ++j) g[j] = gr * g1_over_gr * std::pow(q, j);
      g[M - 1] = gr * gM_over_gr;
      double g_prev = 0.0, f_prev = 0.0;
      for (int j = 0; j < M; ++j) {
        const double fj = p.skeleton.f(g[j]);
        S[j] = (fj - f_prev) / (g[j] - g_prev);
        g_prev = g[j];
        f_prev = fj;
      }
      S[M] = 0.0;
      double sum_ty = 0.0;
      for (int j = 0; j < M; ++j) {
        p.G[j] = S[j] - S[j + 1];
        p.tau_y[j] = p.G[j] * g[j];
        sum_ty += p.tau_y[j];
      }
      double scale = 1.0;
      if (scaling == IwanScaling::exact_G0) scale = 1.0 + g1_over_gr;
      if (scaling == IwanScaling::tau_max) scale = tau_max / sum_ty;
      for (int j = 0; j < M; ++j) {
        p.G[j] *= scale;
        p.tau_y[j] *= scale;
      }
      return p;
    }
    double small_strain_modulus() const {
      double s = 0;
      for (int j = 0; j < M; ++j) s += G[j];
      return s;
    }
    double strength() const {
      double s = 0;
      for (int j = 0; j < M; ++j) s += tau_y[j];
      return s;
    }
  };

  struct State {
    double tau[Cap] = {};  // element stresses τ_i [Pa]
    double gamma = 0;      // current strain
    double T = 0;          // Σ τ_i [Pa]
    double W = 0;          // cumulative shear work, integrated element by element [J/m³]
    double Wd = 0;         // cumulative slider slip work [J/m³]
    std::uint32_t drops = 0;  // always 0 (same fields as the closed form's State for reporting)
    std::uint32_t pad_ = 0;   // explicit padding (always 0; see PoreState::pad_)
    double stored_energy_elements(const Params& p) const {
      double e = 0;
      for (int i = 0; i < p.M; ++i) e += tau[i] * tau[i] / (2.0 * p.G[i]);
      return e;
    }
    double stored_energy() const { return W - Wd; }
  };
  using Kinematics = IwanKinematics;
  using Trial = State;  // every element may change: the trial is a whole state
  struct Result {
    double T, dW, dWd;
    Trial trial;
  };
  static void commit(State& s, const Trial& t) { s = t; }
  static State advanced(const Params& p, const State& s, const Kinematics& k) { return step(p, s, k).trial; }

  // Exact for any step (the strain changes monotonically within it): the committed state advanced
  // on a copy (the trial), by the body of step_commit.
  static Result step(const Params& p, const State& committed, const Kinematics& k, double /*dt*/ = 0) {
    Result r{committed.T, 0.0, 0.0, committed};
    step_commit(p, r.trial, k.dgamma, r.dW, r.dWd);
    r.T = r.trial.T;  // = committed.T when dgamma = 0
    return r;
  }

  // The step written into s: commit(s, step(p, s, {dg}).trial) in place (step() runs this body on a
  // copy). dW, dWd: the step's energy increments.
  static void step_commit(const Params& p, State& s, double dg, double& dW_out, double& dWd_out) {
    dW_out = 0.0;
    dWd_out = 0.0;
    if (dg == 0.0) return;
    double T = 0.0, dW = 0.0, dWd = 0.0;
    for (int i = 0; i < p.M; ++i) {
      const double Gi = p.G[i], ty = p.tau_y[i], t0 = s.tau[i];
      const double trial = t0 + Gi * dg;
      if (std::fabs(trial) > ty) {
        const double slip = (std::fabs(trial) - ty) / Gi;  // slider travel this step
        dWd += ty * slip;
        dW += (ty * ty - t0 * t0) / (2.0 * Gi) + ty * slip;  // elastic part, then sliding at τ_y
        s.tau[i] = trial > 0 ? ty : -ty;
      } else {
        dW += 0.5 * (t0 + trial) * dg;
        s.tau[i] = trial;
      }
      T += s.tau[i];
    }
    s.gamma += dg;
    s.T = T;
    s.W += dW;
    s.Wd += dWd;
    dW_out = dW;
    dWd_out = dWd;
  }

  static State virgin_at(const Params& p, double g0) {
    State s;
    if (g0 != 0.0) s = advanced(p, s, {g0});
    s.W = s.Wd = 0.0;
    return s;
  }
};

using IwanDiscrete = IwanDiscreteT<50>;
using IwanClosed = IwanClosedT<ClosedStateInline>;        // every point inline (drivers, tests)
using IwanClosedPooled = IwanClosedT<ClosedStatePooled>;  // the DEM's contact states

static_assert(std::is_trivially_copyable_v<IwanClosed::State>);
static_assert(std::is_trivially_copyable_v<IwanClosedPooled::State>);
static_assert(std::is_trivially_copyable_v<IwanDiscrete::State>);
// no implicit padding (checkpoints store the states' bytes)
static_assert(sizeof(IwanClosed::State) == 6 * 8 + 4 * 4 + IwanClosed::kTurningPoints * 16);
static_assert(sizeof(IwanClosedPooled::State) == 6 * 8 + 4 * 4 + kClosedInlinePoints * 16 + 8);
static_assert(sizeof(IwanDiscrete::State) == (IwanDiscrete::kCapacity + 4) * 8 + 2 * 4);

}  // namespace ryudo::dem::contact
