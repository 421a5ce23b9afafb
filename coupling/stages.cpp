#include "coupling/stages.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/law_names.hpp"
#include "io/checkpoint.hpp"
#include "core/log.hpp"
#include "io/motion.hpp"
#include "dem/pack.hpp"
#include "coupling/piles.hpp"
#include "dem/settle.hpp"

namespace ryudo::coupling {

namespace {
void warn_short_motion(const BaseMotion& bm, double duration) {
  if (bm.duration() + 1e-9 < duration)
    log::warn("the motion lasts {:.3f} s, less than the shake duration {:.3f} s: the base rests afterwards", bm.duration(), duration);
}

constexpr double kGammaW = 9810.0;  // unit weight of water (N/m³)

// The effective-stress law's input from the material spec, member by member (ks_N_per_m is the law's kt;
// K_pp_Pa is eq. 8's only, for iwan_sand; kn only where the case gives it, else the law's default).
dem::EsLawInput es_law_input(const io::MaterialSpec& s) {
  dem::EsLawInput e;
  if (s.kn_given) e.kn = s.kn;
  e.kt = s.ks;
  e.friction_deg = s.friction_deg;
  e.G = s.G;
  e.K = s.K;
  if (s.law == "iwan_sand") e.K_pp = s.K_pp;  // eq. 8 only; m_v keeps K_Pa
  e.tau_max = s.tau_max;
  e.sigma_ini = s.sigma_ini;
  e.alpha = s.alpha;
  e.beta = s.beta;
  e.iwan_elements = s.iwan_elements;
  e.r_min = s.r_min;
  e.tan_phi_max = s.tan_phi_max;
  e.gamma_tv = s.gamma_tv;
  e.contact_G_factor = s.contact_G_factor;
  e.iwan = s.iwan;
  e.m_v = s.m_v;
  e.energy = s.energy;
  e.clay_area = s.clay_area;
  e.contact_area = s.contact_area;
  e.shear_update = s.shear_update;
  e.eq10_energy = s.eq10_energy;
  e.negative_u = s.negative_u;
  e.shear_cap = s.shear_cap;
  return e;
}

dem::LawParams pair_law(const MaterialPlan& a, const MaterialPlan& b) {
  // springs of the two materials in series, scaled so that equal materials keep their K_n
  const double kn = 2 * a.kn * b.kn / (a.kn + b.kn), ks = 2 * a.ks * b.ks / (a.ks + b.ks);
  const double mu = std::tan(std::min(a.friction_rad, b.friction_rad));
  const double z = 0.5 * (a.damping_ratio + b.damping_ratio);
  return dem::LinearLaw::Params{kn, ks, mu, z, 0.0};
}

// What still moves, or stands at a limit, in a section under the drained Iwan hold (docs/effective-stress.md §10.2):
// per material, the largest and the rms translational speed of its free discs (and where the largest is), and its
// effective-stress contacts (the material of the law that governs the pair, as build_model chooses it) whose shear
// force is at the shear cap F^n tan φ_max (≥ 0.999 of it; ≥ 0.9: near it) or whose rolling moment is at its cap μ_r R̄ F^n.
// Drained (u ≡ 0, r = 1) both caps are the dry ones. Disc-wall contacts (linear law) are not counted.
struct MaterialRest {
  long discs = 0, contacts = 0, at_shear_cap = 0, near_shear_cap = 0, at_rolling_cap = 0;
  double v_max = 0, v2 = 0, x = 0, y = 0;
};
struct RestReport {
  std::vector<MaterialRest> mat;
  double v_max = 0, v_rms = 0, x = 0, y = 0;
  int v_max_material = -1;
  long contacts = 0, at_shear_cap = 0, at_rolling_cap = 0;
  unsigned long drops = 0;  // turning-point pairs the closed-form Iwan dropped on stack overflow, summed over contacts
  // shear_update = potential, estimated from each contact's forces with its Iwan seated on the virgin branch at T =
  // |F^s|/S, S = F^n/σ_ini (what the switch does; docs/effective-stress.md §10.15): the normal term d_c E_v k_n/σ_ini that
  // Ψ counted from the virgin state would add (E_v = c [ln(1+x) − x/(1+x)], x = T/(τ_max − T), c = τ_max²/(κG)), as a
  // share of F^n (median, 90th percentile, max, and Σ term / Σ F^n), and the contacts whose elastic stiffness matrix
  // [[k_n, k_n T/σ], [k_n T/σ, S κG (1 − T/τ_max)²/d_c]] of Ψ + k_n δ²/2 is not positive definite
  double psi_q50 = 0, psi_q90 = 0, psi_qmax = 0, psi_sum = 0;
  long psi_indefinite = 0, psi_contacts = 0;
};

// The largest translational speed of a free disc (m/s): the rest test of the hold (cheap: no contact pass).
// `base`: by disc id, the discs the shake's rough base will prescribe (not counted: they do not move in the shake).
bool counted(const dem::Model& m, std::size_t s, const std::vector<char>& base) {
  if (m.flags()[s] & dem::kFixed) return false;
  const int id = m.id(s);
  return !(id >= 0 && static_cast<std::size_t>(id) < base.size() && base[id]);
}

double largest_free_speed(const dem::Model& m, const std::vector<char>& base) {
  double v2 = 0;
  for (std::size_t s = 0; s < m.size(); ++s)
    if (counted(m, s, base)) v2 = std::max(v2, m.vx()[s] * m.vx()[s] + m.vy()[s] * m.vy()[s]);
  return std::sqrt(v2);
}

RestReport rest_report(const dem::Model& m, const Plan& plan, const std::vector<char>& base) {
  const int nm = static_cast<int>(plan.materials.size());
  RestReport r;
  r.mat.resize(nm);
  double v2all = 0;
  long nall = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (!counted(m, s, base)) continue;
    const int k = m.material()[s];
    if (k < 0 || k >= nm) continue;
    const double v2 = m.vx()[s] * m.vx()[s] + m.vy()[s] * m.vy()[s];
    MaterialRest& mr = r.mat[k];
    ++mr.discs;
    mr.v2 += v2;
    if (v2 > mr.v_max * mr.v_max) {
      mr.v_max = std::sqrt(v2);
      mr.x = m.x()[s];
      mr.y = m.y()[s];
    }
    v2all += v2;
    ++nall;
    if (mr.v_max > r.v_max) {
      r.v_max = mr.v_max;
      r.x = mr.x;
      r.y = mr.y;
      r.v_max_material = k;
    }
  }
  r.v_rms = nall ? std::sqrt(v2all / nall) : 0.0;
  for (auto& mr : r.mat) mr.v2 = mr.discs ? std::sqrt(mr.v2 / mr.discs) : 0.0;  // now the rms speed
  // the law of a pair: the weaker (smaller τ_max) effective-stress material, as build_model
  auto es = [&](int k) { return dem::is_effective_stress_law(plan.materials[k].law); };
  auto tau = [&](int k) { return plan.materials[k].spec.tau_max ? *plan.materials[k].spec.tau_max : 1e300; };
  auto tan_phi = [&](int k) {
    const auto& sp = plan.materials[k].spec;
    if (sp.tan_phi_max && *sp.tan_phi_max > 0) return *sp.tan_phi_max;
    return sp.tau_max && sp.sigma_ini ? *sp.tau_max / *sp.sigma_ini : 0.0;  // PoreParams::make's default
  };
  std::vector<double> psi_q;
  double sum_fn = 0, sum_term = 0;
  for (const dem::ContactRecord& c : m.contacts()) {
    if (c.id_i < 0 || c.id_j < 0) continue;
    const dem::Disc a = m.disc(c.id_i), b = m.disc(c.id_j);
    const int i = a.material, j = b.material;
    if (i < 0 || j < 0 || i >= nm || j >= nm || (!es(i) && !es(j))) continue;
    const int w = !es(j) ? i : !es(i) ? j : (tau(i) <= tau(j) ? i : j);
    MaterialRest& mr = r.mat[w];
    ++mr.contacts;
    ++r.contacts;
    const double fn = std::max(c.fn, 0.0);
    const double cap = fn * tan_phi(w);
    if (cap > 0 && std::fabs(c.ft) >= 0.999 * cap) {
      ++mr.at_shear_cap;
      ++r.at_shear_cap;
    }
    if (cap > 0 && std::fabs(c.ft) >= 0.9 * cap) ++mr.near_shear_cap;
    const double mu_r = std::min(plan.materials[i].rolling_friction, plan.materials[j].rolling_friction);
    const double rcap = mu_r * a.r * b.r / (a.r + b.r) * fn;
    if (rcap > 0 && std::fabs(c.mr) >= 0.999 * rcap) {
      ++mr.at_rolling_cap;
      ++r.at_rolling_cap;
    }
    const auto& sp = plan.materials[w].spec;
    if (fn > 0 && sp.G && sp.tau_max && sp.sigma_ini && *sp.sigma_ini > 0) {
      const double sig = *sp.sigma_ini, tau = *sp.tau_max, kG = *sp.G * sp.contact_G_factor.value_or(1.0);
      const double S = fn / sig, dc = a.r + b.r - c.overlap;
      const double T = std::min(std::fabs(c.ft) / S, 0.99 * tau);
      const double x = T / (tau - T), cc = tau * tau / kG;
      const double Ev = cc * (std::log1p(x) - x / (1.0 + x));
      const double term = dc * Ev * sp.kn / sig;
      psi_q.push_back(term / fn);
      sum_fn += fn;
      sum_term += term;
      const double kt = S * kG * (1.0 - T / tau) * (1.0 - T / tau) / dc, knt = sp.kn * T / sig;
      if (sp.kn * kt < knt * knt) ++r.psi_indefinite;
    }
  }
  r.psi_contacts = static_cast<long>(psi_q.size());
  if (!psi_q.empty()) {
    std::sort(psi_q.begin(), psi_q.end());
    r.psi_q50 = psi_q[psi_q.size() / 2];
    r.psi_q90 = psi_q[std::min(psi_q.size() - 1, psi_q.size() * 9 / 10)];
    r.psi_qmax = psi_q.back();
    r.psi_sum = sum_fn > 0 ? sum_term / sum_fn : 0.0;
  }
  r.drops = m.effective_stress_summary().drops;
  return r;
}

std::string describe(const RestReport& r, const Plan& plan) {
  std::string s = fmt::format("largest free-disc speed {:.3g} m/s ({} at x {:.2f}, y {:.2f} m), rms {:.3g} m/s; {} effective-stress "
                              "contacts, {} at the shear cap, {} with the rolling moment at its cap, {} turning points dropped",
                              r.v_max, r.v_max_material >= 0 ? plan.materials[r.v_max_material].name : "-", r.x, r.y, r.v_rms,
                              r.contacts, r.at_shear_cap, r.at_rolling_cap, r.drops);
  if (r.psi_contacts)
    s += fmt::format("; shear_update = potential estimated on these forces (docs/effective-stress.md §10.15): the virgin Ψ's "
                     "normal term / F^n median {:.3g}, 90 % {:.3g}, max {:.3g}, Σ term / Σ F^n {:.3g}; elastic stiffness not "
                     "positive definite at {} of {} contacts",
                     r.psi_q50, r.psi_q90, r.psi_qmax, r.psi_sum, r.psi_indefinite, r.psi_contacts);
  for (std::size_t k = 0; k < r.mat.size(); ++k) {
    const MaterialRest& mr = r.mat[k];
    if (!mr.discs && !mr.contacts) continue;
    s += fmt::format("\n    {}: {} discs, speed max {:.3g} m/s (x {:.2f}, y {:.2f}), rms {:.3g}; {} contacts: shear cap {} (≥ 0.9: {}), "
                     "rolling cap {}",
                     plan.materials[k].name, mr.discs, mr.v_max, mr.x, mr.y, mr.v2, mr.contacts, mr.at_shear_cap,
                     mr.near_shear_cap, mr.at_rolling_cap);
  }
  return s;
}

// The drained Iwan hold (settle_stage): dem::settle's loop (the same steps, so the same state) to the ratio tolerance,
// logging what still moves every second of held time (log level debug). Then, where rest.speed > 0, the rest test
// (docs/effective-stress.md §10.2): the mean ratio does not see a slope of a few discs that still slides, and the
// shake's smaller local damping lets it run on (past γ_tv, where the sand law starts its pore pressure), so the hold
// goes on, still drained, at the shake's damping (rest.damping) until the largest speed of a disc the shake leaves
// free has stayed ≤ rest.speed for rest.time_s and the ratio is again ≤ the tolerance. Reaching t_max (the whole
// hold's) throws, naming where the fastest disc is.
struct RestRule {
  double speed = 0;     // m/s; 0: no rest test
  double damping = 0;   // local damping of the rest test (the shake's)
  double time_s = 0;    // s the largest speed stays ≤ speed
};

dem::SettleResult iwan_hold(dem::Model& m, const dem::SettleParams& p, const RestRule& rest, const Plan& plan,
                            const std::vector<char>& base) {
  const double a0 = m.local_damping();
  m.set_local_damping(p.local_damping);
  const double t0 = m.time();
  const long s0 = m.steps_done();
  dem::SettleResult r;
  double next_report = 1.0;
  auto fail = [&](const char* what) {
    m.set_local_damping(a0);
    const RestReport rr = rest_report(m, plan, base);
    log::info("Iwan equilibrium stopped: {}", describe(rr, plan));
    throw Error(ExitCode::check_failed,
                fmt::format("dem: settle: {} after {:.4g} s ({} steps): unbalanced-force ratio {:.3g} (tolerance {:.3g}), "
                            "largest free-disc speed {:.3g} m/s{} ({} at x {:.2f}, y {:.2f} m); raise settle t_max or loosen "
                            "the tolerance",
                            what, m.time() - t0, m.steps_done() - s0, r.ratio, p.tolerance, rr.v_max,
                            rest.speed > 0 ? fmt::format(" (rest: {:.3g} m/s for {:.3g} s)", rest.speed, rest.time_s) : std::string(),
                            rr.v_max_material >= 0 ? plan.materials[rr.v_max_material].name : "-", rr.x, rr.y));
  };
  auto report = [&](double t) {
    if (log::level() > log::Level::debug || t < next_report) return;
    while (next_report <= t) next_report += 1.0;
    log::debug("Iwan hold t {:.3f} s, ratio {:.3g}: {}", t, r.ratio, describe(rest_report(m, plan, base), plan));
  };
  for (;;) {
    m.step(p.check_interval);
    r.ratio = m.unbalanced_ratio();
    const double t = m.time() - t0;
    report(t);
    if (r.ratio <= p.tolerance && t >= p.min_time) break;
    if (t >= p.t_max) fail("the unbalanced-force ratio is above the tolerance");
  }
  const double t1 = m.time() - t0;
  log::info("dem: settled in {:.4g} s ({} steps): mean |unbalanced| / mean |contact force| = {:.3g} (tolerance {:.3g})", t1,
            m.steps_done() - s0, r.ratio, p.tolerance);
  log::info("Iwan hold at the tolerance: {}", describe(rest_report(m, plan, base), plan));
  if (rest.speed > 0) {
    m.set_local_damping(rest.damping);
    double v_peak = 0, since = -1;  // since: held time when the largest speed last fell to ≤ rest.speed
    for (;;) {
      const double t = m.time() - t0;
      const double v = largest_free_speed(m, base);
      v_peak = std::max(v_peak, v);
      if (v > rest.speed) since = -1;
      else if (since < 0) since = t;
      if (since >= 0 && t - since >= rest.time_s && r.ratio <= p.tolerance) break;
      if (t >= p.t_max) fail("the section is not at rest");
      m.step(p.check_interval);
      r.ratio = m.unbalanced_ratio();
      report(m.time() - t0);
    }
    log::info("Iwan hold at rest (damping {:.3g}) after {:.4g} s more, the largest free-disc speed at most {:.3g} m/s in between "
              "(ratio {:.3g}): {}",
              rest.damping, m.time() - t0 - t1, v_peak, r.ratio, describe(rest_report(m, plan, base), plan));
  }
  m.set_local_damping(a0);
  r.time = m.time() - t0;
  r.steps = m.steps_done() - s0;
  return r;
}
}  // namespace

