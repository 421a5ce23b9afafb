#pragma once
// Energy-based excess pore pressure and the effective-stress shear force of a contact
// (paper eqs. (2)–(11); theory.md §2.1–§2.4; the options are described in docs/effective-stress.md).
//
//   (3)  F_b = F_b0 − F_s                 effective normal force
//   (5)  F^s = (F_b/σ_ini) T = A_c r T    sand shear force, A_c = F_b0/σ_ini [m], r = 1 − u/σ_ini
//   (8)–(10)  u = K_pp [ √(2 m_v α W_d) − β E_e/σ_ini ],  clamped       excess pore pressure [Pa]
//   (11) F^s = S T                        clay (no pore pressure), S = A_c (default) or 1 m (paper)
//   dry / unsaturated sand: F^s = A_c T, u ≡ 0
// Volumetric threshold shear strain γ_tv (`gamma_tv`, default 1e-4; 0 = the paper's law as
// written): a contact builds no (positive) pore pressure until its shear strain has moved γ_tv away from its
// state at the end of the static stage (Dobry's threshold strain, Vucetic 1994: cyclic amplitudes
// below γ_tv cause no volume change). Slider work before that does not enter eq. (9); E_e stays
// the Iwan stored energy. Without it eq. (9)'s infinite slope at W_d = 0 turns round-off shear
// increments (~1e-15) of a settled, unshaken assembly into u (docs/effective-stress.md §1.1).
// The total normal force F^n = K_n u^n (the DEM's linear normal spring) is what moves the discs;
// only the shear force is reduced by the pore pressure (eqs. (2)–(4) reduce to F^n = K_n u^n).
//
// Contract with the DEM core: `EffectiveStressShear<Iwan>` has Params (constant, validated once by
// `make`), State (trivially copyable, fixed size) and a pure `step(params, committed, kinematics,
// dt) -> Result{shear force, trial state, energy increments}`; the loop commits the trial with
// `commit(state, trial)` once per step (`advanced()` = step + commit, for drivers and tests).
// Units: forces per metre of thickness [N/m], stresses and energies per volume [Pa = J/m³].
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>

#include "core/error.hpp"
#include "dem/contact/iwan.hpp"

namespace ryudo::dem::contact {

// Case-file names are given beside each option (materials.<name>.<key>).
enum class PoreLaw { sand, clay, dry };                  // law = "iwan_sand" | "iwan_clay" | "iwan_dry"
enum class MvChoice { oedometric, bulk };                // m_v = "oedometric" (1/(K+4G/3)) | "bulk" (1/K)
enum class EnergyChoice { unscaled, scaled };            // energy = "unscaled" | "scaled" (by r_prev)
enum class ClayArea { tributary, paper };                // clay_area = "tributary" (S = A_c) | "paper" (S = 1 m)
enum class NewContactRule { inherit, virgin };           // new_contact = "inherit" | "virgin"
enum class InitialShear { static_shear, virgin };        // initial_shear = "static" | "virgin"
enum class ContactArea { initial, current };             // contact_area = "initial" | "current"
// shear_update = "total" | "incremental" | "potential" | "slip_area"
enum class ShearUpdate { total, incremental, potential, slip_area };

inline const char* to_string(PoreLaw v) { return v == PoreLaw::sand ? "sand" : v == PoreLaw::clay ? "clay" : "dry"; }
inline const char* to_string(MvChoice v) { return v == MvChoice::oedometric ? "oedometric" : "bulk"; }
inline const char* to_string(EnergyChoice v) { return v == EnergyChoice::unscaled ? "unscaled" : "scaled"; }
inline const char* to_string(ClayArea v) { return v == ClayArea::tributary ? "tributary" : "paper"; }
inline const char* to_string(ContactArea v) { return v == ContactArea::initial ? "initial" : "current"; }
inline const char* to_string(ShearUpdate v) {
  return v == ShearUpdate::total         ? "total"
         : v == ShearUpdate::incremental ? "incremental"
         : v == ShearUpdate::potential   ? "potential"
                                         : "slip_area";
}

inline constexpr double kDefaultGammaTv = 1e-4;  // materials.*.gamma_tv default

struct PoreParams {
  PoreLaw law = PoreLaw::sand;
  double sigma_ini = 0;  // σ_ini, initial effective confining stress of the layer [Pa]
  double G0 = 0;         // small-strain shear modulus (for m_v) [Pa]
  double K = 0;          // bulk modulus (for m_v) [Pa]
  double K_pp = 0;       // modulus of eq. (8) [Pa] (choice 5; default K)
  double alpha = 0;      // eq. (9) contractive energy fraction [-]
  double beta = 0;       // eq. (10) dilative factor [-]
  MvChoice mv_choice = MvChoice::oedometric;  // choice 1
  EnergyChoice energy = EnergyChoice::unscaled;  // choice 3
  bool negative_u = false;  // choice 4: allow u down to −σ_ini (else u ≥ 0)
  double r_min = 0.0;       // choice 4: u ≤ (1 − r_min) σ_ini
  ClayArea clay_area = ClayArea::tributary;  // choice 10
  // Tributary area of eq. (5) (docs/effective-stress.md "Contact area"): `initial` A_c = F_b0/σ_ini
  // frozen at the end of the static stage (F_b0 = F^n at formation for a contact formed later);
  // `current` A_c = F^n/σ_ini from this step's total normal force (F_b = r F^n), so a contact's
  // shear capacity follows its normal force as Coulomb friction does. Equal while F^n = F_b0.
  ContactArea contact_area = ContactArea::current;
  // How the contact force follows eq. (5) (docs/effective-stress.md §9): `total` F^s = S r T each
  // step (the paper's form); `incremental` F^s ← F^s (r/r_prev) √(S/S_prev) + S r ΔT (§9.3), then kept within
  // S r (τ_max − |T|) of S r T (so within ±S r τ_max, and equal to S r T once T saturates) and under
  // the shear cap, the excess slipping (§9.2). Equal to `total` while S is constant and no limit
  // binds; with a varying S (contact_area = current, or the cap) the total form can return more
  // work than it took (a contact stretched at a low normal force and released at a high one), which
  // pumps energy into a settled assembly. `potential` (docs/effective-stress.md §10.15): F^s = S r T, a function of the
  // contact's state, with the shear cap acting on the Iwan strain (the excess is slip outside the Iwan, so T stays the
  // state's) and the normal force taking ∂Ψ/∂δ_n of the contact's tangential energy Ψ = S r d_c E (E the Iwan's stored
  // energy counted from its seat at the end of the static stage): every closed elastic path then does no work and the
  // force cannot drift (EffectiveStressLaw::eval adds the normal term; the contact leaves the DEM's staged fast path).
  // `slip_area` (§10.15): F^s = S r T with S a state of the contact that follows a fall of F^n/σ_ini at once (the stored
  // S r d_c E_v it releases is dissipated) and a rise only as far as this step's slider work pays for the energy the rise
  // adds (ΔS E_v ≤ S dW_d, E_v the Iwan's stored energy from its virgin state), the shear cap as slip outside the Iwan;
  // no normal term. Every step then dissipates ≥ 0 and an elastic orbit cannot pump: S settles at the orbit's least
  // F^n/σ_ini.
  ShearUpdate shear_update = ShearUpdate::slip_area;  // the default since session 15 (§10.17)
  bool shear_cap = true;    // choice 9: |F^s| ≤ F^n tan φ_max with the total normal force
  double tan_phi_max = 0;   // choice 9: tan φ_max (0 in make() → τ_max/σ_ini)
  double gamma_tv = kDefaultGammaTv;  // volumetric threshold shear strain [-] (0: none)
  // eq. (10) with E_e < 0 (docs/effective-stress.md §7.2): E_e counts from the static state, so
  // unloading a statically sheared contact makes it negative. false ("relative"): −βE_e/σ_ini as
  // computed (then positive); true ("nonnegative"): max(E_e, 0), the dilative term never raises u.
  bool ee_nonnegative = false;
  double mv = 0;            // derived: m_v [1/Pa]
  bool drained_sand = false;  // Model::set_drained(true) turned this sand law into the dry law for now

