#include "coupling/simple_shear.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <limits>
#include <optional>

#include "core/error.hpp"
#include "dem/contact/pore.hpp"
#include "dem/pack.hpp"
#include "dem/settle.hpp"
#include "io/checkpoint.hpp"
#include "io/sweep.hpp"

namespace ryudo::coupling {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kWallMaterial = 1;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// A law value the specimen needs (K_n, G, τ_max): absent is an error naming the key.
double required(const SimpleShearSpec& s, const std::optional<double>& x, const char* key) {
  if (!x) throw InputError(s.source, std::string("material.") + key, "missing", "a value for the law");
  return *x;
}

// Platen servo gain [m/s per Pa]: 0.3/(ρ V_p) with V_p from the chain relation of K_n
// (theory.md §3.3: K_n = (π/4)(1+n) M), so one step's platen motion changes σ_v by at most ~0.3 of the error.
double servo_gain(const SimpleShearSpec& s) {
  const double rho = s.unit_weight / 9.81;
  const double M = 4.0 * required(s, s.material.kn, "kn_N_per_m") / (kPi * (1.0 + s.porosity));
  return 0.3 / (rho * std::sqrt(M / rho));
}

void set_velocities(Specimen& S, double gdot, double vy) {
  dem::Model& m = S.model;
  m.set_wall_group_velocity(1, {gdot * S.height(), vy});
  for (int k = 0; k < S.segments; ++k) m.set_wall_group_velocity(2 + k, {gdot * std::max(0.0, S.seg_y[k] - S.y_base), 0.0});
}

// One step of simple shear at γ̇ with the platen servo on σ_v.
void shear_step(Specimen& S, double gdot, double gain) {
  const double err = S.spec.sigma_v - S.sigma_v_now();
  const double vy = std::clamp(-gain * err, -S.spec.platen_speed_max, S.spec.platen_speed_max);
  set_velocities(S, gdot, vy);
  const double dt = S.model.dt();
  S.model.step(1);
  S.gamma += gdot * dt;
}

ShearSample sample(const Specimen& S, int h, bool with_ratio) {
  ShearSample x;
  x.t = S.model.time();
  x.gamma = S.gamma;
  x.tau = S.tau();
  x.sigma_v = S.sigma_v_now();
  x.ru = with_ratio ? S.ratio() : 0.0;
  x.height = S.height();
  x.half_cycle = h;
  return x;
}

}  // namespace

double Specimen::height() const { return y_platen0 + model.wall_group_displacement(1).y - y_base; }

double Specimen::tau() const {
  double f = 0;
  for (int id : platen) f += model.unbalanced_fx()[model.slot(id)];
  return -f / spec.width;
}

double Specimen::sigma_v_now() const {
  double f = 0;
  if (body_force > 0) {
    // column (gravity on): a platen disc's unbalanced force holds its own weight m gs g_y besides its contact forces; the
    // platen is held by the servo, so the specimen carries what the platen's contacts carry: Σ (F_y − m gs g_y)
    const double gy = model.gravity().y;
    const auto& gs = model.gravity_scale();
    for (int id : platen) {
      const std::size_t s = model.slot(id);
      f += model.unbalanced_fy()[s] - model.mass()[s] * gs[s] * gy;
    }
  } else {
    for (int id : platen) f += model.unbalanced_fy()[model.slot(id)];
  }
  return f / spec.width + overburden_mid;
}

double Specimen::ratio() const {
  const std::vector<double> ru = model.u_ratio_by_id();
  std::vector<double> w(ru.size(), 0.0);
  for (const auto& c : model.contacts()) {
    if (c.id_j < 0 || !(c.fb0 > 0)) continue;  // walls carry the linear law
    w[c.id_i] += c.fb0;
    w[c.id_j] += c.fb0;
  }
  double num = 0, den = 0;
  for (std::size_t d = 0; d < ru.size(); ++d) {
    num += ru[d] * w[d];
    den += w[d];
  }
  return den > 0 ? num / den : 0.0;
}

namespace {

[[noreturn]] void bad_value(const SimpleShearSpec& spec, const char* key, double v, const std::string& expected) {
  throw InputError(spec.source, key, fmt::format("{} = {}", key, v), expected);
}

// The spec's own ranges (the law's are dem::make_es_law's), before any work.
void check_spec(const SimpleShearSpec& spec) {
  auto bad = [&](const char* key, double v, const std::string& expected) { bad_value(spec, key, v, expected); };
  if (!(spec.width > 0) || !(spec.height > 0)) bad("specimen.width_m", spec.width, "width and height > 0 m");
  if (!(spec.radius > 0) || spec.radius > std::min(spec.width, spec.height) / 6)
    bad("specimen.radius_m", spec.radius, "0 < R̄ ≤ min(width, height)/6 (given in cm?)");
  if (!(spec.porosity > 0.08 && spec.porosity < 0.6)) bad("specimen.porosity", spec.porosity, "0.08 < n < 0.6");
  if (!(spec.sigma_v > 0)) bad("specimen.sigma_v_Pa", spec.sigma_v, "> 0 Pa");
  if (!(spec.rolling_friction >= 0 && spec.rolling_friction < 2))
    bad("material.rolling_friction", spec.rolling_friction, "a rolling friction coefficient μ_r in [0, 2)");
  if (!(spec.iwan_equilibrium_s >= 0 && spec.iwan_equilibrium_s < 20))
    bad("specimen.iwan_equilibrium_s", spec.iwan_equilibrium_s, "a hold of 0–20 s (0: off)");
  // the periodic cell's grid needs 3 cells of 2 R_max + skin ≈ 2.6 R̄ across the period (dem/neighbour.cpp)
  if (spec.periodic && !(spec.width >= 8.0 * spec.radius))
    bad("specimen.width_m", spec.width, "a periodic specimen at least 8 R̄ wide");
  if (!(spec.consolidation_gravity >= 0 && spec.consolidation_gravity <= 30))
    bad("specimen.consolidation_gravity_m_per_s2", spec.consolidation_gravity, "0–30 m/s² (0: none)");
  if (!(spec.unit_weight > 5e3 && spec.unit_weight < 3e4))
    bad("specimen.unit_weight_N_per_m3", spec.unit_weight, "5e3–3e4 N/m³ (given in kN/m³?)");
  if (spec.preparation != "servo" && spec.preparation != "column")
    throw InputError(spec.source, "specimen.preparation", "\"" + spec.preparation + "\"", "\"servo\" or \"column\"");
  const bool column = spec.preparation == "column";
  if (column && spec.consolidation_gravity > 0)
    bad("specimen.consolidation_gravity_m_per_s2", spec.consolidation_gravity, "0 with preparation = \"column\" (it settles under its own weight)");
  if (column && !spec.periodic) throw InputError(spec.source, "specimen.periodic_x", "false", "true with preparation = \"column\"");
  if (spec.pack_placement != "random" && spec.pack_placement != "stratified")
    throw InputError(spec.source, "specimen.pack_placement", "\"" + spec.pack_placement + "\"", "\"random\" or \"stratified\"");
  if (spec.cut_consolidation != "undrained" && spec.cut_consolidation != "drained")
    throw InputError(spec.source, "specimen.cut_consolidation", "\"" + spec.cut_consolidation + "\"", "\"undrained\" or \"drained\"");
  if (!(spec.pack_tolerance > 0 && spec.pack_tolerance < 0.1)) bad("specimen.pack_tolerance", spec.pack_tolerance, "0 < tolerance < 0.1");
  if (spec.rolling_cap_rule != "total" && spec.rolling_cap_rule != "effective")
    throw InputError(spec.source, "specimen.rolling_cap_rule", "\"" + spec.rolling_cap_rule + "\"", "\"total\" or \"effective\"");
  if (spec.rolling_stiffness != "static_kt" && spec.rolling_stiffness != "iwan")
    throw InputError(spec.source, "specimen.rolling_stiffness", "\"" + spec.rolling_stiffness + "\"", "\"static_kt\" or \"iwan\"");
}

// The packing of a `col_h` high box (radius expansion to the target porosity), the specimen's law on the disc–disc
// contacts, frictionless walls, the rolling settings. Returns the packer's parameters (the radius range).
dem::PackParams pack_specimen(Specimen& S, double col_h) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  m.set_quiet(true);
  m.set_threads(spec.threads);
  const double kn = required(spec, spec.material.kn, "kn_N_per_m");
  const dem::LawParams law = dem::make_es_law(spec.law, spec.material, spec.source, "material");
  dem::PackRegion reg;
  reg.id = 1;
  reg.material = 0;
  reg.rho_t = spec.unit_weight / 9.81;
  reg.r_mean = spec.radius;
  reg.porosity = spec.porosity;
  reg.polygon = {{0, 0}, {spec.width, 0}, {spec.width, col_h}, {0, col_h}};
  dem::PackParams pp;
  pp.seed = spec.seed;
  pp.kn = kn;
  pp.threads = spec.threads;
  pp.tolerance = spec.pack_tolerance;
  if (spec.pack_placement == "stratified") pp.placement = dem::PackPlacement::stratified;
  pp.mean_overlap = spec.pack_mean_overlap;  // stress relief: consolidation starts from a low stress
  pp.max_overlap = spec.pack_max_overlap;
  const auto pr = dem::pack_regions(m, {reg}, pp);
  S.porosity = pr.regions.at(0).porosity;
  S.discs = m.size();
  if (spec.periodic) m.set_periodic_x(0.0, spec.width);  // packed between the polygon's sides: they touch across the seam
  m.set_law(0, 0, law);
  m.set_law(0, kWallMaterial, dem::LinearLaw::Params{kn, kn, 0.0, 0.0, 0.0});  // frictionless walls
  if (spec.rolling_friction > 0) m.set_rolling_friction(0, 0, spec.rolling_friction);  // disc–disc only
  if (spec.rolling_cap_rule == "effective") m.set_rolling_cap_rule(dem::Model::RollingCapRule::effective);
  if (spec.rolling_stiffness == "iwan") m.set_rolling_stiffness(dem::Model::RollingStiffness::iwan);
  return pp;
}

