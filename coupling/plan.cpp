#include "coupling/plan.hpp"

#include <initializer_list>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "dem/law_names.hpp"
#include "io/checkpoint.hpp"
#include "core/memory.hpp"
#include "coupling/improve.hpp"
#include "coupling/stages.hpp"
#include "io/paths.hpp"
#include "io/run_limits.hpp"

namespace ryudo::coupling {

double Plan::water_at(double x) const {
  if (water_table.empty()) return -std::numeric_limits<double>::infinity();
  if (x <= water_table.front().x) return water_table.front().y;
  if (x >= water_table.back().x) return water_table.back().y;
  for (size_t i = 1; i < water_table.size(); ++i)
    if (x <= water_table[i].x) {
      const Vec2 a = water_table[i - 1], b = water_table[i];
      return a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
    }
  return water_table.back().y;
}

int GroundPlan::uncalibrated() const {
  int n = 0;
  for (const auto& m : materials) n += m.calibrated ? 0 : 1;
  return n;
}

namespace {

// The largest F^n/(σ_ini d_c) among a settled section's contacts, i.e. the Iwan stiffness S κ G / d_c at the force chains
// over κ G: 4.8–5.1 measured on the damaged Yodo-gawa section on cases/yodogawa_damaged/ground.toml (seeds 1–3: Iwan
// shear stiffness max 3.13e9 / 3.28e9 / 3.19e9 N/m in run.log against No.5's κ G = 6.47e8 N/m, the stiffest layer). An
// estimate for `ryudo info`, the run limits and the sweep's cost; the run sets its dt from the contacts themselves.
constexpr double kForceChainFactor = 5.0;
// ground.file: read (or taken from the checkpoint) and applied to the material specs
GroundPlan read_ground(const io::CaseFile& cs, const io::RunSpecs& rs, const RunInputs* carried,
                       std::vector<io::MaterialSpec>& specs) {
  GroundPlan g;
  if (!rs.ground_file) {
    g.materials.resize(specs.size());
    for (auto& m : g.materials) m.reason = "the case names no ground-calibration file (ground.file)";
    return g;
  }
  g.file = carried && carried->ground ? io::parse_ground(carried->ground->text, carried->ground->path) : io::read_case_ground(cs);
  g.materials = io::apply_ground(cs, *g.file, specs);
  return g;
}


// The geometry: a box, the checkpoint's, or the .geo file read through the whitelist reader, its
// wall and base curves checked.
void plan_geometry(Plan& p, const io::CaseFile& cs, const RunInputs* carried) {
  const io::GeometrySpec& gs = p.specs.geometry;
  if (gs.kind == "box") {
    p.geometry = io::box_geometry(gs.width_m, gs.height_m);
    return;
  }
  if (carried && carried->geometry) {
    p.geometry = *carried->geometry;
    p.inputs.geometry = carried->geometry;
    p.inputs.geometry_digest = carried->geometry_digest;
    return;
  }
  const std::filesystem::path gf = cs.file("geometry.file");  // resolved (and checked to exist) only when read
  try {
    p.inputs.geometry_digest = io::digest(read_file(gf));
    p.geometry = io::load_geometry(gf);
  } catch (const Error& e) {
    cs.fail("geometry.file", e.what(), "");
  }
  p.inputs.geometry = p.geometry;
  for (const auto& w : gs.walls)
    if (!p.geometry.curves.count(w)) {
      std::string have;
      for (auto& [n, c] : p.geometry.curves) have += (have.empty() ? "" : ", ") + n;
      cs.fail("geometry.walls", "physical curve '" + w + "' is not in " + p.geometry.file.string(),
              "one of: " + (have.empty() ? std::string("(no physical curves)") : have));
    }
  // (without geometry.base the base is the first wall, checked above)
  if (!p.geometry.curves.count(gs.base))
    cs.fail("geometry.base", "physical curve '" + gs.base + "' is not in " + p.geometry.file.string(),
            "the name of a physical curve");
}

// One material of the plan from its spec (the calibration already applied): its region, the figures
// the time step and the estimates need.
MaterialPlan plan_material(const Plan& p, const io::CaseFile& cs, const io::MaterialSpec& spec) {
  const std::string k = spec.where + ".";
  MaterialPlan m;
  m.spec = spec;
  m.name = spec.name;
  m.group = spec.group;
  m.law = spec.law;
  // options in the schema whose alternatives the DEM contact loop does not compute yet: only the
  // default is accepted, so a case never asks for a choice that would be silently ignored
  for (const auto& [key, val, def] : {std::tuple<const char*, std::string, const char*>{"initial_shear", spec.initial_shear, "static"},
                                      {"sigma_ini_source", spec.sigma_ini_source, "layer"}})
    if (val != def)
      cs.fail(k + key, "found \"" + val + "\" (not implemented in the DEM contact loop yet)",
              std::string("\"") + def + "\", the only value this version computes");
  // group = "": a material with no region of its own, only the target of an improve modifier
  // (modifiers.*.material; coupling/improve.cpp): nothing is packed with it
  m.region = m.group.empty() ? nullptr : p.geometry.region(m.group);
  if (!m.region && !m.group.empty()) {
    std::string have;
    for (auto& n : p.geometry.region_names()) have += (have.empty() ? "" : ", ") + n;
    cs.fail(k + "group", "no physical surface named '" + m.group + "' in the geometry",
            "one of: " + have);
  }
  m.unit_weight = spec.unit_weight;
  m.density_bulk = m.unit_weight / p.gravity;
  m.radius = spec.radius;
  m.r_lo = spec.r_lo;
  m.r_hi = spec.r_hi;
  m.porosity = spec.porosity;
  m.kn = spec.kn;
  m.ks = spec.ks ? *spec.ks : m.kn;
  m.friction_rad = spec.friction_deg * M_PI / 180.0;
  m.damping_ratio = spec.damping_ratio;
  m.rolling_friction = spec.rolling_friction;
  m.priority = spec.priority;
  const double a = m.r_lo * m.radius, b = m.r_hi * m.radius;
  const double er2 = (a * a + a * b + b * b) / 3.0;  // E[R²] for R uniform in [a, b]
  m.est_discs = m.region ? m.region->area() * (1 - m.porosity) / (M_PI * er2) : 0.0;
  const double rho_d = m.density_bulk / (1 - m.porosity);
  m.m_min = rho_d * M_PI * a * a;
  if (dem::is_effective_stress_law(m.law) && spec.G) {
    const double kG = spec.contact_G_factor.value_or(1.0) * *spec.G;
    m.k_es_ref = m.law == "iwan_clay" && spec.clay_area == "paper" ? kG / (2.0 * a) : kG;
  }
  return m;
}

// The water table: a polyline, a level or a physical curve; refused above the model everywhere.
void plan_water(Plan& p, const io::CaseFile& cs) {
  const io::GeometrySpec& gs = p.specs.geometry;
  if (gs.water_table) p.water_table = *gs.water_table;
  else if (gs.water_level_m)
    p.water_table = {{p.geometry.lo.x, *gs.water_level_m}, {p.geometry.hi.x, *gs.water_level_m}};
  else if (gs.water_table_curve) {
    auto it = p.geometry.curves.find(*gs.water_table_curve);
    if (it == p.geometry.curves.end())
      cs.fail("geometry.water_table_curve", "no physical curve named '" + *gs.water_table_curve + "'",
              "the name of a physical curve in the geometry");
    for (auto& c : it->second) p.water_table.insert(p.water_table.end(), c.begin(), c.end());
    std::sort(p.water_table.begin(), p.water_table.end(), [](Vec2 a, Vec2 b) { return a.x < b.x; });
  }
  if (!p.water_table.empty()) {
    bool above_everywhere = true;
    for (auto w : p.water_table) above_everywhere = above_everywhere && w.y > p.geometry.hi.y + 1e-9;
    if (above_everywhere)
      cs.fail(gs.water_table ? "geometry.water_table" : "geometry.water_level_m",
              fmt::format("the water table lies above the model's top (y = {:g} m) everywhere", p.geometry.hi.y),
              "a water table at or below the ground surface somewhere");
  }
}

// The time step, the stage durations and the file motion (the checkpoint's, or read and processed now).
void plan_time(Plan& p, const io::CaseFile& cs, const RunInputs* carried) {
  // time step: mass-spring estimate for the stiffest contact and the lightest disc (two-disc
  // contact: m* = m/2, so ω = √(2k/m); dt_crit = 2/ω = √(2 m / k))
  p.dt_crit = std::sqrt(p.m_min / p.kmax);
  p.dt_safety = p.specs.run.dt_safety;
  p.dt = p.specs.run.dt_s ? *p.specs.run.dt_s : p.dt_safety * p.dt_crit;
  if (p.specs.run.dt_s && p.dt > p.dt_crit)
    cs.fail("run.dt_s", fmt::format("dt = {:.4g} s exceeds dt_crit = √(m_min/k_max) = {:.4g} s (unstable)", p.dt, p.dt_crit),
            fmt::format("dt ≤ {:.4g} s, or leave it out for the automatic {:.4g} s", p.dt_crit, p.dt_safety * p.dt_crit));
  // the effective-stress stages: the Iwan stiffness at the force chains (Plan::dt_shake)
  double k_es = 0;
  for (const auto& m : p.materials)
    if (m.region) k_es = std::max(k_es, m.k_es_ref);
  p.k_es_est = kForceChainFactor * k_es;
  p.dt_shake = p.specs.run.dt_s || !(p.k_es_est > p.kmax) ? p.dt : p.dt_safety * std::sqrt(p.m_min / p.k_es_est);
  p.settle_t_max = p.specs.stages.settle.t_max_s;
  p.shake_duration = p.specs.stages.shake.duration_s ? *p.specs.stages.shake.duration_s
                     : p.specs.motion.kind == "file" ? p.specs.motion.record.window_s : 10.0;
  if (p.specs.motion.kind == "file") {
    if (carried && carried->motion) {
      p.inputs.motion = carried->motion;
      p.inputs.motion_digest = carried->motion_digest;
    } else {
      p.inputs.motion = motion_from_file(cs, p.specs.motion, p.shake_duration, &p.inputs.motion_digest);
    }
    p.motion_description = p.inputs.motion->description;
  }
}

// The size of the run: memory against this machine, files, disk and hours against the run.* limits.
void plan_size(Plan& p, const io::CaseFile& cs) {
  p.est_contacts = 2.2 * p.est_discs;
  // peak resident memory of a whole run (pack, settle, shake), as measured with /usr/bin/time -v: the linear laws
  // ≈ 57 MB + 3.5 KiB a disc (the demo box widened ×1–×64, issue #19); an effective-stress law (its contact state,
  // 256 B a candidate with 4 turning points inline, and the pooled overflow blocks; DEM state version 3) ≈ 48.5 MiB +
  // 10 KiB a disc: the reduced Yodo-gawa section measured (2,593 discs: 70.7 MiB, 87.2 MiB with the 696-B states), the
  // damaged one estimated (10,936 discs: 198–217 MiB with the 696-B states, less the reduced run's 6.5 KiB a disc:
  // ≈ 148 MiB), rounded up (docs/dem.md "Session 17")
  bool effective_stress = false;
  for (const auto& mt : p.materials) effective_stress = effective_stress || dem::is_effective_stress_law(mt.law);
  p.est_memory_bytes = effective_stress ? 48.5 * 1048576.0 + p.est_discs * 10240.0 : 57e6 + p.est_discs * 3584.0;
  const double phys = static_cast<double>(physical_memory_bytes());
  if (phys > 0 && p.est_memory_bytes > 0.8 * phys)
    throw InputError(cs.path().string(), "", fmt::format("the case needs about {:.1f} GiB, more than 80 % of this machine's {:.1f} GiB",
                                                          p.est_memory_bytes / 1073741824.0, phys / 1073741824.0),
                     "a smaller model (larger radii or a smaller section)");
  io::check_run_limits(cs, {p.est_discs, p.est_contacts, p.dt_shake, p.shake_duration, p.settle_t_max});  // io/run_limits.hpp
}
}  // namespace

Plan make_plan(const io::CaseFile& cs, const RunInputs* carried) {
  Plan p;
  p.cs = &cs;
  p.specs = io::read_run_specs(cs);
  plan_geometry(p, cs, carried);
  p.gravity = p.specs.run.gravity_m_per_s2;
  std::vector<io::MaterialSpec> specs = io::read_materials(cs);
  p.ground = read_ground(cs, p.specs, carried, specs);
  if (p.ground.file) p.inputs.ground = RunInputs::File{p.ground.file->file, p.ground.file->text};
  for (const io::MaterialSpec& spec : specs) {
    MaterialPlan m = plan_material(p, cs, spec);
    p.est_discs += m.est_discs;
    p.kmax = std::max({p.kmax, m.kn, m.ks});
    if (m.region) p.m_min = p.m_min == 0 ? m.m_min : std::min(p.m_min, m.m_min);  // a modifier's target keeps its discs' masses
    p.materials.push_back(m);
  }
  if (p.specs.walls.kn) p.kmax = std::max(p.kmax, *p.specs.walls.kn);
  plan_water(p, cs);
  plan_time(p, cs, carried);
  p.piles = read_piles(p);
  check_improve_modifiers(cs, p.geometry, false);  // before run/resume open the output folder, and in ryudo info
  plan_size(p, cs);
  return p;
}

std::string Plan::summary() const {
  std::string s;
  s += fmt::format("geometry: {} region(s), x [{:.3f}, {:.3f}] m, y [{:.3f}, {:.3f}] m\n", geometry.regions.size(),
                   geometry.lo.x, geometry.hi.x, geometry.lo.y, geometry.hi.y);
  for (const auto& m : materials)
    s += fmt::format("material {:<14} group {:<14} law {:<10} γ_t {:.1f} kN/m³  R̄ {:.3f} m  n {:.3f}  "
                     "area {:.2f} m²  ≈ {:.0f} discs\n",
                     m.name, m.group.empty() ? "(modifier)" : m.group, m.law, m.unit_weight / 1e3, m.radius, m.porosity,
                     m.region ? m.region->area() : 0.0, m.est_discs);
  s += ground_summary();
  s += fmt::format("discs ≈ {:.0f}, contacts ≈ {:.0f}\n", est_discs, est_contacts);
  s += fmt::format("dt = {:.4g} s, dt_crit = {:.4g} s, dt/dt_crit = {:.3f} (k_max {:.4g} N/m, m_min {:.4g} kg/m)\n", dt,
                   dt_crit, dt / dt_crit, kmax, m_min);
  if (dt_shake != dt)
    s += fmt::format("dt once the Iwan laws are on ≈ {:.4g} s (estimate: the contacts' Iwan shear stiffness S κ G / d_c reaches "
                     "≈ {:.4g} N/m at the force chains, {:g} × the stiffest layer's κ G; the run prints its own)\n",
                     dt_shake, k_es_est, kForceChainFactor);
  if (!motion_description.empty()) s += "motion: " + motion_description + "\n";
  s += fmt::format("water table: {}\n", water_table.empty() ? std::string("none (dry)")
                                                            : fmt::format("{} point(s)", water_table.size()));
  const double steps = settle_t_max / dt + shake_duration / dt_shake;
  s += fmt::format("steps: shake {:.0f} (+ settle ≤ {:.0f}); memory ≈ {:.0f} MiB\n", shake_duration / dt_shake,
                   settle_t_max / dt, est_memory_bytes / 1048576.0);
  // run-time estimate: the measured single-core rate of the DEM loop (io/run_limits.hpp)
  const double rate = io::kContactUpdatesPerS;
  s += fmt::format("run time ≈ {:.0f} s (shake) to {:.0f} s (with a full settle) at ~{:.0e} contact updates/s\n",
                   shake_duration / dt_shake * est_contacts / rate, steps * est_contacts / rate, rate);
  return s;
}

}  // namespace ryudo::coupling

