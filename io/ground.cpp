#include "io/ground.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "core/error.hpp"
#include "dem/law_names.hpp"
#include "io/paths.hpp"
#include "io/sha256.hpp"
#include "io/spec.hpp"

namespace ryudo::io {

namespace {

const char* kWhat = "a ground-calibration file (docs/case-format.md)";

// two radii (or condition numbers) are the same when within this relative difference: both come from
// decimal text, written by the calibration with full precision
constexpr double kSame = 1e-9;
bool same(double a, double b) { return std::abs(a - b) <= kSame * std::max(std::abs(a), std::abs(b)); }

std::string num_text(double v) { return fmt::format("{}", v); }

[[noreturn]] void bad(const SpecTable& t, const std::string& key, const std::string& found, const std::string& expected) {
  throw InputError(t.file(), t.where(key), found, expected);
}

double need_num(const SpecTable& t, const std::string& key, const std::string& expected) {
  const auto v = t.num(key);
  if (!v) bad(t, key, "missing", expected);
  if (!std::isfinite(*v)) bad(t, key, "found " + num_text(*v), "a finite number");
  return *v;
}

std::string need_str(const SpecTable& t, const std::string& key, const std::string& expected) {
  const auto v = t.str(key);
  if (!v) bad(t, key, "missing", expected);
  if (v->empty()) bad(t, key, "found an empty string", expected);
  return *v;
}

SpecTable need_table(const SpecTable& t, const std::string& key, const std::string& expected) {
  auto v = t.table(key);
  if (!v) bad(t, key, "missing", expected);
  return *v;
}

std::optional<double> opt_nonneg(const SpecTable& t, const std::string& key, const std::string& unit) {
  const auto v = t.num(key);
  if (v && !(std::isfinite(*v) && *v >= 0)) bad(t, key, "found " + num_text(*v), "a number ≥ 0" + unit);
  return v;
}

double need_pos(const SpecTable& t, const std::string& key, const std::string& expected) {
  const double v = need_num(t, key, expected);
  if (!(v > 0)) bad(t, key, "found " + num_text(v), expected + ", > 0");
  return v;
}

double need_nonneg(const SpecTable& t, const std::string& key, const std::string& expected) {
  const double v = need_num(t, key, expected);
  if (!(v >= 0)) bad(t, key, "found " + num_text(v), expected + ", ≥ 0");
  return v;
}

// "YYYY-MM-DD", optionally followed by "THH:MM:SSZ" (UTC)
bool iso_date(const std::string& s) {
  auto digits = [&](size_t a, size_t n) {
    for (size_t i = a; i < a + n; ++i)
      if (i >= s.size() || !std::isdigit(static_cast<unsigned char>(s[i]))) return false;
    return true;
  };
  if (!(digits(0, 4) && s.size() >= 10 && s[4] == '-' && digits(5, 2) && s[7] == '-' && digits(8, 2))) return false;
  if (s.size() == 10) return true;
  return s.size() == 20 && s[10] == 'T' && digits(11, 2) && s[13] == ':' && digits(14, 2) && s[16] == ':' && digits(17, 2) &&
         s[19] == 'Z';
}

// Does a material of contact law `law` read this [calibration.set] key? kn, ks, friction and rolling friction:
// every law (the pair laws, the static stage of iwan_*, the rolling springs); contact_G_factor and tan_phi_max:
// the Iwan laws; alpha, beta and gamma_tv: the sand pore-pressure law only (iwan_clay and iwan_dry build none).
bool law_reads(const std::string& law, const std::string& key) {
  if (key == "kn_N_per_m" || key == "ks_N_per_m" || key == "friction_deg" || key == "rolling_friction") return true;
  if (key == "contact_G_factor" || key == "tan_phi_max") return dem::is_effective_stress_law(law);
  if (key == "alpha" || key == "beta" || key == "gamma_tv") return law == "iwan_sand";
  return false;
}

std::vector<std::string> in_file_order(const SpecTable& t) {
  std::vector<std::string> k = t.keys();
  std::stable_sort(k.begin(), k.end(), [&](const std::string& a, const std::string& b) { return t.line(a) < t.line(b); });
  return k;
}

GroundCalibration read_entry(const SpecTable& e) {
  e.allow({"material", "law", "radius_m", "sigma_v_Pa", "pack_placement", "seeds", "commit", "date", "cpu_s", "set", "target",
           "achieved", "conditions"});
  GroundCalibration c;
  c.where = e.path();
  c.line = e.line("material");
  c.material = need_str(e, "material", "the name of a [materials.NAME] of the case");
  c.law = need_str(e, "law", "the contact law it was calibrated with (materials.*.law)");
  if (const KeySpec* k = find_key_spec("materials.x.law"); k && std::find(k->choices.begin(), k->choices.end(), c.law) == k->choices.end())
    bad(e, "law", "found \"" + c.law + "\"", "a contact law of materials.*.law");
  c.radius = need_num(e, "radius_m", "the mean disc radius R̄ it holds for, in m");
  if (auto p = range_problem(*find_key_spec("materials.x.radius_m"), c.radius); p || !(c.radius > 0))
    bad(e, "radius_m", p ? p->first : "found " + num_text(c.radius), p ? p->second : "R̄ > 0 m");
  c.sigma_v = opt_nonneg(e, "sigma_v_Pa", " Pa");
  if (e.has("pack_placement")) {
    c.pack_placement = need_str(e, "pack_placement", "the fabric of the element, \"random\" or \"stratified\" (stages.pack.placement)");
    const KeySpec* k = find_key_spec("stages.pack.placement");
    if (k && std::find(k->choices.begin(), k->choices.end(), *c.pack_placement) == k->choices.end())
      bad(e, "pack_placement", "found \"" + *c.pack_placement + "\"",
          "\"random\" or \"stratified\": the stages.pack.placement of the element's column");
  }
  c.seeds = e.ints("seeds");
  if (c.seeds.empty()) bad(e, "seeds", e.has("seeds") ? "an empty list" : "missing", "the packing seeds of the calibration, [1, 2, ...]");
  for (size_t i = 0; i < c.seeds.size(); ++i) {
    if (c.seeds[i] < 0) bad(e, "seeds", fmt::format("seed {} is {}", i, c.seeds[i]), "seeds ≥ 0 (run.seed)");
    for (size_t j = 0; j < i; ++j)
      if (c.seeds[j] == c.seeds[i]) bad(e, "seeds", fmt::format("seed {} appears twice", c.seeds[i]), "distinct seeds");
  }
  c.commit = need_str(e, "commit", "the commit of the ryudo that calibrated (git describe --always --dirty)");
  c.date = need_str(e, "date", "the date of the calibration, \"YYYY-MM-DD\" or \"YYYY-MM-DDTHH:MM:SSZ\" (UTC)");
  if (!iso_date(c.date)) bad(e, "date", "found \"" + c.date + "\"", "\"YYYY-MM-DD\" or \"YYYY-MM-DDTHH:MM:SSZ\" (UTC)");
  c.cpu_s = opt_nonneg(e, "cpu_s", " s");

  // the contact parameters it sets
  const SpecTable set = need_table(e, "set", "a [calibration.set] table: the contact parameters the calibration sets");
  std::set<std::string> allowed(ground_settable_keys().begin(), ground_settable_keys().end());
  std::string list;
  for (const auto& k : ground_settable_keys()) list += (list.empty() ? "" : ", ") + k;
  set.allow(allowed, "a contact parameter the calibration sets: one of " + list);
  for (const auto& key : in_file_order(set)) {
    const double v = need_num(set, key, "a number");
    if (auto p = range_problem(*find_key_spec("materials.x." + key), v)) bad(set, key, p->first, p->second);
    if (!law_reads(c.law, key)) {
      std::string read;
      for (const auto& k : ground_settable_keys())
        if (law_reads(c.law, k)) read += (read.empty() ? "" : ", ") + k;
      bad(set, key, fmt::format("{} is not read by law \"{}\" (the entry's law)", key, c.law),
          "a key law " + c.law + " reads: " + read);
    }
    c.set.push_back({key, v, set.line(key)});
  }
  if (c.set.empty()) bad(e, "set", "an empty table", "the contact parameters the calibration sets (one of " + list + ")");

  // targets and what was reached
  const SpecTable tg = need_table(e, "target", "a [calibration.target] table (G_Pa, tau_max_Pa, and R_L20, N_L for a liquefiable layer)");
  tg.allow({"G_Pa", "tau_max_Pa", "R_L20", "N_L"});
  c.target_G = need_pos(tg, "G_Pa", "the target small-strain G in Pa");
  c.target_tau = need_pos(tg, "tau_max_Pa", "the target peak τ in Pa");
  c.target_R_L20 = tg.num("R_L20");
  c.target_N_L = tg.num("N_L");
  if (c.target_R_L20.has_value() != c.target_N_L.has_value())
    bad(tg, c.target_R_L20 ? "N_L" : "R_L20", "missing (the other is given)",
        "R_L20 and N_L together (a liquefiable layer), or neither");
  if (c.target_R_L20 && !(*c.target_R_L20 > 0)) bad(tg, "R_L20", "found " + num_text(*c.target_R_L20), "a stress ratio > 0");
  if (c.target_N_L && !(*c.target_N_L > 0)) bad(tg, "N_L", "found " + num_text(*c.target_N_L), "a number of cycles > 0");
  const SpecTable ac = need_table(e, "achieved", "a [calibration.achieved] table (the seed means and standard errors reached)");
  ac.allow({"G_Pa", "G_se_Pa", "tau_max_Pa", "tau_max_se_Pa", "N_L", "N_L_se", "N_L_censored", "N_L_seeds", "N_L_estimate", "N_L_cap",
            "N_L_sigma_ln", "N_L_liquefied_mean", "N_L_lower_bound", "N_L_median", "N_L_sd_ln", "N_L_ppcc", "N_L_weibull_mean",
            "N_L_weibull_ppcc"});
  c.G_mean = need_pos(ac, "G_Pa", "the seed-mean small-strain G reached, in Pa");
  c.G_se = need_nonneg(ac, "G_se_Pa", "its standard error over the seeds, in Pa");
  c.tau_mean = need_pos(ac, "tau_max_Pa", "the seed-mean peak τ reached, in Pa");
  c.tau_se = need_nonneg(ac, "tau_max_se_Pa", "its standard error over the seeds, in Pa");
  if (c.target_N_L) {
    c.N_L_mean = need_pos(ac, "N_L", "the seed-mean N_L at R_L20 reached (the target has R_L20 and N_L)");
    c.N_L_se = need_nonneg(ac, "N_L_se", "its standard error over the seeds");
    c.N_L_censored = ac.integer("N_L_censored");
    // the cyclic tests' own seeds when they are not the calibration's (calib, #20: N_L needs more seeds than G for se ≤ 2 cycles)
    if (ac.has("N_L_seeds")) {
      c.N_L_seeds = ac.ints("N_L_seeds");
      if (c.N_L_seeds.empty()) bad(ac, "N_L_seeds", "an empty list", "the packing seeds of N_L, [1, 2, ...] (or no key: seeds)");
      for (size_t i = 0; i < c.N_L_seeds.size(); ++i) {
        if (c.N_L_seeds[i] < 0) bad(ac, "N_L_seeds", fmt::format("seed {} is {}", i, c.N_L_seeds[i]), "seeds ≥ 0 (run.seed)");
        for (size_t j = 0; j < i; ++j)
          if (c.N_L_seeds[j] == c.N_L_seeds[i]) bad(ac, "N_L_seeds", fmt::format("seed {} appears twice", c.N_L_seeds[i]), "distinct seeds");
      }
    }
    const size_t n_L = c.N_L_seeds.empty() ? c.seeds.size() : c.N_L_seeds.size();
    if (c.N_L_censored && (*c.N_L_censored < 0 || *c.N_L_censored > static_cast<long long>(n_L)))
      bad(ac, "N_L_censored", fmt::format("found {}", *c.N_L_censored), fmt::format("0 to {} (the seeds of N_L)", n_L));
    // how N_L was estimated (session 16): the log-normal fit with censored seeds, and the figures beside it
    c.N_L_estimate = ac.str("N_L_estimate");
    if (c.N_L_estimate) {
      if (*c.N_L_estimate != kNLEstimateLognormal)
        bad(ac, "N_L_estimate", "\"" + *c.N_L_estimate + "\"",
            std::string("\"") + kNLEstimateLognormal + "\" (the log-normal fit with censored seeds), or no key (the arithmetic seed mean)");
      if (!c.N_L_censored) bad(ac, "N_L_censored", "missing", "the seeds of N_L that did not liquefy within N_L_cap (with N_L_estimate)");
      c.N_L_cap = need_pos(ac, "N_L_cap", "the cyclic tests' cycle cap, where a seed is censored (with N_L_estimate)");
      c.N_L_sigma_ln = need_nonneg(ac, "N_L_sigma_ln", "σ̂ of ln N from the fit (with N_L_estimate)");
      c.N_L_liquefied_mean = opt_nonneg(ac, "N_L_liquefied_mean", " (cycles)");
      c.N_L_lower_bound = opt_nonneg(ac, "N_L_lower_bound", " (cycles)");
      c.N_L_median = opt_nonneg(ac, "N_L_median", " (cycles)");
      c.N_L_sd_ln = opt_nonneg(ac, "N_L_sd_ln", "");
      c.N_L_ppcc = ac.num("N_L_ppcc");
      if (c.N_L_ppcc && !(*c.N_L_ppcc >= -1 && *c.N_L_ppcc <= 1)) bad(ac, "N_L_ppcc", "found " + num_text(*c.N_L_ppcc), "a correlation in [−1, 1]");
      c.N_L_weibull_mean = ac.num("N_L_weibull_mean");
      if (c.N_L_weibull_mean && !(*c.N_L_weibull_mean > 0))
        bad(ac, "N_L_weibull_mean", "found " + num_text(*c.N_L_weibull_mean), "the Weibull mean N_L > 0 (cycles)");
      c.N_L_weibull_ppcc = ac.num("N_L_weibull_ppcc");
      if (c.N_L_weibull_ppcc && !(*c.N_L_weibull_ppcc >= -1 && *c.N_L_weibull_ppcc <= 1))
        bad(ac, "N_L_weibull_ppcc", "found " + num_text(*c.N_L_weibull_ppcc), "a correlation in [−1, 1]");
    } else {
      for (const char* k : {"N_L_cap", "N_L_sigma_ln", "N_L_liquefied_mean", "N_L_lower_bound", "N_L_median", "N_L_sd_ln", "N_L_ppcc",
                            "N_L_weibull_mean", "N_L_weibull_ppcc"})
        if (ac.has(k)) bad(ac, k, "given without N_L_estimate", "N_L_estimate = \"lognormal_mle\" beside it (the figures of the log-normal fit)");
    }
  } else {
    for (const char* k : {"N_L", "N_L_se", "N_L_censored", "N_L_seeds", "N_L_estimate", "N_L_cap", "N_L_sigma_ln", "N_L_liquefied_mean",
                          "N_L_lower_bound", "N_L_median", "N_L_sd_ln", "N_L_ppcc", "N_L_weibull_mean", "N_L_weibull_ppcc"})
      if (ac.has(k)) bad(ac, k, "given without a liquefaction target", "target.R_L20 and target.N_L beside it, or no N_L here");
  }

  // conditions: material keys the calibration holds for
  if (auto cond = e.table("conditions")) {
    for (const auto& key : in_file_order(*cond)) {
      const KeySpec* k = find_key_spec("materials.x." + key);
      if (!k || key == "group" || key == "law" || key == "radius_m" || allowed.count(key))
        bad(*cond, key, "not a condition",
            "a material key the calibration holds for (materials.*.<key>, e.g. porosity, radius_range, G_Pa, sigma_ini_Pa), "
            "not group, law, radius_m or a key of [calibration.set]");
      GroundCalibration::Condition cd;
      cd.key = key;
      cd.line = cond->line(key);
      switch (k->type) {
        case KeyType::Float:
        case KeyType::Int: cd.nums = {need_num(*cond, key, "a number")}; cd.text = num_text(cd.nums[0]); break;
        case KeyType::FloatArray:
          cd.nums = cond->nums(key);
          for (double v : cd.nums) cd.text += (cd.text.empty() ? "[" : ", ") + num_text(v);
          cd.text += "]";
          break;
        case KeyType::String: cd.str = cond->str(key); cd.text = "\"" + *cd.str + "\""; break;
        case KeyType::Bool: cd.flag = cond->flag(key); cd.text = *cd.flag ? "true" : "false"; break;
        default: bad(*cond, key, "not a condition", "a number, string, boolean or array of numbers key");
      }
      c.conditions.push_back(std::move(cd));
    }
  }
  return c;
}

// the case's value of a material key against a condition; "" when equal, else the case's value as text
std::string condition_differs(const CaseFile& cs, const std::string& key, const GroundCalibration::Condition& cd) {
  const KeySpec* k = find_key_spec(key);
  if (cd.str) {
    const std::string v = cs.str(key);
    return v == *cd.str ? "" : "\"" + v + "\"";
  }
  if (cd.flag) {
    const bool v = cs.flag(key);
    return v == *cd.flag ? "" : (v ? "true" : "false");
  }
  std::vector<double> v;
  if (k->type == KeyType::FloatArray) v = cs.nums(key);
  else if (cs.has(key)) v = {cs.num(key)};
  else {
    try {
      v = {cs.num(key)};  // the schema default
    } catch (const InputError&) {
      return "absent";
    }
  }
  bool eq = v.size() == cd.nums.size();
  for (size_t i = 0; eq && i < v.size(); ++i) eq = same(v[i], cd.nums[i]);
  if (eq) return "";
  if (v.size() == 1 && k->type != KeyType::FloatArray) return num_text(v[0]);
  std::string t;
  for (double x : v) t += (t.empty() ? "[" : ", ") + num_text(x);
  return t + "]";
}

void set_value(MaterialSpec& m, const std::string& key, double v) {
  if (key == "kn_N_per_m") { m.kn = v; m.kn_given = true; }
  else if (key == "ks_N_per_m") m.ks = v;
  else if (key == "friction_deg") { m.friction_deg = v; m.friction_given = true; }
  else if (key == "rolling_friction") m.rolling_friction = v;
  else if (key == "contact_G_factor") m.contact_G_factor = v;
  else if (key == "tan_phi_max") m.tan_phi_max = v;
  else if (key == "alpha") m.alpha = v;
  else if (key == "beta") m.beta = v;
  else if (key == "gamma_tv") m.gamma_tv = v;
}

// "line N" of a case key, or the --set that gave it
std::string case_origin(const CaseFile& cs, const std::string& key) {
  const std::string o = cs.overridden(key);
  if (!o.empty()) return "--set " + o;
  return cs.has(key) ? fmt::format("line {}", cs.line(key)) : std::string("the schema default");
}

}  // namespace

const std::vector<std::string>& ground_settable_keys() {
  static const std::vector<std::string> k = {"kn_N_per_m", "ks_N_per_m", "friction_deg", "rolling_friction", "contact_G_factor",
                                             "tan_phi_max", "alpha",      "beta",         "gamma_tv"};
  return k;
}

GroundFile parse_ground(const std::string& text, const std::string& file) {
  const SpecTable t = parse_spec(text, file, kWhat);
  t.allow({"format", "case", "calibration"});
  GroundFile g;
  g.file = file;
  g.text = text;
  g.sha256 = sha256_hex(text);
  const auto format = t.integer("format");
  if (!format) bad(t, "format", "missing", "format = 1 (the ground-calibration file format)");
  if (*format != 1) bad(t, "format", fmt::format("found {}", *format), "format = 1 (the one this ryudo reads)");
  if (auto c = t.str("case")) g.case_file = *c;
  const auto entries = t.tables("calibration");
  if (entries.empty()) bad(t, "calibration", "no [[calibration]] entry", "one [[calibration]] per calibrated (material, radius)");
  for (const auto& e : entries) g.entries.push_back(read_entry(e));
  return g;
}

namespace {
std::string toml_string(const std::string& v) {
  std::string o = "\"";
  for (unsigned char ch : v) {
    if (ch == '"' || ch == '\\') o += '\\', o += static_cast<char>(ch);
    else if (ch < 0x20 || ch == 0x7f) o += fmt::format("\\u{:04x}", ch);
    else o += static_cast<char>(ch);
  }
  return o + "\"";
}
// a number in its shortest round-trip spelling, always a TOML float or integer
std::string toml_number(double v) { return fmt::format("{}", v); }
}  // namespace

std::string ground_toml(const GroundFile& g) {
  std::string t = "# Ground calibration (docs/case-format.md, \"The ground-calibration file\"), written by ryudo\n";
  t += "format = 1\n";
  if (!g.case_file.empty()) t += "case = " + toml_string(g.case_file) + "\n";
  for (const auto& e : g.entries) {
    t += "\n[[calibration]]\n";
    t += "material = " + toml_string(e.material) + "\n";
    t += "law = " + toml_string(e.law) + "\n";
    t += "radius_m = " + toml_number(e.radius) + "\n";
    if (e.sigma_v) t += "sigma_v_Pa = " + toml_number(*e.sigma_v) + "\n";
    if (e.pack_placement) t += "pack_placement = " + toml_string(*e.pack_placement) + "\n";
    std::string seeds;
    for (long long s : e.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
    t += "seeds = [" + seeds + "]\n";
    t += "commit = " + toml_string(e.commit) + "\n";
    t += "date = " + toml_string(e.date) + "\n";
    if (e.cpu_s) t += "cpu_s = " + toml_number(*e.cpu_s) + "\n";
    t += "\n[calibration.set]\n";
    for (const auto& v : e.set) t += v.key + " = " + toml_number(v.value) + "\n";
    t += "\n[calibration.target]\nG_Pa = " + toml_number(e.target_G) + "\ntau_max_Pa = " + toml_number(e.target_tau) + "\n";
    if (e.target_R_L20) t += "R_L20 = " + toml_number(*e.target_R_L20) + "\n";
    if (e.target_N_L) t += "N_L = " + toml_number(*e.target_N_L) + "\n";
    t += "\n[calibration.achieved]\nG_Pa = " + toml_number(e.G_mean) + "\nG_se_Pa = " + toml_number(e.G_se) +
         "\ntau_max_Pa = " + toml_number(e.tau_mean) + "\ntau_max_se_Pa = " + toml_number(e.tau_se) + "\n";
    if (e.N_L_mean) t += "N_L = " + toml_number(*e.N_L_mean) + "\n";
    if (e.N_L_se) t += "N_L_se = " + toml_number(*e.N_L_se) + "\n";
    if (e.N_L_censored) t += "N_L_censored = " + std::to_string(*e.N_L_censored) + "\n";
    if (!e.N_L_seeds.empty()) {
      std::string ns;
      for (long long x : e.N_L_seeds) ns += (ns.empty() ? "" : ", ") + std::to_string(x);
      t += "N_L_seeds = [" + ns + "]\n";
    }
    if (e.N_L_estimate) t += "N_L_estimate = " + toml_string(*e.N_L_estimate) + "\n";
    for (const auto& [k, v] : {std::pair{"N_L_cap", e.N_L_cap}, std::pair{"N_L_sigma_ln", e.N_L_sigma_ln},
                               std::pair{"N_L_liquefied_mean", e.N_L_liquefied_mean}, std::pair{"N_L_lower_bound", e.N_L_lower_bound},
                               std::pair{"N_L_median", e.N_L_median}, std::pair{"N_L_sd_ln", e.N_L_sd_ln}, std::pair{"N_L_ppcc", e.N_L_ppcc},
                               std::pair{"N_L_weibull_mean", e.N_L_weibull_mean}, std::pair{"N_L_weibull_ppcc", e.N_L_weibull_ppcc}})
      if (v) t += std::string(k) + " = " + toml_number(*v) + "\n";
    if (!e.conditions.empty()) {
      t += "\n[calibration.conditions]\n";
      for (const auto& c : e.conditions) {
        t += c.key + " = ";
        if (c.str) t += toml_string(*c.str);
        else if (c.flag) t += *c.flag ? "true" : "false";
        else if (const KeySpec* k = find_key_spec("materials.x." + c.key); k && k->type == KeyType::FloatArray) {
          std::string a;
          for (double v : c.nums) a += (a.empty() ? "" : ", ") + toml_number(v);
          t += "[" + a + "]";
        } else t += toml_number(c.nums.empty() ? 0.0 : c.nums[0]);
        t += "\n";
      }
    }
  }
  return t;
}

void put_calibration(GroundFile& g, GroundCalibration e) {
  for (size_t i = 0; i < g.entries.size(); ++i)
    if (g.entries[i].material == e.material && same(g.entries[i].radius, e.radius)) {
      e.where = g.entries[i].where;
      g.entries[i] = std::move(e);
      return;
    }
  e.where = fmt::format("calibration[{}]", g.entries.size());
  g.entries.push_back(std::move(e));
}

GroundFile read_ground(const std::filesystem::path& path) {
  return parse_ground(read_input_file(path, "ground-calibration file", std::uintmax_t(4) << 20, kWhat), path.string());
}

std::optional<GroundFile> read_case_ground(const CaseFile& cs) {
  if (!cs.has("ground.file") || cs.str("ground.file").empty()) return std::nullopt;  // "": the case's own parameters
  const std::filesystem::path f = cs.file("ground.file");
  std::string text;
  try {
    text = read_input_file(f, "ground-calibration file", std::uintmax_t(4) << 20, kWhat);
  } catch (const InputError& e) {
    cs.fail("ground.file", e.what(), "a readable ground-calibration file");
  }
  return parse_ground(text, f.string());
}

std::vector<MaterialGround> apply_ground(const CaseFile& cs, const GroundFile& g, std::vector<MaterialSpec>& mats) {
  auto at = [&](const GroundCalibration& e, const std::string& key) {
    return fmt::format("{}.{}", e.where, key) + (key == "material" && e.line > 0 ? fmt::format(" (line {})", e.line) : "");
  };
  // entries against the case: its materials, their laws, one entry per (material, radius)
  std::string names;
  for (const auto& m : mats) names += (names.empty() ? "" : ", ") + m.name;
  for (size_t i = 0; i < g.entries.size(); ++i) {
    const auto& e = g.entries[i];
    auto it = std::find_if(mats.begin(), mats.end(), [&](const MaterialSpec& m) { return m.name == e.material; });
    if (it == mats.end())
      throw InputError(g.file, at(e, "material"), "\"" + e.material + "\" is not a material of the case " + cs.path().string(),
                       "one of: " + names);
    if (e.law != it->law)
      throw InputError(g.file, at(e, "material"),
                       fmt::format("{} was calibrated with law \"{}\"; the case runs it with \"{}\" ({})", e.material, e.law, it->law,
                                   case_origin(cs, it->where + ".law")),
                       "a calibration made with the law the case runs (calibrate it again, or set the case's law back)");
    for (size_t j = 0; j < i; ++j)
      if (g.entries[j].material == e.material && same(g.entries[j].radius, e.radius))
        throw InputError(g.file, at(e, "material"),
                         fmt::format("a second calibration of {} at R̄ = {} m (the first: {})", e.material, num_text(e.radius),
                                     at(g.entries[j], "material")),
                         "one [[calibration]] per (material, radius)");
  }
  std::vector<MaterialGround> out(mats.size());
  for (size_t k = 0; k < mats.size(); ++k) {
    MaterialSpec& m = mats[k];
    MaterialGround& st = out[k];
    std::string radii;
    for (size_t i = 0; i < g.entries.size(); ++i) {
      const auto& e = g.entries[i];
      if (e.material != m.name) continue;
      if (same(e.radius, m.radius)) st.entry = static_cast<int>(i);
      else radii += (radii.empty() ? "" : ", ") + num_text(e.radius);
    }
    if (st.entry < 0) {
      st.reason = radii.empty() ? "the ground file holds no calibration of it"
                                : fmt::format("no calibration at R̄ = {} m (the ground file calibrates it at R̄ = {} m)",
                                              num_text(m.radius), radii);
      continue;
    }
    const GroundCalibration& e = g.entries[st.entry];
    st.calibrated = true;
    for (const auto& v : e.set) {
      const std::string key = m.where + "." + v.key;
      const std::string o = cs.overridden(key);
      if (!o.empty()) {  // --set wins over the calibration, and the material runs off it
        st.calibrated = false;
        st.reason += fmt::format("{}--set {} replaces the calibrated {} = {}", st.reason.empty() ? "" : "; ", o, v.key, num_text(v.value));
        continue;
      }
      if (cs.has(key) && cs.num(key) != v.value)
        st.notes.push_back(fmt::format("{} = {} ({}) replaced by the calibration's {} ({}.set.{}, line {})", key, num_text(cs.num(key)),
                                       case_origin(cs, key), num_text(v.value), e.where, v.key, v.line));
      set_value(m, v.key, v.value);
    }
    // the layer the calibration aimed at against the layer the case describes (where the case gives the key)
    struct Aim {
      const char* key;
      std::optional<double> value;
      const char* entry_key;
    };
    for (const Aim& a : {Aim{"G_Pa", e.target_G, "target.G_Pa"}, Aim{"tau_max_Pa", e.target_tau, "target.tau_max_Pa"},
                         Aim{"sigma_ini_Pa", e.sigma_v, "sigma_v_Pa"}, Aim{"R_L20", e.target_R_L20, "target.R_L20"}}) {
      const std::string key = m.where + "." + a.key;
      if (!a.value || !cs.has(key) || same(cs.num(key), *a.value)) continue;
      st.calibrated = false;
      st.reason += fmt::format("{}{} = {} ({}) differs from the {} = {} the calibration aimed at ({}.{})", st.reason.empty() ? "" : "; ",
                               key, num_text(cs.num(key)), case_origin(cs, key), a.entry_key, num_text(*a.value), e.where,
                               a.entry_key);
    }
    // what the entry did not calibrate or did not reach (calib's request 00:58): a layer the case gives R_L20 needs the
    // entry's liquefaction target (α is calibrated against it), and the achieved seed means of G and τ_max must be
    // within kAchievedTolerance of the entry's targets
    if (const std::string key = m.where + ".R_L20"; cs.has(key) && !e.target_R_L20) {
      st.calibrated = false;
      st.reason += fmt::format("{}{} = {} ({}) but {} has no liquefaction target ({}.target.R_L20, N_L): its α is not calibrated",
                               st.reason.empty() ? "" : "; ", key, num_text(cs.num(key)), case_origin(cs, key), e.where, e.where);
    }
    for (const auto& [what, reached, aim] : {std::tuple{"G_Pa", e.G_mean, e.target_G}, std::tuple{"tau_max_Pa", e.tau_mean, e.target_tau}}) {
      if (std::fabs(reached / aim - 1) <= kAchievedTolerance) continue;
      st.calibrated = false;
      st.reason += fmt::format("{}{}.achieved.{} = {} misses its target {} by {:+.1f} % (more than {:g} %)", st.reason.empty() ? "" : "; ",
                               e.where, what, num_text(reached), num_text(aim), 100 * (reached / aim - 1), 100 * kAchievedTolerance);
    }
    // the liquefaction resistance reached (calib's request 06:25): N_L within kAchievedNLCycles of the target, no
    // seed censored (a seed that did not liquefy within the test's cycle cap makes the seed mean a lower bound)
    if (e.target_N_L && e.N_L_mean && std::fabs(*e.N_L_mean - *e.target_N_L) > kAchievedNLCycles) {
      st.calibrated = false;
      st.reason += fmt::format("{}{}.achieved.N_L = {} misses its target {} by {:+.2f} cycles (more than {:g})", st.reason.empty() ? "" : "; ",
                               e.where, num_text(*e.N_L_mean), num_text(*e.target_N_L), *e.N_L_mean - *e.target_N_L, kAchievedNLCycles);
    }
    const bool lognormal = e.N_L_estimate && *e.N_L_estimate == kNLEstimateLognormal;
    const long long n_L = static_cast<long long>(e.N_L_seeds.empty() ? e.seeds.size() : e.N_L_seeds.size());
    if (e.target_N_L && lognormal) {  // the log-normal estimate: censored seeds enter the fit, within the decision's limits
      if (e.N_L_censored && static_cast<double>(*e.N_L_censored) > kAchievedNLCensoredShare * static_cast<double>(n_L)) {
        st.calibrated = false;
        st.reason += fmt::format("{}{}.achieved.N_L_censored = {} of {} seeds (more than {:g} %)", st.reason.empty() ? "" : "; ", e.where,
                                 *e.N_L_censored, n_L, 100 * kAchievedNLCensoredShare);
      }
      if (e.N_L_se && *e.N_L_se > kAchievedNLse) {
        st.calibrated = false;
        st.reason += fmt::format("{}{}.achieved.N_L_se = {} (more than {:g} cycles)", st.reason.empty() ? "" : "; ", e.where,
                                 num_text(*e.N_L_se), kAchievedNLse);
      }
      if (n_L < kAchievedNLSeeds) {
        st.calibrated = false;
        st.reason += fmt::format("{}{}: N_L on {} seeds (the log-normal estimate needs at least {})", st.reason.empty() ? "" : "; ", e.where,
                                 n_L, kAchievedNLSeeds);
      }
    } else if (e.target_N_L && e.N_L_censored && *e.N_L_censored > 0) {
      st.calibrated = false;
      st.reason += fmt::format("{}{}.achieved.N_L_censored = {}: seed(s) that did not liquefy, so achieved.N_L = {} is a lower bound, not "
                               "a seed mean", st.reason.empty() ? "" : "; ", e.where, *e.N_L_censored,
                               e.N_L_mean ? num_text(*e.N_L_mean) : std::string("?"));
    }
    // the fabric: the element's column packed as the case packs its section (absent in the entry: random)
    if (const std::string fab = e.fabric(), have = cs.str("stages.pack.placement"); fab != have) {
      st.calibrated = false;
      st.reason += fmt::format("{}stages.pack.placement = \"{}\" ({}) but {} was measured on the \"{}\" fabric ({}.pack_placement{}): "
                               "the same contacts give another G and N_L on it",
                               st.reason.empty() ? "" : "; ", have, case_origin(cs, "stages.pack.placement"), e.where, fab, e.where,
                               e.pack_placement ? "" : ", absent: random");
    }
    for (const auto& cd : e.conditions) {
      const std::string key = m.where + "." + cd.key;
      const std::string have = condition_differs(cs, key, cd);
      if (have.empty()) continue;
      st.calibrated = false;
      st.reason += fmt::format("{}{} = {} ({}) differs from the {} the calibration holds for ({}.conditions.{}, line {})",
                               st.reason.empty() ? "" : "; ", key, have, case_origin(cs, key), cd.text,
                               e.where, cd.key, cd.line);
    }
  }
  if (cs.flag("ground.required"))
    for (size_t k = 0; k < mats.size(); ++k)
      if (!out[k].calibrated) {
        const std::string key = mats[k].where + ".radius_m";
        throw InputError(cs.path().string(), key + " (" + case_origin(cs, key) + ")",
                         fmt::format("{} is not calibrated: {} (ground file {})", mats[k].name, out[k].reason, g.file),
                         "a [[calibration]] of every material at the radius it runs at, "
                         "or ground.required = false to run uncalibrated materials");
      }
  return out;
}

}  // namespace ryudo::io
