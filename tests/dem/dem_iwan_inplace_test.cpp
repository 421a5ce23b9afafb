// The DEM loop's committing pass updates an effective-stress contact in place
// (EffectiveStressShear::step_commit, IwanClosed/IwanDiscrete::step_commit): it must give, bit for
// bit, the shear force and every byte of the state that step() followed by commit() gives. Checked
// on random strain histories with reversals (the closed form's turning-point stack filled past its
// 32 points, so pairs are dropped, and loops closed), a varying normal force, for the sand, clay
// and dry laws and every option that changes the update path; shear_update = slip_area on the closed form goes through
// the staged pass's in-place pair (slip_iwan_commit, slip_pore_commit; with the shear cap binding: the step taken back
// and cut at the cap), on the discrete form through step() + commit(). The pooled stack runs with an overflow arena set,
// as in the DEM's step, so a step that is final and leaves the stack inline gives its block back (ClosedStatePooled::shed)
// on both paths: after every step a pooled state holds a block exactly when its stack has more than 4 points.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <variant>
#include <vector>

#include "dem/laws.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

struct Tally {
  long steps = 0, mismatches = 0, reversals = 0, drops = 0, closures = 0, slip_capped = 0, over_inline = 0;
  long sheds = 0, block_mismatches = 0;  // pooled: blocks given back; states whose block ≠ (n > 4) after a step
  std::uint64_t hash = 1469598103934665603ULL;  // FNV-1a of every step's F^s, T, u and stack depth
  void add(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t k = 0; k < n; ++k) hash = (hash ^ c[k]) * 1099511628211ULL;
  }
  double u_max = 0;
};

// the closed form's stack depth and dropped pairs (the discrete model has no stack)
template <class St>
int stack_n(const St& s) {
  if constexpr (requires { s.iwan.n; }) return s.iwan.n; else return 0;
}
// a pooled state's overflow block (false for every other storage)
template <class St>
bool has_block(const St& s) {
  if constexpr (requires { s.iwan.ovf; }) return s.iwan.ovf != nullptr; else return false;
}
template <class St>
constexpr bool pooled() {
  return requires(St s) { s.iwan.ovf; };
}
template <class St>
long stack_drops(const St& s) {
  if constexpr (requires { s.iwan.n; }) return s.iwan.drops; else return 0;
}

// every field (bit for bit; padding bytes are not compared)
template <class T>
bool eq(const T& x, const T& y) { return std::memcmp(&x, &y, sizeof x) == 0; }
bool same(const contact::PoreState& a, const contact::PoreState& b) {
  return eq(a.W, b.W) && eq(a.Wd, b.Wd) && eq(a.u, b.u) && eq(a.Fb0, b.Fb0) && eq(a.sigma_ini, b.sigma_ini) &&
         eq(a.gamma_ref, b.gamma_ref) && eq(a.active, b.active) && eq(a.Fs, b.Fs) && eq(a.S, b.S) && eq(a.form, b.form) &&
         eq(a.Ev_ref, b.Ev_ref);
}
// the closed form on either storage (inline; pooled: the points past the fourth in an overflow block, {0, 0} without one)
template <class IS>
  requires requires(IS s) { s.peek(0); }
bool same(const IS& a, const IS& b) {
  bool ok = eq(a.gamma, b.gamma) && eq(a.T, b.T) && eq(a.W, b.W) && eq(a.Wd, b.Wd) && eq(a.F_branch, b.F_branch) &&
            eq(a.D_branch, b.D_branch) && eq(a.n, b.n) && eq(a.dir, b.dir) && eq(a.drops, b.drops);
  for (int i = 0; i < contact::kClosedTurningPoints; ++i) {  // the entries above n too
    const contact::TurningPoint p = a.peek(i), q = b.peek(i);
    ok = ok && eq(p.gamma, q.gamma) && eq(p.T, q.T);
  }
  return ok;
}
bool same(const contact::IwanDiscrete::State& a, const contact::IwanDiscrete::State& b) {
  bool ok = eq(a.gamma, b.gamma) && eq(a.T, b.T) && eq(a.W, b.W) && eq(a.Wd, b.Wd) && eq(a.drops, b.drops);
  for (int i = 0; i < contact::IwanDiscrete::kCapacity; ++i) ok = ok && eq(a.tau[i], b.tau[i]);
  return ok;
}
template <class St>
  requires requires(St s) { s.pore; }
bool same(const St& a, const St& b) { return same(a.pore, b.pore) && same(a.iwan, b.iwan); }

