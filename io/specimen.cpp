#include "io/specimen.hpp"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <sstream>

#include "core/error.hpp"

namespace ryudo::io {

SpecimenFile read_specimen(const std::string& path) {
  toml::table t;
  try {
    t = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    throw InputError(path, fmt::format("line {}", e.source().begin.line), std::string(e.description()), "valid TOML");
  }
  SpecimenFile f;
  f.file = path;
  auto table = [&](const char* name) -> const toml::table& {
    const toml::table* tb = t[name].as_table();
    if (!tb) throw InputError(path, name, "missing table", std::string("[") + name + "]");
    return *tb;
  };
  auto opt = [&](const toml::table& tb, const std::string& where, const std::string& key) -> std::optional<double> {
    const toml::node* n = tb.get(key);
    if (!n) return std::nullopt;
    auto v = n->value<double>();
    if (!v) throw InputError(path, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a number", "a number");
    return *v;
  };
  auto req = [&](const toml::table& tb, const std::string& where, const std::string& key) {
    if (!tb.get(key)) throw InputError(path, where + "." + key, "missing", "a number");
    return *opt(tb, where, key);
  };
  auto list = [&](const toml::table& tb, const std::string& where, const std::string& key) -> std::optional<std::vector<double>> {
    const toml::node* n = tb.get(key);
    if (!n) return std::nullopt;
    const toml::array* a = n->as_array();
    std::vector<double> out;
    if (a)
      for (const auto& e : *a)
        if (auto v = e.value<double>()) out.push_back(*v);
    if (!a || out.size() != a->size() || out.empty())
      throw InputError(path, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a list of numbers",
                       "e.g. [0.14, 0.20]");
    return out;
  };
  auto text = [&](const toml::table& tb, const std::string& where, const std::string& key,
                  const std::string& expected) -> std::optional<std::string> {
    const toml::node* n = tb.get(key);
    if (!n) return std::nullopt;
    const auto* v = n->as_string();
    if (!v) throw InputError(path, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a string", expected);
    return v->get();
  };
  const auto& sp = table("specimen");
  for (auto&& [k, v] : sp) {
    static const char* known[] = {"width_m", "height_m", "radius_m", "porosity", "unit_weight_N_per_m3", "sigma_v_Pa",
                                  "seed", "damping_shear", "damping_consolidation", "threads",
                                  "pack_mean_overlap", "pack_max_overlap", "iwan_equilibrium_s", "periodic_x",
                                  "max_consolidation_s", "rolling_cap_rule", "consolidation_gravity_m_per_s2",
                                  "rolling_stiffness", "preparation", "pack_tolerance"};
    bool ok = false;
    for (const char* q : known) ok = ok || k.str() == q;
    if (!ok)
      throw InputError(path, fmt::format("specimen.{} (line {})", k.str(), v.source().begin.line), "unknown key",
                       "one of width_m, height_m, radius_m, porosity, unit_weight_N_per_m3, sigma_v_Pa, seed, "
                       "damping_shear, damping_consolidation, threads, pack_mean_overlap, pack_max_overlap, "
                       "iwan_equilibrium_s, periodic_x, max_consolidation_s, rolling_cap_rule, consolidation_gravity_m_per_s2, "
                       "rolling_stiffness, preparation, pack_tolerance");
  }
  f.width_m = req(sp, "specimen", "width_m");
  f.height_m = req(sp, "specimen", "height_m");
  f.radius_m = req(sp, "specimen", "radius_m");
  f.porosity = opt(sp, "specimen", "porosity");
  f.unit_weight_N_per_m3 = req(sp, "specimen", "unit_weight_N_per_m3");
  f.sigma_v_Pa = req(sp, "specimen", "sigma_v_Pa");
  f.seed = opt(sp, "specimen", "seed");
  f.damping_shear = opt(sp, "specimen", "damping_shear");
  f.damping_consolidation = opt(sp, "specimen", "damping_consolidation");
  f.threads = opt(sp, "specimen", "threads");
  f.pack_mean_overlap = opt(sp, "specimen", "pack_mean_overlap");
  f.pack_max_overlap = opt(sp, "specimen", "pack_max_overlap");
  f.iwan_equilibrium_s = opt(sp, "specimen", "iwan_equilibrium_s");
  f.max_consolidation_s = opt(sp, "specimen", "max_consolidation_s");
  f.consolidation_gravity_m_per_s2 = opt(sp, "specimen", "consolidation_gravity_m_per_s2");
  if (f.max_consolidation_s && !(*f.max_consolidation_s > 0 && *f.max_consolidation_s <= 600))
    throw InputError(path, "specimen.max_consolidation_s", fmt::format("{}", *f.max_consolidation_s),
                     "a simulated-time cap in (0, 600] s");
  f.rolling_stiffness = text(sp, "specimen", "rolling_stiffness", "\"static_kt\" or \"iwan\"");
  f.rolling_cap_rule = text(sp, "specimen", "rolling_cap_rule", "\"total\" or \"effective\"");
  f.preparation = text(sp, "specimen", "preparation", "\"servo\" or \"column\"");  // calib (#20): checked by build_specimen
  f.pack_tolerance = opt(sp, "specimen", "pack_tolerance");
  if (const toml::node* n = sp.get("periodic_x")) {
    const auto* v = n->as_boolean();  // not value<bool>(): it would take 1 for true
    if (!v) throw InputError(path, fmt::format("specimen.periodic_x (line {})", n->source().begin.line), "not a boolean", "true or false");
    f.periodic_x = v->get();
  }
  const auto& mt = table("material");
  if (const toml::node* n = mt.get("law")) {
    const auto* v = n->as_string();
    if (!v)
      throw InputError(path, fmt::format("material.law (line {})", n->source().begin.line), "not a string",
                       "a law name, e.g. \"iwan_sand\"");
    f.law = v->get();
  }
  // the law's keys: numbers, options (strings) and two booleans, each by name (the law registry's iwan keys)
  SpecimenLaw& lk = f.law_keys;
  const std::pair<const char*, std::optional<double>*> nums[] = {
      {"kn_N_per_m", &lk.kn_N_per_m}, {"kt_N_per_m", &lk.kt_N_per_m}, {"friction_deg", &lk.friction_deg},
      {"G_Pa", &lk.G_Pa}, {"K_Pa", &lk.K_Pa}, {"K_pp_Pa", &lk.K_pp_Pa}, {"tau_max_Pa", &lk.tau_max_Pa},
      {"sigma_ini_Pa", &lk.sigma_ini_Pa}, {"alpha", &lk.alpha}, {"beta", &lk.beta}, {"iwan_elements", &lk.iwan_elements},
      {"r_min", &lk.r_min}, {"tan_phi_max", &lk.tan_phi_max}, {"gamma_tv", &lk.gamma_tv},
      {"contact_G_factor", &lk.contact_G_factor}};
  const std::pair<const char*, std::optional<std::string>*> strs[] = {
      {"iwan", &lk.iwan}, {"m_v", &lk.m_v}, {"energy", &lk.energy}, {"clay_area", &lk.clay_area},
      {"contact_area", &lk.contact_area}, {"shear_update", &lk.shear_update}, {"eq10_energy", &lk.eq10_energy}};
  const std::pair<const char*, std::optional<bool>*> flags[] = {{"negative_u", &lk.negative_u}, {"shear_cap", &lk.shear_cap}};
  for (auto&& [k, v] : mt) {
    const std::string key(k.str());
    if (key == "law") continue;
    const std::string at = fmt::format("material.{} (line {})", key, v.source().begin.line);
    if (key == "rolling_friction") {  // a Model setting, not a law key
      auto d = v.value<double>();
      if (!d) throw InputError(path, at, "not a number", "μ_r ≥ 0");
      f.rolling_friction = *d;
      continue;
    }
    bool known = false;
    for (const auto& [name, x] : nums)
      if (key == name) {
        auto d = v.value<double>();
        if (!d || v.is_boolean()) throw InputError(path, at, "not a number", "a number");
        *x = *d;
        known = true;
      }
    for (const auto& [name, x] : strs)
      if (key == name) {
        const auto* sv = v.as_string();
        if (!sv) throw InputError(path, at, "not a string", "an option of law " + f.law + ", e.g. \"closed\"");
        *x = sv->get();
        known = true;
      }
    for (const auto& [name, x] : flags)
      if (key == name) {
        const auto* b = v.as_boolean();
        if (!b) throw InputError(path, at, "not a boolean", "true or false");
        *x = b->get();
        known = true;
      }
    if (!known) {
      std::string list;
      for (const auto& n : nums) list += std::string(list.empty() ? "" : ", ") + n.first;
      for (const auto& n : strs) list += std::string(", ") + n.first;
      for (const auto& n : flags) list += std::string(", ") + n.first;
      throw InputError(path, at, "unknown key for law " + f.law, "one of rolling_friction, " + list);
    }
  }
  if (const toml::table* ts = t["test"].as_table()) {
    f.has_test = true;
    f.frequency_Hz = opt(*ts, "test", "frequency_Hz");
    f.csr = list(*ts, "test", "csr");
    f.radii_m = list(*ts, "test", "radii_m");
    f.max_cycles = opt(*ts, "test", "max_cycles");
    f.monotonic_gamma = opt(*ts, "test", "monotonic_gamma");
    f.monotonic_rate_per_s = opt(*ts, "test", "monotonic_rate_per_s");
    f.g_fit_window = list(*ts, "test", "g_fit_window");
    if (const auto& w = f.g_fit_window; w && (w->size() != 2 || !((*w)[0] >= 0 && (*w)[1] > (*w)[0])))
      throw InputError(path, "test.g_fit_window", fmt::format("{} values", w->size()), "[lo, hi] strains, 0 ≤ lo < hi");
    if (const toml::node* gm = ts->get("g_measure")) {
      const auto v = gm->value<std::string>();
      if (!v || (*v != "window" && *v != "small_cycles"))
        throw InputError(path, fmt::format("test.g_measure (line {})", gm->source().begin.line), v ? "\"" + *v + "\"" : "not a string",
                         "\"window\" or \"small_cycles\"");
      f.g_measure = *v;
    }
    f.small_amplitude = opt(*ts, "test", "small_amplitude");
    f.small_frequency_Hz = opt(*ts, "test", "small_frequency_Hz");
    if (f.small_amplitude && !(*f.small_amplitude > 0 && *f.small_amplitude < 0.01))
      throw InputError(path, "test.small_amplitude", fmt::format("{}", *f.small_amplitude), "a strain amplitude in (0, 0.01)");
    if (f.small_frequency_Hz && !(*f.small_frequency_Hz > 0))
      throw InputError(path, "test.small_frequency_Hz", fmt::format("{}", *f.small_frequency_Hz), "> 0 Hz");
    if (f.frequency_Hz && !(*f.frequency_Hz > 0))
      throw InputError(path, "test.frequency_Hz", fmt::format("{}", *f.frequency_Hz), "> 0 Hz");
    if (f.max_cycles && static_cast<int>(*f.max_cycles) < 1)
      throw InputError(path, "test.max_cycles", fmt::format("{}", static_cast<int>(*f.max_cycles)), "≥ 1");
  }
  return f;
}

LayerMaterial read_layer_material(const std::string& file, const std::string& name, const std::string& group,
                                  const std::string& law) {
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, fmt::format("line {}", e.source().begin.line), std::string(e.description()), "valid TOML");
  }
  const toml::table* mt = t["materials"][name].as_table();
  if (!mt) throw InputError(file, "materials." + name, "no such material", "a [materials.<name>] table");
  toml::table m = *mt;
  m.insert_or_assign("group", group);
  m.insert_or_assign("law", law);
  std::ostringstream s;
  s << m;
  LayerMaterial r;
  r.file = file;
  r.name = name;
  r.toml = s.str();
  const toml::table back = toml::parse(r.toml);  // the numbers as the generated case will read them (through the text)
  auto num = [&](const char* k) { return back[k].value<double>(); };
  auto str = [&](const char* k) { return back[k].value<std::string>(); };
  r.radius_m = num("radius_m");
  r.porosity = num("porosity");
  r.unit_weight_N_per_m3 = num("unit_weight_N_per_m3");
  r.rolling_friction = num("rolling_friction");
  r.kn_N_per_m = num("kn_N_per_m");
  r.ks_N_per_m = num("ks_N_per_m");  // the case key of K_s (the law's kt_N_per_m)
  r.friction_deg = num("friction_deg");
  r.contact_G_factor = num("contact_G_factor");
  r.G_Pa = num("G_Pa");
  r.tau_max_Pa = num("tau_max_Pa");
  r.sigma_ini_Pa = num("sigma_ini_Pa");
  r.tan_phi_max = num("tan_phi_max");
  r.contact_area = str("contact_area");
  r.shear_update = str("shear_update");
  r.iwan = str("iwan");
  return r;
}

ElementMaterial read_element_material(const std::string& file, const std::string& name) {
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw InputError(file, fmt::format("line {}", e.source().begin.line), std::string(e.description()), "valid TOML");
  }
  const toml::table* mats = t["materials"].as_table();
  if (!mats || mats->empty()) throw InputError(file, "materials", "no [materials.*] tables", "[materials.<name>]");
  const toml::table* mt = nullptr;
  ElementMaterial r;
  r.file = file;
  r.name = name;
  std::string names;
  for (auto&& [k, v] : *mats) {
    names += " " + std::string(k.str());
    if (!mt && (name.empty() || k.str() == name)) {
      mt = v.as_table();
      r.name = std::string(k.str());
    }
  }
  if (!mt) throw InputError(file, "materials." + name, "no such material", "one of:" + names);
  const std::string where = "materials." + r.name;
  auto num = [&](const char* key) -> std::optional<double> {
    const toml::node* n = mt->get(key);
    if (!n) return std::nullopt;
    auto v = n->value<double>();
    if (!v) throw InputError(file, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a number", "a number");
    return *v;
  };
  auto req = [&](const char* key) {
    if (!mt->get(key)) throw InputError(file, fmt::format("{}.{}", where, key), "missing", "a number");
    return *num(key);
  };
  auto str = [&](const char* key) -> std::optional<std::string> {
    const toml::node* n = mt->get(key);
    if (!n) return std::nullopt;
    auto v = n->value<std::string>();
    if (!v) throw InputError(file, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a string", "a string");
    return *v;
  };
  auto flag = [&](const char* key) -> std::optional<bool> {
    const toml::node* n = mt->get(key);
    if (!n) return std::nullopt;
    const auto* v = n->as_boolean();
    if (!v) throw InputError(file, fmt::format("{}.{} (line {})", where, key, n->source().begin.line), "not a boolean", "true or false");
    return v->get();
  };
  r.G_Pa = req("G_Pa");
  r.K_Pa = req("K_Pa");
  r.tau_max_Pa = req("tau_max_Pa");
  r.sigma_ini_Pa = req("sigma_ini_Pa");
  r.K_pp_Pa = num("K_pp_Pa");
  r.alpha = num("alpha");
  r.beta = num("beta");
  r.R_L20 = num("R_L20");
  r.R_L5 = num("R_L5");
  r.gamma_tv = num("gamma_tv");
  r.kn_N_per_m = num("kn_N_per_m");
  r.ks_N_per_m = num("ks_N_per_m");  // the case key of K_s (the law's kt_N_per_m)
  r.friction_deg = num("friction_deg");
  r.contact_G_factor = num("contact_G_factor");
  r.tan_phi_max = num("tan_phi_max");
  r.r_min = num("r_min");
  r.iwan_elements = num("iwan_elements");
  r.rolling_friction = num("rolling_friction");
  r.unit_weight_N_per_m3 = num("unit_weight_N_per_m3");
  r.law = str("law");
  r.m_v = str("m_v");
  r.energy = str("energy");
  r.iwan = str("iwan");
  r.contact_area = str("contact_area");
  r.shear_update = str("shear_update");
  r.eq10_energy = str("eq10_energy");
  r.negative_u = flag("negative_u");
  r.shear_cap = flag("shear_cap");
  return r;
}

}  // namespace ryudo::io