  // Validates and derives m_v. tau_max is the Iwan strength (for the default tan φ_max).
  static PoreParams make(PoreParams p, double tau_max) {
    auto bad = [](const char* key, double v, const char* expected) {
      throw InputError("", key, std::string(key) + " = " + std::to_string(v), expected);
    };
    if (!(p.sigma_ini > 0) || !std::isfinite(p.sigma_ini)) bad("sigma_ini_Pa", p.sigma_ini, "> 0");
    if (p.K_pp == 0) p.K_pp = p.K;
    if (p.law == PoreLaw::sand) {
      if (!(p.G0 > 0)) bad("G_Pa", p.G0, "> 0");
      if (!(p.K > 0)) bad("K_Pa", p.K, "> 0");
      if (!(p.K_pp > 0)) bad("K_pp_Pa", p.K_pp, "> 0");
      if (!(p.alpha >= 0) || !std::isfinite(p.alpha)) bad("alpha", p.alpha, "≥ 0");
      if (!(p.beta >= 0) || !std::isfinite(p.beta)) bad("beta", p.beta, "≥ 0");
      p.mv = p.mv_choice == MvChoice::oedometric ? 1.0 / (p.K + 4.0 * p.G0 / 3.0) : 1.0 / p.K;
    }
    if (!(p.r_min >= 0 && p.r_min < 1)) bad("r_min", p.r_min, "0 ≤ r_min < 1");
    if (!(p.gamma_tv >= 0 && p.gamma_tv < 0.1)) bad("gamma_tv", p.gamma_tv, "0 ≤ γ_tv < 0.1 (a strain, e.g. 1e-4)");
    if (p.tan_phi_max == 0) p.tan_phi_max = tau_max / p.sigma_ini;
    if (!(p.tan_phi_max > 0)) bad("tan_phi_max", p.tan_phi_max, "> 0");
    return p;
  }
  // PEC = σ_ini²/(2 α K_pp² m_v): u_n/σ_ini = √(W_d/PEC) (the GMP form, theory.md §2.1).
  double pec() const { return sigma_ini * sigma_ini / (2.0 * alpha * K_pp * K_pp * mv); }
};

// Per-contact pore-law state.
struct PoreState {
  double W = 0;          // shear work as the pore law counts it [J/m³] (choice 3)
  double Wd = 0;         // dissipated energy as the pore law counts it [J/m³]
  double u = 0;          // shear-induced excess pore pressure [Pa], clamped
  double Fb0 = 0;        // initial effective normal force F_b0 [N/m]
  double sigma_ini = 0;  // σ_ini of this contact [Pa] (the layer's, or local: choice 6)
  double gamma_ref = 0;  // Iwan strain at the end of the static stage (threshold γ_tv measured from it)
  std::int32_t active = 0;  // 1 once |γ − gamma_ref| ≥ γ_tv: slider work counts for eq. (9)
  // 0 for shear_update = total / incremental (the DEM's staged fast path); potential, slip_area: 1 seated, 2 the seat pending (the
  // first step seats the Iwan at T_0 = F^s_0/S with that step's S, so the static force is kept whatever F^n the static
  // stage's F_b0 included). Written deterministically, so a checkpoint's bytes do not depend on how a state was copied.
  std::int32_t form = 0;
  double Fs = 0;         // the contact's shear force at the last commit [N/m] (incremental; potential: F^s_0 until seated)
  double S = 0;          // the area factor S of eq. (5)/(11) at the last commit [m] (incremental; slip_area: its state)
  // F(γ_ref) − D(γ_ref) of the closed-form skeleton (0 for the discrete Iwan): the virgin branch's stored energy at the
  // seat strain [J/m³], a constant of the contact set where γ_ref is, so that slip_area's virgin-counted energy E_v
  // (EffectiveStressShear::virgin_energy_seated) needs no skeleton evaluation a step. Since DEM state version 2.
  double Ev_ref = 0;
  double area() const { return Fb0 / sigma_ini; }  // A_c [m]
  double ratio() const { return u / sigma_ini; }   // U_c/σ_ini (§2.5)
};

struct PoreUpdate {
  double u;      // clamped excess pore pressure [Pa]
  double u_raw;  // before clamping
  double eps_n;  // eq. (9) contractive strain √(2 m_v α W_d) ≥ 0
  double eps_p;  // eq. (10) dilative strain −β E_e/σ_ini ≤ 0
  PoreState trial;
};

// eqs. (8)–(10) for one step written into s, given the Iwan energy increments of the step: the one
// body of pore_step (on a copy of the committed state) and pore_step_commit (in place). Returns the
// clamped u and the terms it came from (all 0 for a law without pore pressure). inv_sig: 1/σ_ini of
// the contact (computed once per contact step by the caller; the law multiplies by it).
struct PoreTerms {
  double u = 0, u_raw = 0, eps_n = 0, eps_p = 0;
};
inline PoreTerms pore_advance(const PoreParams& p, PoreState& s, double dW, double dWd, double inv_sig) {
  PoreTerms r;
  if (p.law != PoreLaw::sand) {
    s.W += dW;
    s.Wd += dWd;
    s.u = 0;
    return r;
  }
  const double sig = s.sigma_ini;
  if (p.energy == EnergyChoice::scaled) {  // dW ← r_prev dW, dW_d ← r_prev dW_d (choice 3)
    const double r_prev = 1.0 - s.u * inv_sig;  // s.u: still the committed u
    s.W += r_prev * dW;
    s.Wd += r_prev * dWd;
  } else {
    s.W += dW;
    s.Wd += dWd;
  }
  const double Ee = s.W - s.Wd;
  r.eps_n = std::sqrt(2.0 * p.mv * p.alpha * std::max(s.Wd, 0.0));  // eq. (9)
  r.eps_p = -p.beta * (p.ee_nonnegative ? std::max(Ee, 0.0) : Ee) * inv_sig;  // eq. (10), F_b0 read as σ_ini
  r.u_raw = p.K_pp * (r.eps_n + r.eps_p);                            // eq. (8)
  const double u_hi = (1.0 - p.r_min) * sig;
  const double u_lo = p.negative_u ? -sig : 0.0;
  r.u = std::clamp(r.u_raw, u_lo, u_hi);
  s.u = r.u;
  return r;
}

// eqs. (8)–(10) for one step: the trial state and the terms.
inline PoreUpdate pore_step(const PoreParams& p, const PoreState& committed, double dW, double dWd,
                            double inv_sig) {
  PoreUpdate r{0, 0, 0, 0, committed};
  const PoreTerms t = pore_advance(p, r.trial, dW, dWd, inv_sig);
  r.u = t.u;
  r.u_raw = t.u_raw;
  r.eps_n = t.eps_n;
  r.eps_p = t.eps_p;
  return r;
}

// The same with 1/σ_ini computed here.
inline PoreUpdate pore_step(const PoreParams& p, const PoreState& committed, double dW, double dWd) {
  return pore_step(p, committed, dW, dWd, 1.0 / committed.sigma_ini);
}

// pore_step(p, s, dW, dWd, inv_sig).trial written into s; returns the clamped u.
inline double pore_step_commit(const PoreParams& p, PoreState& s, double dW, double dWd, double inv_sig) {
  return pore_advance(p, s, dW, dWd, inv_sig).u;
}

// Cumulative dissipated energy that produces pore pressure u with E_e = 0 (inverse of eq. (9)).
inline double dissipated_energy_for(const PoreParams& p, double u) {
  if (p.law != PoreLaw::sand || !(p.alpha > 0) || u <= 0) return 0.0;
  const double en = u / p.K_pp;
  return en * en / (2.0 * p.mv * p.alpha);
}

// ---------------------------------------------------------------------------------------------
// The composed shear law: Iwan shear (closed form or discrete) × sand/clay/dry pore law.
// The parameters of EffectiveStressShear<Iwan>: one type for both storages of the closed form
// (IwanClosed, IwanClosedPooled), whose Params are the same Hyperbola.
template <class IwanParams>
struct ShearParams {
  IwanParams iwan;
  PoreParams pore;
};

template <class Iwan>
struct EffectiveStressShear {
  using Params = ShearParams<typename Iwan::Params>;
  // The pore state first, then the Iwan state (whose turning-point stack comes last), so that a
  // step touches the leading cache lines only.
  struct State {
    PoreState pore;
    typename Iwan::State iwan;
  };
  struct Trial {
    PoreState pore;
    typename Iwan::Trial iwan;
  };
  struct Kinematics {
    double dgamma = 0;  // Δγ = Δu^s/d_c (eq. (7); d_c = centre distance, 2R for a wall: choice 7)
    double Fn = 0;      // total normal force F^n = K_n u^n of this step [N/m] (eq. (4))
    double dc = 0;      // strain length d_c [m] (only for the work in J/m)
  };
  struct Result {
    double Fs;          // shear force [N/m] along the contact tangent (sign of Δγ's axis)
    double T;           // Iwan stress [Pa]
    double u;           // excess pore pressure [Pa]
    double r;           // F_b/F_b0 = 1 − u/σ_ini
    double dW, dWd;     // energy increments of the pore law's accounting [J/m³]
    double dWd_J_per_m; // slider work of this contact, A_c d_c dW_d [J/m]
    bool capped;        // the shear cap (choice 9) limited F^s
    Trial trial;
  };

