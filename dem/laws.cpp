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

}  // namespace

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

double k_max(const LawParams& p) {
  return std::visit([](const auto& q) { return q.k_max(); }, p);
}

void validate(const LawParams& p, const std::string& where) {
  std::visit([&](const auto& q) { q.validate(where); }, p);
}

const std::vector<LawInfo>& law_registry() {
  // name            available  keys (SI)                                  summary
  static const std::vector<LawInfo> table = {
      {"linear",      true,  {"kn", "kt", "mu", "zeta_n", "zeta_t"},
       "linear normal spring (no tension) + tangential spring with Coulomb slider, optional damping ratios"},
      {"hooke_bench", true,  {"kn", "kt", "mu", "gamma_n", "gamma_t"},
       "LAMMPS gran/hooke/history mirrored exactly (dashpot may pull; Coulomb cap on damped normal force)"},
      {"iwan_sand",   false, {}, "Iwan shear x sand pore-pressure law (not in this build yet)"},
      {"iwan_clay",   false, {}, "Iwan shear x clay pore-pressure law (not in this build yet)"},
      {"iwan_dry",    false, {}, "Iwan shear, no pore pressure (not in this build yet)"},
      {"bonded",      false, {}, "bonded contact (not in this build yet)"},
  };
  return table;
}

const char* law_name(LawKind k) {
  switch (k) {
    case LawKind::linear: return "linear";
    case LawKind::hooke_bench: return "hooke_bench";
  }
  return "?";
}

LawParams make_law(const std::string& name, const std::map<std::string, double>& values,
                   const std::string& file, const std::string& where) {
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
                     "linear or hooke_bench");
  for (const auto& [k, v] : values) {
    bool known = false;
    for (const char* key : info->keys) known = known || k == key;
    if (!known) {
      std::string keys;
      for (const char* key : info->keys) keys += (keys.empty() ? "" : ", ") + std::string(key);
      throw InputError(file, where + "." + k, "unknown key for law " + name, "one of " + keys);
    }
  }
  auto get = [&](const char* key, bool required, double dflt) {
    auto it = values.find(key);
    if (it == values.end()) {
      if (required) throw InputError(file, where + "." + key, "missing", "a value for law " + name);
      return dflt;
    }
    return it->second;
  };
  LawParams out;
  try {
    if (name == "linear") {
      LinearLaw::Params p{get("kn", true, 0), get("kt", true, 0), get("mu", true, 0), get("zeta_n", false, 0),
                          get("zeta_t", false, 0)};
      p.validate(where);
      out = p;
    } else {
      HookeBenchLaw::Params p{get("kn", true, 0), get("kt", true, 0), get("mu", true, 0),
                              get("gamma_n", false, 0), get("gamma_t", false, 0)};
      p.validate(where);
      out = p;
    }
  } catch (const InputError& e) {
    if (file.empty()) throw;
    throw InputError(file + ": " + e.what());
  }
  return out;
}

}  // namespace ryudo::dem
