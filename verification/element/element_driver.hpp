#pragma once
// The single-contact ("0-D") cyclic simple-shear driver of theory.md §2.6: one contact of the
// effective-stress law (dem/contact/pore.hpp) with F_b0 = σ_ini·1 m (A_c = 1 m, so F^s = r·T in Pa),
// driven either
//   * strain-controlled: along a list of reversal strains in fixed steps, or
//   * stress-controlled: γ grows in the current direction until r·T reaches ±τ_d, then reverses;
//     the reversal is located exactly (bisection on the step fraction: `exact`, the [UT]
//     reference) or happens at the end of the first step past τ_d (`fixed_step`, the literal
//     algorithm, step-dependent).
// N_L = (completed half cycles + 1)/2 at the first state with u/σ_ini ≥ ru_liquefied (and, with
// `da_criterion`, at the first reversal whose double-amplitude strain ≥ da_limit: N_L = h/2).
// "End of cycle k" is the reversal that completes half cycle 2k (first loading is +γ).
#include <string>
#include <vector>

#include "dem/contact/pore.hpp"
#include "io/specimen.hpp"

namespace ryudo::verification::element {

struct Material {
  double sigma_ini = 98.0e3;  // Pa (Table 2)
  double G0 = 73.6e6;         // Pa
  double tau_max = 59.0e3;    // Pa
  double K = 98.133e6;        // Pa (Table 1)
  double K_pp = 0;            // Pa, 0 = K
  double alpha = 0.14;
  double beta = 1.02;
};
// The layer's law parameters of a [materials.<name>] table read by io::read_element_material: G, K, τ_max and σ_ini
// always, K_pp, α and β where the table gives them (m keeps its own value otherwise).
inline void set_from(Material& m, const io::ElementMaterial& mt) {
  m.G0 = mt.G_Pa;
  m.K = mt.K_Pa;
  m.tau_max = mt.tau_max_Pa;
  m.sigma_ini = mt.sigma_ini_Pa;
  m.K_pp = mt.K_pp_Pa.value_or(m.K_pp);
  m.alpha = mt.alpha.value_or(m.alpha);
  m.beta = mt.beta.value_or(m.beta);
}

enum class IwanKind { closed, discrete };
enum class Reversal { exact, fixed_step };

struct Options {
  IwanKind iwan = IwanKind::closed;
  int elements = 50;               // discrete M
  dem::contact::MvChoice mv = dem::contact::MvChoice::oedometric;
  dem::contact::EnergyChoice energy = dem::contact::EnergyChoice::unscaled;
  bool negative_u = false;         // u ≥ 0 by default (does not change the §2.6 results)
  // Volumetric threshold shear strain (dem/contact/pore.hpp). 0 here: Options{} is the driver of
  // theory.md §2.6 whose [UT] references are the paper's law without a threshold; the commands
  // (ryudo element, ryudo calibrate) pass the case-file default dem::contact::kDefaultGammaTv.
  double gamma_tv = 0.0;
  Reversal reversal = Reversal::exact;
  double steps_per_gamma_r = 40;   // Δγ = γ_r / steps_per_gamma_r
  double ru_liquefied = 0.95;
  bool da_criterion = false;       // also stop at double-amplitude strain ≥ da_limit
  double da_limit = 0.05;
  int max_half_cycles = 4000;
  long max_steps = 20000000;
  bool record_history = false;     // every accepted state into Result::history
};

// u_raw is the unclamped eq. (8) value (the single-contact [UT] values of §2.6 are unclamped).
struct Sample {
  long step;
  int half_cycle;  // completed half cycles
  double gamma, T, rT, ru, W, Wd, Ee, eps_n, eps_p, u_raw;
};

struct StressResult {
  bool liquefied = false;
  std::string criterion;        // "ru" or "double_amplitude" or "" (not liquefied)
  double N_L = 0;               // cycles to liquefaction (half-cycle resolution)
  int half_cycles = 0;          // completed half cycles
  long steps = 0;
  std::vector<double> ru_end_of_cycle;  // u/σ_ini at the end of cycles 1, 2, ...
  std::vector<Sample> reversals;        // the state at each reversal
  std::vector<Sample> history;          // if record_history
  double max_double_amplitude = 0;
  unsigned drops = 0;                   // turning-point pairs dropped (closed form)
};

struct StrainResult {
  std::vector<Sample> samples;  // after every step
  std::vector<Sample> ends;     // at the end of every leg
  unsigned drops = 0;
};

// Stress-controlled cyclic test at CSR = τ_d/σ_ini.
StressResult run_stress_controlled(const Material& m, const Options& o, double csr);
// Strain-controlled path: from the virgin state through the given reversal strains (absolute
// strains), in steps of at most `dgamma` (the last step of a leg lands on its end exactly).
StrainResult run_strain_path(const Material& m, const Options& o, const std::vector<double>& targets,
                             double dgamma);

// Law parameters for the material and options (validated).
dem::contact::PoreParams pore_params(const Material& m, const Options& o);

}  // namespace ryudo::verification::element