// One step of the platen servo at rest: σ_v → target (vertical), τ → 0 (the platen floats horizontally, no shear
// locked in). Returns σ_v before the step.
double servo_hold_step(Specimen& S, double target, double gain) {
  const SimpleShearSpec& spec = S.spec;
  const double sv = S.sigma_v_now();
  const double vy = std::clamp(-gain * (target - sv), -spec.platen_speed_max, spec.platen_speed_max);
  const double vx = std::clamp(-gain * S.tau(), -spec.platen_speed_max, spec.platen_speed_max);
  set_velocities(S, 0.0, vy);
  S.model.set_wall_group_velocity(1, {vx, vy});
  S.model.step(1);
  return sv;
}

// The end of a consolidation: σ_v (before the step) within `tol` of its target, |τ| within tol × target, the assembly
// at rest (unbalanced ratio below tol).
bool consolidated(const Specimen& S, double sv, double target, double tol) {
  return std::fabs(sv / target - 1.0) < tol && std::fabs(S.tau()) < tol * target && S.model.unbalanced_ratio() < tol;
}

// Column: the ground's preparation (coupling/stages.cpp settle_stage and shake_setup on a periodic box): settle under
// the buoyant weight on a frictionless base with the static-stage law, the Iwan equilibrium drained, F_b0 stored again,
// the lowest layer (2 R_max) fixed as the rough base.
void settle_column(Specimen& S, const dem::PackParams& pp) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  m.add_wall({{-spec.width, 0.0}, {2.0 * spec.width, 0.0}, kWallMaterial, 0});
  m.set_gravity({0.0, -S.body_force});
  dem::SettleParams sp;
  sp.tolerance = 1e-3;  // stages.settle.tolerance (the cases' default)
  sp.t_max = spec.max_consolidation_s;
  sp.local_damping = spec.damping_consolidation;
  try {
    S.column_settle_ratio = dem::settle(m, sp).ratio;
    if (spec.iwan_equilibrium_s > 0) {
      dem::SettleParams ip = sp;
      ip.min_time = spec.iwan_equilibrium_s;
      ip.store_fb0 = false;
      m.set_drained(true);
      S.iwan_equilibrium_ratio = dem::settle(m, ip).ratio;
      m.store_fb0();  // F_b0 and the restart from the drained forces, then the law from zero energies (§10.2)
      m.set_drained(false);
    }
  } catch (const Error& e) {
    throw InputError(spec.source, "specimen.max_consolidation_s", e.what(), "a column that settles within the cap (raise it)");
  }
  const double r_max = pp.r_hi * spec.radius;
  m.fix_lowest_layer(0, 2.0 * r_max);
}

// Column: the cut. The column's lowest `height` stays free; every disc above the cut, and the highest free disc of
// each 2 R̄ bin across the period below it, follow the platen (wall group 1): a rigid platen that keeps every contact
// and its state (Model::remove_discs would clear the contact histories), carrying its discs' buoyant weight through
// the servo. Returns σ'v at mid-height as the column carried it.
double cut_column(Specimen& S) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  const double R = spec.radius, g_body = S.body_force;
  double yb = 0;
  double ymin = std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < m.size(); ++s) ymin = std::min(ymin, m.y()[s] - m.radius()[s]);
  const double y_cut = ymin + spec.height;
  double w_top = 0, yt = 0, ytop = -std::numeric_limits<double>::infinity();
  std::vector<char> top(m.size(), 0);
  const int nb = std::max(3, static_cast<int>(spec.width / (2.0 * R)));
  std::vector<int> hi(nb, -1);
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (m.flags()[s] & dem::kFixed) continue;
    if (m.y()[s] > y_cut) {
      top[s] = 1;
      continue;
    }
    const double xw = m.x()[s] - std::floor(m.x()[s] / spec.width) * spec.width;
    const int b = std::clamp(static_cast<int>(xw / spec.width * nb), 0, nb - 1);
    if (hi[b] < 0 || m.y()[s] + m.radius()[s] > m.y()[hi[b]] + m.radius()[hi[b]]) hi[b] = static_cast<int>(s);
  }
  int n_layer = 0;
  for (int s : hi)
    if (s >= 0) {
      top[s] = 1;
      yt += m.y()[s];
      ++n_layer;
    }
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (top[s]) {
      S.platen.push_back(m.id(s));
      w_top += m.mass()[s] * g_body;
      ytop = std::max(ytop, m.y()[s] + m.radius()[s]);
    } else if (m.flags()[s] & dem::kFixed) {
      S.base.push_back(m.id(s));
      yb += m.y()[s];
    }
  }
  if (S.base.size() < 3 || S.platen.size() < 3)
    bad_value(spec, "specimen.height_m", spec.height, "a specimen several disc layers high (base/platen layers too thin)");
  S.y_base = yb / S.base.size();
  S.y_platen0 = yt / std::max(1, n_layer);  // the platen's lowest layer (the specimen's top)
  if (!(S.y_platen0 - S.y_base > 4.0 * R))
    bad_value(spec, "specimen.height_m", spec.height, "a column cut at least 4 R̄ above its fixed base layer");
  for (int id : S.platen) m.set_disc_follow_group(id, 1);
  m.add_wall({{2.0 * spec.width, ytop + 0.05 * R}, {-spec.width, ytop + 0.05 * R}, kWallMaterial, 1});  // keeps the group
  const double y_mid = 0.5 * (S.y_base + S.y_platen0);
  double w = 0;
  for (std::size_t s = 0; s < m.size(); ++s)
    if (!(m.flags()[s] & dem::kFixed) && m.y()[s] > y_mid) w += m.mass()[s] * g_body;
  S.overburden_mid = w / spec.width;
  S.discs = m.size() - (S.platen.size() - n_layer);  // the specimen: base, free discs and the platen layer
  if (!(spec.sigma_v > S.overburden_mid + 0.5 * w_top / spec.width))
    bad_value(spec, "specimen.sigma_v_Pa", spec.sigma_v,
              fmt::format("at least the cut specimen's own overburden at mid-height, {:.4g} Pa (preparation = \"column\": a lower "
                          "specimen, or a larger σ_v)", S.overburden_mid + 0.5 * w_top / spec.width));
  return w_top / spec.width + S.overburden_mid;
}

// Column: the servo from the column's own load `sigma_cut` to σ_v (a few per cent: the column was sized by the
// layer's γ'), then held until consolidated.
void consolidate_column(Specimen& S, double sigma_cut) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  m.set_local_damping(spec.damping_consolidation);
  const double gain = servo_gain(spec), dt = m.dt(), ramp = 0.3;
  const long max_steps = static_cast<long>(spec.max_consolidation_s / dt) + 1;
  long k = 0;
  S.sigma_v0 = sigma_cut;
  const bool drained = spec.cut_consolidation == "drained" && spec.law == "iwan_sand";
  if (drained) m.set_drained(true);
  for (; k < max_steps; ++k) {
    const double t = k * dt;
    const double target = t < ramp ? sigma_cut + (spec.sigma_v - sigma_cut) * t / ramp : spec.sigma_v;
    const double sv = servo_hold_step(S, target, gain);
    if (t >= ramp && k % 50 == 0 && consolidated(S, sv, spec.sigma_v, spec.consolidation_tolerance)) break;
  }
  if (k >= max_steps)
    throw InputError(spec.source, "specimen.sigma_v_Pa",
                     fmt::format("the cut column did not come to σ_v = {:.4g} Pa in {} s (σ_v = {:.4g} Pa, τ = {:.4g} Pa, unbalanced {:.2e})",
                                 spec.sigma_v, spec.max_consolidation_s, S.sigma_v_now(), S.tau(), m.unbalanced_ratio()),
                     "a specimen that comes to rest (check σ_v against the column's own load)");
  S.consolidation_s = k * dt;
  S.consolidation_eps_v = 0;
  set_velocities(S, 0.0, 0.0);
  m.set_wall_group_velocity(1, {0.0, 0.0});
  if (drained) {  // F_b0 and the restart from the drained forces (u = 0), then the sand law from zero energies (as settle_column)
    m.store_fb0();
    m.set_drained(false);
  }
}