Built build_model(const Plan& plan, int threads) {
  Built b;
  const auto& cs = *plan.cs;
  dem::Model& m = b.model;
  m.set_threads(threads);
  const io::RunSpecs& sp = plan.specs;
  m.set_parallel_min_discs(static_cast<std::size_t>(sp.run.parallel_min_discs));
  const int nm = static_cast<int>(plan.materials.size());
  // effective-stress laws, one per material, from its case keys
  std::vector<std::optional<dem::LawParams>> es(nm);
  std::vector<double> tau(nm, 1e300);
  for (int i = 0; i < nm; ++i) {
    const auto& mt = plan.materials[i];
    if (!dem::is_effective_stress_law(mt.law)) continue;
    es[i] = dem::make_es_law(mt.law, es_law_input(mt.spec), cs.path().string(), mt.spec.where);
    tau[i] = mt.spec.tau_max ? *mt.spec.tau_max : 1e300;
  }
  for (int i = 0; i < nm; ++i)
    for (int j = i; j < nm; ++j) {
      const auto& A = plan.materials[i];
      const auto& B = plan.materials[j];
      if (es[i] || es[j]) {
        // between two layers the weaker (smaller τ_max) effective-stress law governs
        const int w = !es[j] ? i : !es[i] ? j : (tau[i] <= tau[j] ? i : j);
        m.set_law(i, j, *es[w]);
      } else if (A.law == "hooke_bench" || B.law == "hooke_bench") {
        m.set_law(i, j, dem::HookeBenchLaw::Params{A.kn, A.ks, std::tan(A.friction_rad), 0.0, 0.0});
      } else {
        m.set_law(i, j, pair_law(A, B));
      }
    }
  // walls: side walls (material nm) and base (nm + 1)
  double kmax = 0;
  for (auto& mt : plan.materials) kmax = std::max(kmax, mt.kn);
  const double kw = sp.walls.kn_or(kmax);
  const double ksw = sp.walls.ks_or(kw);
  const double fw = sp.walls.friction_deg * M_PI / 180;
  const double fb = sp.walls.base_friction_deg ? *sp.walls.base_friction_deg * M_PI / 180 : fw;
  b.wall_material = nm;
  b.base_material = nm + 1;
  for (int i = 0; i < nm; ++i) {
    const double z = plan.materials[i].damping_ratio;
    m.set_law(i, nm, dem::LinearLaw::Params{kw, ksw, std::tan(fw), z, 0.0});
    m.set_law(i, nm + 1, dem::LinearLaw::Params{kw, ksw, std::tan(fb), z, 0.0});
  }
  // rolling resistance (docs/dem.md): between two materials the smaller mu_r, at walls
  // walls.rolling_friction or the disc's own
  for (int i = 0; i < nm; ++i) {
    for (int j = i; j < nm; ++j)
      m.set_rolling_friction(i, j, std::min(plan.materials[i].rolling_friction, plan.materials[j].rolling_friction));
    const double rw = sp.walls.rolling_friction ? *sp.walls.rolling_friction : plan.materials[i].rolling_friction;
    m.set_rolling_friction(i, nm, rw);
    m.set_rolling_friction(i, nm + 1, rw);
  }
  // calib (#20 items 1, 2): the rolling cap and spring of the iwan_* contacts (case defaults: effective since 2aba117, static_kt)
  if (sp.run.rolling_cap_rule == "effective") m.set_rolling_cap_rule(dem::Model::RollingCapRule::effective);
  if (sp.run.rolling_stiffness == "iwan") m.set_rolling_stiffness(dem::Model::RollingStiffness::iwan);
  // wall segments: group 0 = base, 1 = the other walls; both follow the base motion
  const io::GeometrySpec& g = sp.geometry;
  auto add_polyline = [&](const io::Polyline& p, int mat, int group) {
    for (size_t k = 1; k < p.size(); ++k) m.add_wall({p[k - 1], p[k], mat, group});
  };
  if (g.kind == "box" && g.periodic_x) {  // calib (#20): periodic in x, no side walls, the base past the seam
    const double x0 = plan.geometry.lo.x, x1 = plan.geometry.hi.x, y0 = plan.geometry.lo.y, w = x1 - x0;
    m.add_wall({{x0 - w, y0}, {x1 + w, y0}, nm + 1, 0});
    m.set_periodic_x(x0, x1);
  } else if (g.kind == "box") {
    add_polyline(plan.geometry.curves.at("base")[0], nm + 1, 0);
    add_polyline(plan.geometry.curves.at("left")[0], nm, 1);
    add_polyline(plan.geometry.curves.at("right")[0], nm, 1);
  } else {
    // gmsh: periodic_x refused and the base curve named (io::read_run_specs, before any work)
    for (auto& c : plan.geometry.curves.at(g.base)) add_polyline(c, nm + 1, 0);
    for (auto& w : g.walls)
      if (w != g.base)
        for (auto& c : plan.geometry.curves.at(w)) add_polyline(c, nm, 1);
  }
  b.base_group = 0;
  b.moving_groups = {0, 1};
  b.r_min = 1e300;
  for (auto& mt : plan.materials) {
    b.r_max = std::max(b.r_max, mt.r_hi * mt.radius);
    b.r_min = std::min(b.r_min, mt.r_lo * mt.radius);
  }
  if (sp.run.dt_s) m.set_dt(*sp.run.dt_s); else m.set_dt_factor(sp.run.dt_safety);
  return b;
}

