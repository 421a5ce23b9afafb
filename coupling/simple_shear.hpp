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
//     2 + k and moves horizontally with γ̇·(y_k − y_base) (the laminar rings of a simple-shear box);
//     with SimpleShearSpec::periodic there are no side walls: the specimen is periodic in x.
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
#include <filesystem>
#include <map>
#include <string>
#include <utility>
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
  dem::EsLawInput material;            // the law's keys, typed (dem::make_es_law); kn, G, τ_max required
  double damping_consolidation = 0.7;  // local damping while consolidating
  double damping_shear = 0.2;          // local damping while shearing (quasi-static test)
  double pack_mean_overlap = 0, pack_max_overlap = 0;  // packing stress relief (fractions of R̄; 0: none, n honoured)
  double consolidation_tolerance = 5e-3;  // |σ_v/target − 1|, |τ|/σ_v, unbalanced ratio to end consolidation
  double max_consolidation_s = 20.0;   // simulated-time cap of the consolidation (error if reached)
  double platen_speed_max = 0.5;       // |platen velocity| cap [m/s]
  double rolling_friction = 0;         // μ_r of the disc–disc contacts (dem/model.hpp rolling resistance; 0: none)
  // Iwan equilibrium (docs/effective-stress.md §9, as stages.settle.iwan_equilibrium of the dike cases):
  // after consolidation, hold this long [s] under the Iwan shear, drained (u ≡ 0), servo on, then
  // store F_b0 again (every contact restarts from its settled Iwan force). 0: off.
  double iwan_equilibrium_s = 0.5;
  // Periodic in x (the shear direction; dem Model::set_periodic_x over [0, width)): no side walls, the base and
  // top walls extend one width past the seam on either side, the base and platen disc layers span the period
  // (docs/effective-stress.md §10.5). false: the laminar box with rigid side segments, as before.
  bool periodic = false;
  // the rolling cap of the iwan_* contacts (dem Model::set_rolling_cap_rule, docs/dem.md): "effective" (μ_r R̄ r F^n and
  // r k_r, r = 1 − u/σ_ini; the default, as run.rolling_cap_rule) or "total" (μ_r R̄ F^n, the rule before 2026-12-24)
  std::string rolling_cap_rule = "effective";
  // the rolling spring of the iwan_* contacts (dem Model::set_rolling_stiffness): "static_kt" (k_t R̄², the default) or
  // "iwan" (the contact's Iwan first-branch shear stiffness S κ G0/d_c · R̄² after store_fb0; docs/effective-stress.md §10.6)
  std::string rolling_stiffness = "static_kt";
  // a body force in −y while consolidating [m/s²] (the discs settle onto supports), then off and consolidated again
  // to σ_v; 0 (the default): none, as before (docs/effective-stress.md §10.7)
  double consolidation_gravity = 0;
  // how the specimen is prepared (docs/effective-stress.md §10.8): "servo" (the default, as before: no gravity, the platen
  // servo loads the packing to σ_v) or "column" (cut from the ground as a case prepares it: a periodic column of the
  // packing settles under its own weight, buoyant when `submerged`, on a frictionless base with the static-stage law, its
  // Iwan equilibrium drained, its lowest layer (2 R_max) fixed as the rough base; the column's lowest `height` is the
  // specimen: the discs above are removed and its top layer becomes the platen carrying their weight, then the servo
  // brings σ'v at mid-height to σ_v; gravity stays on in every test, and σ_v reads the platen plus the weight of the
  // free discs above mid-height)
  std::string preparation = "servo";
  // column: how the cut specimen is consolidated to σ_v (docs/effective-stress.md §10.13): "undrained" (the sand's pore law
  // on while the servo brings σ'v to σ_v, as before: what the cut's rearrangement dissipates builds pore pressure, so the
  // preparation depends on α) or "drained" (the laboratory's: u ≡ 0 while consolidating, then F_b0 stored again and the
  // sand law restarted from zero energies, so the undrained test starts at u = 0). Only the iwan_sand law differs.
  std::string cut_consolidation = "undrained";
  bool submerged = true;               // column: the discs' weight is buoyant, (ρ_t − ρ_w) g (ρ_w = 1000 kg/m³)
  double pack_tolerance = 0.003;       // porosity tolerance of the packing (dem::PackParams::tolerance; the cases: 0.005)
  // where the packing's discs start (dem::PackParams::placement, as the cases' stages.pack.placement): "random" (uniform in
  // the region; the default) or "stratified" (one per cell of a grid: no density fluctuation longer than a cell)
  std::string pack_placement = "random";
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
  double overburden_mid = 0;      // column: the free discs' weight above mid-height per width [Pa] (0: no gravity)
  double body_force = 0;          // column: the gravity the tests run under [m/s²] (0: none)
  double column_height = 0;       // column: the settled column's height before the cut [m]
  double column_settle_ratio = 0; // column: unbalanced ratio at the end of the column's settle
  std::size_t discs = 0;
  double sigma_v0 = 0;            // after the packing, before consolidation [Pa]
  double consolidation_s = 0, consolidation_eps_v = 0;  // simulated time, vertical strain
  double iwan_equilibrium_ratio = 0;  // unbalanced ratio at the end of the Iwan equilibrium hold
  double K_oed_Pa = 0;            // Δσ_v/Δε_v over the consolidation (ε_x = 0: constrained modulus)
  double gamma = 0;               // accumulated shear strain
  double wall_s = 0;              // wall time of the build
  // CPU seconds of the build's phases (std::clock: this process, all threads): the packing; the column's settle, drained
  // Iwan hold and F_b0 (preparation "column"; "servo": the consolidation and its Iwan hold); the column's cut and its
  // consolidation to σ_v (0 for "servo"). A specimen read back by build_specimen_prepared has the first two of the run that
  // wrote it.
  double cpu_pack_s = 0, cpu_settle_s = 0, cpu_cut_consolidate_s = 0;
  double height() const;          // current platen − base layer distance [m]
  double tau() const;             // current τ [Pa]
  double sigma_v_now() const;     // current σ_v [Pa] (column: at mid-height, the platen's contact force per width + overburden_mid)
  double ratio() const;           // specimen U/σ_ini
};

