#include "dem/laws.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace ryudo::dem {
namespace {

void require(bool ok, const std::string& where, const char* key, double v, const char* expected) {
  if (!ok || !std::isfinite(v))
    throw InputError("", where + "." + key, fmt::format("{} = {}", key, v), expected);
}

// The effective-stress law from typed input. Errors name `file` and where.<key>; make_es_law and
// make_law add the file prefix of their messages.
LawParams make_iwan_typed(const std::string& name, const EsLawInput& in, const std::string& file,
                          const std::string& where) {
  using namespace contact;
  auto get = [&](const std::optional<double>& x, const char* key, bool required, double dflt) {
    if (!x) {
      if (required) throw InputError(file, where + "." + key, "missing", "a value for law " + name);
      return dflt;
    }
    return *x;
  };
  auto opt = [&](const std::string& v, const char* key, std::initializer_list<const char*> allowed) -> const std::string& {
    std::string list;
    for (const char* a : allowed) {
      if (v == a) return v;
      list += (list.empty() ? "" : ", ") + std::string(a);
    }
    throw InputError(file, where + "." + key, "\"" + v + "\"", "one of " + list);
  };
  PoreParams pp;
  pp.law = name == "iwan_sand" ? PoreLaw::sand : name == "iwan_clay" ? PoreLaw::clay : PoreLaw::dry;
  const bool sand = pp.law == PoreLaw::sand;
  pp.sigma_ini = get(in.sigma_ini, "sigma_ini_Pa", true, 0);
  pp.G0 = get(in.G, "G_Pa", true, 0);
  pp.K = get(in.K, "K_Pa", sand, 0);
  pp.K_pp = get(in.K_pp, "K_pp_Pa", false, 0);  // 0: = K (PoreParams::make)
  pp.alpha = get(in.alpha, "alpha", sand, 0);
  pp.beta = get(in.beta, "beta", sand, 0);
  pp.r_min = get(in.r_min, "r_min", false, 0);
  pp.tan_phi_max = get(in.tan_phi_max, "tan_phi_max", false, 0);
  pp.gamma_tv = get(in.gamma_tv, "gamma_tv", false, kDefaultGammaTv);
  pp.mv_choice = opt(in.m_v, "m_v", {"oedometric", "bulk"}) == "bulk" ? MvChoice::bulk : MvChoice::oedometric;
  pp.energy = opt(in.energy, "energy", {"unscaled", "scaled"}) == "scaled" ? EnergyChoice::scaled : EnergyChoice::unscaled;
  pp.negative_u = in.negative_u;
  pp.clay_area = opt(in.clay_area, "clay_area", {"tributary", "paper"}) == "paper" ? ClayArea::paper : ClayArea::tributary;
  pp.shear_cap = in.shear_cap;
  pp.contact_area = opt(in.contact_area, "contact_area", {"initial", "current"}) == "current" ? ContactArea::current
                                                                                              : ContactArea::initial;
  {
    const std::string su = opt(in.shear_update, "shear_update", {"total", "incremental", "potential", "slip_area"});
    pp.shear_update = su == "incremental" ? ShearUpdate::incremental : su == "potential" ? ShearUpdate::potential
                      : su == "slip_area" ? ShearUpdate::slip_area : ShearUpdate::total;
  }
  pp.ee_nonnegative = opt(in.eq10_energy, "eq10_energy", {"relative", "nonnegative"}) == "nonnegative";
  const double tau_max = get(in.tau_max, "tau_max_Pa", true, 0);
  require(pp.G0 > 0, where, "G_Pa", pp.G0, "a shear modulus > 0 Pa");
  require(tau_max > 0, where, "tau_max_Pa", tau_max, "a shear strength > 0 Pa");
  pp = PoreParams::make(pp, tau_max);
  // contact-level Iwan modulus: contact_G_factor × G (docs/effective-stress.md §9: the assembly's G is
  // a fraction of the contact's; m_v of eq. (9) keeps the layer's G)
  const double gk = get(in.contact_G_factor, "contact_G_factor", false, 1.0);
  require(gk > 0, where, "contact_G_factor", gk, "a factor > 0 on G for the contact's Iwan modulus");
  const double kn = get(in.kn, "kn_N_per_m", true, 0);
  const double kt = get(in.kt, "kt_N_per_m", false, kn);
  const double phi = get(in.friction_deg, "friction_deg", true, 0);
  require(phi >= 0 && phi < 90, where, "friction_deg", phi, "a friction angle in [0, 90) degrees");
  const double mu = std::tan(phi * M_PI / 180.0);
  const std::string& kind = opt(in.iwan, "iwan", {"closed", "discrete"});
  if (kind == "closed") {
    IwanClosedLaw::Params p;
    p.es.iwan = Hyperbola::make(gk * pp.G0, tau_max);
    p.es.pore = pp;
    p.kn = kn; p.kt = kt; p.mu = mu;
    p.validate(where);
    return p;
  }
  const double m = get(in.iwan_elements, "iwan_elements", false, 50);
  require(m == std::floor(m) && m >= 2 && m <= IwanDiscrete::kCapacity, where, "iwan_elements", m,
          "an integer number of elements in [2, 50]");
  IwanDiscreteLaw::Params p;
  p.es.iwan = IwanDiscrete::Params::make(gk * pp.G0, tau_max, static_cast<int>(m));
  p.es.pore = pp;
  p.kn = kn; p.kt = kt; p.mu = mu;
  p.validate(where);
  return p;
}

// The one place where the string maps become an EsLawInput (make_law's iwan_* rows). Unknown numeric
// keys are refused by make_law (the registry's key list), unknown options here.
EsLawInput es_law_input(const LawInput& in) {
  for (const auto& [k, v] : in.options) {
    static const char* known[] = {"iwan", "m_v", "energy", "negative_u", "clay_area", "shear_cap", "contact_area",
                                  "shear_update", "eq10_energy"};
    bool ok = false;
    for (const char* q : known) ok = ok || k == q;
    if (!ok)
      throw InputError(in.file, in.where + "." + k, "unknown option for law " + in.name,
                       "one of iwan, m_v, energy, negative_u, clay_area, shear_cap, contact_area, shear_update, eq10_energy");
  }
  EsLawInput e;
  auto num = [&](const char* key, std::optional<double>& x) {
    if (auto it = in.values.find(key); it != in.values.end()) x = it->second;
  };
  num("kn_N_per_m", e.kn);
  num("kt_N_per_m", e.kt);
  num("friction_deg", e.friction_deg);
  num("G_Pa", e.G);
  num("K_Pa", e.K);
  num("K_pp_Pa", e.K_pp);
  num("tau_max_Pa", e.tau_max);
  num("sigma_ini_Pa", e.sigma_ini);
  num("alpha", e.alpha);
  num("beta", e.beta);
  num("iwan_elements", e.iwan_elements);
  num("r_min", e.r_min);
  num("tan_phi_max", e.tan_phi_max);
  num("gamma_tv", e.gamma_tv);
  num("contact_G_factor", e.contact_G_factor);
  auto str = [&](const char* key, std::string& x) {
    if (auto it = in.options.find(key); it != in.options.end()) x = it->second;
  };
  str("iwan", e.iwan);
  str("m_v", e.m_v);
  str("energy", e.energy);
  str("clay_area", e.clay_area);
  str("contact_area", e.contact_area);
  str("shear_update", e.shear_update);
  str("eq10_energy", e.eq10_energy);
  e.negative_u = in.option("negative_u", {"false", "true"}, "false") == "true";
  e.shear_cap = in.option("shear_cap", {"true", "false"}, "true") == "true";
  return e;
}

LawParams make_iwan(const LawInput& in) { return make_iwan_typed(in.name, es_law_input(in), in.file, in.where); }

// A law's InputError with the file named in front, once (the key lookups name it already; the range
// checks of the law's parts do not).
template <class F>
LawParams with_file(const std::string& file, F&& make) {
  try {
    return make();
  } catch (const InputError& e) {
    if (file.empty() || std::string(e.what()).rfind(file + ": ", 0) == 0) throw;
    throw InputError(file + ": " + e.what());
  }
}

LawParams make_linear(const LawInput& in) {  // string options are not read (as before the registry had make rows)
  LinearLaw::Params p{in.get("kn", true, 0), in.get("kt", true, 0), in.get("mu", true, 0), in.get("zeta_n", false, 0),
                      in.get("zeta_t", false, 0)};
  p.validate(in.where);
  return p;
}

LawParams make_hooke(const LawInput& in) {
  in.no_options();
  HookeBenchLaw::Params p{in.get("kn", true, 0), in.get("kt", true, 0), in.get("mu", true, 0),
                          in.get("gamma_n", false, 0), in.get("gamma_t", false, 0)};
  p.validate(in.where);
  return p;
}

}  // namespace