PackReport pack_stage(Built& b, const Plan& plan) {
  std::vector<dem::PackRegion> regions;
  for (size_t k = 0; k < plan.materials.size(); ++k) {
    const auto& mt = plan.materials[k];
    if (!mt.region) continue;  // group = "": an improve modifier's target, not packed
    for (const auto& loop : mt.region->loops) {
      dem::PackRegion r;
      r.id = static_cast<int>(k);
      r.material = static_cast<int>(k);
      r.polygon = loop;
      r.rho_t = mt.density_bulk;
      r.r_mean = mt.radius;
      r.porosity = mt.porosity;
      regions.push_back(r);
      break;  // holes are not packed around (outer loop only)
    }
  }
  dem::PackParams pp;
  pp.r_lo = plan.materials[0].r_lo;
  pp.r_hi = plan.materials[0].r_hi;
  pp.seed = static_cast<std::uint64_t>(plan.specs.run.seed);
  pp.tolerance = plan.specs.stages.pack.tolerance;
  pp.mean_overlap = plan.specs.stages.pack.mean_overlap;
  pp.max_overlap = plan.specs.stages.pack.max_overlap;
  if (plan.specs.stages.pack.placement == "stratified") pp.placement = dem::PackPlacement::stratified;  // speed (#19)
  pp.threads = b.model.threads();
  for (const auto& mt : plan.materials) pp.kn = std::max(pp.kn, mt.kn);
  prepare_packing(b.model, plan, pp);  // piles with install = "packed": the soil is packed around their proxies
  dem::PackResult res = dem::pack_regions(b.model, regions, pp);
  PackReport r;
  double num = 0, den = 0;
  for (const auto& rr : res.regions) {
    log::info("packed region {} ({}): {} discs, porosity {:.4f} (target {:.4f}), overlap/R̄ mean {:.2e} max {:.2e}, ρ_d {:.1f} kg/m³",
              rr.id, plan.materials[rr.id].name, rr.discs, rr.porosity, rr.porosity_target, rr.overlap_mean,
              rr.overlap_max, rr.rho_d);
    num += rr.porosity * rr.area;
    den += rr.area;
  }
  r.porosity = den > 0 ? num / den : 0;
  r.discs = static_cast<long>(res.disc_ids.size());
  return r;
}

