// ryudo element: the single-contact (0-D) cyclic simple-shear driver of theory.md §2.6.
//
//   ryudo element                                  stress-controlled, CSR 0.14 0.20 0.21 0.30, Table 1/2
//   ryudo element --csr 0.2 --reversal fixed-step  the literal fixed-step variant
//   ryudo element --control strain --path 1,-1,1,0.5,10.5   strain path in units of γ_r
//   ryudo element --material out/params/x.toml --name sand_3 --csr 0.24
// Results in <out>/element/<run>/: summary.csv (one row per CSR), cycles_<csr>.csv (state at each
// reversal), history_<csr>.csv (every accepted step), or strain.csv for a strain path.
#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/simple_shear.hpp"
#include "io/specimen.hpp"
#include "verification/element/element_driver.hpp"

namespace {
using namespace ryudo::verification::element;
using namespace ryudo::dem::contact;

struct Opts {
  std::string control = "stress", reversal = "exact", iwan = "closed", mv = "oedometric", energy = "unscaled";
  std::string criterion = "ru", path = "1,-1,1,0.5,10.5", material, name, run = "table2", out;
  std::vector<double> csr = {0.14, 0.20, 0.21, 0.30};
  int elements = 50, max_cycles = 2000;
  double steps = 40;
  bool negative_u = false, no_history = false;
  double gamma_tv = kDefaultGammaTv;
  std::string dem, dem_test = "all";
  std::vector<double> radii;
  double frequency = 0;
  int threads = 1, seeds = 1;
  std::vector<double> small_amplitudes = {1e-5, 3e-5, 1e-4};
  int small_cycles = 3;
  double small_frequency = 0.5;
  Material m;
};
Opts o;

std::string tag(double csr) { return fmt::format("csr{:.3f}", csr); }

std::string sample_header() {
  return "step,half_cycle,gamma,T_Pa,rT_Pa,ru,W_J_per_m3,Wd_J_per_m3,Ee_J_per_m3,eps_n,eps_p,u_raw_Pa\n";
}
std::string sample_row(const Sample& s) {
  return fmt::format("{},{},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e},{:.10e}\n", s.step,
                     s.half_cycle, s.gamma, s.T, s.rT, s.ru, s.W, s.Wd, s.Ee, s.eps_n, s.eps_p, s.u_raw);
}

void load_material(const std::string& file, const std::string& name, Material& m) {
  const ryudo::io::ElementMaterial mt = ryudo::io::read_element_material(file, name);
  set_from(m, mt);
}

std::vector<double> parse_list(const std::string& s) {
  std::vector<double> v;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t pos = 0;
      v.push_back(std::stod(item, &pos));
      if (pos != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw ryudo::InputError("", "--path", "'" + item + "'", "comma-separated numbers (strains in units of γ_r)");
    }
  }
  if (v.empty()) throw ryudo::InputError("", "--path", "an empty list", "comma-separated numbers");
  return v;
}

using namespace ryudo::coupling;

// One `ryudo element --dem` run: the specimen case with the command's settings, the 0-D driver's material beside it,
// the output folder, and the two tables it writes (dem_summary.csv, dem_seeds.csv with K > 1 seeds).
struct DemElement {
  SimpleShearCase c;
  std::filesystem::path dir;
  Material m0;
  Options op0;
  int K = 1;
  std::string summary, seeds_csv;

  // a dem_seeds.csv row: the seed statistics of one radius and test; a seed that does not liquefy within max_cycles
  // enters N_L at the cap (censored; the mean is then a lower bound)
  void stats_row(double R, const char* test, const std::string& csr, const SeedStats& st, const char* q) {
    seeds_csv += fmt::format("{},{},{},{},{},{},{},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{}\n", R, test, csr, st.n,
                             c.spec.seed, st.liquefied(), st.censored, st.mean, st.sd, st.se, st.median, st.min, st.max, q);
  }
  void write_samples(const std::string& name, const std::vector<ShearSample>& v) const {
    std::string csv = "t_s,gamma,tau_Pa,sigma_v_Pa,ru,height_m,half_cycle\n";
    for (const auto& x : v)
      csv += fmt::format("{:.6f},{:.8e},{:.6e},{:.6e},{:.6e},{:.6f},{}\n", x.t, x.gamma, x.tau, x.sigma_v, x.ru, x.height,
                         x.half_cycle);
    ryudo::write_file_atomic(dir / name, csv);
  }
  // the first seed's records under the usual names (tools/fig_element_dem.py), the others in seed<k>/
  std::string seed_dir(std::uint64_t seed) const { return seed == c.spec.seed ? std::string() : fmt::format("seed{}/", seed); }
  std::string seed_tag(std::uint64_t seed) const { return K > 1 ? fmt::format(" seed {}", seed) : std::string(); }

