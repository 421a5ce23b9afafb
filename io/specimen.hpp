#pragma once
// The element-test input files, read by io only (#22 item 1):
//   * a specimen file (cases/cyclic_simple_shear/specimen.toml): [specimen], [material] (the law and its
//     keys), [test] — io::read_specimen gives it typed, every key checked by name and type with the file,
//     the key, its line and what was expected in the error (InputError, exit 2); a key left out is absent
//     here (nullopt) and coupling::read_simple_shear_case puts its default (coupling/simple_shear.hpp);
//   * one [materials.<name>] of a case as `ryudo verify ground` builds its columns and element from it
//     (io::read_layer_material: the table as TOML text with `group` and `law` replaced, and its numbers);
//   * one [materials.<name>] of a case or params file as `ryudo element --material` and `ryudo calibrate
//     --material` take it (io::read_element_material: the 0-D driver's keys, the DEM contact keys, typed).
// The law keys of [material] are typed here (SpecimenLaw: each key checked by name and type, with its line);
// their ranges are the law factory's (dem::make_es_law), called by coupling right after this reader, before any work.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace ryudo::io {

// The effective-stress law keys of a specimen's [material] as written (absent: nullopt; the law's default).
struct SpecimenLaw {
  std::optional<double> kn_N_per_m, kt_N_per_m, friction_deg, G_Pa, K_Pa, K_pp_Pa, tau_max_Pa, sigma_ini_Pa, alpha, beta,
      iwan_elements, r_min, tan_phi_max, gamma_tv, contact_G_factor;
  std::optional<std::string> iwan, m_v, energy, clay_area, contact_area, shear_update, eq10_energy;
  std::optional<bool> negative_u, shear_cap;
};

struct SpecimenFile {
  std::string file;  // the path it was read from (messages)
  // [specimen] (required: width_m, height_m, radius_m, unit_weight_N_per_m3, sigma_v_Pa)
  double width_m = 0, height_m = 0, radius_m = 0, unit_weight_N_per_m3 = 0, sigma_v_Pa = 0;
  std::optional<double> porosity, seed, damping_shear, damping_consolidation, threads, pack_mean_overlap, pack_max_overlap,
      iwan_equilibrium_s, max_consolidation_s, consolidation_gravity_m_per_s2, pack_tolerance;
  std::optional<std::string> rolling_stiffness, rolling_cap_rule, preparation;  // calib (#20): pack_tolerance, preparation
  std::optional<bool> periodic_x;
  // [material]
  std::string law = "iwan_sand";
  std::optional<double> rolling_friction;           // μ_r (a Model setting, not a law key)
  SpecimenLaw law_keys;                             // the law's keys (dem::make_es_law checks their ranges)
  // [test] (absent table: has_test = false)
  bool has_test = false;
  std::optional<double> frequency_Hz, max_cycles, monotonic_gamma, monotonic_rate_per_s, small_amplitude,
      small_frequency_Hz;
  std::optional<std::vector<double>> csr, radii_m, g_fit_window;
  std::optional<std::string> g_measure;  // "window" | "small_cycles"
};

// Reads and checks a specimen file (syntax, tables, key names and types, the ranges of max_consolidation_s,
// g_fit_window, g_measure, small_amplitude, small_frequency_Hz, frequency_Hz, max_cycles).
SpecimenFile read_specimen(const std::string& path);

// One [materials.<name>] of a case file, for `ryudo verify ground`.
struct LayerMaterial {
  std::string file, name;
  std::string toml;  // the table with `group` and `law` replaced, as TOML text (toml++'s spelling), for a generated case
  // its numbers and options as written (absent: nullopt)
  std::optional<double> radius_m, porosity, unit_weight_N_per_m3, rolling_friction, kn_N_per_m, ks_N_per_m, friction_deg,
      contact_G_factor, G_Pa, tau_max_Pa, sigma_ini_Pa, tan_phi_max;
  std::optional<std::string> contact_area, shear_update, iwan;
};
LayerMaterial read_layer_material(const std::string& case_file, const std::string& name, const std::string& group,
                                  const std::string& law);

// One [materials.<name>] of a case or `ryudo params` file for the element commands. Required: G_Pa, K_Pa,
// tau_max_Pa, sigma_ini_Pa; every other key is absent (nullopt) when not written. A number that is not one,
// or an option that is not a string, is refused naming the file, the key and its line.
struct ElementMaterial {
  std::string file, name;  // name: the one asked for, else the file's first [materials.*]
  double G_Pa = 0, K_Pa = 0, tau_max_Pa = 0, sigma_ini_Pa = 0;
  std::optional<double> K_pp_Pa, alpha, beta, R_L20, R_L5, gamma_tv;
  // the DEM contact (calibrate --dem with --material) and the disc
  std::optional<double> kn_N_per_m, ks_N_per_m, friction_deg, contact_G_factor, tan_phi_max, r_min, iwan_elements,
      rolling_friction, unit_weight_N_per_m3;
  std::optional<std::string> law, m_v, energy, iwan, contact_area, shear_update, eq10_energy;
  std::optional<bool> negative_u, shear_cap;
};
ElementMaterial read_element_material(const std::string& file, const std::string& name);

}  // namespace ryudo::io