namespace ryudo::coupling {

std::string Plan::ground_summary() const {
  std::string s;
  if (!ground.file) {
    std::string names;
    for (const auto& m : materials) names += (names.empty() ? "" : ", ") + m.name;
    return "ground: no calibration file (ground.file); uncalibrated: " + names + " (the case's contact parameters)\n";
  }
  const io::GroundFile& f = *ground.file;
  s += fmt::format("ground: {} (sha256 {}), {} of {} material(s) calibrated for the radius they run at\n", f.file, f.sha256,
                   materials.size() - ground.uncalibrated(), materials.size());
  for (size_t k = 0; k < materials.size() && k < ground.materials.size(); ++k) {
    const auto& mg = ground.materials[k];
    const auto& m = materials[k];
    if (mg.entry >= 0) {
      const io::GroundCalibration& e = f.entries[mg.entry];
      std::string set;
      for (const auto& v : e.set) set += fmt::format("{}{} = {}", set.empty() ? "" : ", ", v.key, v.value);
      s += fmt::format("  {} at R̄ = {} m: {} ({}, commit {}, {}, {} seed(s)): {}\n", m.name, m.radius,
                       mg.calibrated ? "calibrated" : "NOT calibrated", e.where, e.commit, e.date, e.seeds.size(), set);
    } else {
      s += fmt::format("  {} at R̄ = {} m: NOT calibrated\n", m.name, m.radius);
    }
    if (!mg.calibrated) s += "    why: " + mg.reason + "\n";
    for (const auto& n : mg.notes) s += "    note: " + n + "\n";
  }
  return s;
}

}  // namespace ryudo::coupling