  void monotonic(double R, const std::string& rt);
  void small(double R, const std::string& rt);
  void cyclic(double R, const std::string& rt);
};

// The drained monotonic test (the law's iwan_dry twin) of each seed at radius R, and its seed statistics.
void DemElement::monotonic(double R, const std::string& rt) {
  std::vector<double> Gs, Ts;
  for (int i = 0; i < K; ++i) {
    SimpleShearSpec dry = c.spec;
    dry.radius = R;
    dry.seed = c.spec.seed + static_cast<std::uint64_t>(i);
    dry.law = "iwan_dry";
    Specimen S = build_specimen(dry);
    const auto r = run_monotonic(S, c.monotonic_gamma, c.monotonic_rate, 20, c.g_fit_lo, c.g_fit_hi);
    const double Gt = backbone_window_modulus(r.samples, r.samples.front().gamma, c.g_fit_lo, c.g_fit_hi, m0.G0, m0.tau_max);
    fmt::print("DEM monotonic R = {} m{}: {} discs, porosity {:.4f}, K_oed {:.4g} Pa, G {:.4g} ± {:.2g} Pa over γ in [{:g}, {:g}] "
               "({} points{}; the backbone's {:.4g} Pa), τ_peak {:.4g} Pa at γ = {:.3e} (τ_max {:.4g} Pa); "
               "Iwan equilibrium unbalanced {:.2e}; wall {:.1f} s (build {:.1f} s)\n",
               R, seed_tag(dry.seed), S.discs, S.porosity, S.K_oed_Pa, r.fit.G_Pa, r.fit.se_Pa, c.g_fit_lo, c.g_fit_hi,
               r.fit.points, r.fit.ok ? "" : ": NOT OK, " + r.fit.why, Gt, r.tau_peak_Pa, r.gamma_at_peak, m0.tau_max,
               S.iwan_equilibrium_ratio, r.wall_s, S.wall_s);
    std::fflush(stdout);
    summary += fmt::format("{},monotonic,,{},{:.5f},,,,,,,{:.6e},{:.6e},{:.6e},{:.4f},{:.2f},,,,,,,{}\n", R, S.discs,
                           S.porosity, r.G_Pa, r.tau_peak_Pa, S.K_oed_Pa, S.model.time(), r.wall_s + S.wall_s, dry.seed);
    write_samples(seed_dir(dry.seed) + "dem_monotonic_" + rt + ".csv", r.samples);
    if (r.fit.ok) Gs.push_back(r.G_Pa);
    Ts.push_back(r.tau_peak_Pa);
  }
  if (K > 1) {
    const SeedStats g = sample_stats(Gs), t = sample_stats(Ts);
    fmt::print("DEM monotonic R = {} m, {} seeds: G mean {:.4g} Pa (sd {:.2g}, se {:.2g}; {} usable fits), τ_peak mean {:.4g} Pa "
               "(sd {:.2g}, se {:.2g})\n",
               R, K, g.mean, g.sd, g.se, g.n, t.mean, t.sd, t.se);
    stats_row(R, "monotonic", "", g, "G_Pa");
    stats_row(R, "monotonic", "", t, "tau_peak_Pa");
  }
}

