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
#include <toml++/toml.h>

#include <cmath>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "verification/element/calibrate.hpp"

namespace {
using namespace ryudo::verification::element;
using namespace ryudo::dem::contact;

struct Opts {
  std::string material, name, out, mv = "oedometric", energy = "unscaled";
  double R_L20 = 0, R_L5 = 0, N20 = 20, N5 = 5, gamma_tv = -1, beta_max = 3.0;
  bool fix_beta = false, quiet = false;
};
Opts o;

// [materials.<name>] of a case or params file: G_Pa, K_Pa, tau_max_Pa, sigma_ini_Pa (required), K_pp_Pa,
// alpha, beta, R_L20, R_L5, gamma_tv, m_v, energy (optional).
Material load(const std::string& file, std::string& name, Opts& opt) {
  toml::table t;
  try {
    t = toml::parse_file(file);
  } catch (const toml::parse_error& e) {
    throw ryudo::InputError(file, fmt::format("line {}", e.source().begin.line), std::string(e.description()), "valid TOML");
  }
  const toml::table* mats = t["materials"].as_table();
  if (!mats || mats->empty()) throw ryudo::InputError(file, "materials", "no [materials.*] tables", "[materials.<name>]");
  const toml::table* mt = nullptr;
  std::string names;
  for (auto&& [k, v] : *mats) {
    names += " " + std::string(k.str());
    if (name.empty() || k.str() == name) {
      if (!mt) {
        mt = v.as_table();
        if (name.empty()) name = std::string(k.str());
      }
    }
  }
  if (!mt) throw ryudo::InputError(file, "materials." + name, "no such material", "one of:" + names);
  Material m;
  auto get = [&](const char* key, double& dst, bool required) {
    const toml::node* n = mt->get(key);
    if (!n) {
      if (required) throw ryudo::InputError(file, fmt::format("materials.{}.{}", name, key), "missing", "a number");
      return false;
    }
    auto v = n->value<double>();
    if (!v)
      throw ryudo::InputError(file, fmt::format("materials.{}.{} (line {})", name, key, n->source().begin.line),
                              "not a number", "a number");
    dst = *v;
    return true;
  };
  get("G_Pa", m.G0, true);
  get("K_Pa", m.K, true);
  get("tau_max_Pa", m.tau_max, true);
  get("sigma_ini_Pa", m.sigma_ini, true);
  get("K_pp_Pa", m.K_pp, false);
  get("alpha", m.alpha, false);
  get("beta", m.beta, false);
  if (opt.R_L20 == 0) get("R_L20", opt.R_L20, false);
  if (opt.R_L5 == 0) get("R_L5", opt.R_L5, false);
  if (opt.gamma_tv < 0) get("gamma_tv", opt.gamma_tv, false);
  if (const toml::node* n = mt->get("m_v"); n && n->value<std::string>()) opt.mv = *n->value<std::string>();
  if (const toml::node* n = mt->get("energy"); n && n->value<std::string>()) opt.energy = *n->value<std::string>();
  if (const toml::node* n = mt->get("law"); n && n->value<std::string>() && *n->value<std::string>() != "iwan_sand")
    throw ryudo::InputError(file, fmt::format("materials.{}.law", name), "\"" + *n->value<std::string>() + "\"",
                            "iwan_sand (only a sand layer has α, β)");
  return m;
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
  return []() -> int {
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
        "# N_L({:g}) = {:g} (target {:g}){}; status {}\n[materials.{}]\nalpha = {:.6g}\nbeta = {:.6g}\n",
        o.material.empty() ? "" : " from " + o.material, o.mv, o.energy, opt.gamma_tv, o.R_L20,
        r.N_at.empty() ? NAN : r.N_at[0], o.N20,
        joint && r.N_at.size() > 1 ? fmt::format(", N_L({:g}) = {:g} (target {:g})", o.R_L5, r.N_at[1], o.N5) : "",
        r.ok ? "PASS" : "FAIL", name, r.alpha, r.beta);
    const auto path = std::filesystem::path(o.out.empty() ? ryudo::app::default_out_dir() : o.out) / "calibrate" /
                      (name + ".toml");
    ryudo::write_file_atomic(path, snip);
    fmt::print("--set materials.{0}.alpha={1:.6g} --set materials.{0}.beta={2:.6g}\n", name, r.alpha, r.beta);
    ryudo::log::info("calibrate: {}", path.string());
    return r.ok ? 0 : 1;
  };
});
}  // namespace