// Packs, consolidates, stores F_b0. Throws InputError on bad spec values (naming spec.source).
Specimen build_specimen(const SimpleShearSpec& spec);

// The column element's preparation kept per packing seed (#20 item 3: what an α tried costs). With preparation = "column"
// every step before the cut runs the static springs or the drained law (the packing, the settle, the drained Iwan hold,
// F_b0; the sand's pore law is off), so the settled column does not depend on the law's α or β. The first call for a key
// builds the column, writes it to <dir>/<hash of the key>.column (the io checkpoint container: the DEM state, the
// specimen's scalars, the key's text) and finishes it; every later call reads it back, gives the contacts the layer law
// with this spec's α and β, and cuts and consolidates it: the specimen build_specimen(spec) gives, bit for bit
// (tests/iwan/prepared_column_test). The key is `build` (the caller's identity of the program that wrote the file: a
// rebuilt program must not read an old state) and every field of `spec` but material.alpha and material.beta. A file
// that does not read back, or holds another key, is rebuilt. `reused` (optional): whether the file was read.
// preparation = "servo" is refused (InputError): its consolidation runs under the sand law.
Specimen build_specimen_prepared(const SimpleShearSpec& spec, const std::filesystem::path& dir, const std::string& build,
                                 bool* reused = nullptr);
// The key's text (the file is named by its io::text_hash).
std::string prepared_column_key(const SimpleShearSpec& spec, const std::string& build);

// The small-strain modulus of a τ–γ record (docs/effective-stress.md §7.1): least squares of
// τ = a + G (γ − γ_0) over the samples with γ − γ_0 in [lo, hi] (a stated strain window, taken
// after the platen servo has settled; the intercept absorbs a residual τ_0). `se` is the standard
// error of G; the fit is `ok` only with ≥ 8 points, G > 0 and se ≤ max_rel_se·G (else `why`).
struct ModulusFit {
  double G_Pa = 0, intercept_Pa = 0, se_Pa = 0, lo = 0, hi = 0;
  int points = 0;
  bool ok = false;
  std::string why;
};
ModulusFit fit_modulus(const std::vector<ShearSample>& samples, double gamma0, double lo, double hi,
                       double max_rel_se = 0.1);
// The same fit of the hyperbolic backbone G0 γ/(1 + γ/γ_r) at the record's own strains: the value a
// specimen that followed the layer's backbone exactly would give (the target of the calibration).
double backbone_window_modulus(const std::vector<ShearSample>& samples, double gamma0, double lo, double hi,
                               double G0, double tau_max);
constexpr double kGFitLo = 1e-5, kGFitHi = 1e-4;  // default strain window of the G fit

struct MonotonicResult {
  std::vector<ShearSample> samples;
  double G_Pa = 0;       // fit_modulus over [kGFitLo, kGFitHi] (0 when the fit is not ok)
  ModulusFit fit;
  double tau_peak_Pa = 0;
  double gamma_at_peak = 0;
  double wall_s = 0;
};
MonotonicResult run_monotonic(Specimen& s, double gamma_max, double rate, int sample_every = 20,
                              double g_fit_lo = kGFitLo, double g_fit_hi = kGFitHi);