// S: the shear law (the DEM's, IwanClosedLaw::Shear on the pooled stack, or contact::SandClosed on the inline one)
template <class S>
void run(const typename S::Params& E, std::uint64_t seed, Tally& t) {
  struct {
    const typename S::Params& es;
  } P{E};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double sig = P.es.pore.sigma_ini, gr = S::skeleton(P.es).gamma_r;
  for (int c = 0; c < 24; ++c) {
    const double Fb0 = sig * (0.05 + 0.3 * U(rng));
    const double Fs0 = (U(rng) - 0.5) * 0.6 * Fb0 * S::skeleton(P.es).tau_max / sig;
    typename S::State a = S::initial(P.es, Fb0, Fs0, sig), b = a;
    // strain: nested cycles of shrinking amplitude (fills the stack), random bursts, pauses
    double amp = (0.3 + 3.0 * U(rng)) * gr, phase = 0, dir = 1;
    for (int k = 0; k < 1500; ++k) {
      double dg;
      const double q = U(rng);
      if (q < 0.05) dg = 0.0;
      else if (q < 0.15) dg = (U(rng) - 0.5) * 0.4 * amp;
      else {
        phase += 0.35 + 0.3 * U(rng);
        if (phase > 1) { phase = 0; dir = -dir; amp *= 0.8; if (amp < 1e-6 * gr) amp = (0.3 + 3.0 * U(rng)) * gr; }
        dg = dir * amp * 0.3;
      }
      const double Fn = Fb0 * (0.5 + U(rng)) * (U(rng) < 0.03 ? 0.0 : 1.0);
      const typename S::Kinematics kin{dg, Fn, 0.6};
      const int n0 = stack_n(a);
      const bool had = has_block(b);
      const auto r = S::step(P.es, a, kin, 1e-4);
      S::commit(a, r.trial);
      const double Fs = S::step_commit(P.es, b, kin);
      ++t.steps;
      if (r.capped && P.es.pore.shear_update == contact::ShearUpdate::slip_area) ++t.slip_capped;
      if (!same(a, b) || std::memcmp(&r.Fs, &Fs, sizeof Fs) != 0) {
        if (t.mismatches++ == 0) std::printf("first mismatch: variant seed %llu contact %d step %d: Fs %.17g vs %.17g\n",
                                             static_cast<unsigned long long>(seed), c, k, r.Fs, Fs);
      }
      const int n1 = stack_n(a);
      if constexpr (pooled<typename S::State>()) {
        const bool past = n1 > contact::kClosedInlinePoints;
        t.block_mismatches += (has_block(a) != past) + (has_block(b) != past);
        t.sheds += had && !has_block(b);
      }
      t.add(&r.Fs, sizeof r.Fs);
      t.add(&a.iwan.T, sizeof a.iwan.T);
      t.add(&a.pore.u, sizeof a.pore.u);
      t.add(&n1, sizeof n1);
      if (n1 > contact::kClosedInlinePoints) ++t.over_inline;
      if (n1 > n0) ++t.reversals;
      if (n1 < n0) ++t.closures;
      t.u_max = std::max(t.u_max, a.pore.u / sig);
    }
    t.drops += stack_drops(a);
  }
}

}  // namespace