// Small strain-controlled cycles about the consolidated state (drained: the law's iwan_dry twin) at each amplitude,
// beside the first loading of the monotonic test at the same strain (its secant τ(γ_a)/γ_a).
void DemElement::small(double R, const std::string& rt) {
  // small strain-controlled cycles about the consolidated state (drained: the law's iwan_dry twin),
  // beside the first loading of the monotonic test at the same strain (its secant τ(γ_a)/γ_a)
  std::vector<std::vector<double>> Gs(o.small_amplitudes.size()), Gf(o.small_amplitudes.size()), Gi(o.small_amplitudes.size()),
      Gm(o.small_amplitudes.size());
  for (int i = 0; i < K; ++i) {
    SimpleShearSpec dry = c.spec;
    dry.radius = R;
    dry.seed = c.spec.seed + static_cast<std::uint64_t>(i);
    dry.law = "iwan_dry";
    Specimen base = build_specimen(dry);
    std::size_t ncont = 0;
    {
      const Specimen probe = base;  // Model::contacts() moves later steps at round-off: read it on a copy
      for (const auto& cr : probe.model.contacts())
        if (cr.id_j >= 0) ++ncont;
    }
    fmt::print("DEM specimen R = {} m{}: {} discs, disc–disc coordination 2C/N {:.3f} after consolidation ({:.2f} s)\n", R,
               seed_tag(dry.seed), base.discs, 2.0 * ncont / base.discs, base.consolidation_s);
    Specimen M = base;
    const auto mono = run_monotonic(M, std::max(c.g_fit_hi, 2.0 * o.small_amplitudes.back()), c.monotonic_rate, 5, c.g_fit_lo,
                                    c.g_fit_hi);
    write_samples(seed_dir(dry.seed) + "dem_small_monotonic_" + rt + ".csv", mono.samples);
    for (std::size_t a = 0; a < o.small_amplitudes.size(); ++a) {
      const double ga = o.small_amplitudes[a];
      Specimen S = base;
      const auto r = run_small_cycles(S, ga, o.small_cycles, o.small_frequency);
      // first loading: mean τ − τ_0 over the monotonic samples within ±10 % of γ_a, over γ_a
      double st = 0, sg = 0;
      int ns = 0;
      const double g0 = mono.samples.front().gamma, tau0 = mono.samples.front().tau;
      for (const auto& x : mono.samples)
        if (std::fabs(x.gamma - g0 - ga) <= 0.1 * ga) { st += x.tau - tau0; sg += x.gamma - g0; ++ns; }
      const double gfirst = ns > 0 && sg > 0 ? st / sg : 0.0;
      const double Gt = m0.G0 / (1.0 + ga / (m0.tau_max / m0.G0));
      fmt::print("DEM small cycles R = {} m{}: {} discs, γ_a {:.3g}, {} cycles at {:g} Hz: G_secant {:.4g} Pa, damping {:.3f}, "
                 "σ_v {:.4g} Pa; interior strain {:.3g} of the imposed {:.3g} (peak to peak), G over it {:.4g} Pa; "
                 "band medians: interior strain {:.3g}, G over it {:.4g} Pa; first loading τ/γ at γ_a {:.4g} Pa ({} samples); backbone secant {:.4g} Pa; "
                 "Iwan equilibrium unbalanced {:.2e}; wall {:.1f} s\n",
                 R, seed_tag(dry.seed), S.discs, ga, o.small_cycles, o.small_frequency, r.G_secant_Pa, r.damping,
                 r.sigma_v_mean_Pa, r.gamma_interior_pp, r.gamma_imposed_pp, r.G_interior_Pa,
                 r.gamma_interior_median_pp, r.G_interior_median_Pa, gfirst, ns, Gt, base.iwan_equilibrium_ratio, r.wall_s);
      std::fflush(stdout);
      write_samples(seed_dir(dry.seed) + fmt::format("dem_small_{}_g{:.0e}.csv", rt, ga), r.samples);
      summary += fmt::format("{},small_{:g},,{},{:.5f},,,,,,,{:.6e},,{:.6e},{:.4f},{:.2f},,,,,,,{}\n", R, ga, S.discs,
                             S.porosity, r.G_secant_Pa, S.K_oed_Pa, r.cycles / r.frequency, r.wall_s, dry.seed);
      Gs[a].push_back(r.G_secant_Pa);
      Gf[a].push_back(gfirst);
      Gi[a].push_back(r.G_interior_Pa);
      Gm[a].push_back(r.G_interior_median_Pa);
    }
  }
  if (K > 1)
    for (std::size_t a = 0; a < o.small_amplitudes.size(); ++a) {
      const SeedStats g = sample_stats(Gs[a]), f = sample_stats(Gf[a]), gi = sample_stats(Gi[a]), gm = sample_stats(Gm[a]);
      fmt::print("DEM small cycles R = {} m, γ_a {:.3g}, seeds {}–{}: G_secant mean {:.4g} Pa (sd {:.3g}, {:.1f} %; se {:.3g}); "
                 "G over the interior strain mean {:.4g} Pa (sd {:.3g}, {:.1f} %; se {:.3g}); "
                 "G over the band-median interior strain mean {:.4g} Pa (sd {:.3g}, {:.1f} %; se {:.3g}); first loading mean {:.4g} Pa (sd {:.3g}, se {:.3g})\n",
                 R, o.small_amplitudes[a], c.spec.seed, c.spec.seed + K - 1, g.mean, g.sd, 100.0 * g.sd / g.mean, g.se, gi.mean,
                 gi.sd, 100.0 * gi.sd / gi.mean, gi.se, gm.mean, gm.sd, 100.0 * gm.sd / gm.mean, gm.se, f.mean, f.sd, f.se);
      stats_row(R, "small", fmt::format("{}", o.small_amplitudes[a]), g, "G_secant_Pa");
      stats_row(R, "small", fmt::format("{}", o.small_amplitudes[a]), f, "G_first_loading_Pa");
      stats_row(R, "small", fmt::format("{}", o.small_amplitudes[a]), gi, "G_interior_Pa");
      stats_row(R, "small", fmt::format("{}", o.small_amplitudes[a]), gm, "G_interior_median_Pa");
    }
}