  static void commit(State& s, const Trial& t) {
    Iwan::commit(s.iwan, t.iwan);
    s.pore = t.pore;
  }
  static State advanced(const Params& p, State s, const Kinematics& k, double dt = 0) {
    commit(s, step(p, s, k, dt).trial);
    return s;
  }

  // Below the threshold strain: the share of this step's slider work beyond |γ − γ_ref| = γ_tv that
  // counts for eq. (9) (the step is monotonic in γ; linear share). e1, e2: |γ − γ_ref| before and after.
  static double threshold_share(const Params& p, double e1, double e2) {
    double share = 0.0;
    if (e2 >= p.pore.gamma_tv) share = e2 > e1 ? std::min(1.0, (e2 - p.pore.gamma_tv) / (e2 - e1)) : 1.0;
    return share;
  }

  // F^s after the step (eq. (5)/(11); docs/effective-stress.md §9): S the area factor, rr = 1 − u/σ_ini
  // after the step; T, T0 the Iwan stress after and before; u0, Fs0 the committed u and F^s; inv_sig
  // 1/σ_ini of the contact; Fn the total normal force. capped: a limit bound (the band or the shear cap).
  // The one body of step() and pore_commit().
  static double shear_force(const Params& p, double S, double rr, double T, double T0, double u0, double Fs0, double S0,
                            double inv_sig, double Fn, bool& capped) {
    const bool sand = p.pore.law == PoreLaw::sand;
    double Fs;
    capped = false;
    if (p.pore.shear_update == ShearUpdate::total) {
      Fs = sand ? S * rr * T : S * T;  // eq. (5) / (11)
      if (p.pore.shear_cap) {
        const double cap = std::max(Fn, 0.0) * p.pore.tan_phi_max;
        if (std::fabs(Fs) > cap) {
          Fs = std::copysign(cap, Fs);
          capped = true;
        }
      }
    } else {
      const double r_old = sand ? 1.0 - u0 * inv_sig : 1.0;
      const double r_new = sand ? rr : 1.0;
      // the committed force follows a change of S as √(S/S0): with S = F^n/σ_ini the contact is a spring of
      // stiffness k S, whose stored energy F²/(2 k S) this keeps through the change, so a change of S alone does no
      // work. Kept unscaled (F^s ← F^s + S r ΔT) it returns more work than it took over a cycle stretched at a high
      // normal force and released at a low one; scaled as S (the total form) over the opposite cycle (§9.3)
      const double area_scale = S == S0 ? 1.0 : S0 > 0.0 ? std::sqrt(S / S0) : 0.0;
      Fs = (r_old > 0.0 ? Fs0 * (r_new / r_old) : 0.0) * area_scale + S * r_new * (T - T0);
      // F^s/(S r) stays within τ_max − |T| of T (docs/effective-stress.md §9.2): free near T = 0,
      // forced to S r T as T saturates, so a sliding contact's force always opposes its slip; for
      // T ≥ 0 the band is [2T − τ_max, τ_max] ⊂ [−τ_max, τ_max] (the old limit S r τ_max).
      const double tau_max = skeleton(p).tau_max;
      const double Sr = std::max(S * r_new, 0.0);
      const double band = std::max(tau_max - std::fabs(T), 0.0);
      const double lo = Sr * (T - band), hi = Sr * (T + band);
      if (Fs < lo || Fs > hi) {
        Fs = std::clamp(Fs, lo, hi);
        capped = true;
      }
      if (p.pore.shear_cap) {
        const double lim = std::max(Fn, 0.0) * p.pore.tan_phi_max;
        if (std::fabs(Fs) > lim) {
          Fs = std::copysign(lim, Fs);
          capped = true;
        }
      }
    }
    return Fs;
  }

