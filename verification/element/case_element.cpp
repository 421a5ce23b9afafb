#include "verification/element/case_element.hpp"

#include "core/error.hpp"

namespace ryudo::verification::element {

namespace {
void apply(coupling::SimpleShearSpec& sp, const CalibrationSet& set) {
  for (const auto& [k, v] : set) {
    if (k == "rolling_friction")
      sp.rolling_friction = v;
    else
      sp.values[k] = v;
  }
}
}  // namespace

coupling::SimpleShearSpec case_element(const io::LayerMaterial& lm, const std::string& source, double sigma_v, double width,
                                       const CalibrationSet& set) {
  coupling::SimpleShearSpec sp = coupling::layer_element_spec(lm, source, sigma_v, "column", 6.0, width);
  apply(sp, set);
  return sp;
}

coupling::SimpleShearCase case_cyclic_element(const io::LayerMaterial& lm, const io::ElementMaterial& em, const std::string& source,
                                              double width, const CalibrationSet& set, double alpha, double frequency, int max_cycles) {
  if (em.law.value_or("") != "iwan_sand")
    throw InputError(em.file, "materials." + em.name + ".law", "\"" + em.law.value_or("") + "\"",
                     "iwan_sand (only a sand layer liquefies: α is calibrated for it)");
  coupling::SimpleShearCase c;
  c.spec = coupling::layer_element_spec(lm, source, em.sigma_ini_Pa, "column", 6.0, width);
  c.spec.law = "iwan_sand";
  auto& v = c.spec.values;
  v["K_Pa"] = em.K_Pa;
  if (em.K_pp_Pa) v["K_pp_Pa"] = *em.K_pp_Pa;
  if (em.beta) v["beta"] = *em.beta;
  if (em.gamma_tv) v["gamma_tv"] = *em.gamma_tv;
  if (em.r_min) v["r_min"] = *em.r_min;
  if (em.iwan_elements) v["iwan_elements"] = *em.iwan_elements;
  v["alpha"] = alpha;
  const std::pair<const char*, const std::optional<std::string>*> opts[] = {{"m_v", &em.m_v}, {"energy", &em.energy},
                                                                          {"eq10_energy", &em.eq10_energy}};
  for (const auto& [k, x] : opts)
    if (*x) c.spec.options[k] = **x;
  if (em.negative_u) c.spec.options["negative_u"] = *em.negative_u ? "true" : "false";
  if (em.shear_cap) c.spec.options["shear_cap"] = *em.shear_cap ? "true" : "false";
  apply(c.spec, set);
  c.frequency = frequency;
  c.max_cycles = max_cycles;
  c.csr = {};
  return c;
}

}  // namespace ryudo::verification::element