// The stress-controlled cyclic tests at each CSR (the specimen's law; residual: then the undrained monotonic shear
// of the liquefied state), the 0-D driver's N_L beside each, and the seed statistics.
void DemElement::cyclic(double R, const std::string& rt) {
  std::vector<std::vector<double>> N(c.csr.size()), Tres(c.csr.size()), Tother(c.csr.size());
  std::vector<std::vector<bool>> L(c.csr.size());
  for (int i = 0; i < K; ++i) {
    SimpleShearSpec spec = c.spec;
    spec.radius = R;
    spec.seed = c.spec.seed + static_cast<std::uint64_t>(i);
    Specimen base = build_specimen(spec);
    for (std::size_t q = 0; q < c.csr.size(); ++q) {
      const double csr = c.csr[q];
      Specimen S = base;
      const auto r = run_cyclic(S, csr, c.frequency, c.max_cycles);
      if (o.dem_test == "residual" && r.liquefied) {
        // the liquefied specimen's residual strength (#20 item 2): undrained monotonic shear from the state at
        // liquefaction, with the specimen's law and rolling rules; τ_peak over monotonic_gamma
        // the same liquefied state sheared with the other cap rule (the rule's own effect on the residual strength)
        Specimen So = S;
        const bool eff = spec.rolling_cap_rule == "effective";
        So.model.set_rolling_cap_rule(eff ? ryudo::dem::Model::RollingCapRule::total : ryudo::dem::Model::RollingCapRule::effective);
        const auto mo = run_monotonic(So, c.monotonic_gamma, c.monotonic_rate, 20, c.g_fit_lo, c.g_fit_hi);
        fmt::print("DEM residual R = {} m{}, CSR {:.3f}: the same liquefied state with the rolling cap {}: τ_peak {:.4g} Pa at γ {:.3e}\n",
                   R, seed_tag(spec.seed), csr, eff ? "total" : "effective", mo.tau_peak_Pa, mo.gamma_at_peak);
        Tother[q].push_back(mo.tau_peak_Pa);
        const auto mres = run_monotonic(S, c.monotonic_gamma, c.monotonic_rate, 20, c.g_fit_lo, c.g_fit_hi);
        double ru_end = mres.samples.empty() ? 0.0 : mres.samples.back().ru;
        fmt::print("DEM residual R = {} m{}, CSR {:.3f}: liquefied at N_L {} ({}); then monotonic to γ {:g}: τ_peak {:.4g} Pa at γ "
                   "{:.3e} (τ_peak/σ_ini {:.4f}), U/σ_ini at the end {:.4f}; rolling cap {}\n",
                   R, seed_tag(spec.seed), csr, r.N_L, r.criterion, c.monotonic_gamma, mres.tau_peak_Pa, mres.gamma_at_peak,
                   mres.tau_peak_Pa / spec.material.sigma_ini.value_or(spec.sigma_v), ru_end,
                   spec.rolling_cap_rule);
        write_samples(seed_dir(spec.seed) + fmt::format("dem_residual_{}_csr{:.3f}.csv", rt, csr), mres.samples);
        Tres[q].push_back(mres.tau_peak_Pa);
      }
      const auto r0 = run_stress_controlled(m0, op0, csr);
      N[q].push_back(r.N_L);
      L[q].push_back(r.liquefied);
      std::string ends;
      for (double x : r.ru_end_of_cycle) ends += fmt::format(" {:.4f}", x);
      fmt::print("DEM cyclic R = {} m{}, CSR {:.3f}: {} discs, N_L {} ({}), 0-D N_L {}; {} half cycles, {:.2f} s simulated, "
                 "wall {:.1f} s; U/σ_ini at cycle ends:{}\n",
                 R, seed_tag(spec.seed), csr, S.discs, r.liquefied ? fmt::format("{}", r.N_L) : "-",
                 r.liquefied ? r.criterion : "none", r0.liquefied ? fmt::format("{}", r0.N_L) : "-", r.half_cycles, r.sim_s,
                 r.wall_s, ends.substr(0, 60));
      std::fflush(stdout);
      summary += fmt::format("{},cyclic,{},{},{:.5f},{},{},{},{},{},{:.6e},,,{:.6e},{:.4f},{:.2f}", R, csr, S.discs,
                             S.porosity, r.liquefied ? 1 : 0, r.criterion, r.liquefied ? fmt::format("{}", r.N_L) : "",
                             r0.liquefied ? fmt::format("{}", r0.N_L) : "", r.half_cycles, r.max_double_amplitude,
                             S.K_oed_Pa, r.sim_s, r.wall_s + base.wall_s);
      for (int k = 0; k < 6; ++k)
        summary += k < static_cast<int>(r.ru_end_of_cycle.size()) ? fmt::format(",{:.6f}", r.ru_end_of_cycle[k]) : ",";
      summary += fmt::format(",{}\n", spec.seed);
      write_samples(seed_dir(spec.seed) + fmt::format("dem_cyclic_{}_csr{:.3f}.csv", rt, csr), r.samples);
      write_samples(seed_dir(spec.seed) + fmt::format("dem_reversals_{}_csr{:.3f}.csv", rt, csr), r.reversals);
    }
  }
  if (K > 1)
    for (std::size_t q = 0; q < c.csr.size(); ++q) {
      const SeedStats st = seed_stats(N[q], L[q], c.max_cycles);
      std::string per;
      for (std::size_t i = 0; i < N[q].size(); ++i)
        per += L[q][i] ? fmt::format(" {:g}", N[q][i]) : fmt::format(" >{}", c.max_cycles);
      fmt::print("DEM cyclic R = {} m, CSR {:.3f}, seeds {}–{}: N_L [{} ]; mean {}{:.4g}, sd {:.3g}, se {:.3g}, median {:g}{}\n", R,
                 c.csr[q], c.spec.seed, c.spec.seed + K - 1, per, st.lower_bound ? "≥ " : "", st.mean, st.sd, st.se, st.median,
                 st.censored ? fmt::format(" ({} of {} did not liquefy in {} cycles: counted at the cap)", st.censored, K,
                                           c.max_cycles)
                             : "");
      stats_row(R, "cyclic", fmt::format("{}", c.csr[q]), st, "N_L");
      if (o.dem_test == "residual" && !Tres[q].empty()) {
        const SeedStats t = sample_stats(Tres[q]);
        fmt::print("DEM residual R = {} m, CSR {:.3f}: τ_peak after liquefaction over {} liquefied seeds: mean {:.4g} Pa (sd {:.3g}, se {:.3g})\n",
                   R, c.csr[q], t.n, t.mean, t.sd, t.se);
        stats_row(R, "residual", fmt::format("{}", c.csr[q]), t, "tau_peak_after_liquefaction_Pa");
        const SeedStats u = sample_stats(Tother[q]);
        fmt::print("DEM residual R = {} m, CSR {:.3f}: the same states with the other rolling cap: mean {:.4g} Pa (sd {:.3g}, se {:.3g})\n", R,
                   c.csr[q], u.mean, u.sd, u.se);
        stats_row(R, "residual_other_cap", fmt::format("{}", c.csr[q]), u, "tau_peak_after_liquefaction_Pa");
      }
    }
}