// Small strain-controlled cycles about the consolidated state (the laboratory's G_max: a resonant
// column, bender elements or cyclic tests at γ ≤ 1e-5 take the secant of a closed unload–reload loop,
// not the first loading from the consolidated state). γ(t) = γ_a e(t) sin(2π f t), e ramping from 0 to 1
// over the first cycle (no velocity jump), then `cycles` cycles at γ_a; drained with the specimen's law.
//   G_secant = (τ̄⁺ − τ̄⁻)/(γ̄⁺ − γ̄⁻) over the last cycle, τ̄^± the mean τ over the samples with
//              |γ − γ_0| ≥ 0.95 γ_a on either side (the loop's peak-to-peak secant);
//   damping  = ΔW/(4π W) of the last cycle (loop area over 4π × the secant's stored energy).
struct SmallCycleResult {
  double amplitude = 0, frequency = 0;
  double G_secant_Pa = 0, damping = 0;
  double tau_plus_Pa = 0, tau_minus_Pa = 0, sigma_v_mean_Pa = 0;
  // the interior's own strain: the slope d(Δx)/dy of the free discs' horizontal displacement between the
  // last cycle's two peaks, over the discs more than 2R̄ from the base and platen layers (peak to peak), and
  // G over it (G_secant × imposed/interior); imposed_pp is the platen's 2γ_a for comparison (interior < imposed: the strain goes to
  // the boundaries)
  double gamma_interior_pp = 0, gamma_imposed_pp = 0, G_interior_Pa = 0;
  // the same from the median Δx of bands 4 R̄ high (robust to rattlers and creeping discs), and G over it
  double gamma_interior_median_pp = 0, G_interior_median_Pa = 0;
  int cycles = 0;
  std::vector<ShearSample> samples;
  double wall_s = 0;
};
SmallCycleResult run_small_cycles(Specimen& s, double amplitude, int cycles, double frequency, int sample_every = 5);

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
  double g_fit_lo = kGFitLo, g_fit_hi = kGFitHi;  // test.g_fit_window = [lo, hi]
  double monotonic_gamma = 0.05, monotonic_rate = 0.02;
  // how the micro–macro loop measures G: "window" (the monotonic first loading's fit over g_fit_window, as
  // before) or "small_cycles" (run_small_cycles at small_amplitude, 3 cycles at small_frequency: the loop's
  // peak-to-peak secant against the backbone's secant at that amplitude; docs/effective-stress.md §10.1)
  std::string g_measure = "window";
  double small_amplitude = 1e-5, small_frequency = 0.5;
};
SimpleShearCase read_simple_shear_case(const std::string& path);
}  // namespace ryudo::coupling

#include <functional>

namespace ryudo::coupling {
// ---- Seed averaging (docs/effective-stress.md §7.4) ----------------------------------------------
// One 424-disc assembly is one sample of a chaotic system (κ changed by 3e-5 moved N_L by 4 cycles):
// the element test is run with K packing seeds (seed, seed + 1, …) and N_L averaged. A seed that does
// not liquefy within the cycle cap enters the statistics AT THE CAP and is counted in `censored`:
// the mean is then a lower bound (`lower_bound`), printed as "≥". All seeds censored: no mean (n_liquefied 0).
struct SeedStats {
  int n = 0, censored = 0;
  double mean = 0, sd = 0, se = 0, median = 0, min = 0, max = 0;  // sd: sample standard deviation (n − 1); se = sd/√n
  bool lower_bound = false;
  int liquefied() const { return n - censored; }
};
// N[i]: the N_L of seed i when liquefied[i]; otherwise N[i] is ignored and `cap` is used.
SeedStats seed_stats(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap);
// The same statistics of a plain sample (G, τ_peak per seed): no censoring.
SeedStats sample_stats(const std::vector<double>& x);

struct CyclicSeedsResult {
  std::vector<std::uint64_t> seeds;
  std::vector<CyclicResult> runs;  // samples and reversals kept only when keep_samples
  std::vector<std::size_t> discs;
  SeedStats stats;
  double wall_s = 0;               // builds and runs
};
// The cyclic test of `spec` with seeds spec.seed … spec.seed + K − 1, a fresh specimen per seed;
// on_run after each seed.
CyclicSeedsResult run_cyclic_seeds(const SimpleShearSpec& spec, int K, double csr, double frequency, int max_cycles,
                                   const std::function<void(std::uint64_t, const CyclicResult&)>& on_run = {},
                                   bool keep_samples = false);

// ---- Writing calibrated numbers (round trip) ----------------------------------------------------
// The shortest decimal text that parses back to the same double (fmt "{}"), always a TOML float
// (".0" added to an integral value), so a written file reproduces the run that produced it bit for bit.
std::string exact_number(double x);
// A specimen file's text with [material] keys set to these values (exact_number): a key already in
// the table has its value replaced in place (its trailing comment kept), a missing key is added at
// the end of the table. Throws InputError (naming `source`) when there is no [material] table.
std::string set_material_keys(const std::string& toml_text, const std::vector<std::pair<std::string, double>>& kv,
                              const std::string& source);
// The same for any top-level table and values already written as TOML text (an integer key, say).
std::string set_table_keys(const std::string& toml_text, const std::string& table,
                           const std::vector<std::pair<std::string, std::string>>& kv, const std::string& source);
}  // namespace ryudo::coupling