SettleReport settle_stage(Built& b, const Plan& plan) {
  const auto& cs = *plan.cs;
  dem::Model& m = b.model;
  std::map<int, double> rho_t;
  for (size_t k = 0; k < plan.materials.size(); ++k) rho_t[static_cast<int>(k)] = plan.materials[k].density_bulk;
  const int wet = dem::apply_buoyancy(m, [&](double x) { return plan.water_at(x); }, rho_t, kGammaW / plan.gravity);
  log::info("buoyancy: {} of {} discs below the water table", wet, m.size());
  m.set_gravity({0.0, -plan.gravity});
  dem::SettleParams sp;
  const io::StagesSpec::Settle& st = plan.specs.stages.settle;
  sp.tolerance = st.tolerance;
  sp.t_max = st.t_max_s;
  sp.local_damping = st.local_damping;
  dem::SettleResult res;
  try {
    res = dem::settle(m, sp);
  } catch (const Error& e) {
    throw Error(e.code(), cs.path().string() + ": stages.settle: " + e.what() +
                              " (raise stages.settle.t_max_s or the local damping, or loosen the tolerance)");
  }
  SettleReport r;
  r.ratio = res.ratio;
  r.time = res.time;
  // K0 in the free field: the middle third in x, below the top 4 R_max
  const double w = plan.geometry.hi.x - plan.geometry.lo.x;
  auto bands = dem::stress_profile(m, 4 * 2 * b.r_max, plan.geometry.lo.x + w / 3, plan.geometry.hi.x - w / 3);
  double sxx = 0, syy = 0;
  for (size_t k = 0; k + 1 < bands.size(); ++k) {
    sxx += bands[k].sxx;
    syy += bands[k].syy;
  }
  r.K0 = syy != 0 ? sxx / syy : NAN;
  r.bands = std::move(bands);
  log::info("settled: unbalanced ratio {:.3g} after {:.3f} s, K0 = {:.3f}", r.ratio, r.time, r.K0);
  // bonded materials (materials.*.law = "bonded", docs/dem.md): every pair of two discs of the
  // material within 1 % of R̄ of touching is bonded now, in the settled ground (F_b0 already stored)
  for (size_t k = 0; k < plan.materials.size(); ++k) {
    const auto& mt = plan.materials[k];
    if (mt.law != "bonded") continue;
    const double kbn = mt.spec.bond_kn ? *mt.spec.bond_kn : mt.kn;
    const double kbs = mt.spec.bond_ks ? *mt.spec.bond_ks : kbn;
    dem::BondParams bp;
    bp.kn_per_area = dem::bond_stiffness_per_area(kbn, mt.radius);
    bp.ks_per_area = dem::bond_stiffness_per_area(kbs, mt.radius);
    if (mt.spec.bond_tensile) bp.tensile_Pa = *mt.spec.bond_tensile;
    if (mt.spec.bond_shear) bp.shear_Pa = *mt.spec.bond_shear;
    // strengths > 0 or unbreakable: checked by io::read_materials before any work
    const int mat = static_cast<int>(k);
    const dem::Model& cm = m;
    const int n = m.bond_pairs([&](int a, int c) { return cm.disc(a).material == mat && cm.disc(c).material == mat; }, bp,
                               0.01 * mt.radius);
    log::info("bonded material {}: {} bonds (k̄_n {:.4g} Pa/m, k̄_s {:.4g} Pa/m, σ_t {:.4g} Pa, τ_s {:.4g} Pa)", mt.name, n,
              bp.kn_per_area, bp.ks_per_area, bp.tensile_Pa, bp.shear_Pa);
  }
  // Iwan equilibrium (docs/effective-stress.md §9): the static stage ended with the linear
  // tangential springs; the effective-stress shear (softer, hyperbolic) takes over from their force
  // but not in equilibrium with it. Settle again with the Iwan shear active and the sand drained
  // (u = 0), then store F_b0 and restart every effective-stress contact from its settled Iwan force
  // with zero energies, so the shake starts from rest under the law it shakes with.
  bool any_iwan = false;
  for (const auto& mt : plan.materials) any_iwan = any_iwan || dem::is_effective_stress_law(mt.law);
  if (any_iwan && st.iwan_equilibrium) {
    dem::SettleParams ip = sp;
    ip.t_max = st.iwan_t_max_s;
    ip.min_time = st.iwan_min_time_s;
    // a section at the settle's 1e-3 is not at rest for the pore-pressure law (the residual creep moves contacts past
    // γ_tv and runs away, docs/effective-stress.md §10.2); default: the settle's tolerance (the full Yodo-gawa section
    // does not reach 1e-6 within the 10 s cap: 2.77e-4)
    if (st.iwan_tolerance) ip.tolerance = *st.iwan_tolerance;
    ip.store_fb0 = false;
    // the rough base the shake will prescribe (by position now, as shake_setup chooses it): its discs do not count
    std::vector<char> base;
    if (b.rough_base || plan.specs.stages.shake.rough_base != "none") {
      const auto ids = b.rough_base ? b.rough_base : rough_base_choice(b, plan);
      if (ids)
        for (int id : *ids) {
          if (id < 0) continue;
          if (static_cast<std::size_t>(id) >= base.size()) base.resize(id + 1, 0);
          base[id] = 1;
        }
    }
    RestRule rest;
    if (st.iwan_rest_speed_m_per_s) {
      rest.speed = *st.iwan_rest_speed_m_per_s;
      rest.damping = plan.specs.stages.shake.local_damping;
      rest.time_s = st.iwan_rest_time_s;
    }
    m.set_drained(true);
    dem::SettleResult ir;
    try {
      ir = iwan_hold(m, ip, rest, plan, base);
    } catch (const Error& e) {
      m.set_drained(false);
      throw Error(e.code(), cs.path().string() + ": stages.settle.iwan_equilibrium: " + e.what() +
                                " (raise stages.settle.iwan_t_max_s, or the section cannot stand under the effective-stress shear)");
    }
    // F_b0 and the restart from the drained forces (u = 0), then the sand law from zero energies: the other order
    // runs the sand law on the hold's slider work in store_fb0's force update and stores a shear cut by r (§10.2)
    m.store_fb0();
    m.set_drained(false);
    r.iwan_ratio = ir.ratio;
    r.iwan_time = ir.time;
    log::info("Iwan equilibrium: unbalanced ratio {:.3g} after {:.3f} s (drained), F_b0 stored again", ir.ratio, ir.time);
  }
  m.set_local_damping(plan.specs.stages.shake.local_damping);
  return r;
}