// The DEM simple shear test of a specimen file, for each radius: monotonic (drained: the law's
// iwan_dry twin) and cyclic stress-controlled tests; the 0-D driver's N_L beside each.
int run_dem(CLI::App& sub) {
  DemElement d;
  SimpleShearCase& c = d.c;
  c = read_simple_shear_case(o.dem);
  if (sub.count("--csr")) c.csr = o.csr;
  if (sub.count("--max-cycles")) c.max_cycles = o.max_cycles;
  if (!o.radii.empty()) c.radii = o.radii;
  if (o.frequency > 0) c.frequency = o.frequency;
  c.spec.threads = o.threads;
  const std::string run = sub.count("--run") ? o.run : "dem_" + std::filesystem::path(o.dem).parent_path().filename().string();
  d.dir = std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "element" / run;
  // the 0-D driver with the same material
  const ryudo::dem::EsLawInput& e = c.spec.material;
  Material& m0 = d.m0;
  m0.sigma_ini = e.sigma_ini.value_or(c.spec.sigma_v);
  m0.G0 = e.G.value_or(m0.G0);
  m0.tau_max = e.tau_max.value_or(m0.tau_max);
  m0.K = e.K.value_or(m0.K);
  m0.K_pp = e.K_pp.value_or(0);
  m0.alpha = e.alpha.value_or(0);
  m0.beta = e.beta.value_or(0);
  d.op0.gamma_tv = e.gamma_tv.value_or(kDefaultGammaTv);
  d.summary =
      "radius_m,test,csr,discs,porosity,liquefied,criterion,N_L,N_L_0D,half_cycles,max_double_amplitude,G_Pa,"
      "tau_peak_Pa,K_oed_Pa,sim_s,wall_s";
  for (int k = 1; k <= 6; ++k) d.summary += fmt::format(",ru_end_cycle_{}", k);
  d.summary += ",seed\n";
  d.seeds_csv = "radius_m,test,csr,seeds,first_seed,liquefied,censored,mean,sd,se,median,min,max,quantity\n";
  d.K = o.seeds;
  for (double R : c.radii) {
    const std::string rt = fmt::format("R{:.3f}", R);
    if (o.dem_test != "cyclic" && o.dem_test != "small" && o.dem_test != "residual") d.monotonic(R, rt);
    if (o.dem_test == "small") {
      d.small(R, rt);
      continue;
    }
    if (o.dem_test == "monotonic") continue;
    d.cyclic(R, rt);
  }
  if (d.K > 1) ryudo::write_file_atomic(d.dir / "dem_seeds.csv", d.seeds_csv);
  ryudo::write_file_atomic(d.dir / "dem_summary.csv", d.summary);
  ryudo::log::info("element --dem: results in {}", d.dir.string());
  return 0;
}