namespace ryudo::coupling {
// ---- DEM calibration (ryudo calibrate --dem; docs/effective-stress.md §7.1) --------------------
// Micro–macro (the paper's Figure 6 adjustment loop, theory.md §3.3 step 5, for this law): the
// contact Iwan modulus factor κ (`contact_G_factor`) and the disc–disc rolling friction μ_r so that
// the drained monotonic test of the specimen gives the layer's G (the backbone's fit over the same
// strain window) and τ_peak = τ_max. K_n is kept: the consolidation's constrained modulus K_oed is
// reported against K + 4G/3. κ by a log–log secant on G(κ), μ_r by a secant/bisection on τ_peak(μ_r).
struct MicroMacroStep {
  double kappa = 0, mu_r = 0, G_Pa = 0, G_se_Pa = 0, G_target_Pa = 0, tau_peak_Pa = 0, gamma_at_peak = 0,
         K_oed_Pa = 0, wall_s = 0;
  bool fit_ok = false;
};
struct MicroMacroResult {
  bool ok = false;
  double kappa = 1, mu_r = 0;
  double tau_target_Pa = 0, M_target_Pa = 0;
  std::vector<MicroMacroStep> steps;
  std::string message;
};
// seeds > 1: every (κ, μ_r) is run with seeds spec.seed … spec.seed + K − 1 and the loop works on the seed
// means of G (usable fits only; the step's fit is usable when at least half the seeds' are), of its target
// and of τ_peak; G_se_Pa is then the standard error of the mean G. seeds = 1: the single-specimen loop.
MicroMacroResult calibrate_micro_macro(const SimpleShearCase& c, double tol_G, double tol_tau, int max_iter,
                                       double mu_r_max, const std::function<void(const MicroMacroStep&)>& on_step,
                                       int seeds = 1);

// α in DEM: the stress-controlled cyclic test at `csr` liquefies at N_target ± tol cycles. N_L falls
// with α; from α0 (the 0-D fit) by a log–log secant inside a bracket, a fresh specimen per run.
struct AlphaDemStep {
  double alpha = 0, N_L = -1, wall_s = 0, sim_s = 0;  // N_L: the seed mean (−1: no seed liquefied)
  int half_cycles = 0;
  std::string criterion;
  std::vector<CyclicResult> runs;  // one per seed (samples dropped)
  SeedStats stats;
};
struct AlphaDemResult {
  bool ok = false;
  double alpha = 0, N_L = -1;
  std::vector<AlphaDemStep> steps;
  std::string message;
};
// With seeds > 1 every α is run with the packing seeds spec.seed, spec.seed + 1, … and the secant
// works on the seed mean of N_L (seed_stats: a seed that does not liquefy enters at the cap; a run
// with such a seed can bracket but not pass). seeds = 1 is the single-specimen loop, bit for bit.
// `run_seeds` (spec with α set, seeds): how each α's seeds are run; empty: run_cyclic_seeds in this process, one after
// another (calibrate --case runs them in child processes with a per-seed cache: app/calibrate_seeds.hpp).
using SeedRunner = std::function<CyclicSeedsResult(const SimpleShearSpec& spec, int seeds)>;
AlphaDemResult calibrate_alpha_dem(const SimpleShearCase& c, double csr, double N_target, double tol, double alpha0,
                                   int max_iter, const std::function<void(const AlphaDemStep&)>& on_step,
                                   int seeds = 1, const SeedRunner& run_seeds = {});
}  // namespace ryudo::coupling

namespace ryudo::io {
struct LayerMaterial;
}
namespace ryudo::coupling {
// The element specimen of a case's layer (its contact keys as io::read_layer_material gives them, law `iwan_dry`: the
// skeleton), periodic, `width` wide: preparation "column" (docs/effective-stress.md §10.8) `height` high with the case
// packer's defaults, or "servo" 12 m high with the dike cases' stress relief (§10.5); σ_v, 60 s consolidation cap.
// Used by `ryudo verify ground` and `ryudo calibrate --case`.
SimpleShearSpec layer_element_spec(const io::LayerMaterial& mt, const std::string& source, double sigma_v,
                                   const std::string& preparation, double height, double width = 12.0);
}  // namespace ryudo::coupling

