#include "io/spec_run.hpp"

namespace ryudo::io {

GeometrySpec read_geometry_spec(const CaseFile& cs) {
  GeometrySpec g;
  g.kind = cs.str("geometry.kind");
  g.periodic_x = cs.flag("geometry.periodic_x");
  if (g.kind == "box") {
    g.width_m = cs.num("geometry.width_m");
    g.height_m = cs.num("geometry.height_m");
  } else {
    if (g.periodic_x) cs.fail("geometry.periodic_x", "true", "false for a gmsh geometry (box cases only)");
    g.walls = cs.strs("geometry.walls");
    g.base = cs.has("geometry.base") ? cs.str("geometry.base") : (g.walls.empty() ? "" : g.walls[0]);
    if (g.base.empty()) cs.fail("geometry.base", "no base curve", "geometry.base or geometry.walls naming the base");
  }
  if (cs.has("geometry.water_table")) g.water_table = cs.points("geometry.water_table");
  if (cs.has("geometry.water_level_m")) g.water_level_m = cs.num("geometry.water_level_m");
  if (cs.has("geometry.water_table_curve")) g.water_table_curve = cs.str("geometry.water_table_curve");
  return g;
}

OutputsSpec read_outputs_spec(const CaseFile& cs) {
  OutputsSpec o;
  o.vtu_interval_s = cs.num("outputs.vtu_interval_s");
  o.history_interval_s = cs.num("outputs.history_interval_s");
  o.checkpoint_interval_s = cs.num("outputs.checkpoint_interval_s");
  if (cs.has("outputs.crest")) {
    const auto c = cs.nums("outputs.crest");
    if (c.size() != 2 || !(c[0] < c[1])) cs.fail("outputs.crest", "not [x_min, x_max]", "[x_min, x_max] with x_min < x_max");
    o.crest = std::make_pair(c[0], c[1]);
  }
  if (cs.has("outputs.H_m")) o.H_m = cs.num("outputs.H_m");
  o.slip = cs.flag("outputs.slip");
  o.slip_method = cs.str("outputs.slip_method");
  o.slip_kh = cs.num("outputs.slip_kh");
  return o;
}

RunSpecs read_run_specs(const CaseFile& cs) {
  auto opt = [&](const std::string& key) -> std::optional<double> {
    if (cs.has(key)) return cs.num(key);
    return std::nullopt;
  };
  RunSpecs s;
  s.geometry = read_geometry_spec(cs);
  if (cs.has("ground.file")) s.ground_file = cs.str("ground.file");
  RunSpec& r = s.run;
  r.seed = cs.integer("run.seed");
  r.threads = cs.integer("run.threads");
  r.parallel_min_discs = cs.integer("run.parallel_min_discs");
  r.dt_s = opt("run.dt_s");
  r.dt_safety = cs.num("run.dt_safety");
  r.rolling_stiffness = cs.str("run.rolling_stiffness");
  r.rolling_cap_rule = cs.str("run.rolling_cap_rule");
  r.gravity_m_per_s2 = cs.num("run.gravity_m_per_s2");
  WallsSpec& w = s.walls;
  w.kn = opt("walls.kn_N_per_m");
  w.ks = opt("walls.ks_N_per_m");
  w.friction_deg = cs.num("walls.friction_deg");
  w.base_friction_deg = opt("walls.base_friction_deg");
  w.rolling_friction = opt("walls.rolling_friction");
  auto& p = s.stages.pack;
  p.enabled = cs.flag("stages.pack.enabled");
  p.tolerance = cs.num("stages.pack.tolerance");
  p.mean_overlap = cs.num("stages.pack.mean_overlap");
  p.max_overlap = cs.num("stages.pack.max_overlap");
  p.placement = cs.str("stages.pack.placement");
  auto& st = s.stages.settle;
  st.enabled = cs.flag("stages.settle.enabled");
  st.tolerance = cs.num("stages.settle.tolerance");
  st.t_max_s = cs.num("stages.settle.t_max_s");
  st.local_damping = cs.num("stages.settle.local_damping");
  st.iwan_equilibrium = cs.flag("stages.settle.iwan_equilibrium");
  st.iwan_min_time_s = cs.num("stages.settle.iwan_min_time_s");
  st.iwan_t_max_s = cs.num("stages.settle.iwan_t_max_s");
  st.iwan_tolerance = opt("stages.settle.iwan_tolerance");
  auto& l = s.stages.load;
  l.enabled = cs.flag("stages.load.enabled");
  l.ramp_s = cs.num("stages.load.ramp_s");
  l.t_max_s = cs.num("stages.load.t_max_s");
  l.tolerance = cs.num("stages.load.tolerance");
  l.local_damping = cs.num("stages.load.local_damping");
  auto& sh = s.stages.shake;
  sh.enabled = cs.flag("stages.shake.enabled");
  sh.local_damping = cs.num("stages.shake.local_damping");
  sh.rough_base = cs.str("stages.shake.rough_base");
  sh.duration_s = opt("stages.shake.duration_s");
  s.outputs = read_outputs_spec(cs);
  CaseMotionSpec& mo = s.motion;
  mo.kind = cs.str("motion.kind");
  mo.polarity = static_cast<int>(cs.integer("motion.polarity"));
  if (mo.polarity == 0) cs.fail("motion.polarity", "found 0", "+1 or -1");
  mo.amplitude_m_per_s2 = cs.num("motion.amplitude_m_per_s2");
  mo.frequency_Hz = cs.num("motion.frequency_Hz");
  mo.cycles = opt("motion.cycles");
  if (mo.kind == "file") {
    MotionSpec& r = mo.record;
    r.format = cs.str("motion.format");
    r.units = cs.str("motion.units");
    r.window_s = cs.num("motion.window_s");
    r.window_start_s = cs.num("motion.window_start_s");
    r.scale_to_pga_m_per_s2 = cs.num("motion.scale_to_pga_m_per_s2");
    r.scale = cs.num("motion.scale");
    r.polarity = mo.polarity;
    r.baseline = cs.str("motion.baseline");
  }
  mo.stand_in = cs.flag("motion.stand_in");
  mo.stand_in_for = cs.str("motion.stand_in_for");
  return s;
}

}  // namespace ryudo::io
