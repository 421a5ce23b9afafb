#pragma once
// Effective-stress contact laws (iwan_sand, iwan_clay, iwan_dry) for the DEM contact loop.
// Normal force: the linear no-tension spring F^n = max(0, K_n delta). Shear force:
//   before Model::store_fb0() (static stage): the linear tangential spring k_t with a Coulomb
//     slider mu = tan(friction_deg), exactly as LinearLaw without damping;
//   after store_fb0(): contact::EffectiveStressShear<Iwan> (docs/effective-stress.md) driven by
//     dgamma = du^s / d_c, du^s = v_t . t dt along t = perp(n) = (-n_y, n_x), d_c = centre
//     distance (2R for a wall contact); the force on disc i is -F^s t.
// The shear scalar along perp(n) is the same seen from (i, j) and (j, i) (both n and t flip), so
// flipping a state negates only the static-stage spring vector.
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "dem/contact/pore.hpp"
#include "dem/tangential.hpp"

namespace ryudo::dem {

template <class IwanT>
struct EffectiveStressLaw {
  using Iwan = IwanT;
  using Shear = contact::EffectiveStressShear<IwanT>;
  static constexpr bool kEffectiveStress = true;
  static constexpr const char* kind_name =
      IwanT::kClosedForm ? "iwan (closed form)" : "iwan (discrete)";
  struct Params {
    typename Shear::Params es;
    double kn = 0, kt = 0, mu = 0;  // static stage (mu = tan friction_deg)
    void validate(const std::string& where) const;
    double k_max() const { return kn > kt ? kn : kt; }
  };
  struct Coef {
    int law = 0;            // index into the group's Params table
    std::int32_t shaking = 0;  // 1 after store_fb0()
    double kn = 0, kt = 0, mu = 0;
    double ru_mean = 0;     // mean u/sigma_ini of the two discs at the last list build (formed())
  };
  struct State {
    double sx = 0, sy = 0;  // static-stage tangential spring elongation (m)
    std::int32_t mode = 0;  // 0: static stage or not yet formed; 1: effective-stress state valid
    std::int32_t pad_ = 0;  // explicit padding (always 0; see contact::PoreState::pad_)
    typename Shear::State es{};
    State flipped() const {
      State s = *this;
      s.sx = -sx;
      s.sy = -sy;
      return s;
    }
    bool active() const { return mode != 0 || sx != 0.0 || sy != 0.0; }
  };
  static Coef coef(const Params& p, double /*meff*/) { return {0, 0, p.kn, p.kt, p.mu, 0.0}; }

  // The Iwan first-branch shear stiffness dF^s/du^s = S kappa G0 / d_c of a shaking contact at
  // normal force fn after this step's eval (S of eq. (5): F^n/sigma_ini with contact_area = current,
  // F_b0/sigma_ini with initial, 1 m for the paper's clay area; a contact forming in an uncommitted
  // evaluation takes F_b0 = F^n and the law's sigma_ini, as formed() does). Without r: the caller
  // scales it (the rolling spring under the effective rule).
  static double iwan_stiffness(const Params& P, const State& s, double fn, double dc) {
    const auto& pp = P.es.pore;
    const double sig = s.mode != 0 ? s.es.pore.sigma_ini : pp.sigma_ini;
    double S;
    if (pp.law == contact::PoreLaw::clay && pp.clay_area == contact::ClayArea::paper) S = 1.0;
    else if (pp.contact_area == contact::ContactArea::current || s.mode == 0) S = (fn > 0.0 ? fn : 0.0) / sig;
    else S = s.es.pore.Fb0 / sig;
    return S * Shear::skeleton(P.es).G0 / dc;
  }

  // One contact update. `s` is the committed state; with `commit` it is replaced by the new one.
  // dc: strain length (m). Outputs as LinearLaw::eval. Returns the u/sigma_ini of the contact.
  // The pieces of eval() that the staged committing pass (kernels.hpp) calls one at a time for a
  // contact on its fast path (staged(): shaking, with a valid effective-stress state).
  // shear_update = potential / slip_area (pore.form ≠ 0) is not on this path (the Iwan step is cut at the shear cap;
  // potential's normal force has the term ∂Ψ/∂δ_n): potential takes eval(), slip_area staged_slip() below.
  static bool staged(const Coef& c, const State& s) { return c.shaking && s.mode != 0 && s.es.pore.form == 0; }
  // shear_update = slip_area on the closed form, shaking with a valid (seated) state: the staged pass runs eval()'s body in
  // place in two stages (Shear::slip_iwan_commit, then Shear::slip_pore_commit), bit for bit eval()'s.
  static constexpr bool kStagedSlip = IwanT::kClosedForm;
  static bool staged_slip(const Params& P, const Coef& c, const State& s) {
    return kStagedSlip && c.shaking && s.mode != 0 && s.es.pore.form == 1 &&
           P.es.pore.shear_update == contact::ShearUpdate::slip_area;
  }
  static double normal_force(const Coef& c, double delta) {
    const double f = c.kn * delta;
    return f > 0.0 ? f : 0.0;
  }
  static double shear_strain_increment(double nx, double ny, double vtx, double vty, double dt, double dc) {
    const double tx = -ny, ty = nx;
    return (vtx * tx + vty * ty) * dt / dc;
  }
  // The same with 1/d_c given (the staged pass: the kinematics' 1/centre distance, no division).
  static double shear_strain_increment_inv(double nx, double ny, double vtx, double vty, double dt, double inv_dc) {
    const double tx = -ny, ty = nx;
    return (vtx * tx + vty * ty) * dt * inv_dc;
  }
  // r = 1 − u/σ_ini of the contact for the rolling spring's effective rule, as the pore law computes it
  // (1 − u (1/σ_ini): Shear::pore_commit's r_out); 1 before the effective-stress state exists.
  static double rolling_r(const State& s) {
    return s.mode != 0 ? 1.0 - s.es.pore.u * (1.0 / s.es.pore.sigma_ini) : 1.0;
  }