TEST_CASE("iwan in-place commit equals step + commit bit for bit", "[dem][iwan]") {
  const std::map<std::string, double> base = {{"kn_N_per_m", 5e8}, {"friction_deg", 35.0}, {"G_Pa", 5e7},
                                              {"K_Pa", 1.2e8},     {"tau_max_Pa", 4e4},    {"sigma_ini_Pa", 8e4},
                                              {"alpha", 0.3},      {"beta", 0.8},          {"iwan_elements", 12}};
  struct Variant {
    const char* law;
    std::map<std::string, std::string> opt;
    std::map<std::string, double> extra;
  };
  const std::vector<Variant> variants = {
      {"iwan_sand", {}, {}},
      {"iwan_sand", {}, {{"gamma_tv", 0.0}}},
      {"iwan_sand", {{"energy", "scaled"}, {"negative_u", "true"}}, {{"r_min", 0.05}}},
      {"iwan_sand", {{"shear_update", "total"}, {"contact_area", "initial"}}, {}},
      {"iwan_sand", {{"shear_update", "total"}, {"shear_cap", "false"}, {"eq10_energy", "nonnegative"}}, {}},
      {"iwan_sand", {{"contact_area", "initial"}, {"shear_cap", "false"}}, {{"beta", 3.0}}},
      {"iwan_clay", {}, {}},
      {"iwan_clay", {{"clay_area", "paper"}, {"shear_update", "total"}}, {}},
      {"iwan_dry", {}, {}},
      {"iwan_sand", {{"shear_update", "slip_area"}}, {}},
      {"iwan_sand", {{"shear_update", "slip_area"}}, {{"tan_phi_max", 0.15}, {"gamma_tv", 0.0}}},  // the cap binds
      {"iwan_sand", {{"shear_update", "slip_area"}, {"energy", "scaled"}, {"contact_area", "initial"}}, {{"tan_phi_max", 0.2}}},
      {"iwan_clay", {{"shear_update", "slip_area"}}, {{"tan_phi_max", 0.15}}},
      {"iwan_dry", {{"shear_update", "slip_area"}}, {{"tan_phi_max", 0.15}}},
  };
  Tally closed, inline_stack, discrete;
  contact::OverflowArena arena;  // the pooled states' blocks come from, and go back to, this arena (the DEM step's way)
  // set for the loop only, and unset when the loop is left by a failed REQUIRE or an exception too: the arena lives on
  // this stack, and a later test case in the process must not give blocks back to it
  std::optional<contact::OverflowArenaScope> arena_scope(std::in_place, &arena);
  std::uint64_t seed = 11;
  for (const auto& v : variants) {
    for (const char* kind : {"closed", "discrete"}) {
      auto values = base;
      for (const auto& [k, x] : v.extra) values[k] = x;
      if (std::string(kind) == "closed") values.erase("iwan_elements");
      auto opt = v.opt;
      opt["iwan"] = kind;
      // the in-place commit (iwan_commit, pore_commit) is the path of the total and incremental forms, so the variants
      // without a form name that one; the default slip_area commits in place through slip_iwan_commit and
      // slip_pore_commit on the closed form and through step() on the discrete (potential: step()), the variants that
      // name it
      if (!opt.count("shear_update")) opt["shear_update"] = "incremental";
      const LawParams lp = make_law(v.law, values, opt);
      if (const auto* p = std::get_if<IwanClosedLaw::Params>(&lp)) {
        run<IwanClosedLaw::Shear>(p->es, ++seed, closed);
        run<contact::SandClosed>(p->es, seed, inline_stack);  // the same histories on the inline stack
      }
      if (const auto* p = std::get_if<IwanDiscreteLaw::Params>(&lp)) run<IwanDiscreteLaw::Shear>(p->es, ++seed, discrete);
    }
  }
  std::printf("in-place commit, closed form (pooled stack, the DEM's): %ld steps, %ld mismatches (reversals %ld, loop "
              "closures %ld, dropped pairs %ld, steps ending with more than 4 points %ld, max u/sigma_ini %.3f, slip_area "
              "steps at the shear cap %ld)\n",
              closed.steps, closed.mismatches, closed.reversals, closed.closures, closed.drops, closed.over_inline,
              closed.u_max, closed.slip_capped);
  arena_scope.reset();
  REQUIRE(contact::overflow_arena == nullptr);
  std::printf("pooled stack: %ld blocks given back, %zu blocks in the arena, %ld states whose block does not match n > 4\n",
              closed.sheds, arena.blocks(), closed.block_mismatches);
  std::printf("in-place commit, closed form (inline stack): %ld steps, %ld mismatches (dropped pairs %ld)\n",
              inline_stack.steps, inline_stack.mismatches, inline_stack.drops);
  std::printf("in-place commit, discrete: %ld steps, %ld mismatches (max u/sigma_ini %.3f)\n", discrete.steps,
              discrete.mismatches, discrete.u_max);
  CHECK(closed.mismatches == 0);
  CHECK(inline_stack.mismatches == 0);
  CHECK(closed.over_inline > 10000);  // the overflow block is exercised
  CHECK(closed.sheds > 1000);          // and given back
  CHECK(closed.block_mismatches == 0);
  CHECK(inline_stack.steps == closed.steps);
  CHECK(inline_stack.hash == closed.hash);  // the two storages give the same forces, stresses and pore pressures
  CHECK(discrete.mismatches == 0);
  // the histories exercise what the in-place path handles differently
  CHECK(closed.reversals > 1000);
  CHECK(closed.closures > 100);
  CHECK(closed.drops > 0);
  CHECK(closed.u_max > 0.2);
  CHECK(closed.slip_capped > 1000);  // slip_area's cap (the step taken back and cut) is exercised
}
