// The case-file schema, schema = 1. Every accepted key, its unit, range and default.
#include "io/case.hpp"

namespace ryudo::io {

namespace {
constexpr double inf = 1e300;

KeySpec S(std::string p, std::string def, std::vector<std::string> choices, std::string d, bool req = false) {
  KeySpec k{std::move(p), KeyType::String};
  k.default_text = std::move(def);
  k.choices = std::move(choices);
  k.description = std::move(d);
  k.required = req;
  return k;
}
KeySpec F(std::string p, std::string unit, double lo, double hi, std::string def, std::string d,
          double plo = -inf, double phi = inf, std::string hint = "", bool req = false) {
  KeySpec k{std::move(p), KeyType::Float, std::move(unit), lo, hi, plo, phi, std::move(hint), req,
            std::move(def)};
  k.description = std::move(d);
  return k;
}
KeySpec I(std::string p, double lo, double hi, std::string def, std::string d, bool req = false) {
  KeySpec k{std::move(p), KeyType::Int, "-", lo, hi};
  k.default_text = std::move(def);
  k.description = std::move(d);
  k.required = req;
  return k;
}
KeySpec B(std::string p, std::string def, std::string d) {
  KeySpec k{std::move(p), KeyType::Bool};
  k.default_text = std::move(def);
  k.description = std::move(d);
  return k;
}
KeySpec A(std::string p, KeyType t, std::string unit, std::string def, std::string d) {
  KeySpec k{std::move(p), t, std::move(unit)};
  k.default_text = std::move(def);
  k.description = std::move(d);
  return k;
}

std::vector<KeySpec> build() {
  const std::string kpa = "given in kPa?", mpa = "given in MPa?", knm3 = "given in kN/m³?";
  return {
      I("schema", 1, 1, "", "case-file schema version; must be 1", true),
      // run
      S("run.name", "folder name", {}, "case name; results go to OUT/<name>/"),
      I("run.seed", 0, 2147483647, "1", "seed of the packing generator (runs are reproducible)"),
      I("run.threads", 0, 256, "0", "OpenMP threads (0 = all cores); --threads overrides"),
      I("run.parallel_min_discs", 0, 2147483647, "2000", "below this many discs a run steps on one thread whatever run.threads says (the thread barriers cost more than the work; results are the same bit for bit)"),
      F("run.max_hours", "h", 0, 1e6, "48 h", "a run whose estimated time (the shake alone, at the DEM loop's measured rate) exceeds this is refused before it starts"),
      I("run.max_files", 1, 1e9, "2000 files", "a run that would write more snapshot and checkpoint files than this is refused before it starts"),
      F("run.max_disk_GiB", "GiB", 0, 1e6, "20 GiB", "a run whose estimated output (snapshots, checkpoints, history) exceeds this is refused before it starts"),
      F("run.dt_s", "s", 0, 1, "auto", "time step; auto = dt_safety·√(m_min/k_max); above dt_crit is an error"),
      F("run.dt_safety", "-", 1e-3, 0.5, "0.2", "safety factor f_s of the automatic time step"),
      S("run.rolling_stiffness", "static_kt", {"static_kt", "iwan"}, "rolling spring of iwan_* contacts: static_kt = k_t R̄²; iwan = the contact's Iwan first-branch shear stiffness S κ G0/d_c · R̄² after the settle (docs/dem.md, docs/effective-stress.md §10.6)"),
      S("run.rolling_cap_rule", "effective", {"effective", "total"}, "rolling cap of iwan_* contacts: effective = μ_r R̄ r F^n and r k_r (r = 1 − u/σ_ini; the default: a liquefied contact loses its rolling resistance with its friction); total = μ_r R̄ F^n (the rule before 2026-12-24; docs/dem.md, docs/effective-stress.md §10.6)"),
      F("run.gravity_m_per_s2", "m/s²", 0, 1000, "9.81", "gravity", 5, 30, "given in g or in gal?"),
      // geometry
      S("geometry.kind", "", {"box", "gmsh"}, "a rectangular box, or regions from a gmsh .geo file", true),
      F("geometry.width_m", "m", 0, 1e4, "", "box: width", 1e-2, 5e3, "given in cm or mm?"),
      F("geometry.height_m", "m", 0, 1e4, "", "box: height", 1e-2, 5e3, "given in cm or mm?"),
      B("geometry.periodic_x", "false", "box: periodic in x (no side walls; the base wall extends a width past either side; docs/effective-stress.md §10.5)"),
      S("geometry.file", "", {}, "gmsh: the .geo file (relative to the case folder or ${RYUDO_SHARED}/...)"),
      A("geometry.walls", KeyType::StringArray, "", "[]",
        "gmsh: names of the physical curves that are walls (the base first, then sides, sheet piles)"),
      S("geometry.base", "", {}, "gmsh: name of the physical curve that is the base (shaken)"),
      A("geometry.water_table", KeyType::PointArray, "m", "none",
        "water table as a polyline [[x, y], ...] (x increasing); below it discs get buoyant weight"),
      F("geometry.water_level_m", "m", -1e4, 1e4, "none", "a horizontal water table at this elevation"),
      S("geometry.water_table_curve", "", {}, "gmsh: physical curve that is the water table"),
      // materials.*
      S("materials.*.group", "", {}, "gmsh physical surface this material fills ('box' for a box case)", true),
      S("materials.*.law", "linear", {"linear", "hooke_bench", "iwan_sand", "iwan_clay", "iwan_dry", "bonded"},
        "contact law (one registry)"),
      F("materials.*.unit_weight_N_per_m3", "N/m³", 0, 1e6, "", "saturated unit weight γ_t", 5e3, 3e4, knm3, true),
      F("materials.*.radius_m", "m", 0, 100, "", "mean disc radius R̄", 1e-3, 5, "given in cm?", true),
      A("materials.*.radius_range", KeyType::FloatArray, "-", "[0.833, 1.167]",
        "radii uniform in R̄·[lo, hi]"),
      F("materials.*.porosity", "-", 0.05, 0.6, "0.16", "target 2-D porosity of the packing"),
      F("materials.*.kn_N_per_m", "N/m", 0, 1e14, "", "normal contact stiffness K_n (per metre of thickness)",
        1e4, 1e12, "given in MN/m?", true),
      F("materials.*.ks_N_per_m", "N/m", 0, 1e14, "= kn", "tangential stiffness K_s", 1e4, 1e12, "given in MN/m?"),
      F("materials.*.friction_deg", "deg", 0, 89, "30", "contact friction angle (μ = tan φ_μ)"),
      F("materials.*.damping_ratio", "-", 0, 1, "0", "contact viscous damping ratio ζ (normal)"),
      F("materials.*.G_Pa", "Pa", 0, 1e12, "", "small-strain shear modulus G (Iwan laws)", 1e5, 1e10, mpa),
      F("materials.*.K_Pa", "Pa", 0, 1e12, "", "bulk modulus K (Iwan laws; eq. 8)", 1e5, 1e11, mpa),
      F("materials.*.K_pp_Pa", "Pa", 0, 1e12, "= K_Pa", "modulus of eq. 8 when it differs from K", 1e5, 1e11, mpa),
      F("materials.*.tau_max_Pa", "Pa", 0, 1e10, "", "shear strength τ_max of the Iwan backbone", 1e2, 1e8, kpa),
      F("materials.*.sigma_ini_Pa", "Pa", 0, 1e10, "", "initial effective confining stress σ_ini", 1e2, 1e8, kpa),
      F("materials.*.alpha", "-", 0, 10, "", "negative-dilatancy constant α (eq. 9)"),
      F("materials.*.beta", "-", 0, 10, "", "positive-dilatancy constant β (eq. 10)"),
      S("materials.*.iwan", "closed", {"closed", "discrete"}, "Iwan model: closed-form hyperbolic Masing or M elements"),
      I("materials.*.iwan_elements", 2, 50, "50", "M, number of Iwan elements (discrete)"),
      S("materials.*.m_v", "oedometric", {"oedometric", "bulk"}, "m_v = 1/(K+4G/3) or 1/K (eq. 9)"),
      S("materials.*.energy", "unscaled", {"unscaled", "scaled"}, "energies from the unscaled Iwan T, or scaled by r"),
      B("materials.*.negative_u", "false", "allow u < 0 (dilation) down to −σ_ini"),
      S("materials.*.clay_area", "tributary", {"tributary", "paper"}, "clay S = F_b0/σ_ini, or the paper's S = 1"),
      F("materials.*.r_min", "-", 0, 1, "0", "floor of the effective-stress ratio r = F_b/F_b0 (u ≤ (1 − r_min)σ_ini)"),
      S("materials.*.sigma_ini_source", "layer", {"layer", "local"}, "σ_ini per contact: the layer value, or the disc's settled mean stress"),
      B("materials.*.shear_cap", "true", "cap |F^s| ≤ F^n tan φ_max with the total normal force"),
      F("materials.*.tan_phi_max", "-", 0, 10, "τ_max/σ_ini", "tan φ_max of the shear cap"),
      F("materials.*.gamma_tv", "-", 0, 0.1, "1e-4", "volumetric threshold shear strain γ_tv: no pore pressure until a contact's strain moves γ_tv from its settled state (0 = the paper's law)"),
      S("materials.*.initial_shear", "static", {"static", "virgin"}, "Iwan starts at the settled shear force, or virgin"),
      F("materials.*.contact_G_factor", "-", 0, 1e4, "1", "Iwan modulus at a contact = this × G_Pa, so the assembly reproduces the layer's G (calibrated by the DEM simple shear test, docs/effective-stress.md §9; 1 = the paper's law)"),
      S("materials.*.shear_update", "slip_area", {"total", "incremental", "potential", "slip_area"}, "eq. 5 each step as F^s = S r T (the paper), or incrementally F^s += S r ΔT kept within S r (τ_max − |T|) of S r T, the excess slipping (passive when S varies, and a sliding contact resists its slip; docs/effective-stress.md §9, §9.2), or `potential`: F^s = S r T with the shear cap as slip outside the Iwan and the normal force taking ∂(S r d_c E)/∂δ_n, so no closed elastic path does work, or `slip_area`: F^s = S r T with S following a fall of F^n/σ_ini at once and a rise only as far as the step's slider work pays (§10.15)"),
      S("materials.*.contact_area", "current", {"initial", "current"}, "tributary area A_c of eq. 5: F_b0/σ_ini frozen at the end of settling (or at formation), or F^n/σ_ini from the current normal force (docs/effective-stress.md, Contact area)"),
      S("materials.*.eq10_energy", "relative", {"relative", "nonnegative"}, "E_e in eq. 10: as counted from the static state (can be < 0 after unloading a statically sheared contact, then −βE_e/σ_ini raises u), or max(E_e, 0) (the paper's stored energy Σ τ_i²/2G_i ≥ 0: the dilative term never raises u; docs/effective-stress.md §7.2)"),
      F("materials.*.phi_deg", "deg", 0, 89, "", "friction angle φ for the circular-slip method"),
      F("materials.*.c_Pa", "Pa", 0, 1e9, "0", "cohesion c for the circular-slip method", 0, 1e7, kpa),
      F("materials.*.R_L20", "-", 0, 5, "", "liquefaction resistance ratio at 20 cycles"),
      F("materials.*.bond_tensile_Pa", "Pa", 0, 1e300, "unbreakable", "bonded law: tensile strength", 0, 1e300, kpa),
      F("materials.*.bond_shear_Pa", "Pa", 0, 1e300, "unbreakable", "bonded law: shear strength", 0, 1e300, kpa),
      I("materials.*.priority", 0, 1000, "0", "where regions overlap, the higher priority wins"),
      F("materials.*.rolling_friction", "-", 0, 10, "0", "rolling friction μ_r: rolling spring k_t R̄² capped at μ_r R̄ F_n (pair: the smaller)"),
      F("materials.*.bond_kn_N_per_m", "N/m", 0, 1e14, "= kn", "bonded law: bond normal stiffness k̄_n A for two discs of radius R̄ (k̄_n = this / 2R̄)", 1e4, 1e12, "given in MN/m?"),
      F("materials.*.bond_ks_N_per_m", "N/m", 0, 1e14, "= bond_kn", "bonded law: bond shear stiffness k̄_s A for two discs of radius R̄", 1e4, 1e12, "given in MN/m?"),
      // walls
      F("walls.kn_N_per_m", "N/m", 0, 1e14, "largest material kn", "disc–wall normal stiffness", 1e4, 1e12, "given in MN/m?"),
      F("walls.ks_N_per_m", "N/m", 0, 1e14, "= walls.kn", "disc–wall tangential stiffness", 1e4, 1e12, "given in MN/m?"),
      F("walls.friction_deg", "deg", 0, 89, "0", "disc–wall friction angle (sides frictionless by default)"),
      F("walls.base_friction_deg", "deg", 0, 89, "= walls.friction_deg", "friction angle of the base wall"),
      F("walls.rolling_friction", "-", 0, 10, "= the disc's material", "disc–wall rolling friction μ_r"),
      // stages
      B("stages.pack.enabled", "true", "pack by radius expansion"),
      B("stages.pack.frictionless", "true", "pack without friction (friction is switched on afterwards)"),
      F("stages.pack.tolerance", "-", 1e-6, 0.1, "0.005", "porosity tolerance of the radius expansion"),
      F("stages.pack.mean_overlap", "-", 0, 0.5, "2e-4", "stress relief after packing: mean overlap / R̄ at most this (0 = off)"),
      F("stages.pack.max_overlap", "-", 0, 0.5, "5e-3", "stress relief after packing: largest overlap / R̄ at most this (0 = off)"),
      S("stages.pack.placement", "stratified", {"random", "stratified"}, "where the discs start: stratified = one per cell of a grid of as many cells, uniform within the cell, the radii stratified along the cells, the stress relief per strip of ~100 R̄ (the solid area has no fluctuation longer than a few cells: pack and settle need about as many steps, and reach the same porosity and K0, whatever the width; docs/dem.md); random = uniform in the region (the default until session 14)"),  // speed (#19 item 6)
      B("stages.settle.enabled", "true", "settle under gravity and buoyancy"),
      F("stages.settle.tolerance", "-", 1e-8, 0.5, "1e-3", "mean |unbalanced force| / mean |contact force| to stop"),
      F("stages.settle.t_max_s", "s", 0, 1e4, "10", "time cap (reaching it is an error)"),
      F("stages.settle.local_damping", "-", 0, 1, "0.7", "local non-viscous damping coefficient"),
      B("stages.settle.iwan_equilibrium", "true", "with effective-stress laws, after settling, switch the effective-stress laws on drained (u = 0) and settle again under the Iwan shear, then store F_b0 and zero the energies (docs/effective-stress.md §9)"),
      F("stages.settle.iwan_min_time_s", "s", 0, 1e4, "0.5", "the Iwan equilibrium runs at least this long (the switch to the softer Iwan shear needs time to relax)"),
      F("stages.settle.iwan_t_max_s", "s", 0, 1e4, "10", "time cap of the Iwan equilibrium (reaching it is an error)"),
      F("stages.settle.iwan_tolerance", "-", 1e-9, 0.5, "= stages.settle.tolerance", "unbalanced-force ratio that ends the Iwan equilibrium; 1e-6 gives a quiet start where the section reaches it (at 1e-3 a settled section is not at rest for the pore-pressure law: docs/effective-stress.md §10.2)"),
      F("stages.settle.iwan_rest_speed_m_per_s", "m/s", 1e-12, 1, "none (no rest test)", "the rest test after the Iwan equilibrium reaches its tolerance: held on drained at stages.shake.local_damping until the largest speed of a disc the shake leaves free (the rough base apart) has stayed at most this for stages.settle.iwan_rest_time_s (the mean ratio does not see a slope of a few discs that still slides: docs/effective-stress.md §10.2)"),
      F("stages.settle.iwan_rest_time_s", "s", 0, 1e4, "1", "how long the largest free-disc speed stays at most stages.settle.iwan_rest_speed_m_per_s to end the rest test"),
      B("stages.shake.enabled", "true", "shake the base"),
      F("stages.shake.duration_s", "s", 0, 1e4, "motion length", "shaking time"),
      F("stages.shake.local_damping", "-", 0, 1, "0", "local damping while shaking"),
      S("stages.shake.rough_base", "fixed", {"none", "fixed", "bonded"}, "lowest disc layer fixed to the base"),
      // motion
      S("motion.kind", "sine", {"sine", "file"}, "base motion: a sine or a recorded accelerogram"),
      F("motion.amplitude_m_per_s2", "m/s²", 0, 1e5, "1.0", "sine: acceleration amplitude", 0, 30, "given in gal?"),
      F("motion.frequency_Hz", "Hz", 0, 1000, "1.0", "sine: frequency"),
      F("motion.cycles", "-", 0, 1e6, "none", "sine: number of cycles (default: the shake duration)"),
      S("motion.file", "", {}, "file: accelerogram (relative to the case folder or ${RYUDO_SHARED}/...)"),
      S("motion.format", "auto", {"auto", "at2", "eqsig", "deepsoil", "csv", "fixed"}, "file format"),
      S("motion.units", "auto", {"auto", "m/s2", "gal", "g"}, "units of the values in the file"),
      F("motion.window_s", "s", 0, 1e5, "25", "length of the window taken (0 = whole record)"),
      F("motion.window_start_s", "s", -1, 1e5, "-1", "window start (−1 = the window of maximum Arias intensity)"),
      F("motion.scale_to_pga_m_per_s2", "m/s²", 0, 1e5, "0", "scale to this peak (0 = no scaling)", 0, 30, "given in gal?"),
      F("motion.scale", "-", 0, 1e3, "1", "scale factor (when no target peak)"),
      I("motion.polarity", -1, 1, "1", "+1 as recorded (positive toward +x, the land side), −1 flipped"),
      S("motion.baseline", "cubic", {"cubic", "none"}, "baseline correction"),
      B("motion.stand_in", "false", "the record stands in for the paper's (flagged in the results)"),
      S("motion.stand_in_for", "", {}, "what the record stands in for"),
      // piles.* (Euler–Bernoulli beams on a polyline, carrying proxy discs in the soil)
      A("piles.*.axis", KeyType::PointArray, "m", "", "pile axis polyline [[x, y], ...] from the head down"),
      F("piles.*.proxy_radius_m", "m", 0, 10, "", "radius of the proxy discs on the axis", 1e-3, 3, "given in cm?"),
      F("piles.*.E_Pa", "Pa", 0, 1e13, "2.06e11", "elastic modulus of the pile", 1e8, 1e12, mpa),
      F("piles.*.I_m4_per_m", "m⁴/m", 0, 10, "", "second moment of area per metre of wall"),
      F("piles.*.A_m2_per_m", "m²/m", 0, 100, "", "cross-section area per metre of wall"),
      F("piles.*.Z_m3_per_m", "m³/m", 0, 100, "", "section modulus per metre of wall (steel check)"),
      F("piles.*.D_m", "m", 0, 20, "", "steel pipe: outer diameter (with t_m and spacing_m instead of I, A, Z)", 0.05, 5, "given in cm?"),
      F("piles.*.t_m", "m", 0, 1, "", "steel pipe: wall thickness", 1e-3, 0.2, "given in mm?"),
      F("piles.*.spacing_m", "m", 0, 100, "", "steel pipe: centre-to-centre spacing along the dike"),
      F("piles.*.density_kg_per_m3", "kg/m³", 0, 1e5, "7850", "density of the pile material"),
      S("piles.*.grade", "SKY400", {"SKY400", "SKY490", "SKK400", "SKK490", "SY295"}, "steel grade for the stress check (SY295: steel sheet piles)"),
      I("piles.*.elements", 1, 100000, "0", "beam elements (0 = one per proxy disc)"),
      S("piles.*.head", "free", {"free", "fixed"}, "head rotation"),
      S("piles.*.tip", "free", {"free", "pinned", "fixed"}, "tip support"),
      F("piles.*.head_load_N_per_m", "N/m", -1e12, 1e12, "0", "horizontal head load (+x), per metre of wall"),
      // (no piles.*.load_height_m: the head load acts at the head node, the axis's first point, so its height
      // above the ground is set by the axis and the settled surface, reported as pile_ground_below_head_m)
      F("piles.*.trench_fill_radius", "-", 0, 1.167, "0.3", "smallest disc radius / R̄ that fills the slot left by the discs absorbed at install (0: no fill)"),
      S("piles.*.install", "slot", {"slot", "packed"}, "slot: the proxies are placed in the settled soil, the discs overlapping them absorbed and the slot filled (trench_fill_radius); packed: the proxies are fixed discs while the soil is packed and settled around them (docs/piles.md)"),
      F("piles.*.interface_friction_deg", "deg", 0, 89, "= soil friction", "friction angle of the soil–pile contacts (the proxies'; on every pile of a case or on none, the same); 0: a smooth pile face"),
      // stages.load: a quasi-static head load (the single-pile case)
      B("stages.load.enabled", "false", "apply the pile head loads slowly and hold them to equilibrium"),
      F("stages.load.ramp_s", "s", 0, 1e4, "1.0", "time to ramp the head load from 0 to its value"),
      F("stages.load.t_max_s", "s", 0, 1e4, "10", "time cap of the hold (reaching it is an error)"),
      F("stages.load.tolerance", "-", 1e-8, 0.5, "1e-3", "unbalanced ratio to stop the hold"),
      F("stages.load.local_damping", "-", 0, 1, "0.7", "local damping while loading"),
      // modifiers.*: region modifiers (stiffness scaling, bonding, improved ground)
      S("modifiers.*.kind", "", {"scale_stiffness", "bond", "improve"}, "what the modifier does (improve: the settled discs inside a polygon take an improved material, bonded; coupling/improve.cpp)", true),
      S("modifiers.*.group", "", {}, "gmsh physical surface it applies to (or use pile/band keys; improve: or polygon)"),
      A("modifiers.*.polygon", KeyType::PointArray, "m", "none", "improve: the zone as a polygon [[x, y], ...] (at least 3 points, not self-intersecting, inside the model's bounding box); or group"),
      S("modifiers.*.material", "", {}, "improve: the [materials.NAME] the discs inside take (a material with group = \"\": no packing region of its own)"),
      F("modifiers.*.area_ratio", "-", 0, 1, "1 (the whole zone)", "improve: the improved share of the zone's area, in (0, 1]; below 1 with pattern = \"walls\""),
      S("modifiers.*.pattern", "the whole zone", {"walls"}, "improve, area_ratio < 1: \"walls\": vertical walls over the zone's x extent, n = the integer nearest area_ratio × zone width / wall_width_m, each area_ratio × zone width / n wide, one centred in each of n equal bays (docs/sweep.md)"),
      F("modifiers.*.wall_width_m", "m", 0, 1e4, "none", "improve, pattern = \"walls\": the walls' width (adjusted to fit n walls exactly); walls and the gaps between them at least 2 disc diameters (4 radius_m)"),
      B("modifiers.*.enabled", "on", "false: the modifier does nothing (a sweep variant switches a zone off; the case's other keys stay, so the rows still branch from one settled state)"),
      S("modifiers.*.pile", "", {}, "the pile whose axis the band surrounds"),
      F("modifiers.*.band_m", "m", 0, 1e3, "", "half-width of the band around the pile axis (centre distance)"),
      F("modifiers.*.depth_m", "m", 0, 1e4, "", "band depth below the pile head (default: the pile length)"),
      F("modifiers.*.factor", "-", 0, 1e6, "1", "scale_stiffness: factor on K_n and K_s"),
      F("modifiers.*.bond_tensile_Pa", "Pa", 0, 1e300, "unbreakable", "bond, improve: tensile strength", 0, 1e300, kpa),
      F("modifiers.*.bond_shear_Pa", "Pa", 0, 1e300, "unbreakable", "bond, improve: shear strength", 0, 1e300, kpa),
      F("modifiers.*.bond_kn_N_per_m", "N/m", 0, 1e14, "= material kn", "bond, improve: normal stiffness (improve: the improved material's kn)", 1e4, 1e12, "given in MN/m?"),
      F("modifiers.*.bond_ks_N_per_m", "N/m", 0, 1e14, "= bond kn", "bond, improve: shear stiffness", 1e4, 1e12, "given in MN/m?"),
      B("modifiers.*.include_pile", "true", "bond: also bond the soil discs touching the pile proxies; improve: bond the zone's discs to the proxies of a pile whose proxy centres lie in the zone's improved part (the treated soil grips the pile)"),
      S("modifiers.*.pile_bond", "parallel", {"parallel", "pinned", "normal"}, "bond: soil–proxy bonds as parallel bonds (with a bond moment from the relative rotation), pinned (normal and shear force only) or normal (normal force only: a smooth tie)"),
      // outputs
      F("outputs.vtu_interval_s", "s", 0, 1e6, "1.0", "interval of particle snapshots (0 = stage ends only)"),
      F("outputs.history_interval_s", "s", 0, 1e6, "0.01", "interval of history.csv rows"),
      A("outputs.crest", KeyType::FloatArray, "m", "none", "crest window [x_min, x_max] for the crest settlement"),
      F("outputs.H_m", "m", 0, 1e3, "none", "embankment height H (settlement/H, Table 4)"),
      F("outputs.checkpoint_interval_s", "s", 0, 1e6, "0", "checkpoint every this much simulated time (0 = stage ends)"),
      B("outputs.slip", "true", "circular slip at the end of a dike run (crest and H given): Fs(kh), Fs(du) in summary.json"),
      S("outputs.slip_method", "fellenius", {"fellenius", "bishop"}, "circular-slip method of the end-of-run slip block"),
      F("outputs.slip_kh", "-", 0, 1, "0.18", "horizontal seismic coefficient of the end-of-run Fs(kh)"),
      // ground: the calibration the materials run on (docs/case-format.md, The ground-calibration file)
      S("ground.file", "", {}, "ground-calibration file (relative to the case folder or ${RYUDO_SHARED}/...), written by `ryudo calibrate --case` (or by hand): per material and radius the contact parameters it sets, which replace the case's (a --set of one replaces the calibration's, and that material then runs uncalibrated); \"\" (--set ground.file=) names none: every material on the case's own parameters"),
      B("ground.required", "false", "refuse the run, before any work, when a material has no calibration for the radius it runs at (false: run.log, `ryudo info` and summary.json's ground_calibrated.<material> name it)"),
  };
}
}  // namespace

const std::vector<KeySpec>& case_schema() {
  static const std::vector<KeySpec> s = [] {
    auto v = build();
    for (auto& k : v)
      if (k.path == "piles.*.axis" || k.path == "piles.*.proxy_radius_m") k.required = true;
    return v;
  }();
  return s;
}

}  // namespace ryudo::io