// Servo: the base layer (group 0, still) and the platen layer (group 1); the walls: base (group 0), top (group 1,
// just above the platen layer), laminar side segments (periodic: none; the base and top walls cross the seam by a
// width on either side, the platen travels γ H).
void layers_and_walls(Specimen& S) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  double ymin = std::numeric_limits<double>::infinity(), ymax = -ymin;
  for (std::size_t s = 0; s < m.size(); ++s) {
    ymin = std::min(ymin, m.y()[s] - m.radius()[s]);
    ymax = std::max(ymax, m.y()[s] + m.radius()[s]);
  }
  const double R = spec.radius;
  double yb = 0, yt = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    const int id = m.id(s);
    if (m.y()[s] - m.radius()[s] <= ymin + 0.5 * R) {
      S.base.push_back(id);
      yb += m.y()[s];
    } else if (m.y()[s] + m.radius()[s] >= ymax - 0.5 * R) {
      S.platen.push_back(id);
      yt += m.y()[s];
    }
  }
  if (S.base.size() < 3 || S.platen.size() < 3)
    bad_value(spec, "specimen.radius_m", spec.radius, "a specimen several discs wide (base/platen layers too thin)");
  S.y_base = yb / S.base.size();
  S.y_platen0 = yt / S.platen.size();
  for (int id : S.base) m.set_disc_follow_group(id, 0);
  for (int id : S.platen) m.set_disc_follow_group(id, 1);
  const double x0 = spec.periodic ? -spec.width : -R, x1 = spec.periodic ? 2.0 * spec.width : spec.width + R;
  m.add_wall({{x0, ymin}, {x1, ymin}, kWallMaterial, 0});
  m.add_wall({{x1, ymax + 0.05 * R}, {x0, ymax + 0.05 * R}, kWallMaterial, 1});
  S.segments = spec.periodic ? 0 : std::max(4, static_cast<int>(std::lround((ymax - ymin) / (2.0 * R))));
  const double hseg = (ymax + 0.05 * R - ymin) / std::max(1, S.segments);
  for (int k = 0; k < S.segments; ++k) {
    const double ya = ymin + k * hseg, yc = ya + hseg;
    m.add_wall({{0.0, yc}, {0.0, ya}, kWallMaterial, 2 + k});
    m.add_wall({{spec.width, ya}, {spec.width, yc}, kWallMaterial, 2 + k});
    S.seg_y.push_back(0.5 * (ya + yc));
  }
}

// Servo: consolidation. The target ramps from the packed σ_v to spec.sigma_v over 0.3 s, then is held.
// consolidation_gravity > 0: consolidate with a body force (each disc settles onto supports, as a column settled under
// gravity does), then switch it off and consolidate again to σ_v (docs/effective-stress.md §10.7); 0: one phase.
// Sets the consolidation's time, vertical strain and constrained modulus K_oed; returns the step it read before the
// consolidation (the Iwan equilibrium's hold is counted in it).
double consolidate_servo(Specimen& S) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  m.set_gravity({0, 0});
  m.set_local_damping(spec.damping_consolidation);
  m.step(1);
  S.sigma_v0 = S.sigma_v_now();
  const double gain = servo_gain(spec), ramp = 0.3, H0 = S.height();
  const double dt = m.dt();
  std::vector<double> es, ss;
  const long max_steps = static_cast<long>(spec.max_consolidation_s / dt) + 1;
  const int phases = spec.consolidation_gravity > 0 ? 2 : 1;
  long k_total = 0;
  for (int phase = 0; phase < phases; ++phase) {
    if (phases == 2) m.set_gravity({0.0, phase == 0 ? -spec.consolidation_gravity : 0.0});
    if (phase == 1) S.sigma_v0 = S.sigma_v_now();  // the ramp starts from the settled state
    long k = 0;
    for (; k < max_steps; ++k) {
      const double t = k * dt;
      // with gravity: phase 0 settles under it at 5 % of σ_v on the platen, phase 1 ramps to σ_v without it
      const bool settling = phases == 2 && phase == 0;
      const double end = settling ? 0.05 * spec.sigma_v : spec.sigma_v;
      const double target = settling ? end : t < ramp ? S.sigma_v0 + (spec.sigma_v - S.sigma_v0) * t / ramp : spec.sigma_v;
      const double sv = servo_hold_step(S, target, gain);
      if (t < ramp && !settling && k % 10 == 0) {
        es.push_back((H0 - S.height()) / H0);
        ss.push_back(sv);
      }
      // (settling: at rest is enough; the platen stress only keeps the top closed)
      if (t >= ramp && k % 50 == 0 &&
          (settling ? m.unbalanced_ratio() < spec.consolidation_tolerance : consolidated(S, sv, end, spec.consolidation_tolerance)))
        break;
    }
    if (k >= max_steps)
      throw InputError(spec.source, "specimen.sigma_v_Pa",
                       fmt::format("consolidation to {:.4g} Pa did not converge in {} s (σ_v = {:.4g} Pa, τ = {:.4g} Pa, unbalanced {:.2e})",
                                   spec.sigma_v, spec.max_consolidation_s, S.sigma_v_now(), S.tau(), m.unbalanced_ratio()),
                       "a specimen that consolidates (check K_n, R̄, porosity)");
    k_total += k;
  }
  S.consolidation_s = k_total * dt;
  S.consolidation_eps_v = (H0 - S.height()) / H0;
  // constrained modulus: least-squares slope of σ_v on ε_v over the upper 80 % of the ramp
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (std::size_t i = 0; i < es.size(); ++i) {
    if (ss[i] < S.sigma_v0 + 0.2 * (spec.sigma_v - S.sigma_v0)) continue;
    sx += es[i]; sy += ss[i]; sxx += es[i] * es[i]; sxy += es[i] * ss[i];
    ++n;
  }
  const double den = n * sxx - sx * sx;
  S.K_oed_Pa = n > 2 && den > 0 ? (n * sxy - sx * sy) / den : 0.0;
  set_velocities(S, 0.0, 0.0);
  return dt;
}

// Servo: F_b0, then the Iwan equilibrium. The Iwan shear takes over from the static springs' force, not in
// equilibrium with it: hold drained with the servo on (consolidation damping), then restart every contact from its
// settled force.
void iwan_equilibrium_servo(Specimen& S, double dt) {
  const SimpleShearSpec& spec = S.spec;
  dem::Model& m = S.model;
  m.store_fb0();
  if (!(spec.iwan_equilibrium_s > 0)) return;
  m.set_drained(true);
  const double gain = servo_gain(spec);
  const long n = static_cast<long>(spec.iwan_equilibrium_s / dt);
  for (long j = 0; j < n; ++j) (void)servo_hold_step(S, spec.sigma_v, gain);
  set_velocities(S, 0.0, 0.0);
  S.iwan_equilibrium_ratio = m.unbalanced_ratio();
  // F_b0 and the restart from the drained forces (u = 0), then the sand law from zero energies: the other
  // order evaluates the sand law on the hold's slider work first and stores a shear cut by r
  // (docs/effective-stress.md §10.2)
  m.store_fb0();
  m.set_drained(false);
}

double cpu_since(std::clock_t c0) { return static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC; }

// Column: the packing and the settle (everything before the cut), with their CPU.
void prepare_column(Specimen& S) {
  const SimpleShearSpec& spec = S.spec;
  const double rho_t = spec.unit_weight / 9.81;
  // the buoyant unit weight, and a column tall enough that its lowest `height` carries σ_v at mid-height
  const double g_body = 9.81 * (spec.submerged ? (rho_t - 1000.0) / rho_t : 1.0);
  const double col_h = spec.height + std::max(0.0, spec.sigma_v - 0.5 * rho_t * g_body * spec.height) / (rho_t * g_body);
  const std::clock_t c0 = std::clock();
  const dem::PackParams pp = pack_specimen(S, col_h);
  S.cpu_pack_s = cpu_since(c0);
  const std::clock_t c1 = std::clock();
  S.column_height = col_h;
  S.body_force = g_body;
  settle_column(S, pp);
  S.cpu_settle_s = cpu_since(c1);
}

// Column: the cut and the consolidation to σ_v, then the shear damping.
void finish_column(Specimen& S, std::chrono::steady_clock::time_point t0) {
  const std::clock_t c0 = std::clock();
  consolidate_column(S, cut_column(S));
  S.cpu_cut_consolidate_s = cpu_since(c0);
  S.model.set_local_damping(S.spec.damping_shear);
  S.gamma = 0;
  S.wall_s = seconds_since(t0);
}