ShakeSetup shake_setup(Built& b, const Plan& plan) {
  ShakeSetup s;
  const std::string& rough = plan.specs.stages.shake.rough_base;
  if (rough != "none" && b.rough_base) {
    for (int id : *b.rough_base) b.model.set_disc_follow_group(id, b.base_group);
    s.fixed_discs = static_cast<int>(b.rough_base->size());
    log::info("rough base: {} disc(s) of the lowest layer, chosen before the improve install, follow the base", s.fixed_discs);
    return s;
  }
  if (rough != "none") s.fixed_discs = b.model.fix_lowest_layer(b.base_group, 2.0 * b.r_max);
  log::info("rough base: {} disc(s) of the lowest layer follow the base", s.fixed_discs);
  return s;
}

std::optional<std::vector<int>> rough_base_choice(const Built& b, const Plan& plan) {
  std::vector<int> ids;
  if (plan.specs.stages.shake.rough_base == "none") return ids;
  const dem::Model& m = b.model;
  double ymin = INFINITY;
  for (std::size_t k = 0; k < m.wall_count(); ++k) {
    const dem::Wall& w = m.wall(static_cast<int>(k));
    if (w.group == b.base_group) ymin = std::min({ymin, w.a.y, w.b.y});
  }
  if (!std::isfinite(ymin)) return std::nullopt;  // no base walls: fix_lowest_layer refuses it at the shake's start
  const double thickness = 2.0 * b.r_max;  // as shake_setup
  for (std::size_t s = 0; s < m.size(); ++s)
    if (m.y()[s] - m.radius()[s] <= ymin + thickness) ids.push_back(m.id(s));
  std::sort(ids.begin(), ids.end());
  return ids;
}