  static inline void eval(const Params& P, const Coef& c, State& s, bool commit, double nx, double ny,
                          double delta, double vtx, double vty, double dt, double dc, double& fn, double& ftx,
                          double& fty) {
    const double f = normal_force(c, delta);
    if (!c.shaking) {  // LinearLaw without damping, term by term
      const CoulombSpring t = coulomb_spring(s.sx, s.sy, nx, ny, vtx, vty, dt, c.kt, c.mu * f);
      if (commit) { s.sx = t.sx; s.sy = t.sy; }
      fn = f; ftx = t.tx; fty = t.ty;
      return;
    }
    const double tx = -ny, ty = nx;
    const double dgamma = shear_strain_increment(nx, ny, vtx, vty, dt, dc);
    if (Shear::state_form(P.es)) {
      // potential: the tangential energy Ψ = S r d_c E depends on δ_n through S = F^n/σ_ini, so the normal force takes
      // ∂Ψ/∂δ_n (docs/effective-stress.md §10.15), from the state after the step, no tension; slip_area: no normal term
      typename Shear::State fresh;
      const typename Shear::State* from = &s.es;
      if (s.mode == 0) {
        fresh = Shear::formed(P.es, f, c.ru_mean, P.es.pore.sigma_ini);
        from = &fresh;
      }
      const typename Shear::Result R = Shear::step(P.es, *from, {dgamma, f, dc}, dt);
      if (commit) {
        if (s.mode == 0) s.es = fresh;
        Shear::commit(s.es, R.trial);
        s.mode = 1;
      }
      const double fnt = f + Shear::normal_term(P.es, R.trial.pore, R.trial.iwan, c.kn, dc);
      fn = fnt > 0.0 ? fnt : 0.0; ftx = -R.Fs * tx; fty = -R.Fs * ty;
      return;
    }
    if (s.mode == 0) {
      // formed while shaking: F_b0 = F^n now, u from the discs' mean ratio, virgin Iwan
      typename Shear::State fresh = Shear::formed(P.es, f, c.ru_mean, P.es.pore.sigma_ini);
      double Fs;
      if (commit) {
        s.es = fresh;
        Fs = Shear::step_commit(P.es, s.es, {dgamma, f, dc});
        s.mode = 1;
      } else {
        Fs = Shear::step(P.es, fresh, {dgamma, f, dc}, dt).Fs;
      }
      fn = f; ftx = -Fs * tx; fty = -Fs * ty;
      return;
    }
    // committing: the in-place step (bit for bit step + commit, without the trial's copies)
    const double Fs = commit ? Shear::step_commit(P.es, s.es, {dgamma, f, dc}) : Shear::step(P.es, s.es, {dgamma, f, dc}, dt).Fs;
    fn = f; ftx = -Fs * tx; fty = -Fs * ty;
  }
};

// The closed form's DEM states hold 4 turning points inline and the rest in pooled overflow blocks
// (contact::ClosedStatePooled; the model's OverflowPool owns the blocks).
using IwanClosedLaw = EffectiveStressLaw<contact::IwanClosedPooled>;
using IwanDiscreteLaw = EffectiveStressLaw<contact::IwanDiscrete>;
// no implicit padding (checkpoints store the states' bytes)
static_assert(sizeof(IwanClosedLaw::State) == 3 * 8 + sizeof(contact::SandPooled::State));
static_assert(sizeof(IwanDiscreteLaw::State) == 3 * 8 + sizeof(contact::SandDiscrete::State));

template <class L, class = void>
struct is_effective_stress : std::false_type {};
template <class L>
struct is_effective_stress<L, std::void_t<decltype(L::kEffectiveStress)>> : std::true_type {};

}  // namespace ryudo::dem