// The prepared column's file: the specimen's scalars after prepare_column (the model is the DEM state).
std::string column_scalars(const Specimen& S) {
  io::ByteWriter w;
  w.put<double>(S.porosity);
  w.put<std::uint64_t>(S.discs);
  w.put<double>(S.column_height);
  w.put<double>(S.body_force);
  w.put<double>(S.column_settle_ratio);
  w.put<double>(S.iwan_equilibrium_ratio);
  w.put<double>(S.cpu_pack_s);
  w.put<double>(S.cpu_settle_s);
  return w.take();
}
void read_column_scalars(Specimen& S, const std::string& bytes, const std::string& context) {
  io::ByteReader in(bytes, context);
  S.porosity = in.get<double>();
  S.discs = static_cast<std::size_t>(in.get<std::uint64_t>());
  S.column_height = in.get<double>();
  S.body_force = in.get<double>();
  S.column_settle_ratio = in.get<double>();
  S.iwan_equilibrium_ratio = in.get<double>();
  S.cpu_pack_s = in.get<double>();
  S.cpu_settle_s = in.get<double>();
  if (!in.done()) in.fail("trailing bytes after the specimen's scalars");
}

std::string opt_text(const std::optional<double>& x) { return x ? exact_number(*x) : std::string("none"); }

}  // namespace

Specimen build_specimen(const SimpleShearSpec& spec) {
  const auto t0 = std::chrono::steady_clock::now();
  check_spec(spec);
  Specimen S;
  S.spec = spec;
  if (spec.preparation == "column") {
    prepare_column(S);
    finish_column(S, t0);
    return S;
  }
  const std::clock_t c0 = std::clock();
  (void)pack_specimen(S, spec.height);
  S.cpu_pack_s = cpu_since(c0);
  const std::clock_t c1 = std::clock();
  layers_and_walls(S);
  iwan_equilibrium_servo(S, consolidate_servo(S));
  S.cpu_settle_s = cpu_since(c1);
  S.model.set_local_damping(spec.damping_shear);
  S.gamma = 0;
  S.wall_s = seconds_since(t0);
  return S;
}

std::string prepared_column_key(const SimpleShearSpec& s, const std::string& build) {
  const dem::EsLawInput& m = s.material;
  std::string k = fmt::format("ryudo prepared column element, version 1\nbuild {}\n", build);
  k += fmt::format("width {}\nheight {}\nradius {}\nporosity {}\nunit_weight {}\nsigma_v {}\nseed {}\nlaw {}\n", exact_number(s.width),
                   exact_number(s.height), exact_number(s.radius), exact_number(s.porosity), exact_number(s.unit_weight),
                   exact_number(s.sigma_v), s.seed, s.law);
  k += fmt::format("damping_consolidation {}\ndamping_shear {}\npack_mean_overlap {}\npack_max_overlap {}\nconsolidation_tolerance {}\n"
                   "max_consolidation_s {}\nplaten_speed_max {}\nrolling_friction {}\niwan_equilibrium_s {}\nperiodic {}\n",
                   exact_number(s.damping_consolidation), exact_number(s.damping_shear), exact_number(s.pack_mean_overlap),
                   exact_number(s.pack_max_overlap), exact_number(s.consolidation_tolerance), exact_number(s.max_consolidation_s),
                   exact_number(s.platen_speed_max), exact_number(s.rolling_friction), exact_number(s.iwan_equilibrium_s), s.periodic);
  k += fmt::format("rolling_cap_rule {}\nrolling_stiffness {}\nconsolidation_gravity {}\npreparation {}\nsubmerged {}\npack_tolerance {}\n"
                   "threads {}\n",
                   s.rolling_cap_rule, s.rolling_stiffness, exact_number(s.consolidation_gravity), s.preparation, s.submerged,
                   exact_number(s.pack_tolerance), s.threads);
  if (s.pack_placement != "random") k += fmt::format("pack_placement {}\n", s.pack_placement);  // (absent: the keys before it)
  // the law's keys but α and β (no step before the cut runs the sand's pore law)
  k += fmt::format("kn {}\nkt {}\nfriction_deg {}\nG {}\nK {}\nK_pp {}\ntau_max {}\nsigma_ini {}\niwan_elements {}\nr_min {}\n"
                   "tan_phi_max {}\ngamma_tv {}\ncontact_G_factor {}\n",
                   opt_text(m.kn), opt_text(m.kt), opt_text(m.friction_deg), opt_text(m.G), opt_text(m.K), opt_text(m.K_pp),
                   opt_text(m.tau_max), opt_text(m.sigma_ini), opt_text(m.iwan_elements), opt_text(m.r_min), opt_text(m.tan_phi_max),
                   opt_text(m.gamma_tv), opt_text(m.contact_G_factor));
  k += fmt::format("iwan {}\nm_v {}\nenergy {}\nclay_area {}\ncontact_area {}\nshear_update {}\neq10_energy {}\nnegative_u {}\n"
                   "shear_cap {}\n",
                   m.iwan, m.m_v, m.energy, m.clay_area, m.contact_area, m.shear_update, m.eq10_energy, m.negative_u, m.shear_cap);
  return k;
}

Specimen build_specimen_prepared(const SimpleShearSpec& spec, const std::filesystem::path& dir, const std::string& build,
                                 bool* reused) {
  const auto t0 = std::chrono::steady_clock::now();
  check_spec(spec);
  if (spec.preparation != "column")
    throw InputError(spec.source, "specimen.preparation", "\"" + spec.preparation + "\"",
                     "\"column\" for a prepared element (the servo's consolidation runs under the sand law, so it depends on α)");
  if (reused) *reused = false;
  const std::string key = prepared_column_key(spec, build);
  const std::filesystem::path file = dir / (io::text_hash(key) + ".column");
  if (std::filesystem::exists(file)) {
    try {
      const io::Checkpoint cp = io::read_checkpoint(file, dem::Model::state_signature());
      const auto k = cp.sections.find("key"), d = cp.sections.find("dem"), sc = cp.sections.find("specimen");
      if (k != cp.sections.end() && d != cp.sections.end() && sc != cp.sections.end() && k->second == key) {
        Specimen S;
        S.spec = spec;
        S.model.set_quiet(true);
        S.model.set_threads(spec.threads);
        S.model.read_state(d->second, file.string());
        read_column_scalars(S, sc->second, file.string());
        // the disc–disc law with this spec's α and β: the state holds the writer's, which no step before the cut used
        S.model.set_law(0, 0, dem::make_es_law(spec.law, spec.material, spec.source, "material"));
        finish_column(S, t0);
        if (reused) *reused = true;
        return S;
      }
    } catch (const InputError&) {
      // not this key's, or not readable: prepared again below, and the file replaced
    }
  }
  Specimen S;
  S.spec = spec;
  prepare_column(S);
  io::Checkpoint cp;
  cp.program_version = build;
  cp.law_table = dem::Model::state_signature();
  cp.sections["key"] = key;
  cp.sections["dem"] = S.model.write_state();
  cp.sections["specimen"] = column_scalars(S);
  std::filesystem::create_directories(dir);
  io::write_checkpoint(file, cp);
  finish_column(S, t0);
  return S;
}
ModulusFit fit_modulus(const std::vector<ShearSample>& v, double gamma0, double lo, double hi, double max_rel_se) {
  ModulusFit f;
  f.lo = lo;
  f.hi = hi;
  double sx = 0, sy = 0, sxx = 0, sxy = 0, syy = 0;
  int n = 0;
  for (const auto& x : v) {
    const double g = x.gamma - gamma0;
    if (g < lo || g > hi) continue;
    sx += g; sy += x.tau; sxx += g * g; sxy += g * x.tau; syy += x.tau * x.tau;
    ++n;
  }
  f.points = n;
  const double sgg = sxx - sx * sx / std::max(n, 1), sgt = sxy - sx * sy / std::max(n, 1), stt = syy - sy * sy / std::max(n, 1);
  if (n < 8 || !(sgg > 0)) {
    f.why = fmt::format("{} samples in the strain window [{:g}, {:g}] (need ≥ 8)", n, lo, hi);
    return f;
  }
  f.G_Pa = sgt / sgg;
  f.intercept_Pa = (sy - f.G_Pa * sx) / n;
  const double rss = std::max(0.0, stt - f.G_Pa * sgt);
  f.se_Pa = std::sqrt(rss / (n - 2) / sgg);
  if (!(f.G_Pa > 0)) f.why = fmt::format("G = {:.4g} Pa ≤ 0 over [{:g}, {:g}]", f.G_Pa, lo, hi);
  else if (!(f.se_Pa <= max_rel_se * f.G_Pa))
    f.why = fmt::format("noisy: G = {:.4g} ± {:.2g} Pa over [{:g}, {:g}] (standard error > {:g} G)", f.G_Pa, f.se_Pa, lo,
                        hi, max_rel_se);
  f.ok = f.why.empty();
  return f;
}

double backbone_window_modulus(const std::vector<ShearSample>& v, double gamma0, double lo, double hi, double G0,
                               double tau_max) {
  std::vector<ShearSample> b = v;
  const double gr = tau_max / G0;
  for (auto& x : b) {
    const double g = x.gamma - gamma0;
    x.tau = G0 * g / (1.0 + std::fabs(g) / gr);
  }
  return fit_modulus(b, gamma0, lo, hi, 1.0).G_Pa;
}