  // The pore law's part of step(): eqs. (8)–(10) on the Iwan step ir from the committed state, with the threshold γ_tv.
  static PoreUpdate pore_part(const Params& p, const State& committed, const typename Iwan::Result& ir, double inv_sig) {
    PoreUpdate pu;
    if (committed.pore.active || p.pore.law != PoreLaw::sand) {
      pu = pore_step(p.pore, committed.pore, ir.dW, ir.dWd, inv_sig);
    } else {
      // below the threshold strain: the part of this step's slider work beyond |γ − γ_ref| = γ_tv
      // counts (the step is monotonic in γ; linear share), the rest is stored-energy neutral
      const double e1 = std::fabs(committed.iwan.gamma - committed.pore.gamma_ref);
      const double e2 = std::fabs(ir.trial.gamma - committed.pore.gamma_ref);
      const double dWd = threshold_share(p, e1, e2) * ir.dWd;
      pu = pore_step(p.pore, committed.pore, ir.dW - (ir.dWd - dWd), dWd, inv_sig);
      pu.trial.active = e2 >= p.pore.gamma_tv ? 1 : 0;
      // nor through eq. (10): E_e counts from the static state (energies zeroed there), so
      // unloading a statically sheared contact makes it negative and −βE_e/σ_ini positive
      if (!pu.trial.active && pu.u > 0) pu.u = pu.trial.u = 0.0;
    }
    return pu;
  }

  // A_c of eq. (5) for this step (contact_area), and S (eq. (5)/(11): A_c, or 1 m for the paper's clay area).
  static double area_of(const Params& p, const State& c, double Fn, double inv_sig) {
    return p.pore.contact_area == ContactArea::current ? std::max(Fn, 0.0) * inv_sig : c.pore.area();
  }
  static double S_of(const Params& p, double A_c) {
    return p.pore.law == PoreLaw::clay && p.pore.clay_area == ClayArea::paper ? 1.0 : A_c;
  }

