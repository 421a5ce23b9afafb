#pragma once
// Contact laws of the DEM core. Each law is a struct with
//   Params  constant, validated once (validate() throws ryudo::InputError naming the key);
//   Coef    per-contact constants precomputed from Params and the effective mass m* at list build;
//   State   trivially copyable per-contact history; flipped() gives the state seen from (j, i);
//   eval()  a pure, branch-free update: committed state + kinematics -> force and trial state.
// The core commits the trial state once per step. Laws are dispatched per contact group (one
// contact array per law kind, the kernel a template argument), never by a virtual call per contact.
//
// Kinematics (2-D, disc i against disc j or a wall): n = unit normal from j to i, delta = overlap
// (> 0 in contact), vn = (v_i - v_j)·n (> 0 separating), (vtx, vty) = tangential relative velocity
// of the contact point of i with respect to j (translation and rotation, LAMMPS convention).
// Output: fn = normal force on i along +n (repulsive > 0), (ftx, fty) = tangential force on i.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "dem/law_names.hpp"
#include "dem/laws_iwan.hpp"
#include "dem/tangential.hpp"

namespace ryudo::dem {

// Kind = position in LawTypes (below); the names of the built-in ones.
enum class LawKind : std::uint8_t { linear = 0, hooke_bench = 1, iwan_closed = 2, iwan_discrete = 3 };

// Linear normal spring with no tension, linear tangential spring with a Coulomb slider, optional
// viscous contact damping given as critical-damping ratios (c = 2 zeta sqrt(m* k)). The normal
// force is max(0, kn delta - cn vn); the slider caps |ft| at mu fn; the tangential dashpot acts
// only while the contact sticks.
struct LinearLaw {
  static constexpr const char* kind_name = "linear";
  struct Params {
    double kn = 0, kt = 0, mu = 0, zeta_n = 0, zeta_t = 0;
    void validate(const std::string& where) const;
    double k_max() const { return kn > kt ? kn : kt; }
  };
  struct Coef {
    double kn, kt, mu, cn, ct, inv_kt;
  };
  struct State {
    double sx = 0, sy = 0;  // tangential spring elongation (m)
    State flipped() const { return {-sx, -sy}; }
    State masked(bool keep) const { return {keep ? sx : 0.0, keep ? sy : 0.0}; }
    bool active() const { return sx != 0.0 || sy != 0.0; }
  };
  static Coef coef(const Params& p, double meff) {
    const double sm = std::sqrt(meff);
    return {p.kn, p.kt, p.mu, 2.0 * p.zeta_n * std::sqrt(p.kn) * sm, 2.0 * p.zeta_t * std::sqrt(p.kt) * sm,
            p.kt > 0 ? 1.0 / p.kt : 0.0};
  }
  static inline void eval(const Coef& c, State& s, double nx, double ny, double delta, double vn,
                          double vtx, double vty, double dt, double& fn, double& ftx, double& fty) {
    double f = c.kn * delta - c.cn * vn;
    f = f > 0.0 ? f : 0.0;
    const CoulombSpring t = coulomb_spring(s.sx, s.sy, nx, ny, vtx, vty, dt, c.kt, c.mu * f);
    s.sx = t.sx;
    s.sy = t.sy;
    fn = f;
    ftx = t.slip ? t.tx : t.tx - c.ct * vtx;  // the dashpot only while sticking
    fty = t.slip ? t.ty : t.ty - c.ct * vty;
  }
};

// LAMMPS pair/fix gran/hooke/history (dampflag 1), mirrored term by term: normal force
// kn delta - m* gamma_n vn (the dashpot may pull), shear history incremented by v_t dt and
// projected on the tangent plane, tangential force -(kt s + m* gamma_t v_t), Coulomb cap
// mu |normal force including damping|, history rescaled as LAMMPS does on slip.
struct HookeBenchLaw {
  static constexpr const char* kind_name = "hooke_bench";
  struct Params {
    double kn = 0, kt = 0, mu = 0, gamma_n = 0, gamma_t = 0;
    void validate(const std::string& where) const;
    double k_max() const { return kn > kt ? kn : kt; }
  };
  struct Coef {
    double kn, kt, mu, dn, dt_, dt_over_kt;  // dn = m* gamma_n, dt_ = m* gamma_t, dt_/kt
  };
  struct State {
    double sx = 0, sy = 0;
    State flipped() const { return {-sx, -sy}; }
    State masked(bool keep) const { return {keep ? sx : 0.0, keep ? sy : 0.0}; }
    bool active() const { return sx != 0.0 || sy != 0.0; }
  };
  static Coef coef(const Params& p, double meff) {
    const double d = meff * p.gamma_t;
    return {p.kn, p.kt, p.mu, meff * p.gamma_n, d, p.kt > 0 ? d / p.kt : 0.0};
  }
  static inline void eval(const Coef& c, State& s, double nx, double ny, double delta, double vn,
                          double vtx, double vty, double dt, double& fn, double& ftx, double& fty) {
    const double f = c.kn * delta - c.dn * vn;
    double sx = s.sx + vtx * dt, sy = s.sy + vty * dt;
    const double rs = sx * nx + sy * ny;
    sx -= rs * nx;
    sy -= rs * ny;
    double tx = -(c.kt * sx + c.dt_ * vtx), ty = -(c.kt * sy + c.dt_ * vty);
    const double fs = std::sqrt(tx * tx + ty * ty);
    const double fc = c.mu * std::fabs(f);
    const bool slip = fs > fc;
    const double q = fc / fs;  // evaluated unconditionally: keeps the kernel branch-free
    const double ratio = slip ? q : 1.0;
    const double ax = c.dt_over_kt * vtx, ay = c.dt_over_kt * vty;
    sx = slip ? ratio * (sx + ax) - ax : sx;
    sy = slip ? ratio * (sy + ay) - ay : sy;
    tx = slip ? tx * ratio : tx;
    ty = slip ? ty * ratio : ty;
    s.sx = sx;
    s.sy = sy;
    fn = f;
    ftx = tx;
    fty = ty;
  }
};

// The contact-law list: every law kind the core computes, in LawKind order (the order of LawParams'
// alternatives, of the contact groups in Model::Impl and of the step's passes). Adding a law: its
// header with the law struct, one entry here, one row in law_registry() (laws.cpp); docs/dem.md
// "Adding a contact law".
template <class... L>
struct LawList {
  static constexpr int size = sizeof...(L);
};
using LawTypes = LawList<LinearLaw, HookeBenchLaw, IwanClosedLaw, IwanDiscreteLaw>;

template <class List>
struct ParamsVariant;
template <class... L>
struct ParamsVariant<LawList<L...>> {
  using type = std::variant<typename L::Params...>;
};
using LawParams = ParamsVariant<LawTypes>::type;

inline constexpr int kLawKinds = LawTypes::size;
inline LawKind kind_of(const LawParams& p) { return static_cast<LawKind>(p.index()); }
double k_max(const LawParams& p);
void validate(const LawParams& p, const std::string& where);

// What a law's make function reads: the case's numeric values (SI) and string options, and where
// they came from (for the error messages). get(): a value, or dflt, or InputError if required and
// missing. option(): a string option, one of `allowed`, default dflt.
struct LawInput {
  const std::string& name;
  const std::map<std::string, double>& values;
  const std::map<std::string, std::string>& options;
  const std::string& file;
  const std::string& where;
  double get(const char* key, bool required, double dflt) const;
  std::string option(const char* key, std::initializer_list<const char*> allowed, const char* dflt) const;
  void no_options() const;  // InputError if any string option was given
};

// The registry: one row per law name a case file may use.
struct LawInfo {
  const char* name;
  bool available;             // false: reserved name, law not in this build yet
  std::vector<const char*> keys;  // parameter names (SI), in order
  const char* summary;
  LawParams (*make)(const LawInput&) = nullptr;  // validated parameters from the case's values
  // an effective-stress law (iwan_*): the names of dem/law_names.hpp
  bool effective_stress() const { return is_effective_stress_law(name); }
};
const std::vector<LawInfo>& law_registry();
// Builds a law from its name and key/value pairs (SI). Unknown name or key, a missing required key
// or a value out of range -> ryudo::InputError naming `file` and `where`.
LawParams make_law(const std::string& name, const std::map<std::string, double>& values,
                   const std::string& file = "", const std::string& where = "law");
// The same with string options (the effective-stress laws: iwan = "closed"|"discrete", m_v =
// "oedometric"|"bulk", energy = "unscaled"|"scaled", negative_u = "true"|"false", clay_area =
// "tributary"|"paper", shear_cap = "true"|"false"). Numeric keys of iwan_*: kn_N_per_m, kt_N_per_m
// (static stage, default kn), friction_deg (static stage), G_Pa, K_Pa, tau_max_Pa, sigma_ini_Pa,
// alpha, beta, iwan_elements, r_min, tan_phi_max (0: tau_max/sigma_ini).
LawParams make_law(const std::string& name, const std::map<std::string, double>& values,
                   const std::map<std::string, std::string>& options, const std::string& file = "",
                   const std::string& where = "law");
// The typed entry of the effective-stress laws (iwan_sand, iwan_clay, iwan_dry): one member per case
// key, in SI; an absent optional is the key not given (its default, or InputError naming file and
// where.<key> if the law requires it). The strings are the options' values, checked against their
// allowed lists (as make_law's options); the defaults here are the laws' defaults.
struct EsLawInput {
  std::optional<double> kn,  // kn_N_per_m (static stage)
      kt,                    // kt_N_per_m (static stage; absent: kn)
      friction_deg,          // static stage
      G,                     // G_Pa
      K,                     // K_Pa
      K_pp,                  // K_pp_Pa (eq. 8 only; absent or 0: K)
      tau_max,               // tau_max_Pa
      sigma_ini,             // sigma_ini_Pa
      alpha, beta, iwan_elements, r_min, tan_phi_max, gamma_tv, contact_G_factor;
  std::string iwan = "closed", m_v = "oedometric", energy = "unscaled", clay_area = "tributary",
              contact_area = "current", shear_update = "slip_area", eq10_energy = "relative";
  bool negative_u = false, shear_cap = true;
};
// Builds an effective-stress law from typed input; make_law's map form fills an EsLawInput and
// calls this. A law name other than iwan_sand/iwan_clay/iwan_dry, a missing required key or a
// value out of range -> ryudo::InputError naming `file` and `where`.
// The law's option keys of a typed row that holds them as std::optional (io::SpecimenLaw, io::ElementMaterial): each
// one written replaces the default in `e`; clay_area only where the row has it.
template <class Keys>
void take_law_options(EsLawInput& e, const Keys& k) {
  e.iwan = k.iwan.value_or(e.iwan);
  e.m_v = k.m_v.value_or(e.m_v);
  e.energy = k.energy.value_or(e.energy);
  if constexpr (requires { k.clay_area; }) e.clay_area = k.clay_area.value_or(e.clay_area);
  e.contact_area = k.contact_area.value_or(e.contact_area);
  e.shear_update = k.shear_update.value_or(e.shear_update);
  e.eq10_energy = k.eq10_energy.value_or(e.eq10_energy);
  e.negative_u = k.negative_u.value_or(e.negative_u);
  e.shear_cap = k.shear_cap.value_or(e.shear_cap);
}

LawParams make_es_law(const std::string& law, const EsLawInput& in, const std::string& file = "",
                      const std::string& where = "law");
const char* law_name(LawKind k);

}  // namespace ryudo::dem
