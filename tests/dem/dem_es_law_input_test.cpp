// The typed entry of the effective-stress laws (dem::EsLawInput, make_es_law) against the string-map
// form of make_law: the same values and options give the same parameters, member by member, and the
// same errors (file and key named); a law that is not an effective-stress law is refused.
#include <catch2/catch.hpp>

#include <functional>
#include <map>
#include <string>
#include <variant>

#include "core/error.hpp"
#include "dem/laws.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

const std::map<std::string, double> kSand = {
    {"kn_N_per_m", 5e7}, {"kt_N_per_m", 4e7}, {"friction_deg", 20.0}, {"G_Pa", 5e7}, {"K_Pa", 1e8},
    {"K_pp_Pa", 2e8}, {"tau_max_Pa", 25e3}, {"sigma_ini_Pa", 50e3}, {"alpha", 0.02}, {"beta", 0.1},
    {"iwan_elements", 20}, {"r_min", 0.05}, {"tan_phi_max", 0.6}, {"gamma_tv", 2e-4}, {"contact_G_factor", 1.5}};

EsLawInput typed_sand() {
  EsLawInput e;
  e.kn = 5e7; e.kt = 4e7; e.friction_deg = 20.0; e.G = 5e7; e.K = 1e8; e.K_pp = 2e8; e.tau_max = 25e3;
  e.sigma_ini = 50e3; e.alpha = 0.02; e.beta = 0.1; e.iwan_elements = 20; e.r_min = 0.05; e.tan_phi_max = 0.6;
  e.gamma_tv = 2e-4; e.contact_G_factor = 1.5;
  return e;
}

void same_pore(const contact::PoreParams& a, const contact::PoreParams& b) {
  CHECK(a.law == b.law);
  CHECK(a.sigma_ini == b.sigma_ini);
  CHECK(a.G0 == b.G0);
  CHECK(a.K == b.K);
  CHECK(a.K_pp == b.K_pp);
  CHECK(a.alpha == b.alpha);
  CHECK(a.beta == b.beta);
  CHECK(a.mv_choice == b.mv_choice);
  CHECK(a.energy == b.energy);
  CHECK(a.negative_u == b.negative_u);
  CHECK(a.r_min == b.r_min);
  CHECK(a.clay_area == b.clay_area);
  CHECK(a.contact_area == b.contact_area);
  CHECK(a.shear_update == b.shear_update);
  CHECK(a.shear_cap == b.shear_cap);
  CHECK(a.tan_phi_max == b.tan_phi_max);
  CHECK(a.gamma_tv == b.gamma_tv);
  CHECK(a.ee_nonnegative == b.ee_nonnegative);
  CHECK(a.mv == b.mv);
  CHECK(a.drained_sand == b.drained_sand);
}

