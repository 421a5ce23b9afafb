// ryudo calibrate: α (and β) of a sand layer so that the 0-D element driver (theory.md §2.6) liquefies
// at N = 20 cycles at CSR = R_L20 (and at N = 5 at R_L5 when given): Figure 6 step 7 of the paper.
//
//   ryudo calibrate                                        Table 1/2 specimen: R_L20 = 0.21 (and R_L5 = 0.30)
//   ryudo calibrate --material cases/yodogawa_damaged/case.toml --name No2_sand
//   ryudo calibrate --material F --name N --R-L5 0.23      joint (α, β)
// Prints every driver run, then measured vs target N_L, error and tolerance; writes
// <out>/calibrate/<name>.toml ([materials.<name>] alpha, beta) and prints the --set lines.
// Exit 0 when every target is met within a half cycle, 1 otherwise.
#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <regex>
#include <sstream>

#include "app/calibrate_seeds.hpp"
#include "app/commands.hpp"
#include "app/process_pool.hpp"
#include "ryudo/build_commit.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "verification/element/calibrate.hpp"
#include "verification/element/case_element.hpp"
#include "verification/element/censored_lognormal.hpp"
#include "verification/ground/layer_water.hpp"

namespace {
using namespace ryudo::verification::element;
using namespace ryudo::dem::contact;

struct Opts {
  std::string material, name, out, mv = "oedometric", energy = "unscaled";
  double R_L20 = 0, R_L5 = 0, N20 = 20, N5 = 5, gamma_tv = -1, beta_max = 3.0;
  bool fix_beta = false, quiet = false;
  // --dem: finish in the DEM element test (docs/effective-stress.md §7.1)
  std::string dem, dem_stage = "all", write, write_specimen;
  double alpha_start = 0, radius = 0, tol_G = 0.10, tol_tau = 0.10, mu_r_max = 1.0, N_tol = 2.0, kappa = 0, mu_r = -1;
  int max_runs = 8, dem_cycles = 40, threads = 1, seeds = 1;
  std::vector<double> check_csr;
  // --case: the layer's contact G factor κ on the element cut from a settled column (#20 item 3)
  std::string case_file, write_ground;
  int confirm_seeds = 10;
  double element_width = 24.0;  // the cut element's periodic width [m] (seed sd 6.9 % at 24 m, 11.7 % at 12 m)
  double tan_phi_max = 0;       // --case --tan-phi-max: the contacts' shear cap (default: the material's, else τ_max/σ_ini)
  // --case --friction-deg: the static stage's Coulomb friction of the entry (default: the material's friction_deg, else the
  // schema's 30°). It decides how far the settled contacts' Iwan starts up its skeleton at store_fb0 (T_0 ≤ tan φ_s σ_ini):
  // docs/effective-stress.md §10.16
  double friction_deg = 0;
  bool trial = false, trial_g_only = false, fit_tan_phi = false;           // --case --trial: measure G and τ_peak at the given κ, μ_r over seeds 1…K, write nothing
  // --case --stage: "all" (G and strength, then α for a sand layer with R_L20), "g" (G and strength only), "alpha" (α only, on
  // the contacts of the ground file's entry for the material and radius)
  std::string case_stage = "all";
  int alpha_seeds = 40;         // --case: seeds 1…N of the cyclic tests at R_L20 (the same for every α; the pass rule needs ≥ 40)
  double alpha_slope = 0;       // --case: the α stage's first-step exponent, N_L ∝ α^−p (0: AlphaLognormalRule's default)
  std::string from_log;         // --from-log: an α stage's output to estimate again (runs nothing)
  double N_se_max = 2.0;        // --case: the largest standard error of the seed-mean N_L that passes (cycles)
  int jobs = 1;                 // --case: the α stage's seeds at once, each in a child process (app/calibrate_seeds.hpp)
  std::string seed_cache;       // --case: the α stage's per-seed result cache (default <out>/calibrate/seed_cache)
  bool no_column_cache = false; // --case: prepare every seed's column for every α (default: once per seed, <seed cache>/columns)
  // --case α stage: the cut element's consolidation (docs/effective-stress.md §10.13): drained (u ≡ 0, then F_b0 stored again),
  // so the specimen before the first cycle is the same for every α tried; undrained: the sand law on while consolidating
  std::string cut_consolidation = "drained";
  // --case --shear-update: the tangential form of the layer's law on the element (materials.*.shear_update; default: the
  // case's, else the schema's). Written into the entry as the condition it holds for (docs/effective-stress.md §10.18)
  std::string shear_update;
  // --case --pack-placement: how the column's discs are placed before they settle, in every stage (coupling::SimpleShearSpec::
  // pack_placement): random or stratified (docs/dem.md "Settling that scales"). Default (""): the case's own
  // stages.pack.placement, the fabric its section runs on. Written into the entry (GroundCalibration::pack_placement); the α and
  // startup stages take the entry's
  std::string pack_placement;
  // --case --stage startup: the first quarter cycle at this CSR (docs/effective-stress.md §10.16, §10.18)
  double startup_csr = 0.02;
};
Opts o;

// The ground file --case writes (--write-ground, default: the case's folder, ground.toml).
std::filesystem::path ground_path() {
  return o.write_ground.empty() ? std::filesystem::path(o.case_file).parent_path() / "ground.toml" : std::filesystem::path(o.write_ground);
}

// The commit this binary was built from (`git describe --always --dirty` at build time, "unknown" when built outside a
// repository; ryudo/build_commit.hpp), and the UTC time now.
std::string git_commit() { return ryudo::kBuildCommit; }
std::string utc_now() {
  char buf[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

// Puts `e` into the ground file, replacing the entry for the same material and radius.
void write_ground(const ryudo::io::GroundCalibration& e) {
  const std::filesystem::path gp = ground_path();
  ryudo::io::GroundFile g;
  if (std::filesystem::exists(gp)) g = ryudo::io::read_ground(gp);
  g.case_file = o.case_file;
  ryudo::io::put_calibration(g, e);
  ryudo::write_file_atomic(gp, ryudo::io::ground_toml(g));
  fmt::print("wrote {} (material {}, radius {} m)\n", gp.string(), e.material, e.radius);
}

// The calibration's entry for the G and strength stage: what it sets (κ, K_n, μ_r, tan φ_max), targets, seed means and se
// over seeds 1…`seeds`, commit, date, CPU.
ryudo::io::GroundCalibration ground_entry(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm, double kappa,
                                          double mu_r, std::optional<double> tphi, int seeds, const ryudo::coupling::SeedStats& G,
                                          const ryudo::coupling::SeedStats& T, double cpu) {
  const double sig = em.sigma_ini_Pa, G_t = em.G_Pa, tau_t = em.tau_max_Pa;
  const bool set_tphi = tphi.has_value();
  ryudo::io::GroundCalibration e;
  e.material = o.name;
  e.law = em.law.value_or("iwan_sand");
  e.radius = lm.radius_m.value_or(0.3);
  e.sigma_v = sig;
  for (int s = 1; s <= seeds; ++s) e.seeds.push_back(s);
  e.commit = git_commit();
  e.date = utc_now();
  e.cpu_s = cpu;
  e.set.push_back({"contact_G_factor", kappa, 0});
  if (lm.kn_N_per_m) e.set.push_back({"kn_N_per_m", *lm.kn_N_per_m, 0});
  if (lm.rolling_friction || o.mu_r >= 0) e.set.push_back({"rolling_friction", mu_r, 0});
  if (set_tphi) e.set.push_back({"tan_phi_max", *tphi, 0});
  if (o.friction_deg > 0) e.set.push_back({"friction_deg", o.friction_deg, 0});
  e.target_G = G_t;
  e.target_tau = tau_t;
  e.G_mean = G.mean;
  e.G_se = G.se;
  e.tau_mean = T.mean;
  e.tau_se = T.se;
  if (lm.porosity) e.conditions.push_back({"porosity", {*lm.porosity}, std::nullopt, std::nullopt, ryudo::coupling::exact_number(*lm.porosity), 0});
  if (!o.shear_update.empty()) e.conditions.push_back({"shear_update", {}, o.shear_update, std::nullopt, "\"" + o.shear_update + "\"", 0});
  e.pack_placement = o.pack_placement;
  return e;
}

bool liquefiable(const ryudo::io::ElementMaterial& em) { return em.law.value_or("") == "iwan_sand" && em.R_L20.has_value(); }
bool case_alpha_stage(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm, ryudo::io::GroundCalibration& e);
int run_case_alpha(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm);
int case_startup_stage(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm, const ryudo::io::GroundCalibration& e);

// ryudo calibrate --case CASE --name MATERIAL (#20 item 3, started: G only): κ = contact_G_factor of the layer so that
// the seed mean of the small-strain G (band-median interior G, γ_a 2e-5 at 0.125 Hz) of the element cut from a settled
// column (SimpleShearSpec::preparation = "column", --element-width (24 m) × 6 m, σ'v = σ_ini at mid-height; docs/effective-stress.md §10.8)
// is within --tol-G of the layer's G_Pa: a secant on log G(log κ) over seeds 1…K (--seeds, the same seeds for every κ),
// then seeds 1…--confirm-seeds at the κ found, with the peak τ of a drained monotonic shear (γ 3 %, 0.002/s) of each.
// Writes the entry through io::ground_toml into --write-ground (default: the case's folder, ground.toml), replacing one
// for the same material and radius. The strength: --rolling-friction and --tan-phi-max (the shear cap) are held while κ
// is fitted, or with --fit-tan-phi the cap is fitted on τ_peak in an outer loop (κ re-fitted after each step); τ_peak is
// checked against --tol-tau; --trial measures one pair (docs/effective-stress.md §10.9). Then (--stage all, the default) for a sand
// layer with R_L20, α on the same contacts (case_alpha_stage; --stage alpha: α only, on the ground file's entry); --stage g: G and
// strength only (the entry then has no R_L20, so a case whose layer has one runs it uncalibrated, saying so).
int run_case() {
  const auto t_cpu = std::clock();
  if (o.name.empty()) throw ryudo::InputError(o.case_file, "--name", "missing", "the material to calibrate (a [materials.NAME] of the case)");
  const ryudo::io::ElementMaterial em = ryudo::io::read_element_material(o.case_file, o.name);
  ryudo::io::LayerMaterial lm = ryudo::io::read_layer_material(o.case_file, o.name, "box", "iwan_dry");
  if (o.case_stage == "alpha" || o.case_stage == "startup") return run_case_alpha(em, lm);
  // the fabric: the case's own unless --pack-placement names another (the entry then does not calibrate this case: say so)
  const std::string case_fabric = ryudo::io::CaseFile::load(o.case_file).str("stages.pack.placement");
  if (o.pack_placement.empty()) o.pack_placement = case_fabric;
  else if (o.pack_placement != case_fabric)
    fmt::print("calibrate --case: note: --pack-placement {} is not the case's stages.pack.placement ({}): the entry written holds for "
               "the {} fabric, so {} runs uncalibrated on it in this case\n", o.pack_placement, case_fabric, o.pack_placement, o.name);
  if (!o.shear_update.empty()) lm.shear_update = o.shear_update;
  const double G_t = em.G_Pa, sig = em.sigma_ini_Pa, tau_t = em.tau_max_Pa;
  const int K = std::max(1, o.seeds);
  const std::string src = o.case_file + " [materials." + o.name + "] (calibrate --case)";
  struct Seed {
    double G_med = 0, G_sec = 0, tau = 0;
  };
  // the strength parameter: μ_r (--rolling-friction), held fixed while κ is fitted (docs/effective-stress.md §10.9)
  const double mu_r = o.mu_r >= 0 ? o.mu_r : lm.rolling_friction.value_or(0.0);
  // the shear cap: set on the element only when given or fitted (--fit-tan-phi: a secant on log τ_peak(log tan φ_max))
  const bool set_tphi = o.tan_phi_max > 0 || o.fit_tan_phi;
  double tphi = o.tan_phi_max > 0 ? o.tan_phi_max : lm.tan_phi_max.value_or(tau_t / sig);
  // the column settles under the buoyant weight below the case's water table, under γ_t above it (No.1: docs §10.11)
  const auto water = ryudo::verification::ground::layer_water(o.case_file, o.name);
  auto measure = [&](double kappa, int s, bool with_tau) {
    ryudo::coupling::SimpleShearSpec sp = ryudo::coupling::layer_element_spec(lm, src, sig, "column", 6.0, o.element_width);
    sp.submerged = water.submerged;
    sp.material.contact_G_factor = kappa;
    sp.rolling_friction = mu_r;
    if (set_tphi) sp.material.tan_phi_max = tphi;
    if (o.friction_deg > 0) sp.material.friction_deg = o.friction_deg;
    sp.pack_placement = o.pack_placement;
    sp.threads = o.threads;
    sp.seed = static_cast<std::uint64_t>(s);
    ryudo::coupling::Specimen S = ryudo::coupling::build_specimen(sp);
    const auto r = ryudo::coupling::run_small_cycles(S, 2e-5, 3, 0.125);
    Seed x{r.G_interior_median_Pa, r.G_secant_Pa, 0.0};
    if (with_tau) x.tau = ryudo::coupling::run_monotonic(S, 0.03, 0.002, 20).tau_peak_Pa;
    fmt::print("  κ {:.6g} seed {}: {} discs, G band-median interior {:.4g} Pa, G platen secant {:.4g} Pa{}\n", kappa, s, S.discs,
               x.G_med, x.G_sec, with_tau ? fmt::format(", τ_peak {:.4g} Pa", x.tau) : "");
    std::fflush(stdout);
    return x;
  };
  auto mean_G = [](const std::vector<Seed>& v) {
    std::vector<double> g;
    for (const auto& x : v) g.push_back(x.G_med);
    return ryudo::coupling::sample_stats(g);
  };
  fmt::print("calibrate --case {}: {} at σ'v = {:.6g} Pa, target G_Pa {:.6g} Pa (tolerance {:g}), seeds 1–{}; column {} ({:.3g} of the "
             "layer below the water table); static stage friction {}°; shear_update {}{}\n", o.case_file, o.name, sig, G_t, o.tol_G, K,
             water.submerged ? "submerged" : "dry", water.share_below,
             o.friction_deg > 0 ? ryudo::coupling::exact_number(o.friction_deg) : fmt::format("{:g} (material's)", lm.friction_deg.value_or(30.0)),
             lm.shear_update ? *lm.shear_update : std::string("(default)"),
             "; pack placement " + o.pack_placement);
  double kappa = o.kappa > 0 ? o.kappa : lm.contact_G_factor.value_or(1.0), k_prev = 0, g_prev = 0, p = 0.4;
  if (o.trial) {  // one trial pair (κ, μ_r): G (and τ_peak unless --trial-g-only) over seeds 1…K, nothing written
    const bool with_tau = !o.trial_g_only;
    std::vector<double> gm, gs, tp;
    for (int s = 1; s <= K; ++s) {
      const auto c0 = std::clock();
      const Seed x = measure(kappa, s, with_tau);
      gm.push_back(x.G_med), gs.push_back(x.G_sec), tp.push_back(x.tau);
      fmt::print("  seed {}: CPU {:.2f} s\n", s, static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
    }
    const auto G = ryudo::coupling::sample_stats(gm), Gs = ryudo::coupling::sample_stats(gs), T = ryudo::coupling::sample_stats(tp);
    fmt::print("trial κ {} μ_r {} tan_phi_max {}, element {} m × 6 m: G band-median interior {:.5g} Pa (sd {:.3g} = {:.3g} %, se {:.3g}, {:+.4f}), "
               "G platen secant {:.5g} Pa (sd {:.3g} = {:.3g} %, se {:.3g}){}, seeds 1–{}; CPU {:.1f} s\n",
               ryudo::coupling::exact_number(kappa), ryudo::coupling::exact_number(mu_r),
               o.tan_phi_max > 0 ? ryudo::coupling::exact_number(o.tan_phi_max) : std::string("(material's)"), o.element_width, G.mean, G.sd,
               100.0 * G.sd / G.mean, G.se, G.mean / G_t - 1.0, Gs.mean, Gs.sd, 100.0 * Gs.sd / Gs.mean, Gs.se,
               with_tau ? fmt::format(", τ_peak {:.5g} Pa (sd {:.3g}, se {:.3g}, {:+.4f})", T.mean, T.sd, T.se, T.mean / tau_t - 1.0) : std::string(),
               K, static_cast<double>(std::clock() - t_cpu) / CLOCKS_PER_SEC);
    return 0;
  }
  std::vector<Seed> last;
  auto fit_kappa = [&]() {
  k_prev = 0, g_prev = 0;
  for (int run = 0; run < o.max_runs; ++run) {
    last.clear();
    for (int s = 1; s <= K; ++s) last.push_back(measure(kappa, s, o.fit_tan_phi));
    const double g = mean_G(last).mean;
    fmt::print("run {}: κ {:.6g}: G seed mean {:.5g} Pa = {:.4f} × target\n", run + 1, kappa, g, g / G_t);
    if (std::fabs(g / G_t - 1.0) <= 0.5 * o.tol_G) return true;  // aim at half the tolerance: the confirming seeds scatter
    if (k_prev > 0 && g != g_prev) p = std::clamp(std::log(g / g_prev) / std::log(kappa / k_prev), 0.1, 2.0);
    k_prev = kappa;
    g_prev = g;
    kappa = kappa * std::pow(G_t / g, 1.0 / p);
  }
  return false;
  };
  bool ok = fit_kappa();
  if (ok && o.fit_tan_phi) {  // the outer loop: tan φ_max on τ_peak (seeds 1…K), κ re-fitted on G after each step
    ok = false;
    double t_prev = 0, tau_prev = 0, q = 0.5;  // τ_peak ∝ tan φ_max^0.52 measured at μ_r 0 (§10.9)
    for (int run = 0; run < o.max_runs; ++run) {
      double tau = 0;
      for (const auto& x : last) tau += x.tau / static_cast<double>(last.size());
      fmt::print("strength run {}: tan_phi_max {:.6g}, κ {:.6g}: τ_peak seed mean {:.5g} Pa = {:.4f} × target\n", run + 1, tphi, kappa,
                 tau, tau / tau_t);
      if (std::fabs(tau / tau_t - 1.0) <= 0.5 * o.tol_tau) {
        ok = true;
        break;
      }
      if (t_prev > 0 && tau != tau_prev) q = std::clamp(std::log(tau / tau_prev) / std::log(tphi / t_prev), 0.1, 2.0);
      t_prev = tphi;
      tau_prev = tau;
      tphi = std::clamp(tphi * std::pow(tau_t / tau, 1.0 / q), 0.01, 10.0);
      if (!fit_kappa()) break;
    }
  }
  if (!ok) {
    fmt::print("calibrate --case: G{} not within half its tolerance after {} runs\n", o.fit_tan_phi ? " or τ_peak" : "", o.max_runs);
    return 1;
  }
  // confirm with more seeds, with τ_peak. Seeds 1…K at the κ and cap found were just measured with τ_peak when the cap was
  // fitted (`last`): kept (the same seed, κ and cap give the same specimen, bit for bit), the others run
  std::vector<Seed> all;
  if (o.fit_tan_phi) all = last;
  for (int s = static_cast<int>(all.size()) + 1; s <= std::max(K, o.confirm_seeds); ++s) all.push_back(measure(kappa, s, true));
  std::vector<double> gm, gs, tp;
  for (const auto& x : all) gm.push_back(x.G_med), gs.push_back(x.G_sec), tp.push_back(x.tau);
  const auto G = ryudo::coupling::sample_stats(gm), Gs = ryudo::coupling::sample_stats(gs), T = ryudo::coupling::sample_stats(tp);
  const double cpu = static_cast<double>(std::clock() - t_cpu) / CLOCKS_PER_SEC;
  fmt::print("{:<44} {:>12} {:>12} {:>9} {:>9} {}\n", "quantity", "measured", "target", "error", "tolerance", "status");
  const bool pass_G = std::fabs(G.mean / G_t - 1.0) <= o.tol_G, pass_T = std::fabs(T.mean / tau_t - 1.0) <= o.tol_tau;
  const bool pass = pass_G && pass_T;
  fmt::print("{:<44} {:>12.5g} {:>12.5g} {:>9.4f} {:>9g} {}\n", fmt::format("G band-median interior, {} seeds (se {:.3g})", G.n, G.se),
             G.mean, G_t, G.mean / G_t - 1.0, o.tol_G, pass_G ? "PASS" : "FAIL");
  fmt::print("{:<44} {:>12.5g} {:>12} {:>9} {:>9} INFO\n", fmt::format("G platen secant (sd {:.3g})", Gs.sd), Gs.mean, "", "", "");
  fmt::print("{:<44} {:>12.5g} {:>12.5g} {:>9.4f} {:>9g} {}\n", fmt::format("τ_peak drained monotonic (se {:.3g})", T.se),
             T.mean, tau_t, T.mean / tau_t - 1.0, o.tol_tau, pass_T ? "PASS" : "FAIL");
  fmt::print("κ = contact_G_factor = {}, μ_r = rolling_friction = {}{}; CPU {:.1f} s\n", ryudo::coupling::exact_number(kappa),
             ryudo::coupling::exact_number(mu_r), set_tphi ? ", tan_phi_max = " + ryudo::coupling::exact_number(tphi) : std::string(), cpu);
  ryudo::io::GroundCalibration e = ground_entry(em, lm, kappa, mu_r, set_tphi ? std::optional<double>(tphi) : std::nullopt,
                                                static_cast<int>(all.size()), G, T, cpu);
  if (!pass) {  // a failed confirmation is not written: it would replace a good entry for the same material and radius
    fmt::print("calibrate --case: {} not written (G or τ_peak outside its tolerance){}\n", ground_path().string(),
               o.case_stage == "all" && liquefiable(em) ? "; α not calibrated" : "");
    return 1;
  }
  const bool pass_alpha = o.case_stage == "all" && liquefiable(em) ? case_alpha_stage(em, lm, e) : true;
  write_ground(e);
  return pass_alpha ? 0 : 1;
}

// [materials.<name>] of a case or params file: G_Pa, K_Pa, tau_max_Pa, sigma_ini_Pa (required), K_pp_Pa,
// alpha, beta, R_L20, R_L5, gamma_tv, m_v, energy (optional).
Material load(const std::string& file, std::string& name, Opts& opt) {
  const ryudo::io::ElementMaterial mt = ryudo::io::read_element_material(file, name);
  name = mt.name;
  Material m;
  set_from(m, mt);
  if (opt.R_L20 == 0) opt.R_L20 = mt.R_L20.value_or(opt.R_L20);
  if (opt.R_L5 == 0) opt.R_L5 = mt.R_L5.value_or(opt.R_L5);
  if (opt.gamma_tv < 0) opt.gamma_tv = mt.gamma_tv.value_or(opt.gamma_tv);
  opt.mv = mt.m_v.value_or(opt.mv);
  opt.energy = mt.energy.value_or(opt.energy);
  if (mt.law && *mt.law != "iwan_sand")
    throw ryudo::InputError(file, fmt::format("materials.{}.law", name), "\"" + *mt.law + "\"",
                            "iwan_sand (only a sand layer has α, β)");
  return m;
}

// The DEM stages: the specimen file's geometry and test; the material from the specimen file
// (Table 2) or, with --material, from the layer (its law keys, σ_v = σ_ini, γ_t).
using namespace ryudo::coupling;

// The law of a layer from --material for the DEM specimen (its contact keys, the 0-D material's G, K, τ_max, σ_ini).
ryudo::dem::EsLawInput layer_law(const ryudo::io::ElementMaterial& mt, const Material& m, const std::string& name) {
  ryudo::dem::EsLawInput e;
  e.kn = mt.kn_N_per_m;
  e.kt = mt.ks_N_per_m;  // the case's K_s (materials.*.ks_N_per_m) is the law's static kt
  e.friction_deg = mt.friction_deg;
  e.contact_G_factor = mt.contact_G_factor;
  e.tan_phi_max = mt.tan_phi_max;
  e.r_min = mt.r_min;
  e.iwan_elements = mt.iwan_elements;
  ryudo::dem::take_law_options(e, mt);
  if (!e.kn) throw ryudo::InputError(o.material, "materials." + name + ".kn_N_per_m", "missing", "the layer's K_n (ryudo params)");
  if (!e.friction_deg) e.friction_deg = 30.0;  // the case schema's default
  e.G = m.G0;
  e.K = m.K;
  if (m.K_pp > 0) e.K_pp = m.K_pp;
  e.tau_max = m.tau_max;
  e.sigma_ini = m.sigma_ini;
  return e;
}

// The specimen case of --dem with the command's settings (threads, cycle cap, radius, the layer of --material, α, β,
// γ_tv, κ, μ_r); `src` names it in messages, `file_cycles` is the file's own cycle cap.
SimpleShearCase dem_case(const Material& m, const std::string& name, double alpha0, double beta, double gamma_tv,
                         std::string& src, int& file_cycles) {
  SimpleShearCase c = read_simple_shear_case(o.dem);
  // --write-specimen writes the specimen file's [material] keys: a layer from --material has other keys
  // (its K_n, G, K, τ_max, friction, options) that the specimen file would not carry
  if (!o.write_specimen.empty() && !o.material.empty())
    throw ryudo::InputError("", "--write-specimen", "given with --material " + o.material,
                            "--write-specimen for the specimen file's own material only (the layer's keys are not written; use --write)");
  file_cycles = c.max_cycles;
  c.spec.threads = o.threads;
  c.max_cycles = o.dem_cycles;
  if (o.radius > 0) c.spec.radius = o.radius;
  src = o.dem;
  if (!o.material.empty()) {
    const ryudo::io::ElementMaterial mt = ryudo::io::read_element_material(o.material, name);
    c.spec.material = layer_law(mt, m, name);
    c.spec.rolling_friction = mt.rolling_friction.value_or(0.0);
    c.spec.unit_weight = mt.unit_weight_N_per_m3.value_or(c.spec.unit_weight);
    c.spec.sigma_v = m.sigma_ini;
    src = o.material + " [materials." + name + "] in " + o.dem;
  }
  c.spec.material.beta = beta;
  c.spec.material.alpha = alpha0;
  c.spec.material.gamma_tv = gamma_tv;
  if (o.kappa > 0) c.spec.material.contact_G_factor = o.kappa;
  if (o.mu_r >= 0) c.spec.rolling_friction = o.mu_r;
  return c;
}

// The micro–macro stage (κ, μ_r on the drained monotonic test); sets them in `c`. Returns 0 when it passed.
int micro_macro_stage(SimpleShearCase& c, std::string& snip_extra) {
  fmt::print("micro–macro (drained monotonic, iwan_dry, {:g} /s to γ = {:g}; G {}{}):\n", c.monotonic_rate, c.monotonic_gamma,
             c.g_measure == "small_cycles"
                 ? fmt::format("from 3 small cycles of γ_a = {:g} at {:g} Hz (loop secant; target: the backbone's secant there)",
                               c.small_amplitude, c.small_frequency)
                 : fmt::format("fitted over γ in [{:g}, {:g}]", c.g_fit_lo, c.g_fit_hi),
             o.seeds > 1 ? fmt::format("; means over seeds {}–{}, ± se of the mean", c.spec.seed, c.spec.seed + o.seeds - 1) : "");
  fmt::print("{:>4} {:>8} {:>7} {:>11} {:>9} {:>11} {:>11} {:>10} {:>10} {:>7}\n", "run", "κ", "μ_r", "G_Pa", "± se", "G_target",
             "τ_peak_Pa", "γ_peak", "K_oed_Pa", "wall_s");
  int k = 0;
  const auto mm = calibrate_micro_macro(c, o.tol_G, o.tol_tau, o.max_runs, o.mu_r_max, [&](const MicroMacroStep& s) {
    fmt::print("{:>4} {:>8.4g} {:>7.4g} {:>11.4g} {:>9.2g} {:>11.4g} {:>11.4g} {:>10.3e} {:>10.4g} {:>7.1f}{}\n", ++k, s.kappa,
               s.mu_r, s.G_Pa, s.G_se_Pa, s.G_target_Pa, s.tau_peak_Pa, s.gamma_at_peak, s.K_oed_Pa, s.wall_s,
               s.fit_ok ? "" : "  (fit not ok)");
    std::fflush(stdout);
  }, o.seeds);
  fmt::print("{:<28} {:>12} {:>12} {:>8} {:>10} {}\n", "quantity", "measured", "target", "error", "tolerance", "status");
  if (!mm.steps.empty()) {
    const auto& s = mm.steps.back();
    const double eG = s.G_Pa / s.G_target_Pa - 1, eT = s.tau_peak_Pa / mm.tau_target_Pa - 1, eM = s.K_oed_Pa / mm.M_target_Pa - 1;
    fmt::print("{:<28} {:>12.4g} {:>12.4g} {:>+8.3f} {:>10g} {}\n", "G (window fit) [Pa]", s.G_Pa, s.G_target_Pa, eG, o.tol_G,
               std::fabs(eG) <= o.tol_G ? "PASS" : "FAIL");
    fmt::print("{:<28} {:>12.4g} {:>12.4g} {:>+8.3f} {:>10g} {}\n", "tau_peak [Pa]", s.tau_peak_Pa, mm.tau_target_Pa, eT,
               o.tol_tau, std::fabs(eT) <= o.tol_tau ? "PASS" : "FAIL");
    fmt::print("{:<28} {:>12.4g} {:>12.4g} {:>+8.3f} {:>10} {}\n", "K_oed vs K+4G/3 [Pa]", s.K_oed_Pa, mm.M_target_Pa, eM, "-",
               "INFO (K_n kept)");
  }
  if (!mm.message.empty()) fmt::print("calibrate --dem: micro–macro: {}\n", mm.message);
  fmt::print("micro–macro result: contact_G_factor = {}, rolling_friction = {} ({})\n", exact_number(mm.kappa),
             exact_number(mm.mu_r), mm.ok ? "PASS" : "FAIL");
  c.spec.material.contact_G_factor = mm.kappa;
  c.spec.rolling_friction = mm.mu_r;
  snip_extra = fmt::format("# micro–macro: contact_G_factor = {}, rolling_friction = {} ({})\n", exact_number(mm.kappa),
                           exact_number(mm.mu_r), mm.ok ? "PASS" : "FAIL");
  return mm.ok ? 0 : 1;
}

// " [ N_L per seed ]; sd, se" of a seed set (a seed not liquefied in `cap` cycles: "> cap").
std::string seed_line(const std::vector<CyclicResult>& runs, const SeedStats& st, int cap) {
  std::string per;
  for (const auto& x : runs) per += x.liquefied ? fmt::format(" {:g}", x.N_L) : fmt::format(" >{}", cap);
  return fmt::format(" [{} ]; sd {:.3g}, se {:.3g}{}", per, st.sd, st.se,
                     st.censored ? fmt::format(", {} censored at {}: mean is a lower bound", st.censored, cap) : "");
}

// The α stage: the cyclic test at `csr` (R_L20) from α0 to N_L = N20 ± N_tol over packing seeds spec.seed … + seeds − 1 (the
// same seeds for every α), printed run by run, then the result table.
AlphaDemResult alpha_stage(const SimpleShearCase& c, double alpha0, double beta, double kappa, int seeds, double csr,
                           const SeedRunner& run_seeds = {}) {
  const std::string seed_list =
      seeds == 1 ? fmt::format("seed {}", c.spec.seed)
                   : fmt::format("seeds {}–{} (mean N_L; a seed not liquefied in {} cycles counts at the cap)", c.spec.seed,
                                 c.spec.seed + seeds - 1, c.max_cycles);
  fmt::print("α in DEM: cyclic CSR {:g} at {:g} Hz, target N_L = {:g} ± {:g}, β = {:g}, κ = {:g}, μ_r = {:g}, starting at α = {:.5g}; {}\n",
             csr, c.frequency, o.N20, o.N_tol, beta, kappa, c.spec.rolling_friction, alpha0, seed_list);
  fmt::print("{:>4} {:>10} {:>7} {:>17} {:>7} {:>8} {:>8}{}\n", "run", "α", "N_L", "criterion", "half", "sim_s", "wall_s",
             seeds > 1 ? "  N_L per seed; sd, se" : "");
  int k = 0;
  const auto ad = calibrate_alpha_dem(
      c, csr, o.N20, o.N_tol, alpha0, o.max_runs,
      [&](const AlphaDemStep& s) {
        fmt::print("{:>4} {:>10.5g} {:>7} {:>17} {:>7} {:>8.2f} {:>8.1f}{}\n", ++k, s.alpha,
                   s.N_L < 0 ? std::string("none")
                             : fmt::format("{}{:g}", s.stats.lower_bound ? "≥" : "", seeds == 1 ? s.N_L : std::round(s.N_L * 100) / 100),
                   s.criterion, s.half_cycles, s.sim_s, s.wall_s, seeds > 1 ? seed_line(s.runs, s.stats, c.max_cycles) : "");
        std::fflush(stdout);
      },
      seeds, run_seeds);
  fmt::print("α = {} (full precision)\n", exact_number(ad.alpha));
  fmt::print("{:<28} {:>10} {:>10} {:>8} {:>10} {}\n", "quantity", "measured", "target", "error", "tolerance", "status");
  fmt::print("{:<28} {:>10.4g} {:>10g} {:>+8.3g} {:>10g} {}\n",
             fmt::format("DEM N_L at CSR {:g}{}", csr, seeds > 1 ? fmt::format(" (mean of {})", seeds) : ""), ad.N_L,
             o.N20, ad.N_L - o.N20, o.N_tol, ad.ok ? "PASS" : "FAIL");
  if (seeds > 1)
    for (const auto& s : ad.steps)
      if (s.alpha == ad.alpha) {
        fmt::print("{:<28} {:>10.4g} {:>10} {:>8} {:>10} {}\n", "  standard error of the mean", s.stats.se, "-", "-", "-", "INFO");
        fmt::print("{:<28} {:>10.4g} {:>10} {:>8} {:>10} {}\n", "  seed standard deviation", s.stats.sd, "-", "-", "-", "INFO");
        break;
      }
  if (!ad.message.empty()) fmt::print("calibrate --dem: {}\n", ad.message);
  return ad;
}

constexpr double kCaseCyclicHz = 2.0;  // the cyclic element test's loading frequency (the specimen files' test.frequency_Hz)

// The cut element's cyclic test of --case's material on the contacts `set` at `csr`, 2 Hz, `max_cycles` (the α stage's and
// the startup stage's: the same element, width, threads, consolidation and tangential form from the command line).
ryudo::app::AlphaSeedTask case_alpha_task(const CalibrationSet& set, double csr, int max_cycles) {
  ryudo::app::AlphaSeedTask task;
  task.case_file = o.case_file;
  task.name = o.name;
  task.width = o.element_width;
  task.set = set;
  task.csr = csr;
  task.frequency = kCaseCyclicHz;
  task.max_cycles = max_cycles;
  task.threads = o.threads;
  task.cut_consolidation = o.cut_consolidation;
  task.shear_update = o.shear_update;
  task.pack_placement = o.pack_placement;
  return task;
}

// The α stage's per-seed result cache (--seed-cache, default <out>/calibrate/seed_cache); its columns/ holds the settled columns.
std::filesystem::path case_seed_cache() {
  return o.seed_cache.empty() ? std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "calibrate" / "seed_cache"
                              : std::filesystem::path(o.seed_cache);
}

// One α of the --case α stage: the estimate and the figures beside it, and " [ N_L per seed ]" (a censored seed "> cap").
void print_lognormal_step(const AlphaLognormalStep& s, int k, int cap) {
  std::string per;
  for (const auto& x : s.seeds.runs) per += x.liquefied ? fmt::format(" {:g}", x.N_L) : fmt::format(" >{}", cap);
  const auto& f = s.fit;
  const auto& g = s.fig;
  fmt::print("{:>4} {:>10.5g} {:>9} {:>7} {:>7} {:>6} {:>8} {:>9.4g} {:>9.4g} {:>7.4g} {:>7.3f} {:>6.4f}  {}\n", k, s.alpha,
             f.ok ? fmt::format("{:.4g}", f.mean) : std::string("none"), f.ok ? fmt::format("{:.3g}", f.se) : std::string("-"),
             f.ok ? fmt::format("{:.4f}", f.sigma) : std::string("-"), fmt::format("{}/{}", g.censored, g.n),
             f.ok ? fmt::format("{:.4f}", f.mu) : std::string("-"), g.liquefied_mean, g.lower_bound, g.median, g.sd_ln, g.ppcc,
             s.pass ? "PASS" : "FAIL: " + s.why);
  fmt::print("     N_L per seed {}–{}: [{} ]\n", s.seeds.seeds.empty() ? 0 : s.seeds.seeds.front(),
             s.seeds.seeds.empty() ? 0 : s.seeds.seeds.back(), per);
  const auto& w = s.weibull;
  if (w.ok)
    fmt::print("     Weibull (censored, information): mean λΓ(1 + 1/k) {:.4g} (se {:.3g}), k {:.4f}, λ {:.4g}, Weibull-plot ppcc {:.4f}; "
               "minus the log-normal estimate {:+.3g}\n", w.mean, w.se, w.k, w.lambda, w.ppcc, f.ok ? w.mean - f.mean : NAN);
  else
    fmt::print("     Weibull (censored, information): no fit ({})\n", w.message);
  std::fflush(stdout);
}

// The Weibull sensitivity's α (session 17's decision 2): were the pass on the Weibull mean m_W in place of the log-normal
// estimate m̂, N_L ∝ α^−p moves α by (m_W/m̂)^(1/p); p from the fitted step nearest `at` in ln α (the stage's own exponent),
// else `slope` (the first-step exponent, --alpha-slope).
struct WeibullShift {
  double p = 0, alpha = 0;
  std::string from;
};
WeibullShift weibull_alpha_shift(const std::vector<AlphaLognormalStep>& steps, const AlphaLognormalStep& at, double slope) {
  WeibullShift r;
  r.p = slope;
  r.from = "assumed: one α (--alpha-slope)";
  const AlphaLognormalStep* nb = nullptr;
  for (const auto& st : steps)
    if (st.fit.ok && st.alpha != at.alpha && st.fit.mean != at.fit.mean &&
        (!nb || std::fabs(std::log(st.alpha / at.alpha)) < std::fabs(std::log(nb->alpha / at.alpha))))
      nb = &st;
  if (nb) {
    r.p = std::log(nb->fit.mean / at.fit.mean) / std::log(at.alpha / nb->alpha);
    r.from = fmt::format("from α {:.5g} and {:.5g}", nb->alpha, at.alpha);
  }
  r.alpha = at.alpha * std::pow(at.weibull.mean / at.fit.mean, 1 / r.p);
  return r;
}
// The line that says a step is model-sensitive: the two means more than --N-tol apart.
void print_model_sensitive(const AlphaLognormalStep& at, const WeibullShift& sh) {
  const double d = at.weibull.mean - at.fit.mean;
  if (std::fabs(d) > o.N_tol)
    fmt::print("calibrate: at α {:.5g} the Weibull mean differs from the log-normal estimate by {:+.3g} cycles, more than the tolerance "
               "{:g}: the α is model-sensitive (on the Weibull mean it would be {:.5g}, {:+.2f} %)\n", at.alpha, d, o.N_tol, sh.alpha,
               100 * (sh.alpha / at.alpha - 1));
}

// calibrate --from-log LOG: an α stage's output read back (each "N_L per seed" line, the α of the row above it, the cycle cap
// of its header) and every α estimated again, on the log-normal (the stage's pass) and the censored Weibull (information);
// runs nothing. The sensitivity of session 17's decision 2 on the seeds of a stage that an earlier build ran (a seed cache is
// readable by the build that wrote it only). The step nearest the target gets the Weibull rows and the α they would move to.
int run_from_log() {
  std::ifstream in(o.from_log);
  if (!in) throw ryudo::InputError(o.from_log, "--from-log", "cannot be read", "the output of calibrate --case --stage alpha");
  const std::regex cap_re(R"(cycle cap (\d+))"), row_re(R"(^\s*\d+\s+([0-9.]+(?:[eE][-+]?\d+)?)\s+\S)"),
      seeds_re(R"(N_L per seed (\d+)\S+?(\d+): \[(.*)\])");
  double cap = 0, alpha = 0;
  std::vector<AlphaLognormalStep> steps;
  AlphaLognormalRule rule;
  rule.N_target = o.N20;
  rule.tol = o.N_tol;
  rule.se_max = o.N_se_max;
  if (o.alpha_slope > 0) rule.slope = o.alpha_slope;
  std::string line;
  std::smatch m;
  while (std::getline(in, line)) {
    if (cap == 0 && std::regex_search(line, m, cap_re)) cap = std::stod(m[1]);
    if (std::regex_search(line, m, row_re) && line.find("N_L per seed") == std::string::npos) alpha = std::stod(m[1]);
    if (!std::regex_search(line, m, seeds_re)) continue;
    if (cap == 0) throw ryudo::InputError(o.from_log, "--from-log", "no \"cycle cap N\" before the seeds", "an α stage's output");
    if (alpha == 0) throw ryudo::InputError(o.from_log, "--from-log", "seeds without an α row above them", "an α stage's output");
    AlphaLognormalStep st;
    st.alpha = alpha;
    std::istringstream ts(m[3].str());
    std::string tok;
    std::vector<double> N;
    std::vector<bool> liq;
    for (std::uint64_t seed = std::stoull(m[1]); ts >> tok; ++seed) {
      ryudo::coupling::CyclicResult r;
      r.liquefied = tok[0] != '>';
      r.N_L = r.liquefied ? std::stod(tok) : cap;
      st.seeds.seeds.push_back(seed);
      st.seeds.runs.push_back(r);
      N.push_back(r.N_L);
      liq.push_back(r.liquefied);
    }
    st.fit = fit_lognormal_censored(N, liq, cap);
    st.fig = seed_figures(N, liq, cap);
    st.weibull = fit_weibull_censored(N, liq, cap);
    st.why = alpha_step_misses(st, rule);
    st.pass = st.why.empty();
    steps.push_back(st);
  }
  if (steps.empty()) throw ryudo::InputError(o.from_log, "--from-log", "no \"N_L per seed\" line", "the output of an α stage");
  fmt::print("calibrate --from-log {}: {} α(s), cycle cap {:g}; the pass rule {:g} ± {:g}, se ≤ {:g}, at most {:g} % censored, ≥ {} seeds\n",
             o.from_log, steps.size(), cap, rule.N_target, rule.tol, rule.se_max, 100 * rule.censored_share, rule.min_seeds);
  fmt::print("{:>4} {:>10} {:>9} {:>7} {:>7} {:>6} {:>8} {:>9} {:>9} {:>7} {:>7} {:>6}  {}\n", "run", "α", "N_L est", "se", "σ̂ ln",
             "cens", "μ̂ ln", "liq mean", "lower bd", "median", "sd ln", "ppcc", "status");
  const AlphaLognormalStep* at = nullptr;
  for (std::size_t k = 0; k < steps.size(); ++k) {
    print_lognormal_step(steps[k], static_cast<int>(k + 1), static_cast<int>(cap));
    if (steps[k].fit.ok && (!at || std::fabs(steps[k].fit.mean - rule.N_target) < std::fabs(at->fit.mean - rule.N_target))) at = &steps[k];
  }
  if (at && at->weibull.ok) {
    const WeibullShift sh = weibull_alpha_shift(steps, *at, rule.slope);
    fmt::print("nearest the target: α {:.5g}, log-normal {:.4g} (se {:.3g}), Weibull {:.4g} (se {:.3g}), difference {:+.3g}; on the Weibull "
               "mean α would be {:.5g} ({:+.2f} %, p {:.3g}, {})\n",
               at->alpha, at->fit.mean, at->fit.se, at->weibull.mean, at->weibull.se, at->weibull.mean - at->fit.mean, sh.alpha,
               100 * (sh.alpha / at->alpha - 1), sh.p, sh.from);
    print_model_sensitive(*at, sh);
    fmt::print("  the entry's keys (full precision): N_L_weibull_mean = {}, N_L_weibull_ppcc = {}\n", exact_number(at->weibull.mean),
               exact_number(at->weibull.ppcc));
    // each model's PPCC against its own reference: 4000 samples of the same n and cap at the fitted parameters
    const int n = at->fit.n;
    const auto q = [](const std::vector<double>& v, double p) { return v.empty() ? NAN : v[static_cast<std::size_t>(p * (v.size() - 1))]; };
    const std::vector<double> rl = lognormal_ppcc_reference(at->fit, n, 4000, 20261225), rw = weibull_ppcc_reference(at->weibull, n, 4000, 20261225);
    fmt::print("model check at α {:.5g} (4000 samples of {} seeds censored at {:g} from each fit): log-normal PPCC {:.4f} against its 1 % "
               "point {:.4f} (median {:.4f}); Weibull-plot PPCC {:.4f} against its 1 % point {:.4f} (median {:.4f})\n",
               at->alpha, n, cap, at->fig.ppcc, q(rl, 0.01), q(rl, 0.5), at->weibull.ppcc, q(rw, 0.01), q(rw, 0.5));
  }
  return 0;
}

// The α stage of --case (#20 item 3): the layer's sand law on the contacts the entry `e` sets (κ, K_n, μ_r, tan φ_max; the layer's
// β unless the entry sets one), on the same cut element (verification::element::case_cyclic_element; its cut consolidated drained
// unless --cut-consolidation undrained, so every α starts from the same specimen), stress-controlled at CSR = R_L20 and 2 Hz over
// seeds 1…--alpha-seeds (the same seeds for every α), α from --alpha-start, else the entry's, else the layer's. N_L per α is the
// log-normal estimate with the seeds not liquefied within --dem-max-cycles right-censored (docs/effective-stress.md §10.19,
// verification/element/censored_lognormal.hpp), α by calibrate_alpha_lognormal's log–log secant on it. Passes when the estimated
// mean is within --N-tol of --N20, its se at most --N-se-max, at most 10 % of the seeds censored and at least 40 seeds; then `e`
// gets alpha (and beta) in its set, the liquefaction target, the N_L reached (the estimate, its se, censored, the fit's σ̂, the
// cap, the figures beside it, its seeds), this run's commit and date, and its CPU added to cpu_s. Returns whether it passed
// (else `e` is unchanged).
bool case_alpha_stage(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm, ryudo::io::GroundCalibration& e) {
  const auto t_cpu = std::clock();
  const double csr = em.R_L20.value();
  CalibrationSet set;
  std::optional<double> alpha_entry;
  for (const auto& v : e.set) {
    if (v.key == "alpha") alpha_entry = v.value;
    // the layer's own β, as an earlier α stage wrote it into the entry: left to the layer, so the seeds' cache key is the one
    // of the stage that wrote it (the same specimen either way) and a rerun on the entry reads its seeds back
    else if (v.key == "beta" && em.beta && *em.beta == v.value) continue;
    else set.emplace_back(v.key, v.value);
  }
  const double alpha0 = o.alpha_start > 0 ? o.alpha_start : alpha_entry ? *alpha_entry : em.alpha.value_or(0.3);
  // the seeds run in child processes (-j at a time) and are cached per seed (app/calibrate_seeds.hpp)
  ryudo::app::AlphaSeedTask task = case_alpha_task(set, csr, o.dem_cycles);
  const SimpleShearCase c = ryudo::app::alpha_seed_case(task, lm, em, alpha0);
  const std::filesystem::path cache = case_seed_cache();
  if (!o.no_column_cache) task.column_cache = (cache / "columns").string();  // the settled columns, once per seed
  ryudo::app::AlphaSeedCost seeds_cost;
  const double children_cpu0 = ryudo::app::children_cpu_s();
  const SeedRunner runner = [&](const SimpleShearSpec& s, int K) {
    return ryudo::app::run_alpha_seeds(task, lm, s.material.alpha.value(), s.seed, K, o.jobs, cache, &seeds_cost);
  };
  const double beta = c.spec.material.beta.value_or(0.0), kappa = c.spec.material.contact_G_factor.value_or(1.0);
  AlphaLognormalRule rule;
  rule.N_target = o.N20;
  rule.tol = o.N_tol;
  rule.se_max = o.N_se_max;
  if (o.alpha_slope > 0) rule.slope = o.alpha_slope;
  fmt::print("calibrate --case {}: α stage for {} (law iwan_sand, β {}, γ_tv {}), the cut element {} m × 6 m at σ'v = {:.6g} Pa, "
             "cycle cap {}, {} consolidation of the cut, shear_update {}{}\n",
             o.case_file, o.name, exact_number(beta), c.spec.material.gamma_tv ? exact_number(*c.spec.material.gamma_tv) : "default",
             o.element_width, c.spec.sigma_v, c.max_cycles, o.cut_consolidation, c.spec.material.shear_update,
             ", pack placement " + o.pack_placement);
  fmt::print("α in DEM: cyclic CSR {:g} at {:g} Hz, κ = {:g}, μ_r = {:g}, starting at α = {:.5g}; seeds 1–{} (the same for every α). N_L: "
             "the log-normal estimate exp(μ̂ + σ̂²/2), ln N ~ Normal(μ, σ²) by maximum likelihood with a seed not liquefied in {} cycles "
             "right-censored, se by the delta method; passes at {:g} ± {:g} with se ≤ {:g}, at most {:g} % censored, ≥ {} seeds\n",
             csr, c.frequency, kappa, c.spec.rolling_friction, alpha0, o.alpha_seeds, c.max_cycles, rule.N_target, rule.tol, rule.se_max,
             100 * rule.censored_share, rule.min_seeds);
  fmt::print("{:>4} {:>10} {:>9} {:>7} {:>7} {:>6} {:>8} {:>9} {:>9} {:>7} {:>7} {:>6}  {}\n", "run", "α", "N_L est", "se", "σ̂ ln",
             "cens", "μ̂ ln", "liq mean", "lower bd", "median", "sd ln", "ppcc", "status");
  int k = 0;
  const AlphaLognormalResult ar = calibrate_alpha_lognormal(c, alpha0, 1, o.alpha_seeds, o.max_runs, rule, runner,
                                                            [&](const AlphaLognormalStep& s) { print_lognormal_step(s, ++k, c.max_cycles); });
  const AlphaLognormalStep* at = ar.best >= 0 ? &ar.steps[static_cast<std::size_t>(ar.best)] : nullptr;
  // this process and its seed processes (the seeds read from the cache cost nothing now: their CPU when they ran apart)
  const double cpu_self = static_cast<double>(std::clock() - t_cpu) / CLOCKS_PER_SEC,
               cpu_children = ryudo::app::children_cpu_s() - children_cpu0, cpu = cpu_self + cpu_children;
  fmt::print("α = {} (full precision){}\n", exact_number(ar.alpha),
             ar.ok ? "" : at ? " (the closest estimate; not passed)" : " (the start: no α had a log-normal fit)");
  if (at) {
    const auto& f = at->fit;
    const auto& g = at->fig;
    const AlphaStepChecks ok = alpha_step_checks(f, rule);
    const auto pf = [](bool b) { return std::string(b ? "PASS" : "FAIL"); };
    const auto row = [](const std::string& q, const std::string& m, const std::string& t, const std::string& err, const std::string& tol,
                        const std::string& status) {
      fmt::print("{:<52} {:>10} {:>10} {:>8} {:>10} {}\n", q, m, t, err, tol, status);
    };
    row("quantity", "measured", "target", "error", "tolerance", "status");
    row(fmt::format("N_L at CSR {:g}: log-normal estimate ({} seeds)", csr, f.n), fmt::format("{:.4g}", f.mean), fmt::format("{:g}", o.N20),
        fmt::format("{:+.3g}", f.mean - o.N20), fmt::format("{:g}", o.N_tol), pf(ok.mean));
    row("  its standard error (delta method)", fmt::format("{:.3g}", f.se), "-", "-", fmt::format("≤ {:g}", o.N_se_max), pf(ok.se));
    row("  seeds censored", fmt::format("{} of {}", f.censored, f.n), "-", "-", fmt::format("≤ {:g} %", 100 * rule.censored_share),
        pf(ok.censored));
    row("  seeds", fmt::format("{}", f.n), "-", "-", fmt::format("≥ {}", rule.min_seeds), pf(ok.seeds));
    row("  μ̂, σ̂ of ln N", fmt::format("{:.4f}, {:.4f}", f.mu, f.sigma), "-", "-", "-", "INFO");
    row("  arithmetic mean of the liquefied seeds", fmt::format("{:.4g}", g.liquefied_mean), "-", "-", "-", "INFO");
    row(fmt::format("  lower bound (censored at {})", c.max_cycles), fmt::format("{:.4g}", g.lower_bound), "-", "-", "-", "INFO");
    row("  median", fmt::format("{:g}", g.median), "-", "-", "-", "INFO");
    row("  sd of ln N (liquefied seeds)", fmt::format("{:.4f}", g.sd_ln), "-", "-", "-", "INFO");
    row("  probability-plot correlation (model check)", fmt::format("{:.4f}", g.ppcc), "-", "-", "-", "INFO");
    // the sensitivity to the model (session 17's decision 2): the same seeds under a censored Weibull
    const auto& w = at->weibull;
    if (w.ok && f.ok) {
      row("  Weibull mean λΓ(1 + 1/k) (censored MLE)", fmt::format("{:.4g}", w.mean), "-", fmt::format("{:+.3g}", w.mean - f.mean),
          fmt::format("{:g}", o.N_tol), "INFO");
      row("    its se (delta method); k, λ", fmt::format("{:.3g}; {:.4f}, {:.4g}", w.se, w.k, w.lambda), "-", "-", "-", "INFO");
      row("    Weibull-plot correlation", fmt::format("{:.4f}", w.ppcc), "-", "-", "-", "INFO");
      const WeibullShift sh = weibull_alpha_shift(ar.steps, *at, rule.slope);
      row(fmt::format("    α on the Weibull mean (p {:.3g}, {})", sh.p, sh.from), fmt::format("{:.5g}", sh.alpha), "-",
          fmt::format("{:+.2f} %", 100 * (sh.alpha / at->alpha - 1)), "-", "INFO");
      print_model_sensitive(*at, sh);
    } else {
      row("  Weibull mean (censored MLE)", "no fit", "-", "-", "-", "INFO");
    }
  }
  if (!ar.message.empty()) fmt::print("calibrate --case: {}\n", ar.message);
  fmt::print("α stage: CPU {:.1f} s ({:.1f} s this process, {:.1f} s its {} seed process(es), -j {}; {} seed run(s) from the cache, "
             "which took {:.1f} s CPU when they ran)\n",
             cpu, cpu_self, cpu_children, seeds_cost.ran, o.jobs, seeds_cost.cached, seeds_cost.cached_cpu_s);
  if (!ar.ok || !at) {
    fmt::print("calibrate --case: α not written ({})\n", at ? at->why : std::string("no α had a log-normal fit"));
    return false;
  }
  auto put = [&](const char* key, double v) {
    for (auto& x : e.set)
      if (x.key == key) {
        x.value = v;
        return;
      }
    e.set.push_back({key, v, 0});
  };
  put("alpha", ar.alpha);
  put("beta", beta);
  e.target_R_L20 = csr;
  e.target_N_L = o.N20;
  e.N_L_mean = at->fit.mean;
  e.N_L_se = at->fit.se;
  e.N_L_censored = at->fit.censored;
  e.N_L_estimate = ryudo::io::kNLEstimateLognormal;
  e.N_L_cap = c.max_cycles;
  e.N_L_sigma_ln = at->fit.sigma;
  e.N_L_liquefied_mean = at->fig.liquefied_mean;
  e.N_L_lower_bound = at->fig.lower_bound;
  e.N_L_median = at->fig.median;
  e.N_L_sd_ln = at->fig.sd_ln;
  e.N_L_ppcc = at->fig.ppcc;
  e.N_L_weibull_mean.reset();
  e.N_L_weibull_ppcc.reset();
  if (at->weibull.ok) {
    e.N_L_weibull_mean = at->weibull.mean;
    e.N_L_weibull_ppcc = at->weibull.ppcc;
  }
  std::vector<long long> ns;
  for (int k = 1; k <= o.alpha_seeds; ++k) ns.push_back(k);
  e.N_L_seeds = ns == e.seeds ? std::vector<long long>{} : ns;
  e.cpu_s = e.cpu_s.value_or(0.0) + cpu;
  e.commit = git_commit();
  e.date = utc_now();
  return true;
}

// --case --stage startup (docs/effective-stress.md §10.16, §10.18): the α stage's cut element (its cut consolidated drained unless
// --cut-consolidation undrained) on the entry's contacts, with --friction-deg / --kappa in place of the entry's static friction / κ
// when given, at α (--alpha-start, else the entry's, else the layer's), over seeds 1…--seeds: what each contact carries at the
// switch to the cyclic test (T_0 = |F^s| σ_ini/F^n against τ_max; |F^s|/F^n at the shear cap tan φ_max), then the first quarter
// cycle at --startup-csr (default 0.02) and 2 Hz: U/σ_ini at the first reversal and the platen's work ∫τ dγ up to it. Writes
// nothing; the settled columns go to the α stage's column cache (the same key: an α stage on the same contacts reads them back).
int case_startup_stage(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm, const ryudo::io::GroundCalibration& e) {
  const auto t_cpu = std::clock();
  CalibrationSet set;
  std::optional<double> alpha_entry;
  bool has_fric = false;
  for (const auto& v : e.set) {
    if (v.key == "alpha") alpha_entry = v.value;
    else if (v.key == "friction_deg" && o.friction_deg > 0) set.emplace_back(v.key, o.friction_deg), has_fric = true;
    else if (v.key == "contact_G_factor" && o.kappa > 0) set.emplace_back(v.key, o.kappa);
    else set.emplace_back(v.key, v.value);
  }
  if (o.friction_deg > 0 && !has_fric) set.emplace_back("friction_deg", o.friction_deg);
  const double alpha = o.alpha_start > 0 ? o.alpha_start : alpha_entry ? *alpha_entry : em.alpha.value_or(0.3);
  const ryudo::app::AlphaSeedTask task = case_alpha_task(set, o.startup_csr, 1);
  const std::filesystem::path cache = case_seed_cache();
  const double sig = em.sigma_ini_Pa, tau_max = em.tau_max_Pa;
  const SimpleShearCase c0 = ryudo::app::alpha_seed_case(task, lm, em, alpha);
  const double tphi = c0.spec.material.tan_phi_max.value_or(tau_max / sig);
  double fric = 30.0;
  for (const auto& [k, v] : set)
    if (k == "friction_deg") fric = v;
  fmt::print("calibrate --case {} --stage startup: {} (σ_ini {:.6g} Pa, τ_max {:.6g} Pa), static stage {}° (tan {:.4g}; atan(τ_max/(2σ_ini)) "
             "= {:.4g}°), shear cap tan φ_max {}, κ {}, α {}, CSR {}, shear_update {}, {} m element, seeds 1–{}{}\n",
             o.case_file, o.name, sig, tau_max, exact_number(fric), std::tan(fric * M_PI / 180.0),
             std::atan(tau_max / (2.0 * sig)) * 180.0 / M_PI, exact_number(tphi),
             exact_number(c0.spec.material.contact_G_factor.value_or(1.0)), exact_number(alpha), exact_number(o.startup_csr),
             c0.spec.material.shear_update, o.element_width, std::max(1, o.seeds),
             ", pack placement " + o.pack_placement);
  std::vector<double> rus;
  int negative_work = 0;
  long at_cap_all = 0, above_half_all = 0;
  double t0_max_all = 0;
  for (int s = 1; s <= std::max(1, o.seeds); ++s) {
    const auto c_seed = std::clock();
    SimpleShearCase c = c0;
    c.spec.seed = static_cast<std::uint64_t>(s);
    bool reused = false;
    Specimen S = o.no_column_cache ? build_specimen(c.spec)
                                   : build_specimen_prepared(c.spec, (cache / "columns").string(), ryudo::app::build_id(), &reused);
    long n = 0, at_cap = 0, above_half = 0;
    double t0_max = 0;
    for (const auto& k : S.model.contacts()) {  // a read (the model is left as it was)
      if (k.id_j < 0 || !(k.fb0 > 0) || !(k.fn > 0)) continue;  // walls carry the linear law
      ++n;
      const double q = std::fabs(k.ft) / k.fn, t0 = q * sig / tau_max;
      if (q >= (1.0 - 1e-6) * tphi) ++at_cap;
      if (t0 > 0.5) ++above_half;
      t0_max = std::max(t0_max, t0);
    }
    const CyclicResult r = run_cyclic(S, o.startup_csr, kCaseCyclicHz, 1, 20);
    double work = 0, gam = 0;
    for (std::size_t k = 1; k < r.samples.size(); ++k) {
      const auto &a = r.samples[k - 1], &b = r.samples[k];
      if (b.half_cycle > 0) break;
      work += 0.5 * (a.tau + b.tau) * (b.gamma - a.gamma);
      gam = b.gamma;
    }
    const bool reached = !r.reversals.empty();
    const double ru = reached ? r.reversals.front().ru : NAN;
    if (reached) rus.push_back(ru);
    if (work < 0) ++negative_work;
    at_cap_all += at_cap, above_half_all += above_half;
    t0_max_all = std::max(t0_max_all, t0_max);
    fmt::print("  seed {}: {} discs, {} contacts: at the cap {}, T_0 > τ_max/2 {}, largest T_0/τ_max {:.4f}; first reversal {}: U/σ_ini "
               "{:.4f}, platen work {:.4g} J/m³ to γ {:.3g}; CPU {:.2f} s{}\n",
               s, S.discs, n, at_cap, above_half, t0_max, reached ? "reached" : "NOT reached", ru, work, gam,
               static_cast<double>(std::clock() - c_seed) / CLOCKS_PER_SEC, reused ? " (column read back)" : "");
    std::fflush(stdout);
  }
  double mean = 0, mx = 0;
  for (double v : rus) mean += v / static_cast<double>(rus.size()), mx = std::max(mx, v);
  fmt::print("startup: U/σ_ini at the first reversal over {} of {} seeds: mean {:.4f}, max {:.4f}; platen work < 0 in {}; contacts at the "
             "cap {}, T_0 > τ_max/2 {}, largest T_0/τ_max {:.4f}; CPU {:.1f} s\n",
             rus.size(), std::max(1, o.seeds), mean, mx, negative_work, at_cap_all, above_half_all, t0_max_all,
             static_cast<double>(std::clock() - t_cpu) / CLOCKS_PER_SEC);
  return 0;
}

// --case --stage alpha: α only, on the contacts of the ground file's entry for the material at its radius (refused before any
// DEM work when the layer has no R_L20, is not sand, or the file has no such entry); the entry is rewritten with the α part.
int run_case_alpha(const ryudo::io::ElementMaterial& em, const ryudo::io::LayerMaterial& lm) {
  const std::string where = "materials." + o.name;
  if (em.law.value_or("") != "iwan_sand")
    throw ryudo::InputError(o.case_file, where + ".law", "\"" + em.law.value_or("") + "\"", "iwan_sand for --stage alpha (only a sand layer liquefies)");
  if (!em.R_L20)
    throw ryudo::InputError(o.case_file, where + ".R_L20", "missing", "the layer's R_L20 for --stage alpha (α is calibrated against it)");
  const std::filesystem::path gp = ground_path();
  if (!std::filesystem::exists(gp))
    throw ryudo::InputError(gp.string(), "calibration", "no such file", "the ground file with the G and strength entry of " + o.name +
                                                                            " (calibrate --case --stage g first)");
  const ryudo::io::GroundFile g = ryudo::io::read_ground(gp);
  const double R = lm.radius_m.value_or(0.3);
  for (const auto& x : g.entries)
    if (x.material == o.name && std::fabs(x.radius - R) <= 1e-12 * R) {
      ryudo::io::GroundCalibration e = x;
      // the tangential form: the one the entry holds for (its condition), which --shear-update may name but not change (the
      // startup stage, which writes nothing, takes --shear-update when given)
      std::string form;
      for (const auto& cd : x.conditions)
        if (cd.key == "shear_update" && cd.str) form = *cd.str;
      if (o.case_stage == "startup" && !o.shear_update.empty()) form = o.shear_update;
      if (!o.shear_update.empty() && o.shear_update != form)
        throw ryudo::InputError(gp.string(), x.where + ".conditions.shear_update",
                                form.empty() ? std::string("absent (the entry's G and strength were measured on the case's form)")
                                             : "\"" + form + "\"",
                                "the --shear-update " + o.shear_update + " the α stage was asked for (calibrate --case --stage g with "
                                "--shear-update first)");
      o.shear_update = form;
      // the fabric: the entry's (absent: random), which --pack-placement may name but not change (the startup stage, which
      // writes nothing, takes --pack-placement when given)
      const std::string fabric = x.fabric();
      if (o.case_stage != "startup" && !o.pack_placement.empty() && o.pack_placement != fabric)
        throw ryudo::InputError(gp.string(), x.where + ".pack_placement",
                                "\"" + fabric + "\"" + (x.pack_placement ? std::string() : std::string(" (absent: random)")),
                                "the --pack-placement " + o.pack_placement + " the α stage was asked for (calibrate --case --stage g "
                                "with --pack-placement " + o.pack_placement + " first)");
      if (o.pack_placement.empty()) o.pack_placement = fabric;
      ryudo::io::LayerMaterial lf = lm;
      if (!form.empty()) lf.shear_update = form;
      fmt::print("calibrate --case {} --stage {}: {} at radius {} m on {} of {} ({} set keys{})\n", o.case_file, o.case_stage, o.name, R,
                 x.where, gp.string(), x.set.size(), form.empty() ? std::string() : ", shear_update " + form);
      if (o.case_stage == "startup") return case_startup_stage(em, lf, e);
      if (!case_alpha_stage(em, lf, e)) return 1;
      write_ground(e);
      return 0;
    }
  throw ryudo::InputError(gp.string(), "calibration", fmt::format("no entry for material {} at radius {} m", o.name, R),
                          "an entry from calibrate --case --stage g (its contacts are the ones α is calibrated on)");
}

// The --check-csr runs at the α found; returns their lines for the snippet (after the seed line of the fit).
std::string check_stage(const SimpleShearCase& c, const AlphaDemResult& ad) {
  std::string checks;
  if (o.seeds > 1)
    for (const auto& s : ad.steps)
      if (s.alpha == ad.alpha) {
        checks += fmt::format("# N_L({:g}) per seed {}–{}:{}\n", o.R_L20, c.spec.seed, c.spec.seed + o.seeds - 1,
                              seed_line(s.runs, s.stats, c.max_cycles));
        break;
      }
  if (o.check_csr.empty()) return checks;
  SimpleShearSpec s = c.spec;
  s.material.alpha = ad.alpha;
  double prev = -1, prev_csr = 0;
  bool prev_censored = false;
  for (double csr : o.check_csr) {
    if (o.seeds == 1) {
      Specimen S = build_specimen(s);
      const auto cy = run_cyclic(S, csr, c.frequency, c.max_cycles);
      const std::string N = cy.liquefied ? fmt::format("{:g}", cy.N_L) : fmt::format("> {}", c.max_cycles);
      fmt::print("check: α = {:.5g}, CSR {:g}: N_L {} ({}), {:.2f} s simulated, wall {:.1f} s\n", ad.alpha, csr, N,
                 cy.liquefied ? cy.criterion : "none", cy.sim_s, cy.wall_s);
      checks += fmt::format("# check: N_L({:g}) = {}\n", csr, N);
      const double Nn = cy.liquefied ? cy.N_L : 1e9;
      if (prev > 0 && csr > prev_csr)
        fmt::print("check: CSR {:g} liquefies in fewer cycles than CSR {:g}: {} ({} vs {})\n", csr, prev_csr,
                   Nn < prev ? "PASS" : "FAIL", N, prev >= 1e9 ? "none" : fmt::format("{:g}", prev));
      prev = Nn;
      prev_csr = csr;
      continue;
    }
    const auto cs = run_cyclic_seeds(s, o.seeds, csr, c.frequency, c.max_cycles, [&](std::uint64_t seed, const CyclicResult& cy) {
      fmt::print("check: α = {:.5g}, CSR {:g}, seed {}: N_L {} ({}), {:.2f} s simulated, wall {:.1f} s\n", ad.alpha, csr, seed,
                 cy.liquefied ? fmt::format("{:g}", cy.N_L) : fmt::format("> {}", c.max_cycles),
                 cy.liquefied ? cy.criterion : "none", cy.sim_s, cy.wall_s);
      std::fflush(stdout);
    });
    const bool any = cs.stats.liquefied() > 0;
    const std::string N = any ? fmt::format("{}{:.4g}", cs.stats.lower_bound ? "≥ " : "", cs.stats.mean)
                              : fmt::format("> {}", c.max_cycles);
    fmt::print("check: α = {:.5g}, CSR {:g}: mean N_L {} over {} seeds;{} ({:.0f} s wall)\n", ad.alpha, csr, N, o.seeds,
               seed_line(cs.runs, cs.stats, c.max_cycles), cs.wall_s);
    checks += fmt::format("# check: mean N_L({:g}) = {} over seeds {}–{}:{}\n", csr, N, c.spec.seed,
                          c.spec.seed + o.seeds - 1, seed_line(cs.runs, cs.stats, c.max_cycles));
    const double Nn = any ? cs.stats.mean : 1e9;
    // the higher CSR's mean must be a true mean (no censored seed) and below the lower CSR's (a lower bound suffices there)
    if (prev > 0 && csr > prev_csr)
      fmt::print("check: CSR {:g} liquefies in fewer cycles than CSR {:g} (seed means): {} ({} vs {}{})\n", csr, prev_csr,
                 Nn < prev && cs.stats.censored == 0 ? "PASS" : "FAIL", N, prev_censored ? "≥ " : "",
                 prev >= 1e9 ? "none" : fmt::format("{:.4g}", prev));
    prev = Nn;
    prev_csr = csr;
    prev_censored = cs.stats.censored > 0;
  }
  return checks;
}

// The outputs of --dem: <out>/calibrate/<name>_dem.toml, --write (appended per material), --write-specimen (only when
// the calibration passed), the --set lines.
void write_dem_outputs(const SimpleShearCase& c, const std::string& name, const AlphaDemResult& ad, double beta,
                       double gamma_tv, double kappa, int file_cycles, const std::string& snip_extra,
                       const std::string& checks, int rc) {
  std::string snip = fmt::format(
      "# ryudo calibrate --dem{}: DEM cyclic simple shear ({} m x {} m, R = {} m, {} Hz), beta from the 0-D fit\n"
      "# {}N_L({:g}) = {:.4g} (target {:g} +- {:g}); status {}; contact_G_factor {}, rolling_friction {} in the specimen\n{}{}"
      "# alpha holds with these contact parameters only (the DEM specimen's): keep them together\n"
      "# the numbers below are written to round-trip precision (a file reproduces its run bit for bit)\n"
      "[materials.{}]\nalpha = {}\nbeta = {}\ncontact_G_factor = {}\nrolling_friction = {}\n",
      o.material.empty() ? "" : " from " + o.material, c.spec.width, c.spec.height, c.spec.radius, c.frequency,
      o.seeds > 1 ? fmt::format("mean over {} seeds ", o.seeds) : "", o.R_L20, ad.N_L, o.N20, o.N_tol, ad.ok ? "PASS" : "FAIL",
      exact_number(kappa), exact_number(c.spec.rolling_friction), snip_extra, checks, name, exact_number(ad.alpha), exact_number(beta),
      exact_number(kappa), exact_number(c.spec.rolling_friction));
  const auto path = std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "calibrate" /
                    (name + "_dem.toml");
  ryudo::write_file_atomic(path, snip);
  if (!o.write.empty()) {
    std::string old;
    if (std::filesystem::exists(o.write)) {
      std::ifstream in(o.write);
      old.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      // replace this material's block if present
      const auto at = old.find("[materials." + name + "]");
      if (at != std::string::npos) {
        auto start = old.rfind("# ryudo calibrate --dem", at);
        if (start == std::string::npos) start = at;
        auto end = old.find("# ryudo calibrate --dem", at);
        old.erase(start, end == std::string::npos ? std::string::npos : end - start);
      }
      if (!old.empty() && old.back() != '\n') old += "\n";
    }
    ryudo::write_file_atomic(o.write, old + snip);
    ryudo::log::info("calibrate --dem: {}", o.write);
  }
  if (!o.write_specimen.empty() && rc != 0) {
    ryudo::log::warn("calibrate --dem: {} not written: the calibration did not pass", o.write_specimen);
  } else if (!o.write_specimen.empty()) {
    // the specimen file (o.dem) with the calibrated [material] keys, the radius and a cycle cap no lower
    // than the calibration's: `ryudo element --dem` on it reruns the calibrated point exactly (the same
    // seeds, the same doubles)
    std::string text = ryudo::read_file(o.dem);
    std::vector<std::pair<std::string, double>> kv = {{"alpha", ad.alpha},
                                                      {"beta", beta},
                                                      {"contact_G_factor", kappa},
                                                      {"rolling_friction", c.spec.rolling_friction},
                                                      {"gamma_tv", gamma_tv}};
    text = set_material_keys(text, kv, o.dem);
    if (o.radius > 0) text = set_table_keys(text, "specimen", {{"radius_m", exact_number(o.radius)}}, o.dem);
    if (o.dem_cycles > file_cycles) text = set_table_keys(text, "test", {{"max_cycles", std::to_string(o.dem_cycles)}}, o.dem);
    ryudo::write_file_atomic(o.write_specimen, text);
    ryudo::log::info("calibrate --dem: specimen {}", o.write_specimen);
  }
  fmt::print("--set materials.{0}.alpha={1} --set materials.{0}.beta={2} --set materials.{0}.contact_G_factor={3} "
             "--set materials.{0}.rolling_friction={4}\n",
             name, exact_number(ad.alpha), exact_number(beta), exact_number(kappa), exact_number(c.spec.rolling_friction));
  ryudo::log::info("calibrate --dem: {}", path.string());
}

int run_dem(const Material& m, const std::string& name, double alpha0, double beta, double gamma_tv) {
  std::string src;
  int file_cycles = 0;
  SimpleShearCase c = dem_case(m, name, alpha0, beta, gamma_tv, src, file_cycles);
  const double kappa_in = c.spec.material.contact_G_factor.value_or(1.0);
  fmt::print("calibrate --dem {}: {} m × {} m, R̄ = {} m, n = {}, σ_v = {:.6g} Pa, K_n = {:.4g} N/m, static friction {}°, "
             "κ = {:g}, μ_r = {:g}, γ_tv = {:g}, {} Hz, cycle cap {}\n",
             src, c.spec.width, c.spec.height, c.spec.radius, c.spec.porosity, c.spec.sigma_v, c.spec.material.kn.value(),
             c.spec.material.friction_deg.value(), kappa_in, c.spec.rolling_friction, gamma_tv, c.frequency, c.max_cycles);
  int rc = 0;
  std::string snip_extra;
  if (o.dem_stage != "alpha") {
    rc = micro_macro_stage(c, snip_extra);
    if (o.dem_stage == "micro") return rc;
  }
  const double kappa = c.spec.material.contact_G_factor.value_or(1.0);
  const AlphaDemResult ad = alpha_stage(c, alpha0, beta, kappa, o.seeds, o.R_L20);
  if (!ad.ok) rc = 1;
  const std::string checks = check_stage(c, ad);
  write_dem_outputs(c, name, ad, beta, gamma_tv, kappa, file_cycles, snip_extra, checks, rc);
  return rc;
}

ryudo::app::CommandRegistrar reg("calibrate", [](CLI::App& root) {
  auto* sub = root.add_subcommand("calibrate", "fit α (and β) so the 0-D element test liquefies at N = 20 at R_L20");
  sub->add_option("--material", o.material, "a case or params file with [materials.<name>] (default: Table 1/2)");
  sub->add_option("--name", o.name, "the material in --material (default: the first)");
  sub->add_option("--R-L20", o.R_L20, "target CSR at N = 20 (default: the material's R_L20; Table 1: 0.21)");
  sub->add_option("--R-L5", o.R_L5, "target CSR at N = 5: fit β too (default: the material's R_L5; Table 1: 0.30)");
  sub->add_option("--N20", o.N20, "cycles for the first target (default 20)");
  sub->add_option("--N5", o.N5, "cycles for the second target (default 5)");
  sub->add_flag("--fix-beta", o.fix_beta, "keep β even when R_L5 is given");
  sub->add_option("--beta-max", o.beta_max, "upper end of the β grid (default 3)");
  sub->add_option("--gamma-tv", o.gamma_tv, "volumetric threshold strain (default: the material's, else 1e-4)");
  sub->add_option("--out", o.out, "output root (default: $RYUDO_OUT or ./out)");
  sub->add_flag("--quiet", o.quiet, "do not print every driver run");
  sub->add_option("--dem", o.dem, "finish in the DEM element test of this specimen file (cases/cyclic_simple_shear/specimen.toml)");
  sub->add_option("--dem-stage", o.dem_stage, "DEM: micro (κ, μ_r only) | alpha (α only) | all")
      ->check(CLI::IsMember({"micro", "alpha", "all"}));
  sub->add_option("--radius", o.radius, "DEM: disc radius R̄ [m] (default: the specimen's)");
  sub->add_option("--tol-G", o.tol_G, "DEM micro–macro: relative tolerance on G (default 0.10)");
  sub->add_option("--tol-tau", o.tol_tau, "DEM micro–macro: relative tolerance on τ_peak/τ_max (default 0.10)");
  sub->add_option("--mu-r-max", o.mu_r_max, "DEM micro–macro: largest rolling friction tried (default 1)");
  sub->add_option("--kappa", o.kappa, "DEM α stage: contact_G_factor (default: the material's, else 1)");
  sub->add_option("--rolling-friction", o.mu_r, "DEM α stage: rolling friction μ_r (default: the material's)");
  sub->add_option("--alpha-start", o.alpha_start, "DEM α stage: start here instead of the 0-D α");
  sub->add_option("--N-tol", o.N_tol, "DEM α: tolerance on N_L in cycles (default 2)");
  sub->add_option("--max-runs", o.max_runs, "DEM: runs per stage (default 8)");
  sub->add_option("--dem-max-cycles", o.dem_cycles, "DEM: cycle cap of a cyclic run (default 40)");
  sub->add_option("--check-csr", o.check_csr, "DEM: after the α fit, N_L at these CSR too (e.g. 0.14 0.20)");
  sub->add_option("--threads", o.threads, "DEM: OpenMP threads")->check(CLI::PositiveNumber);
  sub->add_option("--seeds", o.seeds,
                  "DEM: packing seeds per run (seed, seed+1, …): the micro–macro loop fits the seed means of G and τ_peak, "
                  "the α loop the mean N_L (a seed not liquefied within --dem-max-cycles counts at the cap); default 1")
      ->check(CLI::Range(1, 100));
  sub->add_option("--write-specimen", o.write_specimen,
                  "DEM: write the --dem specimen file with the calibrated alpha, beta, contact_G_factor, rolling_friction, "
                  "gamma_tv (round-trip precision) to this path");
  sub->add_option("--write", o.write, "DEM: also write the TOML snippet here (e.g. cases/yodogawa_damaged/calibrated_dem.toml; appended per material)");
  sub->add_option("--case", o.case_file,
                  "calibrate the contact G factor κ of the material --name of this case on the element cut from a settled "
                  "column (#20 item 3: G only), and write its entry into the ground file");
  sub->add_option("--confirm-seeds", o.confirm_seeds, "--case: seeds at the κ found (default 10)")->check(CLI::Range(1, 100));
  sub->add_option("--element-width", o.element_width, "--case: periodic width of the element cut from the column [m] (default 24)")
      ->check(CLI::Range(6.0, 96.0));
  sub->add_option("--tan-phi-max", o.tan_phi_max, "--case: the contacts' shear cap tan φ_max (default: the material's, else τ_max/σ_ini)")
      ->check(CLI::Range(1e-3, 10.0));
  sub->add_option("--friction-deg", o.friction_deg,
                  "--case: the static stage's friction of the entry [°] (default: the material's, else 30; written into the entry when "
                  "given; docs/effective-stress.md §10.16)")
      ->check(CLI::Range(1.0, 60.0));
  sub->add_flag("--fit-tan-phi", o.fit_tan_phi,
                "--case: also fit the shear cap tan φ_max (start: --tan-phi-max, else the material's, else τ_max/σ_ini) until the "
                "seed-mean τ_peak is within half --tol-tau, κ re-fitted on G after each step (μ_r held)");
  sub->add_flag("--trial", o.trial, "--case: measure G and τ_peak at --kappa and --rolling-friction over seeds 1…--seeds; write nothing");
  sub->add_flag("--trial-g-only", o.trial_g_only, "--case --trial: the small-cycle G only (band median and platen secant), no τ_peak");
  sub->add_option("--write-ground", o.write_ground, "--case: the ground file to write (default: the case's folder, ground.toml)");
  sub->add_option("--stage", o.case_stage,
                  "--case: all (G and strength, then α for a sand layer with R_L20; default) | g (G and strength only) | alpha (α only, on "
                  "the contacts of the ground file's entry) | startup (the first quarter cycle at --startup-csr on the entry's contacts, seeds "
                  "1…--seeds; writes nothing)")
      ->check(CLI::IsMember({"all", "g", "alpha", "startup"}));
  sub->add_option("--alpha-seeds", o.alpha_seeds, "--case: packing seeds 1…N of the cyclic tests at R_L20 (default 40, the fewest that pass; at most 1000)")
      ->check(CLI::Range(1, 1000));
  sub->add_option("--alpha-slope", o.alpha_slope,
                  "--case α stage: the exponent p of N_L ∝ α^−p for the first step, and for the Weibull sensitivity's α shift while "
                  "the stage has one α (default 4.4)")
      ->check(CLI::Range(1.0, 10.0));
  sub->add_option("-j,--jobs", o.jobs, "--case: the α stage's seeds at once, each in its own process (default 1)")->check(CLI::PositiveNumber);
  sub->add_option("--seed-cache", o.seed_cache,
                  "--case: the α stage's per-seed result cache (default <out>/calibrate/seed_cache; keyed by the build, the layer, "
                  "the set keys, α, CSR, cycle cap, width, threads and seed)");
  sub->add_option("--cut-consolidation", o.cut_consolidation,
                  "--case α stage: the cut element's consolidation to σ_v: drained (u ≡ 0, then F_b0 stored again: the same specimen for "
                  "every α; default) | undrained (the sand law on, as before)")
      ->check(CLI::IsMember({"undrained", "drained"}));
  sub->add_flag("--no-column-cache", o.no_column_cache,
                "--case: prepare each seed's column for every α tried (default: once per seed, kept in <seed cache>/columns and "
                "read back: the same specimen, bit for bit)");
  sub->add_option("--shear-update", o.shear_update,
                  "--case: the layer law's tangential form on the element (materials.*.shear_update; default: the case's); written into "
                  "the entry as its condition, and the α and startup stages take the entry's")
      ->check(CLI::IsMember({"total", "incremental", "potential", "slip_area"}));
  sub->add_option("--pack-placement", o.pack_placement,
                  "--case: how the column's discs are placed before they settle, in every stage: random | stratified (default: the "
                  "case's stages.pack.placement); written into the entry, which a case with another placement does not run on; the α "
                  "stage takes the entry's; the column and seed caches key it when not random")
      ->check(CLI::IsMember({"random", "stratified"}));
  sub->add_option("--startup-csr", o.startup_csr, "--case --stage startup: the CSR of the first quarter cycle (default 0.02)");
  sub->add_option("--N-se-max", o.N_se_max, "--case: largest standard error of the seed-mean N_L that passes (default 2 cycles)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--from-log", o.from_log,
                  "read an α stage's output (calibrate --case --stage alpha) back and estimate every α in it again, on the log-normal "
                  "and the censored Weibull models (the cycle cap from its header); runs nothing");
  return []() -> int {
    if (!o.from_log.empty()) return run_from_log();
    if (!o.case_file.empty()) return run_case();
    Material m;
    std::string name = o.name;
    if (!o.material.empty()) {
      m = load(o.material, name, o);
    } else {
      if (name.empty()) name = "table2";
      if (o.R_L20 == 0) o.R_L20 = 0.21;  // Table 1: 20.6 kPa at N = 20 (decisions.md C)
      if (o.R_L5 == 0 && !o.fix_beta) o.R_L5 = 0.30;
    }
    if (!(o.R_L20 > 0))
      throw ryudo::InputError(o.material.empty() ? "--R-L20" : o.material, "materials." + name + ".R_L20", "missing",
                              "a liquefaction resistance ratio (R_L20 key or --R-L20)");
    if (!(o.R_L20 < m.tau_max / m.sigma_ini))
      throw ryudo::InputError(o.material, "R_L20", fmt::format("{}", o.R_L20),
                              fmt::format("< τ_max/σ_ini = {:.4g}", m.tau_max / m.sigma_ini));
    Options opt;
    opt.gamma_tv = o.gamma_tv < 0 ? kDefaultGammaTv : o.gamma_tv;
    opt.mv = o.mv == "bulk" ? MvChoice::bulk : MvChoice::oedometric;
    opt.energy = o.energy == "scaled" ? EnergyChoice::scaled : EnergyChoice::unscaled;
    opt.max_half_cycles = 2000;
    (void)pore_params(m, opt);  // validates (InputError → exit 2)
    const bool joint = o.R_L5 > 0 && !o.fix_beta;
    fmt::print("calibrate {}: σ_ini = {:.6g} Pa, G0 = {:.6g} Pa, τ_max = {:.6g} Pa, K = {:.6g} Pa{}, start α = {}, β = {}; "
               "targets N_L({:g}) = {:g}{}; 0-D driver, exact reversal, m_v {}, energy {}, γ_tv = {:g}\n",
               name, m.sigma_ini, m.G0, m.tau_max, m.K, m.K_pp > 0 ? fmt::format(", K_pp = {:.6g} Pa", m.K_pp) : "",
               m.alpha, m.beta, o.R_L20, o.N20, joint ? fmt::format(", N_L({:g}) = {:g}", o.R_L5, o.N5) : "", o.mv,
               o.energy, opt.gamma_tv);
    const CalibTarget t1{o.R_L20, o.N20}, t2{o.R_L5, o.N5};
    const CalibResult r = joint ? calibrate_alpha_beta(m, opt, t1, t2, 0.0, o.beta_max) : calibrate_alpha(m, opt, t1);
    if (!o.quiet) {
      fmt::print("{:>5} {:>12} {:>8} {:>7} {:>8}\n", "run", "α", "β", "CSR", "N_L");
      int k = 0;
      for (const auto& s : r.steps)
        fmt::print("{:>5} {:>12.6g} {:>8.4g} {:>7.4g} {:>8}\n", ++k, s.alpha, s.beta, s.csr,
                   s.N_L < 0 ? std::string("none") : fmt::format("{:g}", s.N_L));
    }
    fmt::print("{:<28} {:>10} {:>10} {:>8} {:>10} {}\n", "quantity", "measured", "target", "error", "tolerance", "status");
    const std::vector<CalibTarget> ts = joint ? std::vector<CalibTarget>{t1, t2} : std::vector<CalibTarget>{t1};
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const double N = i < r.N_at.size() ? r.N_at[i] : NAN;
      fmt::print("{:<28} {:>10g} {:>10g} {:>8g} {:>10} {}\n", fmt::format("N_L at CSR {:g}", ts[i].csr), N, ts[i].N,
                 N - ts[i].N, "0.5 cycle", std::fabs(N - ts[i].N) <= 0.5 ? "PASS" : "FAIL");
    }
    if (!r.message.empty()) fmt::print("calibrate: {}\n", r.message);
    if (r.alpha > 0)
      fmt::print("α = {:.6g} (N_L({:g}) = {:g} for α in [{:.6g}, {:.6g}] at β = {:g}), β = {:g}\n", r.alpha, o.R_L20,
                 o.N20, r.alpha_lo, r.alpha_hi, r.beta, r.beta);
    std::string snip = fmt::format(
        "# ryudo calibrate{}: 0-D element driver (exact reversal, m_v {}, energy {}, gamma_tv {:g})\n"
        "# N_L({:g}) = {:g} (target {:g}){}; status {}\n[materials.{}]\nalpha = {}\nbeta = {}\n",
        o.material.empty() ? "" : " from " + o.material, o.mv, o.energy, opt.gamma_tv, o.R_L20,
        r.N_at.empty() ? NAN : r.N_at[0], o.N20,
        joint && r.N_at.size() > 1 ? fmt::format(", N_L({:g}) = {:g} (target {:g})", o.R_L5, r.N_at[1], o.N5) : "",
        r.ok ? "PASS" : "FAIL", name, ryudo::coupling::exact_number(r.alpha), ryudo::coupling::exact_number(r.beta));
    const auto path = std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "calibrate" /
                      (name + ".toml");
    ryudo::write_file_atomic(path, snip);
    fmt::print("--set materials.{0}.alpha={1} --set materials.{0}.beta={2}\n", name, ryudo::coupling::exact_number(r.alpha),
               ryudo::coupling::exact_number(r.beta));
    ryudo::log::info("calibrate: {}", path.string());
    if (o.dem.empty()) return r.ok ? 0 : 1;
    return run_dem(m, name, o.alpha_start > 0 ? o.alpha_start : r.alpha > 0 ? r.alpha : m.alpha, r.beta, opt.gamma_tv);
  };
});
}  // namespace