ryudo::app::CommandRegistrar reg("element", [](CLI::App& root) {
  auto* sub = root.add_subcommand("element", "single-contact (0-D) cyclic simple shear, strain or stress controlled");
  sub->add_option("--control", o.control, "stress | strain")->check(CLI::IsMember({"stress", "strain"}));
  sub->add_option("--csr", o.csr, "stress control: cyclic stress ratios τ_d/σ_ini");
  sub->add_option("--reversal", o.reversal, "exact (reversal located where r·T = τ_d) | fixed-step (literal)")
      ->check(CLI::IsMember({"exact", "fixed-step"}));
  sub->add_option("--path", o.path, "strain control: reversal strains in units of γ_r, comma-separated");
  sub->add_option("--iwan", o.iwan, "closed | discrete")->check(CLI::IsMember({"closed", "discrete"}));
  sub->add_option("--iwan-elements", o.elements, "discrete: M (2–50)")->check(CLI::Range(2, 50));
  sub->add_option("--m-v", o.mv, "oedometric (1/(K+4G/3)) | bulk (1/K)")->check(CLI::IsMember({"oedometric", "bulk"}));
  sub->add_option("--energy", o.energy, "unscaled (Iwan T energies) | scaled (by r of the previous step)")
      ->check(CLI::IsMember({"unscaled", "scaled"}));
  sub->add_flag("--negative-u", o.negative_u, "allow u < 0 down to −σ_ini");
  sub->add_option("--criterion", o.criterion, "ru (u/σ_ini ≥ 0.95) | ru_or_da (or double amplitude ≥ 5 %)")
      ->check(CLI::IsMember({"ru", "ru_or_da"}));
  sub->add_option("--steps-per-gamma-r", o.steps, "strain step Δγ = γ_r / this")->check(CLI::PositiveNumber);
  sub->add_option("--max-cycles", o.max_cycles, "stop after this many cycles")->check(CLI::PositiveNumber);
  sub->add_option("--sigma-ini-Pa", o.m.sigma_ini, "σ_ini (default Table 2: 98.0e3)");
  sub->add_option("--G-Pa", o.m.G0, "G0 (default 73.6e6)");
  sub->add_option("--tau-max-Pa", o.m.tau_max, "τ_max (default 59.0e3)");
  sub->add_option("--K-Pa", o.m.K, "K for m_v (default Table 1: 98.133e6)");
  sub->add_option("--K-pp-Pa", o.m.K_pp, "K of eq. (8) (default = K)");
  sub->add_option("--alpha", o.m.alpha, "α (default 0.14)");
  sub->add_option("--beta", o.m.beta, "β (default 1.02)");
  sub->add_option("--material", o.material, "read G_Pa, K_Pa, tau_max_Pa, sigma_ini_Pa, alpha, beta from [materials.<name>]");
  sub->add_option("--name", o.name, "the material name in --material (default: the first)");
  sub->add_option("--run", o.run, "run name: results go to <out>/element/<run>/");
  sub->add_flag("--no-history", o.no_history, "do not write history_<csr>.csv");
  sub->add_option("--out", o.out, "output root (default: $RYUDO_OUT or ./out)");
  sub->add_option("--gamma-tv", o.gamma_tv, "volumetric threshold shear strain (default 1e-4; 0 = the paper's law)")
      ->check(CLI::Range(0.0, 0.1));
  sub->add_option("--dem", o.dem, "DEM simple shear: a specimen file (cases/cyclic_simple_shear/specimen.toml)");
  sub->add_option("--dem-test", o.dem_test,
                  "DEM: monotonic | cyclic | all | small (strain-controlled small cycles: G_max) | residual (cyclic, then the "
                  "liquefied specimen sheared monotonically: its residual strength)")
      ->check(CLI::IsMember({"monotonic", "cyclic", "all", "small", "residual"}));
  sub->add_option("--small-amplitude", o.small_amplitudes, "DEM small cycles: strain amplitudes (default 1e-5 3e-5 1e-4)")
      ->check(CLI::Range(1e-8, 1e-2));
  sub->add_option("--small-cycles", o.small_cycles, "DEM small cycles: full cycles after the ramp cycle (default 3)")
      ->check(CLI::Range(1, 100));
  sub->add_option("--small-frequency", o.small_frequency, "DEM small cycles: frequency [Hz] (default 0.5)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--radius", o.radii, "DEM: disc radii R̄ [m] (default: the file's test.radii_m)");
  sub->add_option("--threads", o.threads, "DEM: OpenMP threads")->check(CLI::PositiveNumber);
  sub->add_option("--seeds", o.seeds,
                  "DEM: packing seeds per test (specimen.seed, +1, …): N_L, G, τ_peak per seed and their mean, sd, se "
                  "(a seed not liquefied within max_cycles counts at the cap; default 1)")
      ->check(CLI::Range(1, 100));
  sub->add_option("--frequency", o.frequency, "DEM: loading frequency [Hz] (default: the file's test.frequency_Hz)")
      ->check(CLI::PositiveNumber);
  return [sub]() -> int {
    if (!o.dem.empty()) return run_dem(*sub);
    if (!o.material.empty()) {
      load_material(o.material, o.name, o.m);
      if (o.run == "table2") o.run = o.name.empty() ? "material" : o.name;
    }
    Options opt;
    opt.iwan = o.iwan == "closed" ? IwanKind::closed : IwanKind::discrete;
    opt.elements = o.elements;
    opt.mv = o.mv == "oedometric" ? MvChoice::oedometric : MvChoice::bulk;
    opt.energy = o.energy == "unscaled" ? EnergyChoice::unscaled : EnergyChoice::scaled;
    opt.negative_u = o.negative_u;
    opt.gamma_tv = o.gamma_tv;
    opt.reversal = o.reversal == "exact" ? Reversal::exact : Reversal::fixed_step;
    opt.steps_per_gamma_r = o.steps;
    opt.da_criterion = o.criterion == "ru_or_da";
    opt.max_half_cycles = 2 * o.max_cycles;
    opt.record_history = !o.no_history;
    (void)pore_params(o.m, opt);  // validates the material (InputError → exit 2)
    (void)ryudo::dem::contact::Hyperbola::make(o.m.G0, o.m.tau_max);
    const std::filesystem::path dir =
        std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "element" / o.run;
    const double gr = o.m.tau_max / o.m.G0;
    fmt::print("element: σ_ini = {:.6g} Pa, G0 = {:.6g} Pa, τ_max = {:.6g} Pa, K = {:.6g} Pa, α = {}, β = {}; "
               "iwan {}, m_v {}, energy {}, reversal {}, Δγ = γ_r/{}, γ_tv = {:g}\n",
               o.m.sigma_ini, o.m.G0, o.m.tau_max, o.m.K, o.m.alpha, o.m.beta, o.iwan, o.mv, o.energy, o.reversal,
               o.steps, o.gamma_tv);
    if (o.control == "strain") {
      auto pts = parse_list(o.path);
      for (double& p : pts) p *= gr;
      const auto r = run_strain_path(o.m, opt, pts, gr / o.steps);
      std::string csv = sample_header();
      for (const auto& s : r.samples) csv += sample_row(s);
      ryudo::write_file_atomic(dir / "strain.csv", csv);
      std::string legs = sample_header();
      fmt::print("{:>10} {:>14} {:>14} {:>14} {:>14}\n", "γ/γ_r", "T_Pa", "W_d_J_per_m3", "E_e_J_per_m3", "u_raw_Pa");
      for (const auto& s : r.ends) {
        legs += sample_row(s);
        fmt::print("{:>10.4g} {:>14.8g} {:>14.8g} {:>14.8g} {:>14.8g}\n", s.gamma / gr, s.T, s.Wd, s.Ee, s.u_raw);
      }
      ryudo::write_file_atomic(dir / "legs.csv", legs);
      ryudo::log::info("element: strain path, {} steps -> {}", r.samples.size() - 1, dir.string());
      return 0;
    }
    std::string summary = "csr,liquefied,criterion,N_L,half_cycles,steps,max_double_amplitude,turning_point_drops";
    for (int k = 1; k <= 6; ++k) summary += fmt::format(",ru_end_cycle_{}", k);
    summary += "\n";
    fmt::print("{:>6} {:>6} {:>11} {:>8} {:>10}  u/σ_ini at the end of cycles 1–6\n", "CSR", "N_L", "criterion",
               "steps", "max DA");
    for (double csr : o.csr) {
      if (!(csr > 0 && csr < o.m.tau_max / o.m.sigma_ini))
        throw ryudo::InputError("", "--csr", fmt::format("{}", csr),
                                fmt::format("0 < CSR < τ_max/σ_ini = {:.4g}", o.m.tau_max / o.m.sigma_ini));
      const auto r = run_stress_controlled(o.m, opt, csr);
      std::string ends;
      summary += fmt::format("{},{},{},{},{},{},{:.6e},{}", csr, r.liquefied ? 1 : 0, r.criterion,
                             r.liquefied ? fmt::format("{}", r.N_L) : "", r.half_cycles, r.steps,
                             r.max_double_amplitude, r.drops);
      for (int k = 0; k < 6; ++k) {
        const bool has = k < static_cast<int>(r.ru_end_of_cycle.size());
        summary += has ? fmt::format(",{:.8f}", r.ru_end_of_cycle[k]) : ",";
        if (has) ends += fmt::format(" {:.5f}", r.ru_end_of_cycle[k]);
      }
      summary += "\n";
      fmt::print("{:>6.3f} {:>6} {:>11} {:>8} {:>10.3e} {}\n", csr, r.liquefied ? fmt::format("{}", r.N_L) : "-",
                 r.liquefied ? r.criterion : "none", r.steps, r.max_double_amplitude, ends);
      std::string cyc = sample_header();
      for (const auto& s : r.reversals) cyc += sample_row(s);
      ryudo::write_file_atomic(dir / ("cycles_" + tag(csr) + ".csv"), cyc);
      if (opt.record_history) {
        std::string h = sample_header();
        for (const auto& s : r.history) h += sample_row(s);
        ryudo::write_file_atomic(dir / ("history_" + tag(csr) + ".csv"), h);
      }
    }
    ryudo::write_file_atomic(dir / "summary.csv", summary);
    ryudo::log::info("element: results in {}", dir.string());
    return 0;
  };
});
}  // namespace