void same_law(const LawParams& a, const LawParams& b) {
  REQUIRE(a.index() == b.index());
  if (const auto* p = std::get_if<IwanClosedLaw::Params>(&a)) {
    const auto& q = std::get<IwanClosedLaw::Params>(b);
    CHECK(p->kn == q.kn);
    CHECK(p->kt == q.kt);
    CHECK(p->mu == q.mu);
    CHECK(p->es.iwan.G0 == q.es.iwan.G0);
    CHECK(p->es.iwan.tau_max == q.es.iwan.tau_max);
    CHECK(p->es.iwan.gamma_r == q.es.iwan.gamma_r);
    CHECK(p->es.iwan.c == q.es.iwan.c);
    CHECK(p->es.iwan.inv_gamma_r == q.es.iwan.inv_gamma_r);
    same_pore(p->es.pore, q.es.pore);
  } else {
    const auto& p2 = std::get<IwanDiscreteLaw::Params>(a);
    const auto& q = std::get<IwanDiscreteLaw::Params>(b);
    CHECK(p2.kn == q.kn);
    CHECK(p2.kt == q.kt);
    CHECK(p2.mu == q.mu);
    REQUIRE(p2.es.iwan.M == q.es.iwan.M);
    for (int k = 0; k < p2.es.iwan.M; ++k) {
      CHECK(p2.es.iwan.G[k] == q.es.iwan.G[k]);
      CHECK(p2.es.iwan.tau_y[k] == q.es.iwan.tau_y[k]);
    }
    same_pore(p2.es.pore, q.es.pore);
  }
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("make_es_law: typed input gives the parameters of the string maps", "[dem][iwan]") {
  // every numeric key given; options at their defaults, then each option at its other value
  SECTION("defaults") {
    for (const char* law : {"iwan_sand", "iwan_clay", "iwan_dry"}) {
      auto v = kSand;
      if (std::string(law) != "iwan_sand") v.erase("K_pp_Pa");
      EsLawInput e = typed_sand();
      if (std::string(law) != "iwan_sand") e.K_pp.reset();
      same_law(make_law(law, v, std::map<std::string, std::string>{}), make_es_law(law, e));
    }
  }
  SECTION("each option") {
    const std::map<std::string, std::string> other = {
        {"iwan", "discrete"}, {"m_v", "bulk"}, {"energy", "scaled"}, {"clay_area", "paper"},
        {"contact_area", "initial"}, {"shear_update", "total"}, {"eq10_energy", "nonnegative"},
        {"negative_u", "true"}, {"shear_cap", "false"}};
    for (const auto& [k, val] : other) {
      EsLawInput e = typed_sand();
      if (k == "iwan") e.iwan = val;
      if (k == "m_v") e.m_v = val;
      if (k == "energy") e.energy = val;
      if (k == "clay_area") e.clay_area = val;
      if (k == "contact_area") e.contact_area = val;
      if (k == "shear_update") e.shear_update = val;
      if (k == "eq10_energy") e.eq10_energy = val;
      if (k == "negative_u") e.negative_u = true;
      if (k == "shear_cap") e.shear_cap = false;
      INFO(k);
      same_law(make_law("iwan_sand", kSand, {{k, val}}), make_es_law("iwan_sand", e));
    }
  }
  SECTION("absent keys take the laws' defaults (kt = kn, contact_G_factor 1, 50 elements)") {
    EsLawInput e;
    e.kn = 5e7; e.friction_deg = 30; e.G = 5e7; e.tau_max = 25e3; e.sigma_ini = 50e3;
    e.iwan = "discrete";
    const std::map<std::string, double> v = {{"kn_N_per_m", 5e7}, {"friction_deg", 30}, {"G_Pa", 5e7},
                                             {"tau_max_Pa", 25e3}, {"sigma_ini_Pa", 50e3}};
    const LawParams t = make_es_law("iwan_dry", e);
    same_law(make_law("iwan_dry", v, {{"iwan", "discrete"}}), t);
    const auto& p = std::get<IwanDiscreteLaw::Params>(t);
    CHECK(p.kt == 5e7);
    CHECK(p.es.iwan.M == 50);
  }
}

TEST_CASE("make_es_law: errors name the file and the key, as the string maps do", "[dem][iwan]") {
  EsLawInput e = typed_sand();
  e.tau_max.reset();
  auto v = kSand;
  v.erase("tau_max_Pa");
  const std::string typed = message([&] { make_es_law("iwan_sand", e, "case.toml", "materials.sand"); });
  const std::string map = message([&] { make_law("iwan_sand", v, std::map<std::string, std::string>{}, "case.toml", "materials.sand"); });
  CHECK(typed == map);
  CHECK(typed.find("case.toml") != std::string::npos);
  CHECK(typed.find("materials.sand.tau_max_Pa") != std::string::npos);
  CHECK(typed.rfind("case.toml: materials.sand.tau_max_Pa", 0) == 0);  // the file named once

  EsLawInput bad = typed_sand();
  bad.m_v = "isotropic";
  const std::string opt = message([&] { make_es_law("iwan_sand", bad, "case.toml", "materials.sand"); });
  CHECK(opt == message([&] { make_law("iwan_sand", kSand, {{"m_v", "isotropic"}}, "case.toml", "materials.sand"); }));
  CHECK(opt.rfind("case.toml: materials.sand.m_v", 0) == 0);
  EsLawInput neg = typed_sand();
  neg.G = -1;  // a range check of the law's parts (no file of its own): named once too
  CHECK(message([&] { make_es_law("iwan_sand", neg, "case.toml", "materials.sand"); }).rfind("case.toml: ", 0) == 0);
  CHECK(message([&] { make_es_law("iwan_sand", neg, "case.toml", "materials.sand"); }).find("case.toml: case.toml") ==
        std::string::npos);

  EsLawInput range = typed_sand();
  range.friction_deg = 95;
  CHECK_THROWS_AS(make_es_law("iwan_sand", range, "case.toml", "materials.sand"), InputError);
  // K, alpha and beta are required for sand only
  EsLawInput dry;
  dry.kn = 5e7; dry.friction_deg = 30; dry.G = 5e7; dry.tau_max = 25e3; dry.sigma_ini = 50e3;
  CHECK_NOTHROW(make_es_law("iwan_dry", dry));
  CHECK(message([&] { make_es_law("iwan_sand", dry, "f.toml", "materials.m"); }).find("materials.m.K_Pa") !=
        std::string::npos);

  const std::string other = message([&] { make_es_law("linear", typed_sand(), "case.toml", "materials.sand"); });
  CHECK(other.find("case.toml") != std::string::npos);
  CHECK(other.find("not an effective-stress law") != std::string::npos);
  CHECK_THROWS_AS(make_es_law("bonded", typed_sand()), InputError);
}