  // shear_update = potential (docs/effective-stress.md §10.15). The seat (form 2): the Iwan on its virgin branch at
  // T_0 = F^s_0/S with this step's S, so S T_0 is the static stage's force.
  static State seated(const Params& p, const State& c, double Fn) {
    State s = c;
    const double inv_sig = 1.0 / c.pore.sigma_ini;
    const double S = S_of(p, area_of(p, c, Fn, inv_sig));
    const Hyperbola& h = skeleton(p);
    s.iwan = typename Iwan::State{};
    if (S > 0.0 && c.pore.Fs != 0.0) {
      const double T0 = std::clamp(c.pore.Fs / S, -0.99 * h.tau_max, 0.99 * h.tau_max);
      s.iwan = Iwan::virgin_at(p.iwan, h.f_inverse(T0));
    }
    s.pore.gamma_ref = s.iwan.gamma;
    s.pore.Ev_ref = seat_energy(p, s.pore.gamma_ref);
    s.pore.form = 1;
    return s;
  }
  // The Iwan step from cs to the stress Ts (the shear cap of the potential form: the rest of the step's Δγ is slip outside
  // the Iwan). T after one step is increasing in its Δγ (reversal included) and its slope is at most G0, so the root is
  // bracketed by stepping away from dg, then found by false position (Illinois); the end returned lies on the inner side
  // (|T| ≤ |Ts|). r0: the step by dg itself (the caller's). Each trial step is kept in one of three slots (the two ends and
  // the new point), so the end returned is not stepped again: the same steps as stepping it again, one fewer a call.
  static typename Iwan::Result iwan_to_stress(const Params& p, const typename Iwan::State& cs, double dg, double Ts,
                                              const typename Iwan::Result& r0) {
    const Hyperbola& h = skeleton(p);
    typename Iwan::Result slot[3];
    int ia = 0, ib = 0;  // the slots of the ends a and b
    slot[0] = r0;
    auto f = [&](double x, int into) {
      slot[into] = Iwan::step(p.iwan, cs, {x});
      return slot[into].T - Ts;
    };
    const double sgn = Ts > 0.0 ? 1.0 : -1.0;  // f(dg) has this sign; the root lies on the other side of dg
    double xa = dg, fa = r0.T - Ts;
    const double h0 = std::fabs(fa) / h.G0;
    double xb = dg, fb = fa;
    for (double m = 1.0; m < 1e30 && fb * sgn > 0.0; m *= 2.0) {
      xb = dg - sgn * m * h0;
      ib = 1;
      fb = f(xb, ib);
    }
    const double tol = 1e-13 * h.tau_max;
    int side = 0;
    for (int it = 0; it < 200 && std::fabs(fb) > tol && xa != xb; ++it) {
      const double x = (xa * fb - xb * fa) / (fb - fa);
      if (!(x > std::min(xa, xb) && x < std::max(xa, xb))) break;
      const int ix = 3 - ia - ib;  // the free slot (ia ≠ ib here: xa ≠ xb)
      const double fx = f(x, ix);
      if (fx * fb < 0.0) {  // the root lies between x and b: a := b
        xa = xb;
        fa = fb;
        ia = ib;
        side = 0;
      } else if (side == 1) {
        fa *= 0.5;  // Illinois: the end kept twice in a row counts half
      } else {
        side = 1;
      }
      xb = x;
      fb = fx;
      ib = ix;
    }
    return fb * sgn <= 0.0 ? slot[ib] : slot[ia];  // the inner end
  }
  // ∂Ψ/∂δ_n of the potential form's tangential energy Ψ = S r d_c E (E = the Iwan's W − W_d, counted from its seat):
  // r d_c E dS/dδ_n with dS/dδ_n = k_n/σ_ini where S = F^n/σ_ini (contact_area = current), else 0. iw: the Iwan state
  // (or the closed form's trial) after the step, ps the pore state after it.
  template <class IS>
  static double normal_term(const Params& p, const PoreState& ps, const IS& iw, double kn, double dc) {
    if (p.pore.shear_update != ShearUpdate::potential || p.pore.contact_area != ContactArea::current ||
        (p.pore.law == PoreLaw::clay && p.pore.clay_area == ClayArea::paper))
      return 0.0;
    const double inv_sig = 1.0 / ps.sigma_ini;
    const double r = p.pore.law == PoreLaw::sand ? 1.0 - ps.u * inv_sig : 1.0;
    return r * dc * (iw.W - iw.Wd) * kn * inv_sig;
  }

  // The forms whose force is a function of the contact's state (potential, slip_area): eval() and step(), not the staged path.
  static bool state_form(const Params& p) {
    return p.pore.shear_update == ShearUpdate::potential || p.pore.shear_update == ShearUpdate::slip_area;
  }
  // The Iwan's stored energy counted from its virgin state (≥ 0): W − W_d from the seat plus the virgin branch's at the seat
  // strain γ_ref (the closed form), or the elements' Σ τ_i²/(2 G_i) (the discrete).
  template <class IS>
  static double virgin_energy(const Params& p, const IS& iw, double gamma_ref) {
    if constexpr (std::is_same_v<typename Iwan::Params, Hyperbola>) {
      const Hyperbola::Eval e = p.iwan.eval(gamma_ref);
      return iw.W - iw.Wd + (e.F - e.D);
    } else {
      return iw.stored_energy_elements(p.iwan);
    }
  }
  // The seat's term of virgin_energy, F(γ_ref) − D(γ_ref) (closed form; 0 for the discrete, whose E_v does not use it):
  // PoreState::Ev_ref.
  static double seat_energy(const Params& p, double gamma_ref) {
    if constexpr (std::is_same_v<typename Iwan::Params, Hyperbola>) {
      const Hyperbola::Eval e = p.iwan.eval(gamma_ref);
      return e.F - e.D;
    } else {
      return 0.0;
    }
  }
  // virgin_energy(p, iw, ps.gamma_ref) with the seat's term read from the state (ps.Ev_ref): the same operations on the
  // same values, so the same bits, without the skeleton evaluation.
  template <class IS>
  static double virgin_energy_seated(const Params& p, const IS& iw, const PoreState& ps) {
    if constexpr (std::is_same_v<typename Iwan::Params, Hyperbola>) {
      return iw.W - iw.Wd + ps.Ev_ref;
    } else {
      return iw.stored_energy_elements(p.iwan);
    }
  }
  // slip_area's S after a step with slider work dWd [J/m³] that leaves the virgin-counted stored energy Ev.
  static double slip_area_S(double S_prev, double S_target, double dWd, double Ev) {
    if (S_target <= S_prev || !(Ev > 0.0)) return S_target;
    return std::min(S_target, S_prev + S_prev * std::max(dWd, 0.0) / Ev);
  }