double LawInput::get(const char* key, bool required, double dflt) const {
  auto it = values.find(key);
  if (it == values.end()) {
    if (required) throw InputError(file, where + "." + key, "missing", "a value for law " + name);
    return dflt;
  }
  return it->second;
}

std::string LawInput::option(const char* key, std::initializer_list<const char*> allowed, const char* dflt) const {
  std::string v = dflt;
  if (auto it = options.find(key); it != options.end()) v = it->second;
  std::string list;
  for (const char* a : allowed) {
    if (v == a) return v;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw InputError(file, where + "." + key, "\"" + v + "\"", "one of " + list);
}

void LawInput::no_options() const {
  if (!options.empty())
    throw InputError(file, where + "." + options.begin()->first, "string option for law " + name, "no options");
}

void LinearLaw::Params::validate(const std::string& where) const {
  require(kn > 0, where, "kn", kn, "a normal stiffness > 0 N/m per metre");
  require(kt >= 0, where, "kt", kt, "a tangential stiffness >= 0 N/m per metre");
  require(mu >= 0, where, "mu", mu, "a friction coefficient >= 0");
  require(zeta_n >= 0 && zeta_n < 1, where, "zeta_n", zeta_n, "a normal damping ratio in [0, 1)");
  require(zeta_t >= 0 && zeta_t < 1, where, "zeta_t", zeta_t, "a tangential damping ratio in [0, 1)");
}

void HookeBenchLaw::Params::validate(const std::string& where) const {
  require(kn > 0, where, "kn", kn, "a normal stiffness > 0 N/m per metre");
  require(kt >= 0, where, "kt", kt, "a tangential stiffness >= 0 N/m per metre");
  require(mu >= 0, where, "mu", mu, "a friction coefficient >= 0");
  require(gamma_n >= 0, where, "gamma_n", gamma_n, "a normal damping rate >= 0 1/s");
  require(gamma_t >= 0, where, "gamma_t", gamma_t, "a tangential damping rate >= 0 1/s");
}

template <class IwanT>
void EffectiveStressLaw<IwanT>::Params::validate(const std::string& where) const {
  require(kn > 0, where, "kn_N_per_m", kn, "a normal stiffness > 0 N/m per metre");
  require(kt >= 0, where, "kt_N_per_m", kt, "a tangential stiffness >= 0 N/m per metre");
  require(mu >= 0, where, "friction_deg", mu, "a friction angle in [0, 90) degrees");
  require(es.pore.sigma_ini > 0, where, "sigma_ini_Pa", es.pore.sigma_ini, "> 0 Pa");
}
template struct EffectiveStressLaw<contact::IwanClosedPooled>;
template struct EffectiveStressLaw<contact::IwanDiscrete>;

double k_max(const LawParams& p) {
  return std::visit([](const auto& q) { return q.k_max(); }, p);
}

void validate(const LawParams& p, const std::string& where) {
  std::visit([&](const auto& q) { q.validate(where); }, p);
}

const std::vector<LawInfo>& law_registry() {
  static const std::vector<const char*> kIwanKeys = {"kn_N_per_m", "kt_N_per_m", "friction_deg", "G_Pa", "K_Pa",
                                                     "K_pp_Pa", "tau_max_Pa", "sigma_ini_Pa", "alpha", "beta",
                                                     "iwan_elements", "r_min", "tan_phi_max", "gamma_tv", "contact_G_factor"};
  // name            available  keys (SI)                                  summary, make
  static const std::vector<LawInfo> table = {
      {"linear",      true,  {"kn", "kt", "mu", "zeta_n", "zeta_t"},
       "linear normal spring (no tension) + tangential spring with Coulomb slider, optional damping ratios", &make_linear},
      {"hooke_bench", true,  {"kn", "kt", "mu", "gamma_n", "gamma_t"},
       "LAMMPS gran/hooke/history mirrored exactly (dashpot may pull; Coulomb cap on damped normal force)", &make_hooke},
      {"iwan_sand",   true,  kIwanKeys, "linear normal spring + Iwan shear x sand pore-pressure law (eqs. 5, 8-10)", &make_iwan},
      {"iwan_clay",   true,  kIwanKeys, "linear normal spring + Iwan shear, clay (no pore pressure, eq. 11)", &make_iwan},
      {"iwan_dry",    true,  kIwanKeys, "linear normal spring + Iwan shear, no pore pressure (F^s = A_c T)", &make_iwan},
      {"bonded",      false, {}, "a material setting, not a contact law: linear contacts + bonds (Model::bond_pairs) made at the end of settling"},
  };
  return table;
}

namespace {
template <class... L>
const char* kind_name_of(int k, LawList<L...>) {
  const char* names[] = {L::kind_name...};
  return k >= 0 && k < static_cast<int>(sizeof...(L)) ? names[k] : "?";
}
}  // namespace

const char* law_name(LawKind k) { return kind_name_of(static_cast<int>(k), LawTypes{}); }

LawParams make_law(const std::string& name, const std::map<std::string, double>& values,
                   const std::string& file, const std::string& where) {
  return make_law(name, values, {}, file, where);
}

LawParams make_law(const std::string& name, const std::map<std::string, double>& values,
                   const std::map<std::string, std::string>& options, const std::string& file,
                   const std::string& where) {
  const LawInfo* info = nullptr;
  std::string names;
  for (const auto& row : law_registry()) {
    if (!names.empty()) names += ", ";
    names += row.name;
    if (name == row.name) info = &row;
  }
  if (!info) throw InputError(file, where, "unknown contact law \"" + name + "\"", "one of " + names);
  if (!info->available)
    throw InputError(file, where, "contact law \"" + name + "\" is not available in this build",
                     "linear, hooke_bench, iwan_sand, iwan_clay or iwan_dry");
  for (const auto& [k, v] : values) {
    bool known = false;
    for (const char* key : info->keys) known = known || k == key;
    if (!known) {
      std::string keys;
      for (const char* key : info->keys) keys += (keys.empty() ? "" : ", ") + std::string(key);
      throw InputError(file, where + "." + k, "unknown key for law " + name, "one of " + keys);
    }
  }
  return with_file(file, [&] { return info->make(LawInput{name, values, options, file, where}); });
}

LawParams make_es_law(const std::string& law, const EsLawInput& in, const std::string& file, const std::string& where) {
  const LawInfo* info = nullptr;
  for (const auto& row : law_registry())
    if (law == row.name && row.make == &make_iwan) info = &row;
  if (!info) throw InputError(file, where, "\"" + law + "\" is not an effective-stress law", "iwan_sand, iwan_clay or iwan_dry");
  return with_file(file, [&] { return make_iwan_typed(law, in, file, where); });
}

}  // namespace ryudo::dem