MonotonicResult run_monotonic(Specimen& S, double gamma_max, double rate, int sample_every, double g_fit_lo,
                              double g_fit_hi) {
  const auto t0 = std::chrono::steady_clock::now();
  MonotonicResult r;
  const double gain = servo_gain(S.spec);
  const bool with_ratio = S.spec.law == "iwan_sand";
  const double g_start = S.gamma;
  r.samples.push_back(sample(S, 0, with_ratio));
  const double t0s = S.model.time();
  for (long k = 1; S.gamma - g_start < gamma_max; ++k) {
    // the rate ramps up over the first second (a sudden platen velocity v sends a shear wave of
    // stress ρ V_s v through the specimen)
    shear_step(S, rate * std::min(1.0, (S.model.time() - t0s) / 1.0 + 1e-3), gain);
    if (k % sample_every == 0) r.samples.push_back(sample(S, 0, with_ratio));
  }
  for (const auto& x : r.samples)
    if (x.tau > r.tau_peak_Pa) {
      r.tau_peak_Pa = x.tau;
      r.gamma_at_peak = x.gamma - g_start;
    }
  r.fit = fit_modulus(r.samples, g_start, g_fit_lo, g_fit_hi);
  r.G_Pa = r.fit.ok ? r.fit.G_Pa : 0.0;
  r.wall_s = seconds_since(t0);
  return r;
}

double run_hold(Specimen& S, double duration_s) {
  const double gain = servo_gain(S.spec);
  const long n = static_cast<long>(duration_s / S.model.dt());
  for (long k = 0; k < n; ++k) shear_step(S, 0.0, gain);
  return S.ratio();
}

CyclicResult run_cyclic(Specimen& S, double csr, double frequency, int max_cycles, int sample_every) {
  const auto t0 = std::chrono::steady_clock::now();
  CyclicResult r;
  r.csr = csr;
  r.frequency = frequency;
  const double sigma_ini = S.spec.material.sigma_ini.value_or(S.spec.sigma_v);
  const double tau_d = csr * sigma_ini;
  const double G = required(S.spec, S.spec.material.G, "G_Pa"), tmax = required(S.spec, S.spec.material.tau_max, "tau_max_Pa");
  if (!(tau_d > 0 && tau_d < tmax))
    throw InputError(S.spec.source, "test.csr", fmt::format("{}", csr), fmt::format("0 < CSR < τ_max/σ_ini = {:.4g}", tmax / sigma_ini));
  const double gain = servo_gain(S.spec);
  const double dt = S.model.dt();
  const double rate_max = S.spec.platen_speed_max / S.height();
  // first quarter cycle: the skeleton strain of τ_d in 1/(4f)
  double rate = std::min(rate_max, 4.0 * frequency * tau_d / (G * (1.0 - tau_d / tmax)));
  // τ filtered over 1/(50 f) against the assembly's high-frequency noise
  const double a = std::min(1.0, dt * 50.0 * frequency);
  double tau_f = S.tau();
  int d = +1, h = 0;
  double g_last = S.gamma, t_start = S.model.time(), t_rev = t_start, da_prev = 0;
  const long max_steps = static_cast<long>(10.0 * max_cycles / frequency / dt);
  r.samples.push_back(sample(S, 0, true));
  long k = 0;
  for (; k < max_steps && h < 2 * max_cycles; ++k) {
    shear_step(S, d * rate, gain);
    tau_f += a * (S.tau() - tau_f);
    if ((k + 1) % sample_every == 0) {
      ShearSample x = sample(S, h, true);
      x.tau = tau_f;
      r.samples.push_back(x);
      if (x.ru >= dem::contact::kLiquefiedRatio) {
        r.liquefied = true;
        r.criterion = "ru";
        r.N_L = 0.5 * (h + 1);
        break;
      }
    }
    const double da = std::fabs(S.gamma - g_last);
    if (da >= dem::contact::kLiquefiedDoubleAmplitude) {  // the strain runs away within the half cycle
      r.liquefied = true;
      r.criterion = "double_amplitude";
      r.N_L = 0.5 * (h + 1);
      r.max_double_amplitude = std::max(r.max_double_amplitude, da);
      break;
    }
    // a reversal needs τ_d reached and at least 1/(10 f) spent in the half cycle: a stress spike right
    // after a reversal (a dynamic event) must not end the half cycle (its tiny travel would set the
    // next half cycle's rate near zero and stall the test)
    if (d * tau_f >= tau_d && S.model.time() - t_rev >= 0.1 / frequency) {
      ++h;
      ShearSample x = sample(S, h, true);
      x.tau = tau_f;
      r.reversals.push_back(x);
      if (h % 2 == 0) r.ru_end_of_cycle.push_back(x.ru);
      r.max_double_amplitude = std::max(r.max_double_amplitude, da);
      if (x.ru >= dem::contact::kLiquefiedRatio) {
        r.liquefied = true;
        r.criterion = "ru";
        r.N_L = 0.5 * h;
        break;
      }
      g_last = S.gamma;
      d = -d;
      // a half cycle in 1/(2f) at the larger travel of the last two half cycles (one short half cycle
      // does not slow the next)
      if (h >= 2) rate = std::min(rate_max, 2.0 * frequency * std::max(da, da_prev));
      da_prev = da;
      t_rev = S.model.time();
    }
  }
  r.half_cycles = h;
  r.steps = k;
  r.sim_s = S.model.time() - t_start;
  r.wall_s = seconds_since(t0);
  return r;
}

}  // namespace ryudo::coupling

#include "io/specimen.hpp"

namespace ryudo::coupling {

namespace {
// The specimen file's law keys as the law factory's typed input (a key left out: the law's default).
dem::EsLawInput law_input(const io::SpecimenLaw& k) {
  dem::EsLawInput e;
  e.kn = k.kn_N_per_m;
  e.kt = k.kt_N_per_m;
  e.friction_deg = k.friction_deg;
  e.G = k.G_Pa;
  e.K = k.K_Pa;
  e.K_pp = k.K_pp_Pa;
  e.tau_max = k.tau_max_Pa;
  e.sigma_ini = k.sigma_ini_Pa;
  e.alpha = k.alpha;
  e.beta = k.beta;
  e.iwan_elements = k.iwan_elements;
  e.r_min = k.r_min;
  e.tan_phi_max = k.tan_phi_max;
  e.gamma_tv = k.gamma_tv;
  e.contact_G_factor = k.contact_G_factor;
  dem::take_law_options(e, k);
  return e;
}
}  // namespace

// The specimen file is read and checked by io (io/specimen.cpp); the defaults of the keys it leaves out are
// SimpleShearSpec's and SimpleShearCase's.
SimpleShearCase read_simple_shear_case(const std::string& path) {
  const io::SpecimenFile f = io::read_specimen(path);
  SimpleShearCase c;
  SimpleShearSpec& s = c.spec;
  s.source = path;
  s.width = f.width_m;
  s.height = f.height_m;
  s.radius = f.radius_m;
  s.porosity = f.porosity.value_or(0.16);
  s.unit_weight = f.unit_weight_N_per_m3;
  s.sigma_v = f.sigma_v_Pa;
  s.seed = static_cast<std::uint64_t>(f.seed.value_or(1));
  s.damping_shear = f.damping_shear.value_or(s.damping_shear);
  s.damping_consolidation = f.damping_consolidation.value_or(s.damping_consolidation);
  s.threads = static_cast<int>(f.threads.value_or(1));
  s.pack_mean_overlap = f.pack_mean_overlap.value_or(s.pack_mean_overlap);
  s.pack_max_overlap = f.pack_max_overlap.value_or(s.pack_max_overlap);
  s.iwan_equilibrium_s = f.iwan_equilibrium_s.value_or(s.iwan_equilibrium_s);
  s.max_consolidation_s = f.max_consolidation_s.value_or(s.max_consolidation_s);
  s.consolidation_gravity = f.consolidation_gravity_m_per_s2.value_or(s.consolidation_gravity);
  s.rolling_stiffness = f.rolling_stiffness.value_or(s.rolling_stiffness);
  s.rolling_cap_rule = f.rolling_cap_rule.value_or(s.rolling_cap_rule);
  s.periodic = f.periodic_x.value_or(s.periodic);
  s.preparation = f.preparation.value_or(s.preparation);
  s.pack_tolerance = f.pack_tolerance.value_or(s.pack_tolerance);
  s.law = f.law;
  s.rolling_friction = f.rolling_friction.value_or(s.rolling_friction);
  s.material = law_input(f.law_keys);
  (void)dem::make_es_law(s.law, s.material, path, "material");  // validates the law's values now
  c.radii = f.radii_m.value_or(std::vector<double>{s.radius});
  if (!f.has_test) return c;
  c.frequency = f.frequency_Hz.value_or(c.frequency);
  c.csr = f.csr.value_or(c.csr);
  c.max_cycles = static_cast<int>(f.max_cycles.value_or(c.max_cycles));
  c.monotonic_gamma = f.monotonic_gamma.value_or(c.monotonic_gamma);
  c.monotonic_rate = f.monotonic_rate_per_s.value_or(c.monotonic_rate);
  if (f.g_fit_window) {
    c.g_fit_lo = (*f.g_fit_window)[0];
    c.g_fit_hi = (*f.g_fit_window)[1];
  }
  c.g_measure = f.g_measure.value_or(c.g_measure);
  c.small_amplitude = f.small_amplitude.value_or(c.small_amplitude);
  c.small_frequency = f.small_frequency_Hz.value_or(c.small_frequency);
  return c;
}

}  // namespace ryudo::coupling