  static Result step_potential(const Params& p, const State& c_in, const Kinematics& k) {
    State seat;
    const State* cp = &c_in;
    if (c_in.pore.form == 2) {
      seat = seated(p, c_in, k.Fn);
      cp = &seat;
    }
    const State& c = *cp;
    return step_potential_rest(p, c, Iwan::step(p.iwan, c.iwan, {k.dgamma}), k);
  }
  // step_potential after the Iwan's step ir from the seated committed state c: S, the shear cap, the pore law, the force.
  // The staged pass (kernels.hpp) runs the Iwan step of a block's slip_area contacts first and this after it, so the
  // contacts' chains overlap; the same operations as step_potential, so the same bits.
  static Result step_potential_rest(const Params& p, const State& c, typename Iwan::Result ir, const Kinematics& k) {
    const double inv_sig = 1.0 / c.pore.sigma_ini;
    const double A_c = area_of(p, c, k.Fn, inv_sig);
    const bool slip = p.pore.shear_update == ShearUpdate::slip_area;
    const bool sand = p.pore.law == PoreLaw::sand;
    auto S_after = [&](const typename Iwan::Result& x) {
      const double S_target = S_of(p, A_c);
      if (!slip || S_target <= c.pore.S) return S_target;  // slip_area_S's fall: the virgin energy is not needed
      return slip_area_S(c.pore.S, S_target, x.dWd, virgin_energy_seated(p, x.trial, c.pore));
    };
    double S = S_after(ir);
    bool capped = false;
    const double lim = std::max(k.Fn, 0.0) * p.pore.tan_phi_max;
    if (p.pore.shear_cap) {
      const double Sr = S * (sand ? 1.0 - c.pore.u * inv_sig : 1.0);  // r of the committed state
      if (Sr > 0.0 && std::fabs(ir.T) * Sr > lim) {
        ir = iwan_to_stress(p, c.iwan, k.dgamma, std::copysign(lim / Sr, ir.T), ir);
        if (slip) S = std::min(S, S_after(ir));  // less slider work: a rise no larger (so S r T stays under the cap)
        capped = true;
      }
    }
    const PoreUpdate pu = pore_part(p, c, ir, inv_sig);
    Result r;
    r.trial.iwan = ir.trial;
    r.trial.pore = pu.trial;
    r.T = ir.T;
    r.u = pu.u;
    r.r = 1.0 - pu.u * inv_sig;
    r.dW = pu.trial.W - c.pore.W;
    r.dWd = pu.trial.Wd - c.pore.Wd;
    double Fs = (sand ? S * r.r : S) * ir.T;  // eq. (5) / (11)
    if (p.pore.shear_cap && std::fabs(Fs) > lim) {  // only where u fell this step (the cap used the committed r)
      Fs = std::copysign(lim, Fs);
      capped = true;
    }
    r.capped = capped;
    r.trial.pore.Fs = Fs;
    r.trial.pore.S = S;
    r.trial.pore.form = 1;
    r.Fs = Fs;
    r.dWd_J_per_m = A_c * k.dc * r.dWd;
    return r;
  }

  // slip_area in place (the closed form, seated: form 1): commit(s, step_potential(p, s, k).trial) bit for bit, in two
  // parts as the staged pass runs them, slip_iwan_commit (the Iwan step in place, keeping what it overwrote) and
  // slip_pore_commit (the rest of step_potential_rest on the state; where the shear cap binds, the Iwan step is taken back
  // and cut at the cap from the committed state, as step_potential_rest does). tests/dem/dem_iwan_inplace_test.cpp
  // compares them with step + commit.
  static constexpr bool kSlipInPlace = Iwan::kClosedForm;
  static bool slip_in_place(const Params& p, const State& s) {
    return kSlipInPlace && p.pore.shear_update == ShearUpdate::slip_area && s.pore.form == 1;
  }
  struct SlipCommitted {
    ClosedTrial iwan;  // IwanClosedT::Undo: the committed Iwan scalars (and the stack entry the step overwrote)
    double dW, dWd;         // the step's energy increments
  };
  static SlipCommitted slip_iwan_commit(const Params& p, State& s, double dgamma) {
    SlipCommitted c;
    c.iwan = Iwan::undo_point(s.iwan, dgamma);
    Iwan::step_commit(p.iwan, s.iwan, dgamma, c.dW, c.dWd);
    return c;
  }
  // r_out (optional): r = 1 − u/σ_ini after the step, as 1 − u (1/σ_ini) (the rolling spring's r: Law::rolling_r's value).
  static double slip_pore_commit(const Params& p, State& s, const SlipCommitted& c, double dgamma, double Fn,
                                 double* r_out = nullptr) {
    const double inv_sig = 1.0 / s.pore.sigma_ini;
    const double A_c = area_of(p, s, Fn, inv_sig);  // the pore state is still the committed one until the pore law
    const bool sand = p.pore.law == PoreLaw::sand;
    const double S_prev = s.pore.S;
    // S_after of step_potential_rest: W, Wd of the Iwan after the step (the state's, once committed)
    auto S_after = [&](double dWd_step) {
      const double S_target = S_of(p, A_c);
      if (S_target <= S_prev) return S_target;
      return slip_area_S(S_prev, S_target, dWd_step, virgin_energy_seated(p, s.iwan, s.pore));
    };
    double dW = c.dW, dWd = c.dWd;
    double S = S_after(dWd);
    const double lim = std::max(Fn, 0.0) * p.pore.tan_phi_max;
    if (p.pore.shear_cap) {
      const double Sr = S * (sand ? 1.0 - s.pore.u * inv_sig : 1.0);  // r of the committed state
      const double T1 = s.iwan.T;
      if (Sr > 0.0 && std::fabs(T1) * Sr > lim) {
        // r0 = Iwan::step(committed, dgamma), read off the state the in-place step left (step_commit is step + commit
        // bit for bit: the same scalars; the point pushed is the entry c.iwan saved, if no closure popped it again)
        typename Iwan::Result r0;
        r0.T = T1;
        r0.dW = c.dW;
        r0.dWd = c.dWd;
        const int pushed = c.iwan.new_index >= 0 && c.iwan.new_index < s.iwan.n ? c.iwan.new_index : -1;
        r0.trial = {s.iwan.gamma, s.iwan.T, s.iwan.W, s.iwan.Wd, s.iwan.F_branch, s.iwan.D_branch, s.iwan.n, s.iwan.dir,
                    s.iwan.drops, pushed, pushed >= 0 ? s.iwan.at(pushed) : TurningPoint{0.0, 0.0}};
        Iwan::undo(s.iwan, c.iwan);  // the committed Iwan state again
        const typename Iwan::Result ir = iwan_to_stress(p, s.iwan, dgamma, std::copysign(lim / Sr, T1), r0);
        Iwan::commit(s.iwan, ir.trial);
        dW = ir.dW;
        dWd = ir.dWd;
        S = std::min(S, S_after(dWd));
      }
    }
    // pore_part on the state (eqs. (8)–(10), the threshold γ_tv from the committed γ)
    double u;
    if (s.pore.active || p.pore.law != PoreLaw::sand) {
      u = pore_step_commit(p.pore, s.pore, dW, dWd, inv_sig);
    } else {
      const double e1 = std::fabs(c.iwan.gamma - s.pore.gamma_ref);
      const double e2 = std::fabs(s.iwan.gamma - s.pore.gamma_ref);
      const double dWd_c = threshold_share(p, e1, e2) * dWd;
      u = pore_step_commit(p.pore, s.pore, dW - (dWd - dWd_c), dWd_c, inv_sig);
      s.pore.active = e2 >= p.pore.gamma_tv ? 1 : 0;
      if (!s.pore.active && u > 0) u = s.pore.u = 0.0;
    }
    const double rr = 1.0 - u * inv_sig;
    if (r_out) *r_out = rr;
    double Fs = (sand ? S * rr : S) * s.iwan.T;  // eq. (5) / (11)
    if (p.pore.shear_cap && std::fabs(Fs) > lim) Fs = std::copysign(lim, Fs);
    s.pore.Fs = Fs;
    s.pore.S = S;
    s.pore.form = 1;
    shed_overflow(s.iwan);  // the step is final now (the cap's undo is behind): a stack inline again lets its block go
    return Fs;
  }

