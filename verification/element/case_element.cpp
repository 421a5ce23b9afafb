#include "verification/element/case_element.hpp"

#include "core/error.hpp"

namespace ryudo::verification::element {

namespace {
// a ground file's [calibration.set] keys (io::ground_settable_keys: the case's names) on the element
void apply(coupling::SimpleShearSpec& sp, const CalibrationSet& set) {
  dem::EsLawInput& e = sp.material;
  for (const auto& [k, v] : set) {
    if (k == "rolling_friction") sp.rolling_friction = v;
    else if (k == "kn_N_per_m") e.kn = v;
    else if (k == "ks_N_per_m") e.kt = v;
    else if (k == "friction_deg") e.friction_deg = v;
    else if (k == "contact_G_factor") e.contact_G_factor = v;
    else if (k == "tan_phi_max") e.tan_phi_max = v;
    else if (k == "alpha") e.alpha = v;
    else if (k == "beta") e.beta = v;
    else if (k == "gamma_tv") e.gamma_tv = v;
    else
      throw InputError(sp.source, "calibration.set." + k, "not a contact parameter of the element",
                       "kn_N_per_m, ks_N_per_m, friction_deg, rolling_friction, contact_G_factor, tan_phi_max, alpha, beta, gamma_tv");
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
  dem::EsLawInput& e = c.spec.material;
  e.K = em.K_Pa;
  e.K_pp = em.K_pp_Pa;
  e.beta = em.beta;
  e.gamma_tv = em.gamma_tv;
  e.r_min = em.r_min;
  e.iwan_elements = em.iwan_elements;
  e.alpha = alpha;
  if (em.m_v) e.m_v = *em.m_v;
  if (em.energy) e.energy = *em.energy;
  if (em.eq10_energy) e.eq10_energy = *em.eq10_energy;
  if (em.negative_u) e.negative_u = *em.negative_u;
  if (em.shear_cap) e.shear_cap = *em.shear_cap;
  apply(c.spec, set);
  c.frequency = frequency;
  c.max_cycles = max_cycles;
  c.csr = {};
  return c;
}

}  // namespace ryudo::verification::element