namespace ryudo::coupling {

MicroMacroResult calibrate_micro_macro(const SimpleShearCase& c, double tol_G, double tol_tau, int max_iter,
                                       double mu_r_max, const std::function<void(const MicroMacroStep&)>& on_step,
                                       int seeds) {
  if (seeds < 1) throw InputError(c.spec.source, "--seeds", fmt::format("{}", seeds), "≥ 1 packing seeds");
  MicroMacroResult r;
  const double G0 = required(c.spec, c.spec.material.G, "G_Pa"), tmax = required(c.spec, c.spec.material.tau_max, "tau_max_Pa");
  const double K = c.spec.material.K.value_or(0.0);
  r.tau_target_Pa = tmax;
  r.M_target_Pa = K + 4.0 * G0 / 3.0;
  double kappa = c.spec.material.contact_G_factor.value_or(1.0);
  double mu = c.spec.rolling_friction;
  double p = 0.8;  // d ln G / d ln κ (first guess: G 6.6 → 42.6 MPa for κ 1 → 10, docs/effective-stress.md §9)
  // τ_peak(μ_r) bracket: below target at mu_lo, above at mu_hi (−1: not yet)
  double mu_lo = -1, t_lo = 0, mu_hi = -1, t_hi = 0;
  r.kappa = kappa;
  r.mu_r = mu;
  for (int it = 0; it < max_iter; ++it) {
    SimpleShearSpec s = c.spec;
    s.law = "iwan_dry";
    s.material.contact_G_factor = kappa;
    s.rolling_friction = mu;
    const auto t0 = std::chrono::steady_clock::now();
    MicroMacroStep st;
    st.kappa = kappa;
    st.mu_r = mu;
    ModulusFit last_fit;
    std::vector<double> Gs, Gt, tp, gp, ko;
    for (int i = 0; i < seeds; ++i) {
      SimpleShearSpec si = s;
      si.seed = s.seed + static_cast<std::uint64_t>(i);
      Specimen S = build_specimen(si);
      Specimen S2 = c.g_measure == "small_cycles" ? S : Specimen{};
      auto m = run_monotonic(S, c.monotonic_gamma, c.monotonic_rate, 20, c.g_fit_lo, c.g_fit_hi);
      double target = 0;
      if (c.g_measure == "small_cycles") {
        // G from a closed small loop about the consolidated state; the backbone's secant at that amplitude
        const auto sc = run_small_cycles(S2, c.small_amplitude, 3, c.small_frequency);
        m.fit = ModulusFit{};
        m.fit.G_Pa = sc.G_secant_Pa;
        m.fit.ok = sc.G_secant_Pa > 0;
        if (!m.fit.ok) m.fit.why = fmt::format("small cycles: G_secant = {:.4g} Pa ≤ 0", sc.G_secant_Pa);
        target = G0 / (1.0 + c.small_amplitude / (tmax / G0));
      } else {
        target = backbone_window_modulus(m.samples, m.samples.front().gamma, c.g_fit_lo, c.g_fit_hi, G0, tmax);
      }
      if (seeds == 1) {  // the single-specimen loop as before
        st.G_Pa = m.fit.G_Pa;
        st.G_se_Pa = m.fit.se_Pa;
        st.fit_ok = m.fit.ok;
        st.G_target_Pa = target;
        st.tau_peak_Pa = m.tau_peak_Pa;
        st.gamma_at_peak = m.gamma_at_peak;
        st.K_oed_Pa = S.K_oed_Pa;
      }
      if (m.fit.ok) Gs.push_back(m.fit.G_Pa);
      else last_fit = m.fit;
      Gt.push_back(target);
      tp.push_back(m.tau_peak_Pa);
      gp.push_back(m.gamma_at_peak);
      ko.push_back(S.K_oed_Pa);
    }
    if (seeds > 1) {
      const SeedStats g = sample_stats(Gs);
      st.G_Pa = g.mean;
      st.G_se_Pa = g.se;
      st.fit_ok = 2 * g.n >= seeds && g.mean > 0;
      st.G_target_Pa = sample_stats(Gt).mean;
      st.tau_peak_Pa = sample_stats(tp).mean;
      st.gamma_at_peak = sample_stats(gp).mean;
      st.K_oed_Pa = sample_stats(ko).mean;
    }
    st.wall_s = seconds_since(t0);
    r.steps.push_back(st);
    if (on_step) on_step(st);
    // an unusable G fit (the assembly barely resists in the window: G ≈ 0 within its noise) counts as
    // G far below the target: κ × 10, no slope update
    const double eG = st.fit_ok ? st.G_Pa / st.G_target_Pa - 1.0 : -1.0, eT = st.tau_peak_Pa / tmax - 1.0;
    r.kappa = kappa;
    r.mu_r = mu;
    if (!st.fit_ok) r.message = "the G fit is not usable (" + last_fit.why + ")";
    if (st.fit_ok && std::fabs(eG) <= tol_G && std::fabs(eT) <= tol_tau) {
      r.message.clear();
      r.ok = true;
      break;
    }
    // κ: log–log secant (slope from the last two runs when κ moved, clamped)
    if (r.steps.size() >= 2 && st.fit_ok) {
      const auto& a = r.steps[r.steps.size() - 2];
      if (std::fabs(std::log(st.kappa / a.kappa)) > 1e-3 && a.fit_ok && a.G_Pa > 0)
        p = std::clamp(std::log(st.G_Pa / a.G_Pa) / std::log(st.kappa / a.kappa), 0.2, 1.5);
    }
    if (!st.fit_ok) kappa *= 10.0;
    else if (std::fabs(eG) > tol_G) kappa *= std::clamp(std::pow(st.G_target_Pa / st.G_Pa, 1.0 / p), 0.1, 10.0);
    // μ_r: bracket, then secant inside it
    if (std::fabs(eT) > tol_tau) {
      if (st.tau_peak_Pa < tmax) { mu_lo = mu; t_lo = st.tau_peak_Pa; }
      else { mu_hi = mu; t_hi = st.tau_peak_Pa; }
      if (mu_lo >= 0 && mu_hi >= 0) {
        const double w = (tmax - t_lo) / std::max(t_hi - t_lo, 1e-9);
        mu = mu_lo + std::clamp(w, 0.1, 0.9) * (mu_hi - mu_lo);
      } else if (mu_hi < 0) {
        if (mu >= mu_r_max) {
          r.message = fmt::format("τ_peak {:.4g} Pa < τ_max {:.4g} Pa at the largest rolling friction μ_r = {:g}",
                                  st.tau_peak_Pa, tmax, mu);
          break;
        }
        mu = std::min(mu_r_max, mu <= 0 ? 0.1 : 2.0 * mu);
      } else {
        mu = 0.5 * mu;
      }
    }
  }
  if (!r.ok && !r.steps.empty()) {  // the closest run (largest error relative to its tolerance)
    double best = std::numeric_limits<double>::infinity();
    for (const auto& st : r.steps) {
      if (!st.fit_ok) continue;
      const double e = std::max(std::fabs(st.G_Pa / st.G_target_Pa - 1) / tol_G, std::fabs(st.tau_peak_Pa / tmax - 1) / tol_tau);
      if (e < best) { best = e; r.kappa = st.kappa; r.mu_r = st.mu_r; }
    }
  }
  if (!r.ok) r.message = fmt::format("not within tolerance after {} runs{}{}", max_iter, r.message.empty() ? "" : "; last: ", r.message);
  return r;
}

AlphaDemResult calibrate_alpha_dem(const SimpleShearCase& c, double csr, double N_target, double tol, double alpha0,
                                   int max_iter, const std::function<void(const AlphaDemStep&)>& on_step, int seeds,
                                   const SeedRunner& run_seeds) {
  if (seeds < 1) throw InputError(c.spec.source, "--seeds", fmt::format("{}", seeds), "≥ 1 packing seeds");
  AlphaDemResult r;
  r.alpha = alpha0;  // until a run with every seed liquefied is closer
  r.N_L = -1;
  double a = alpha0;
  double a_lo = -1, N_lo = 0, a_hi = -1, N_hi = 0;  // a_lo: N > target (α too small); a_hi: N < target
  double best = std::numeric_limits<double>::infinity();
  for (int it = 0; it < max_iter; ++it) {
    SimpleShearSpec s = c.spec;
    s.material.alpha = a;
    const auto t0 = std::chrono::steady_clock::now();
    const auto cs = run_seeds ? run_seeds(s, seeds) : run_cyclic_seeds(s, seeds, csr, c.frequency, c.max_cycles);
    AlphaDemStep st;
    st.alpha = a;
    st.stats = cs.stats;
    st.runs = cs.runs;
    // every seed censored: no mean, N = ∞ (as a single specimen that did not liquefy)
    const bool any = cs.stats.liquefied() > 0;
    st.N_L = any ? cs.stats.mean : -1;
    st.criterion = seeds == 1 ? (any ? cs.runs[0].criterion : "none")
                              : fmt::format("{} of {} liquefied", cs.stats.liquefied(), seeds);
    for (const auto& x : cs.runs) {
      st.half_cycles += x.half_cycles;
      st.sim_s += x.sim_s;
    }
    st.wall_s = seconds_since(t0);
    r.steps.push_back(st);
    if (on_step) on_step(st);
    const double N = any ? cs.stats.mean : std::numeric_limits<double>::infinity();
    if (std::fabs(N - N_target) < best && cs.stats.censored == 0) {  // the closest point: uncensored means only
      best = std::fabs(N - N_target);
      r.alpha = a;
      r.N_L = st.N_L;
    }
    // a censored mean at or below the target: the true mean may lie on either side (a bracket end
    // taken from it could send α the wrong way), so stop and ask for a larger cycle cap
    if (any && cs.stats.censored > 0 && N <= N_target + tol) {
      r.message = fmt::format("at α = {:.6g}, {} of {} seeds did not liquefy within {} cycles: the mean N_L ≥ {:g} is a lower bound that "
                              "cannot be placed against the target {:g} ± {:g}; raise --dem-max-cycles",
                              a, cs.stats.censored, seeds, c.max_cycles, N, N_target, tol);
      return r;
    }
    // a mean with a censored seed is a lower bound: it brackets, it does not pass
    if (std::fabs(N - N_target) <= tol && cs.stats.censored == 0) {
      r.ok = true;
      r.alpha = a;
      r.N_L = st.N_L;
      break;
    }
    if (N > N_target) { a_lo = a; N_lo = N; }
    else { a_hi = a; N_hi = N; }
    if (a_lo > 0 && a_hi > 0) {
      // log–log interpolation between the bracket ends (geometric midpoint if the low end never liquefied)
      double w = 0.5;
      if (std::isfinite(N_lo) && N_hi > 0) w = std::log(N_lo / N_target) / std::log(N_lo / N_hi);
      a = std::exp(std::log(a_lo) + std::clamp(w, 0.15, 0.85) * (std::log(a_hi) - std::log(a_lo)));
    } else if (std::isfinite(N)) {
      a *= std::clamp(N / N_target, 0.25, 4.0);  // N_L ∝ 1/α to first order (0-D)
    } else {
      a *= 3.0;
    }
  }
  if (!r.ok)
    r.message = best < std::numeric_limits<double>::infinity()
                    ? fmt::format("N_L = {:g} ± {:g} not reached in {} runs (closest uncensored: α = {:.4g}, N_L = {:g})", N_target, tol,
                                  max_iter, r.alpha, r.N_L)
                    : fmt::format("N_L = {:g} ± {:g} not reached in {} runs (no run with every seed liquefied)", N_target, tol, max_iter);
  return r;
}

}  // namespace ryudo::coupling