  static Result step(const Params& p, const State& committed, const Kinematics& k, double dt = 0) {
    if (state_form(p)) return step_potential(p, committed, k);
    const auto ir = Iwan::step(p.iwan, committed.iwan, {k.dgamma}, dt);
    const double inv_sig = 1.0 / committed.pore.sigma_ini;
    const PoreUpdate pu = pore_part(p, committed, ir, inv_sig);
    Result r;
    r.trial.iwan = ir.trial;
    r.trial.pore = pu.trial;
    const double A_c = area_of(p, committed, k.Fn, inv_sig);
    r.T = ir.T;
    r.u = pu.u;
    r.r = 1.0 - pu.u * inv_sig;
    r.dW = pu.trial.W - committed.pore.W;
    r.dWd = pu.trial.Wd - committed.pore.Wd;
    const double S = S_of(p, A_c);
    const double Fs = shear_force(p, S, r.r, ir.T, committed.iwan.T, committed.pore.u, committed.pore.Fs,
                                  committed.pore.S, inv_sig, k.Fn, r.capped);
    r.trial.pore.Fs = Fs;
    r.trial.pore.S = S;
    r.Fs = Fs;
    r.dWd_J_per_m = A_c * k.dc * r.dWd;
    return r;
  }

  // commit(s, step(p, s, k).trial) in place, bit for bit (the same operations in the same order,
  // every byte of the state the same); returns the shear force F^s. The DEM loop's committing pass
  // uses it in two stages, iwan_commit then pore_commit, over a block of contacts (no trial copies,
  // and the latencies of one contact's chain overlap with the next's);
  // tests/dem/dem_iwan_inplace_test.cpp compares it with step + commit.
  struct Committed {  // the committed values step() reads after the Iwan update
    double gamma0, T0, u0, Fs0;
  };
  static Committed iwan_commit(const Params& p, State& s, double dgamma, double& dW, double& dWd) {
    const Committed c{s.iwan.gamma, s.iwan.T, s.pore.u, s.pore.Fs};
    Iwan::step_commit(p.iwan, s.iwan, dgamma, dW, dWd);
    shed_overflow(s.iwan);  // the step is final (this path takes none back): a stack inline again lets its block go
    return c;
  }
  // r_out (optional): r = 1 − u/σ_ini after the step, as 1 − u (1/σ_ini) (the rolling spring's r).
  static double pore_commit(const Params& p, State& s, const Committed& c, double dW, double dWd, double Fn,
                            double* r_out = nullptr) {
    const double inv_sig = 1.0 / s.pore.sigma_ini;
    const double T = s.iwan.T;
    double u;
    if (s.pore.active || p.pore.law != PoreLaw::sand) {
      u = pore_step_commit(p.pore, s.pore, dW, dWd, inv_sig);
    } else {
      const double e1 = std::fabs(c.gamma0 - s.pore.gamma_ref);
      const double e2 = std::fabs(s.iwan.gamma - s.pore.gamma_ref);
      const double dWd_c = threshold_share(p, e1, e2) * dWd;
      u = pore_step_commit(p.pore, s.pore, dW - (dWd - dWd_c), dWd_c, inv_sig);
      s.pore.active = e2 >= p.pore.gamma_tv ? 1 : 0;
      if (!s.pore.active && u > 0) u = s.pore.u = 0.0;
    }
    const double A_c = area_of(p, s, Fn, inv_sig);
    const double rr = 1.0 - u * inv_sig;
    if (r_out) *r_out = rr;
    const double S = S_of(p, A_c);
    bool capped;
    const double Fs = shear_force(p, S, rr, T, c.T0, c.u0, c.Fs0, s.pore.S, inv_sig, Fn, capped);
    s.pore.Fs = Fs;
    s.pore.S = S;
    return Fs;
  }
  static double step_commit(const Params& p, State& s, const Kinematics& k) {
    if (state_form(p)) {  // not on the DEM's staged path (EffectiveStressLaw::staged)
      if constexpr (kSlipInPlace) {
        if (slip_in_place(p, s)) {
          const SlipCommitted c = slip_iwan_commit(p, s, k.dgamma);
          return slip_pore_commit(p, s, c, k.dgamma, k.Fn);
        }
      }
      const Result r = step(p, s, k);
      commit(s, r.trial);
      return r.Fs;
    }
    double dW, dWd;
    const Committed c = iwan_commit(p, s, k.dgamma, dW, dWd);
    return pore_commit(p, s, c, dW, dWd, k.Fn);
  }