BaseMotion motion_from_file(const io::CaseFile& cs, const io::CaseMotionSpec& motion, double duration, std::string* digest) {
  io::MotionSpec spec = motion.record;
  spec.file = cs.file("motion.file");  // resolved here, not in the spec: a resume opens no file
  io::ProcessedMotion pm;
  try {
    if (digest) *digest = io::digest(read_file(spec.file));
    pm = io::process_motion(spec);
  } catch (const Error& e) {
    cs.fail("motion.file", e.what(), "");
  }
  pm.provenance.stand_in = motion.stand_in;
  pm.provenance.stand_in_for = motion.stand_in_for;
  BaseMotion bm;
  bm.dt = pm.dt;
  bm.acc = pm.acc;
  bm.vel = pm.vel;
  bm.disp = pm.disp;
  const auto& p = pm.provenance;
  bm.description = fmt::format("{} ({}), window {:.2f}–{:.2f} s ({}), scale {:.4g} ({}), polarity {:+d}, PGA {:.4g} m/s²{}",
                               p.file, p.component, p.window_start_s, p.window_start_s + p.window_length_s, p.window_rule,
                               p.scale_factor, p.scale_rule, p.polarity, p.pga_m_per_s2,
                               p.stand_in ? " — stand-in for " + p.stand_in_for : "");
  bm.provenance_json = io::to_json(p);
  bm.file = p.file;
  bm.window_start_s = p.window_start_s;
  bm.scale = p.scale_factor;
  bm.polarity = p.polarity;
  bm.stand_in = p.stand_in;
  warn_short_motion(bm, duration);
  return bm;
}

BaseMotion make_motion(const Plan& plan, double duration, double dt) {
  const io::CaseMotionSpec& mo = plan.specs.motion;
  if (mo.kind == "sine") {
    double dur = duration;
    if (mo.cycles) dur = std::min(dur, *mo.cycles / mo.frequency_Hz);
    BaseMotion bm = sine_motion(mo.amplitude_m_per_s2 * static_cast<double>(mo.polarity), mo.frequency_Hz, dur, std::min(dt, 1e-3));
    bm.polarity = mo.polarity;
    return bm;
  }
  if (!plan.inputs.motion) return motion_from_file(*plan.cs, mo, duration);
  warn_short_motion(*plan.inputs.motion, duration);
  return *plan.inputs.motion;
}

}  // namespace ryudo::coupling