namespace ryudo::coupling {

SeedStats sample_stats(const std::vector<double>& x) {
  SeedStats st;
  st.n = static_cast<int>(x.size());
  if (x.empty()) return st;
  double sum = 0;
  for (double v : x) sum += v;
  st.mean = sum / st.n;
  double ss = 0;
  for (double v : x) ss += (v - st.mean) * (v - st.mean);
  st.sd = st.n > 1 ? std::sqrt(ss / (st.n - 1)) : 0.0;
  st.se = st.sd / std::sqrt(static_cast<double>(st.n));
  std::vector<double> s = x;
  std::sort(s.begin(), s.end());
  st.min = s.front();
  st.max = s.back();
  st.median = st.n % 2 ? s[st.n / 2] : 0.5 * (s[st.n / 2 - 1] + s[st.n / 2]);
  return st;
}

SeedStats seed_stats(const std::vector<double>& N, const std::vector<bool>& liquefied, double cap) {
  if (N.size() != liquefied.size())
    throw std::invalid_argument(fmt::format("seed_stats: {} N_L values, {} flags", N.size(), liquefied.size()));
  std::vector<double> x;
  int censored = 0;
  for (std::size_t i = 0; i < N.size(); ++i) {
    if (liquefied[i]) {
      x.push_back(N[i]);
    } else {
      x.push_back(cap);
      ++censored;
    }
  }
  SeedStats st = sample_stats(x);
  st.censored = censored;
  st.lower_bound = censored > 0;
  return st;
}

CyclicSeedsResult run_cyclic_seeds(const SimpleShearSpec& spec, int K, double csr, double frequency, int max_cycles,
                                   const std::function<void(std::uint64_t, const CyclicResult&)>& on_run,
                                   bool keep_samples) {
  if (K < 1) throw InputError(spec.source, "--seeds", fmt::format("{}", K), "≥ 1 packing seeds");
  const auto t0 = std::chrono::steady_clock::now();
  CyclicSeedsResult out;
  std::vector<double> N;
  std::vector<bool> liq;
  for (int i = 0; i < K; ++i) {
    SimpleShearSpec s = spec;
    s.seed = spec.seed + static_cast<std::uint64_t>(i);
    Specimen S = build_specimen(s);
    CyclicResult cy = run_cyclic(S, csr, frequency, max_cycles);
    if (!keep_samples) {
      cy.samples.clear();
      cy.samples.shrink_to_fit();
    }
    if (on_run) on_run(s.seed, cy);
    N.push_back(cy.N_L);
    liq.push_back(cy.liquefied);
    out.seeds.push_back(s.seed);
    out.discs.push_back(S.discs);
    out.runs.push_back(std::move(cy));
  }
  out.stats = seed_stats(N, liq, max_cycles);
  out.wall_s = seconds_since(t0);
  return out;
}

std::string exact_number(double x) {
  std::string s = fmt::format("{}", x);
  if (std::isfinite(x) && s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string set_material_keys(const std::string& text, const std::vector<std::pair<std::string, double>>& kv,
                              const std::string& source) {
  std::vector<std::pair<std::string, std::string>> kt;
  for (const auto& [k, v] : kv) kt.push_back({k, exact_number(v)});
  return set_table_keys(text, "material", kt, source);
}

std::string set_table_keys(const std::string& text, const std::string& table,
                           const std::vector<std::pair<std::string, std::string>>& kv, const std::string& source) {
  std::vector<std::string> lines;
  {
    std::size_t p = 0;
    while (p < text.size()) {
      const std::size_t e = text.find('\n', p);
      lines.push_back(text.substr(p, e == std::string::npos ? std::string::npos : e - p));
      p = e == std::string::npos ? text.size() : e + 1;
    }
  }
  auto trim_left = [](const std::string& s) { return s.substr(std::min(s.size(), s.find_first_not_of(" \t"))); };
  auto header = [&](const std::string& l) {
    const std::string t = trim_left(l);
    if (t.empty() || t[0] != '[') return std::string();
    const auto e = t.find(']');
    return e == std::string::npos ? std::string() : t.substr(0, e + 1);
  };
  std::size_t begin = lines.size(), end = lines.size();
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string h = header(lines[i]);
    if (h.empty()) continue;
    if (begin == lines.size()) {
      if (h == "[" + table + "]") begin = i;
    } else {
      end = i;
      break;
    }
  }
  if (begin == lines.size())
    throw InputError(source, table, "no [" + table + "] table", "a specimen file with [" + table + "]");
  std::vector<bool> done(kv.size(), false);
  std::size_t last_key = begin;  // the last key line of the table (new keys go after it)
  for (std::size_t i = begin + 1; i < end; ++i) {
    const std::string t = trim_left(lines[i]);
    if (t.empty() || t[0] == '#') continue;
    last_key = i;
    const auto eq = t.find('=');
    if (eq == std::string::npos) continue;
    std::string key = t.substr(0, eq);
    key.erase(key.find_last_not_of(" \t") + 1);
    for (std::size_t j = 0; j < kv.size(); ++j) {
      if (key != kv[j].first) continue;
      // keep the trailing comment (a '#' after the value; the values here are numbers, so no '#' in strings)
      const std::string indent = lines[i].substr(0, lines[i].size() - t.size());
      const auto hash = t.find('#', eq);
      std::string line = indent + key + " = " + kv[j].second;
      if (hash != std::string::npos) {
        const std::size_t col = indent.size() + hash;  // the comment's column in the old line
        line += std::string(line.size() + 2 <= col ? col - line.size() : 2, ' ') + t.substr(hash);
      }
      lines[i] = line;
      done[j] = true;
    }
  }
  std::vector<std::string> add;
  for (std::size_t j = 0; j < kv.size(); ++j)
    if (!done[j]) add.push_back(kv[j].first + " = " + kv[j].second);
  lines.insert(lines.begin() + static_cast<std::ptrdiff_t>(last_key) + 1, add.begin(), add.end());
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

}  // namespace ryudo::coupling

namespace ryudo::coupling {

SmallCycleResult run_small_cycles(Specimen& S, double amplitude, int cycles, double frequency, int sample_every) {
  const auto t0w = std::chrono::steady_clock::now();
  if (!(amplitude > 0 && amplitude < 0.01))
    throw InputError(S.spec.source, "test.small_amplitude", fmt::format("{}", amplitude), "a strain amplitude in (0, 0.01)");
  if (!(frequency > 0)) throw InputError(S.spec.source, "test.small_frequency_Hz", fmt::format("{}", frequency), "> 0 Hz");
  if (cycles < 1) throw InputError(S.spec.source, "test.small_cycles", fmt::format("{}", cycles), "≥ 1");
  SmallCycleResult r;
  r.amplitude = amplitude;
  r.frequency = frequency;
  r.cycles = cycles;
  const double gain = servo_gain(S.spec);
  const double dt = S.model.dt();
  const double w = 2.0 * kPi * frequency, T = 1.0 / frequency;
  const double g0 = S.gamma, ts = S.model.time();
  auto target = [&](double t) {
    const double e = std::min(1.0, t / T);
    return g0 + amplitude * e * std::sin(w * t);
  };
  const long n = static_cast<long>(std::ceil((cycles + 1) * T / dt));
  r.samples.push_back(sample(S, 0, false));
  // disc positions at the last cycle's peaks (phase π/2: +γ_a, 3π/2: −γ_a)
  const double t_hi = cycles * T + 0.25 * T, t_lo = cycles * T + 0.75 * T;
  std::vector<double> xp, xm, yp;
  double gam_p = 0, gam_m = 0;
  auto snap = [&](std::vector<double>& xs, double& g) {
    const dem::Model& m = S.model;
    xs.assign(m.size(), 0.0);
    yp.assign(m.size(), 0.0);
    for (std::size_t q = 0; q < m.size(); ++q) {
      xs[m.id(q)] = m.x()[q];
      yp[m.id(q)] = m.y()[q];
    }
    g = S.gamma;
  };
  for (long k = 0; k < n; ++k) {
    const double t = S.model.time() - ts;
    if (t < t_hi && t + dt >= t_hi) snap(xp, gam_p);
    if (t < t_lo && t + dt >= t_lo) snap(xm, gam_m);
    // the rate that brings γ to its target at the end of this step (no drift from round-off)
    const double gdot = (target(t + dt) - S.gamma) / dt;
    shear_step(S, gdot, gain);
    if ((k + 1) % sample_every == 0) {
      ShearSample x = sample(S, static_cast<int>((t + dt) / T), false);
      r.samples.push_back(x);
    }
  }
  // the last cycle
  const double t_last = ts + cycles * T;
  double sp = 0, sm = 0, gp = 0, gm = 0, sv = 0, area = 0;
  int np = 0, nm = 0, nv = 0;
  const ShearSample* prev = nullptr;
  for (const auto& x : r.samples) {
    if (x.t < t_last - 1e-12) continue;
    const double g = x.gamma - g0;
    if (g >= 0.95 * amplitude) { sp += x.tau; gp += g; ++np; }
    if (g <= -0.95 * amplitude) { sm += x.tau; gm += g; ++nm; }
    sv += x.sigma_v;
    ++nv;
    if (prev) area += 0.5 * (x.tau + prev->tau) * (x.gamma - prev->gamma);
    prev = &x;
  }
  if (np > 0 && nm > 0) {
    r.tau_plus_Pa = sp / np;
    r.tau_minus_Pa = sm / nm;
    r.G_secant_Pa = (r.tau_plus_Pa - r.tau_minus_Pa) / (gp / np - gm / nm);
    const double Wst = 0.5 * r.G_secant_Pa * amplitude * amplitude;
    r.damping = Wst > 0 ? std::fabs(area) / (4.0 * kPi * Wst) : 0.0;
  }
  r.sigma_v_mean_Pa = nv ? sv / nv : 0.0;
  if (!xp.empty() && !xm.empty() && xp.size() == xm.size()) {
    const dem::Model& m = S.model;
    const double R = S.spec.radius, ylo = S.y_base + 2.0 * R, yhi = S.y_base + S.height() - 2.0 * R;
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int cnt = 0;
    for (std::size_t q = 0; q < m.size(); ++q) {
      if (m.flags()[q] & dem::kFixed) continue;
      const int id = m.id(q);
      const double y = yp[id];
      if (y < ylo || y > yhi) continue;
      const double d = m.min_image_dx(xp[id] - xm[id]);  // a disc that crossed the seam between the peaks
      sx += y; sy += d; sxx += y * y; sxy += y * d;
      ++cnt;
    }
    // robust to rattlers and to the few discs that creep: the median Δx of each band of 4 R̄ (by height at the
    // +γ_a peak), regressed on the bands' median heights
    {
      const int nb = std::max(3, static_cast<int>(std::lround((yhi - ylo) / (4.0 * R))));
      std::vector<std::vector<double>> bd(nb), by(nb);
      for (std::size_t q = 0; q < m.size(); ++q) {
        if (m.flags()[q] & dem::kFixed) continue;
        const int id = m.id(q);
        const double y = yp[id];
        if (y < ylo || y > yhi) continue;
        const int b = std::clamp(static_cast<int>((y - ylo) / (yhi - ylo) * nb), 0, nb - 1);
        bd[b].push_back(m.min_image_dx(xp[id] - xm[id]));
        by[b].push_back(y);
      }
      auto median = [](std::vector<double>& v) {
        std::sort(v.begin(), v.end());
        const std::size_t n = v.size();
        return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
      };
      double bx = 0, bdy = 0, bxx = 0, bxy = 0;
      int nbu = 0;
      for (int b = 0; b < nb; ++b) {
        if (bd[b].size() < 5) continue;
        const double yb = median(by[b]), db = median(bd[b]);
        bx += yb; bdy += db; bxx += yb * yb; bxy += yb * db;
        ++nbu;
      }
      const double bden = nbu * bxx - bx * bx;
      if (nbu >= 3 && bden > 0) {
        r.gamma_interior_median_pp = (nbu * bxy - bx * bdy) / bden;
        if (r.gamma_interior_median_pp > 0 && gam_p - gam_m > 0)
          r.G_interior_median_Pa = r.G_secant_Pa * (gam_p - gam_m) / r.gamma_interior_median_pp;
      }
    }
    const double den = cnt * sxx - sx * sx;
    if (cnt > 10 && den > 0) {
      r.gamma_interior_pp = (cnt * sxy - sx * sy) / den;
      r.gamma_imposed_pp = gam_p - gam_m;
      // the secant scaled by imposed/interior: τ̄± are means over |γ| ≥ 0.95 γ_a (at γ̄± ≈ ±0.98 γ_a), the snapshots are at
      // the peaks (±γ_a); (τ̄⁺ − τ̄⁻)/γ_interior would read 1–2 % low (the periodic lattice of periodic_shear_test)
      if (r.gamma_interior_pp > 0) r.G_interior_Pa = r.G_secant_Pa * r.gamma_imposed_pp / r.gamma_interior_pp;
    }
  }
  r.wall_s = seconds_since(t0w);
  return r;
}

}  // namespace ryudo::coupling

namespace ryudo::coupling {
SimpleShearSpec layer_element_spec(const io::LayerMaterial& mt, const std::string& source, double sigma_v,
                                   const std::string& preparation, double height, double width) {
  SimpleShearSpec s;
  s.source = source;
  s.width = s.height = 12.0;
  if (preparation == "column") s.width = width;
  s.periodic = true;
  s.preparation = preparation;
  if (preparation == "column") {  // the column's own preparation: the case packer's defaults (stages.pack)
    s.height = height;
    s.pack_tolerance = 0.005;
  }
  s.max_consolidation_s = 60.0;  // a marginal seed of the stress-relief packing creeps for longer than 20 s (§10.5)
  s.radius = mt.radius_m.value_or(0.3);
  s.porosity = mt.porosity.value_or(0.16);
  s.unit_weight = mt.unit_weight_N_per_m3.value_or(19e3);
  s.sigma_v = sigma_v;
  s.law = "iwan_dry";
  s.rolling_friction = mt.rolling_friction.value_or(0.0);
  s.pack_mean_overlap = 2e-4;
  s.pack_max_overlap = 5e-3;
  dem::EsLawInput& e = s.material;
  e.kn = mt.kn_N_per_m;
  e.kt = mt.ks_N_per_m;  // the case's K_s (materials.*.ks_N_per_m) is the law's static kt
  e.friction_deg = mt.friction_deg.value_or(30.0);  // the case schema's default
  e.contact_G_factor = mt.contact_G_factor;
  e.G = mt.G_Pa;
  e.tau_max = mt.tau_max_Pa;
  e.sigma_ini = mt.sigma_ini_Pa;
  e.tan_phi_max = mt.tan_phi_max;
  if (mt.contact_area) e.contact_area = *mt.contact_area;
  if (mt.shear_update) e.shear_update = *mt.shear_update;
  if (mt.iwan) e.iwan = *mt.iwan;
  return s;
}
}  // namespace ryudo::coupling