  // Initial state at the end of the static stage (theory.md §2.3): F_b0 = F^n, A_c = F_b0/σ_ini;
  // with InitialShear::static_shear the Iwan starts at T_0 = F^s_0/A_c by a virgin loading to
  // f⁻¹(T_0) (|T_0| capped at 0.99 τ_max), then the energies are zeroed.
  static State initial(const Params& p, double Fb0, double Fs0, double sigma_ini_contact,
                       InitialShear mode = InitialShear::static_shear) {
    if (!(sigma_ini_contact > 0))
      throw InputError("", "contact sigma_ini", "σ_ini = " + std::to_string(sigma_ini_contact) + " Pa", "> 0");
    State s{};
    s.pore.Fb0 = Fb0;
    s.pore.sigma_ini = sigma_ini_contact;
    s.pore.S = S_of(p, s.pore.area());
    if (mode == InitialShear::static_shear && Fb0 > 0 && Fs0 != 0) {
      const Hyperbola& h = skeleton(p);
      double T0 = Fs0 / s.pore.area();
      T0 = std::clamp(T0, -0.99 * h.tau_max, 0.99 * h.tau_max);
      s.iwan = Iwan::virgin_at(p.iwan, h.f_inverse(T0));
      // The force stays the static stage's, whatever the clamp did to T_0 (eq. (6): F^s_0 = A_c T_0 is the force the
      // settled assembly is in equilibrium with; storing A_c·0.99 τ_max instead unloads every contact the hold left
      // above the clamp at the switch, an unbalance that set off the run-away of a settled dike at rest,
      // docs/effective-stress.md §10.2). The incremental form carries F^s as its state (after a drained hold
      // |F^s_0| ≤ A_c τ_max, inside the band [2T − τ_max, τ_max]·A_c at T = 0.99 τ_max; the first step's band and
      // cap limit any other); the total form recomputes S r T every step.
      s.pore.Fs = ((p.pore.shear_update == ShearUpdate::incremental) ? Fs0 : s.pore.area() * s.iwan.T);
    }
    if (p.pore.shear_update == ShearUpdate::potential) {  // seated on the first step, from F^s_0 and that step's S
      const bool seat = mode == InitialShear::static_shear && Fb0 > 0 && Fs0 != 0;
      s.pore.form = seat ? 2 : 1;
      if (seat) s.pore.Fs = Fs0;
    } else if (p.pore.shear_update == ShearUpdate::slip_area) {  // seated here: F^n = F_b0, no normal term; S = A_c
      s.pore.form = 1;
    }
    s.pore.gamma_ref = s.iwan.gamma;
    s.pore.Ev_ref = seat_energy(p, s.pore.gamma_ref);
    s.pore.active = p.pore.gamma_tv > 0 ? 0 : 1;
    return s;
  }

  // A contact formed during flow (choice 8): F_b0 := F^n at formation; with `inherit`, u is the
  // mean of the two discs' u/σ_ini times σ_ini, with W_d from the inverse of eq. (9) and E_e = 0;
  // the Iwan state is virgin.
  static State formed(const Params& p, double Fn, double ru_mean, double sigma_ini_contact,
                      NewContactRule rule = NewContactRule::inherit) {
    State s = initial(p, Fn, 0.0, sigma_ini_contact, InitialShear::virgin);
    if (rule == NewContactRule::inherit && p.pore.law == PoreLaw::sand) {
      const double u = std::clamp(ru_mean, p.pore.negative_u ? -1.0 : 0.0, 1.0 - p.pore.r_min) *
                       sigma_ini_contact;
      const double wd = dissipated_energy_for(p.pore, u);
      s.pore.W = s.pore.Wd = wd;
      s.pore.u = u > 0 ? u : 0.0;
      if (u > 0) s.pore.active = 1;  // inherited pore pressure: already past the threshold
    }
    return s;
  }

  static const Hyperbola& skeleton(const Params& p) {
    if constexpr (std::is_same_v<typename Iwan::Params, Hyperbola>)
      return p.iwan;
    else
      return p.iwan.skeleton;
  }
};

using SandClosed = EffectiveStressShear<IwanClosed>;
using SandPooled = EffectiveStressShear<IwanClosedPooled>;  // the DEM's
using SandDiscrete = EffectiveStressShear<IwanDiscrete>;

static_assert(std::is_trivially_copyable_v<SandClosed::State>);
static_assert(std::is_trivially_copyable_v<SandDiscrete::State>);
static_assert(std::is_trivially_copyable_v<SandPooled::State>);
static_assert(std::is_same_v<SandClosed::Params, SandPooled::Params>);
static_assert(sizeof(PoreState) == 10 * 8);  // no implicit padding (checkpoints store the states' bytes)
static_assert(sizeof(SandClosed::State) == sizeof(PoreState) + sizeof(IwanClosed::State));
static_assert(sizeof(SandPooled::State) == sizeof(PoreState) + sizeof(IwanClosedPooled::State));
static_assert(sizeof(SandDiscrete::State) == sizeof(PoreState) + sizeof(IwanDiscrete::State));

// Per-disc (or per-specimen) excess pore-pressure ratio, F_b0-weighted (theory.md §2.5):
// U/σ_ini = Σ F_s,c / Σ F_b0,c with F_s,c = (u_c/σ_ini,c) F_b0,c. No contacts: `empty` (1.0 floating).
struct RatioAccumulator {
  double sum_Fs = 0, sum_Fb0 = 0;
  void add(const PoreState& s) {
    sum_Fs += s.ratio() * s.Fb0;
    sum_Fb0 += s.Fb0;
  }
  double ratio(double empty = 1.0) const { return sum_Fb0 > 0 ? sum_Fs / sum_Fb0 : empty; }
};

// Liquefaction criteria (theory.md §2.5): U/σ_ini ≥ 0.95, or double-amplitude strain ≥ 5 %.
inline constexpr double kLiquefiedRatio = 0.95;
inline constexpr double kLiquefiedDoubleAmplitude = 0.05;
inline bool liquefied(double ratio, double double_amplitude_strain = 0.0) {
  return ratio >= kLiquefiedRatio || double_amplitude_strain >= kLiquefiedDoubleAmplitude;
}

}  // namespace ryudo::dem::contact
