#pragma once
// The DEM cyclic simple shear element test (theory.md §3.2, issue #5 item 5): a specimen of discs
// packed by radius expansion, consolidated by a servo platen, sheared in a laminar box.
//
// Kinematics (no gravity, SI units, per metre of thickness):
//   * the lowest disc layer follows wall group 0 (held still; with the base wall, a rough base);
//   * the highest disc layer is the platen: it follows wall group 1, whose vertical velocity is a
//     servo on the vertical total stress σ_v = Σ F_y(platen discs)/W and whose horizontal velocity
//     is a servo on τ → 0 while consolidating and γ̇·H (H = platen − base layer centre distance); a top wall (group 1) keeps corner discs in;
//   * each side wall is a stack of frictionless segments; segment k (both sides) is wall group
//     2 + k and moves horizontally with γ̇·(y_k − y_base) (the laminar rings of a simple-shear box).
// Measured: τ = −Σ F_x(platen discs)/W, σ_v, γ = ∫γ̇ dt, and the specimen's U/σ_ini, the
// F_b0-weighted mean of u/σ_ini over its contacts (theory.md §2.5).
//
// Stages: build_specimen() packs (porosity target), consolidates with the static-stage law to σ_v
// (local damping, servo), then Model::store_fb0() ends the static stage. run_monotonic() shears at a
// constant rate; run_cyclic() is stress controlled as the 0-D driver (verification/element): the
// strain runs at a constant rate in the current direction until d·τ ≥ τ_d, then reverses; the rate
// of each half cycle is set from the previous double amplitude so that a cycle lasts about 1/f.
// N_L = (completed half cycles + 1)/2 at the first U/σ_ini ≥ 0.95, or half cycles/2 at the first
// reversal with double-amplitude strain ≥ 5 %.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dem/model.hpp"

namespace ryudo::coupling {

struct SimpleShearSpec {
  double width = 12.0, height = 12.0;  // specimen size [m]
  double radius = 0.30;                // mean disc radius R̄ [m]; radii uniform in R̄·[0.833, 1.167]
  double porosity = 0.16;              // target 2-D porosity of the packing
  double unit_weight = 19.0e3;         // γ_t [N/m³] (inertia only: no gravity)
  double sigma_v = 98.0e3;             // vertical total stress held by the platen [Pa]
  std::uint64_t seed = 1;
  std::string law = "iwan_sand";       // iwan_sand | iwan_dry | iwan_clay
  std::map<std::string, double> values;            // law keys (dem::make_law)
  std::map<std::string, std::string> options;      // law options
  double damping_consolidation = 0.7;  // local damping while consolidating
  double damping_shear = 0.2;          // local damping while shearing (quasi-static test)
  double pack_mean_overlap = 0, pack_max_overlap = 0;  // packing stress relief (fractions of R̄; 0: none, n honoured)
  double consolidation_tolerance = 5e-3;  // |σ_v/target − 1|, |τ|/σ_v, unbalanced ratio to end consolidation
  double max_consolidation_s = 20.0;   // simulated-time cap of the consolidation (error if reached)
  double platen_speed_max = 0.5;       // |platen velocity| cap [m/s]
  int threads = 1;
  std::string source = "specimen";     // for messages (file name)
};

struct ShearSample {
  double t = 0, gamma = 0, tau = 0, sigma_v = 0, ru = 0, height = 0;
  int half_cycle = 0;
};

struct Specimen {
  dem::Model model;
  SimpleShearSpec spec;
  std::vector<int> platen, base;  // disc ids of the top and bottom layers
  int segments = 0;               // side-wall segments per side
  std::vector<double> seg_y;      // mid height of each segment [m]
  double y_base = 0, y_platen0 = 0;  // layer centre heights [m]
  double porosity = 0;            // achieved by the packing
  std::size_t discs = 0;
  double sigma_v0 = 0;            // after the packing, before consolidation [Pa]
  double consolidation_s = 0, consolidation_eps_v = 0;  // simulated time, vertical strain
  double K_oed_Pa = 0;            // Δσ_v/Δε_v over the consolidation (ε_x = 0: constrained modulus)
  double gamma = 0;               // accumulated shear strain
  double wall_s = 0;              // wall time of the build
  double height() const;          // current platen − base layer distance [m]
  double tau() const;             // current τ [Pa]
  double sigma_v_now() const;     // current σ_v [Pa]
  double ratio() const;           // specimen U/σ_ini
};

// Packs, consolidates, stores F_b0. Throws InputError on bad spec values (naming spec.source).
Specimen build_specimen(const SimpleShearSpec& spec);

struct MonotonicResult {
  std::vector<ShearSample> samples;
  double G_Pa = 0;       // secant τ/γ at τ = 0.2 τ_peak... fitted over τ ≤ 0.3 τ_peak (least squares through 0)
  double tau_peak_Pa = 0;
  double gamma_at_peak = 0;
  double wall_s = 0;
};
MonotonicResult run_monotonic(Specimen& s, double gamma_max, double rate, int sample_every = 20);

struct CyclicResult {
  double csr = 0, frequency = 0;
  bool liquefied = false;
  std::string criterion;          // "ru", "double_amplitude" or ""
  double N_L = 0;
  int half_cycles = 0;
  std::vector<ShearSample> reversals, samples;
  std::vector<double> ru_end_of_cycle;
  double max_double_amplitude = 0;
  double wall_s = 0, sim_s = 0;
  long steps = 0;
};
// Holds the specimen (no shear, servo on) for `duration_s` of simulated time; returns U/σ_ini.
double run_hold(Specimen& s, double duration_s);

CyclicResult run_cyclic(Specimen& s, double csr, double frequency, int max_cycles, int sample_every = 20);

}  // namespace ryudo::coupling

namespace ryudo::coupling {
// A specimen file (cases/cyclic_simple_shear/specimen.toml): [specimen], [material] (law and its
// keys), [test]. Errors name the file, the key and its line, and what was expected (InputError).
struct SimpleShearCase {
  SimpleShearSpec spec;
  double frequency = 2.0;
  std::vector<double> csr = {0.14, 0.20};
  std::vector<double> radii = {0.30};
  int max_cycles = 100;
  double monotonic_gamma = 0.05, monotonic_rate = 0.02;
};
SimpleShearCase read_simple_shear_case(const std::string& path);
}  // namespace ryudo::coupling
