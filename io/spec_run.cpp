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
  RunSpecs s;
  s.geometry = read_geometry_spec(cs);
  if (cs.has("ground.file") && !cs.str("ground.file").empty()) s.ground_file = cs.str("ground.file");  // "": none
  RunSpec& r = s.run;
  WallsSpec& w = s.walls;
  auto& p = s.stages.pack;
  auto& st = s.stages.settle;
  auto& l = s.stages.load;
  auto& sh = s.stages.shake;
  CaseMotionSpec& mo = s.motion;
  // one row per key and the member it fills: a key left out has its schema default (CaseFile), an optional one
  // stays absent
  const std::pair<const char*, long*> ints[] = {
      {"run.seed", &r.seed}, {"run.threads", &r.threads}, {"run.parallel_min_discs", &r.parallel_min_discs}};
  const std::pair<const char*, double*> nums[] = {
      {"run.dt_safety", &r.dt_safety},
      {"run.gravity_m_per_s2", &r.gravity_m_per_s2},
      {"walls.friction_deg", &w.friction_deg},
      {"stages.pack.tolerance", &p.tolerance},
      {"stages.pack.mean_overlap", &p.mean_overlap},
      {"stages.pack.max_overlap", &p.max_overlap},
      {"stages.settle.tolerance", &st.tolerance},
      {"stages.settle.t_max_s", &st.t_max_s},
      {"stages.settle.local_damping", &st.local_damping},
      {"stages.settle.iwan_min_time_s", &st.iwan_min_time_s},
      {"stages.settle.iwan_t_max_s", &st.iwan_t_max_s},
      {"stages.settle.iwan_rest_time_s", &st.iwan_rest_time_s},
      {"stages.load.ramp_s", &l.ramp_s},
      {"stages.load.t_max_s", &l.t_max_s},
      {"stages.load.tolerance", &l.tolerance},
      {"stages.load.local_damping", &l.local_damping},
      {"stages.shake.local_damping", &sh.local_damping},
      {"motion.amplitude_m_per_s2", &mo.amplitude_m_per_s2},
      {"motion.frequency_Hz", &mo.frequency_Hz}};
  const std::pair<const char*, std::optional<double>*> opts[] = {
      {"run.dt_s", &r.dt_s},
      {"walls.kn_N_per_m", &w.kn},
      {"walls.ks_N_per_m", &w.ks},
      {"walls.base_friction_deg", &w.base_friction_deg},
      {"walls.rolling_friction", &w.rolling_friction},
      {"stages.settle.iwan_tolerance", &st.iwan_tolerance},
      {"stages.settle.iwan_rest_speed_m_per_s", &st.iwan_rest_speed_m_per_s},
      {"stages.shake.duration_s", &sh.duration_s},
      {"motion.cycles", &mo.cycles}};
  const std::pair<const char*, bool*> flags[] = {
      {"stages.pack.enabled", &p.enabled},   {"stages.settle.enabled", &st.enabled},
      {"stages.settle.iwan_equilibrium", &st.iwan_equilibrium}, {"stages.load.enabled", &l.enabled},
      {"stages.shake.enabled", &sh.enabled}, {"motion.stand_in", &mo.stand_in}};
  const std::pair<const char*, std::string*> strs[] = {
      {"run.rolling_stiffness", &r.rolling_stiffness}, {"run.rolling_cap_rule", &r.rolling_cap_rule},
      {"stages.pack.placement", &p.placement},         {"stages.shake.rough_base", &sh.rough_base},
      {"motion.kind", &mo.kind},                       {"motion.stand_in_for", &mo.stand_in_for}};
  for (const auto& [key, m] : ints) *m = cs.integer(key);
  for (const auto& [key, m] : nums) *m = cs.num(key);
  for (const auto& [key, m] : opts)
    if (cs.has(key)) *m = cs.num(key);
  for (const auto& [key, m] : flags) *m = cs.flag(key);
  for (const auto& [key, m] : strs) *m = cs.str(key);
  s.outputs = read_outputs_spec(cs);
  mo.polarity = static_cast<int>(cs.integer("motion.polarity"));
  if (mo.polarity == 0) cs.fail("motion.polarity", "found 0", "+1 or -1");
  if (mo.kind == "file") {  // how the record is processed (a sine reads none of these)
    MotionSpec& rec = mo.record;
    const std::pair<const char*, double*> rnums[] = {{"motion.window_s", &rec.window_s},
                                                     {"motion.window_start_s", &rec.window_start_s},
                                                     {"motion.scale_to_pga_m_per_s2", &rec.scale_to_pga_m_per_s2},
                                                     {"motion.scale", &rec.scale}};
    const std::pair<const char*, std::string*> rstrs[] = {
        {"motion.format", &rec.format}, {"motion.units", &rec.units}, {"motion.baseline", &rec.baseline}};
    for (const auto& [key, m] : rnums) *m = cs.num(key);
    for (const auto& [key, m] : rstrs) *m = cs.str(key);
    rec.polarity = mo.polarity;
  }
  return s;
}

}  // namespace ryudo::io
