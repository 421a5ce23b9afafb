// ryudo verify ground (issue #20 item 6; docs/effective-stress.md §10.3, §10.11): for each layer of a case (every material of
// the case folder's ground.toml, on its calibrated contacts; RYUDO_VERIFY_GROUND_LAYERS to choose), a settled column of its
// discs (the material's contacts with its `iwan_dry` twin: the skeleton as waves see it, no pore pressure), submerged when the
// layer lies below the case's water table (layer_water) and dry above it, on a rigid rough base, periodic in x
// (geometry.periodic_x; frictionless rigid side walls with RYUDO_VERIFY_GROUND_PERIODIC=0), shaken by a small broadband
// motion. Rows per column width: the first resonance of the surface/base transfer function (H1, Welch) against the first mode
// of a 1-D shear beam with the G(z) the law implies at the column's stresses, G(z) = G_Pa · σ'v(z)/σ_ini (the contact's
// tributary area A_c = F^n/σ_ini makes the contact stiffness, hence the assembly's G, proportional to the local stress;
// σ'v(z) = γ' z), tolerance 10 %, and against the beam of the element test's G(σ') profile; σ'v(z) in bands (the mean over
// the column seeds) against γ' z (5 %); the frequency resolution; the two widths against each other (lateral boundaries).
// Those natural columns span σ'v 0–γ'H, far below a layer's σ_ini, where the assembly's G does not follow the law's G ∝ σ'
// (docs §10.11), so since session 12 the default (RYUDO_VERIFY_GROUND_MODE=surcharge; "natural" or "both" for the rows above)
// is the surcharged column: the calibration's own element with its platen turned into a massless surcharge, σ'v = σ_ini ± γ'H/2,
// free top, shaken at its base; σ'v at mid-height against σ_ini and per band against the statics (5 %), two widths
// (docs/effective-stress.md §10.12). Since session 13 its G check is the in-situ G of the mode shape at f1 (each band's complex
// transfer: between neighbouring bands the inertia above over the strain) over the interior bands, against G_Pa (10 %), with
// the method's check (the shear beam of the measured G(z) gives f1 back, 10 %); f1 against Vs/4H is INFO: the fixed base
// discs make the lowest interval 3–4 × stiffer than the interior and the cantilever's strain is largest there (§10.14).
// Every specimen packs on the fabric of the entry it checks (its pack_placement, absent: random; an uncalibrated layer: the
// case's stages.pack.placement; session 20, docs/effective-stress.md §10.27): the entry's G was measured on that fabric.
#include <fmt/format.h>

#include <cmath>
#include <complex>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <algorithm>
#include <optional>
#include <tuple>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "coupling/pipeline.hpp"
#include "coupling/simple_shear.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"
#include "io/case.hpp"
#include "io/specimen.hpp"
#include "verification/ground/ground_column.hpp"
#include "verification/ground/layer_water.hpp"
#include "io/ground.hpp"
#include "verification/report.hpp"

namespace ryudo::verification::ground {
namespace {

constexpr double kGammaW = 9.81e3;  // the DEM's buoyancy (γ_w = ρ_w g, ρ_w = 1000, g = 9.81)

struct Layer {
  std::string case_file, name;
  // the layer's contacts: the case's [materials.<name>] with its ground-file entry's contact parameters on top (calibrated), as
  // the column's --set overrides and in `lm` (the element)
  io::LayerMaterial lm;
  std::vector<std::string> overrides;
  bool calibrated = false;
  double G_achieved = 0, G_achieved_se = 0;  // the calibration's seed-mean G on its element and its standard error
  bool submerged = true;    // the layer lies below the case's water table (layer_water): the column is buoyant, else dry
  double gamma_eff = 0;     // the column's σ'v per depth [N/m³]: γ_t, less γ_w when submerged
  double height = 6.0;
  bool periodic = true;  // geometry.periodic_x: no side walls (RYUDO_VERIFY_GROUND_PERIODIC=0: the rigid-walled box as before)
  // periodic widths of the columns: 24 and 48 m (a 12 m period, 2H, stiffens a column without rolling resistance: calibrated
  // No.2 and No.5, μ_r 0, read 21 % and 17 % above 24 m; No.2 at 24 vs 48 m: 1.3 %, se 7.2 %; docs/effective-stress.md §10.11)
  std::vector<double> widths = {24.0, 48.0};
  std::string rolling = "static_kt";  // run.rolling_stiffness of the columns and the element (RYUDO_VERIFY_GROUND_ROLLING)
  // how the element specimens are prepared (RYUDO_VERIFY_GROUND_ELEMENT_PREP): "column" (cut from a settled periodic column
  // prepared as the columns are, SimpleShearSpec::preparation; docs/effective-stress.md §10.8) or "servo" (as before)
  std::string element_prep = "column";
  // packing seeds of each column (RYUDO_VERIFY_GROUND_COLUMN_SEEDS): f1 and f2 are their means (one column's f1 scatters
  // by sd 7.8 % over seeds 1–5, docs/effective-stress.md §10.8); the other rows are seed 1's
  int column_seeds = 3;
  double duration = 30.0, rms = 0.05, f_lo = 0.5, f_hi = 20.0, segment = 8.0;
  // which columns (RYUDO_VERIFY_GROUND_MODE): "surcharge" (the default: the calibration's element with its platen as a
  // massless surcharge, against Vs/4H; the only row that checks a calibrated G_Pa at the layer's stress), "natural" (the
  // settled columns under their own weight against the law's and the element's G(z) profiles, as before) or "both"
  std::string mode = "surcharge";
  double surcharge_height = 6.0;     // the calibration's element height (calibrate --case)
  double surcharge_duration = 20.0;  // RYUDO_VERIFY_GROUND_DURATION_S sets both records
  double surcharge_segment = 4.0;    // df ≈ 0.24 Hz: ≤ 3.5 % of the layers' Vs/4H (7–12 Hz at 6 m)
  double surcharge_f_hi = 40.0;      // the motion band and the peak search: above f2 ≈ 3 f1 of the stiffest layer
  bool surcharge_element = false;    // RYUDO_VERIFY_GROUND_SURCHARGE_ELEMENT=1: the element's G on each specimen too (≈ 2x)
  // the element's small cycles on each surcharged specimen (RYUDO_VERIFY_GROUND_ELEMENT_CYCLES="2e-5@0.125,2e-6@0.125,…":
  // amplitude@frequency in Hz; the first is the paired ratio's): the strain amplitude and the rate against the column's
  std::vector<std::pair<double, double>> element_cycles = {{2e-5, 0.125}};
  // the fabric of every specimen (the surcharged column, the natural columns, the element test): how the discs are placed
  // before they settle (coupling::SimpleShearSpec::pack_placement, the cases' stages.pack.placement). A calibrated layer's:
  // its entry's pack_placement (absent: random, the fabric of every entry written before the key), so the column is the
  // element the entry was measured on; an uncalibrated layer's: the case's stages.pack.placement (the fabric it runs on)
  std::string pack_placement = "stratified";
};

struct ColumnResult {
  double f1 = 0, f2 = 0, df = 0, width = 0, sim_s = 0;
  int segments = 0, discs = 0;
  std::vector<dem::StressBand> bands;
  std::vector<double> overburden;  // per band: the buoyant weight of the discs above the band's middle, per unit width [Pa]
  double y_surface = 0, y_base = 0, gamma_eff = 0, n_achieved = 0;
  double coordination = 0;  // 2 × disc–disc contacts / discs at the start of the shake (the fabric, §10.5)
  double y_fixed = 0;       // the mean centre height of the discs fixed to the base (the rough base's shear level)
};

// the layer's [materials.<name>] with its `iwan_dry` twin (the skeleton: no pore pressure), read by io
io::LayerMaterial layer_material(const Layer& L) { return io::read_layer_material(L.case_file, L.name, "box", "iwan_dry"); }

ColumnResult run_column(const Layer& L, double W, const std::filesystem::path& out, Report& rep, int seed) {
  const io::LayerMaterial& lm = L.lm;
  const std::string& mat = lm.toml;
  const double gt = lm.unit_weight_N_per_m3.value_or(0.0);
  const double dt_m = 0.005;
  const auto acc = broadband_motion(L.f_lo, L.f_hi, L.rms, dt_m, L.duration, 1);
  std::string mot = fmt::format("# units = m/s2\n# dt = {}\n", dt_m);
  for (double a : acc) mot += fmt::format("{:.8e}\n", a);
  std::filesystem::create_directories(out);
  const auto mfile = out / "broadband.csv";
  write_file_atomic(mfile, mot);
  const std::string name = fmt::format("column_{}_W{:g}{}", L.name, W, seed == 1 ? std::string() : fmt::format("_s{}", seed));
  // submerged to its surface when the layer lies below the case's water table, else dry (no water table)
  const std::string water = L.submerged ? fmt::format("water_level_m = {}\n", L.height) : std::string();
  const std::string text = fmt::format(R"(schema = 1
[run]
name = "{}"
seed = {}
rolling_stiffness = "{}"
[geometry]
kind = "box"
width_m = {}
height_m = {}
{}periodic_x = {}
[materials.{}]
{}
[stages.pack]
placement = "{}"
[stages.settle]
tolerance = 1e-3
t_max_s = 30.0
[stages.shake]
rough_base = "fixed"
local_damping = 0.0
duration_s = {}
[motion]
kind = "file"
file = "{}"
format = "csv"
units = "m/s2"
window_s = 0.0
baseline = "none"
[outputs]
vtu_interval_s = 0.0
history_interval_s = 0.05
)",
                                       name, seed, L.rolling, W, L.height, water,
                                       L.periodic ? "true" : "false", L.name, mat, L.pack_placement, L.duration,
                                       std::filesystem::absolute(mfile).string());
  const auto cfile = out / (name + ".toml");
  write_file_atomic(cfile, text);
  std::vector<std::string> ov = L.overrides;
  ov.push_back("outputs.vtu_interval_s=1000");
  const auto cs = io::CaseFile::load(cfile, ov);
  coupling::RunOptions o;
  o.out_root = out;
  o.threads = 1;
  ColumnResult r;
  r.width = W;
  std::vector<int> top;
  std::vector<double> vin, vout;
  long k = 0, every = 1;
  double R = 0;
  o.test_shake_hook = [&](dem::Model& m) {
    if (k == 0) {
      every = std::max(1L, std::lround(0.002 / m.dt()));
      double ytop = -1e300, ybot = 1e300, area = 0, mass_w = 0;
      for (std::size_t s = 0; s < m.size(); ++s) {
        ytop = std::max(ytop, m.y()[s] + m.radius()[s]);
        ybot = std::min(ybot, m.y()[s] - m.radius()[s]);
        R += m.radius()[s];
        area += M_PI * m.radius()[s] * m.radius()[s];
        mass_w += m.mass()[s] * m.gravity_scale()[s];
      }
      R /= m.size();
      for (std::size_t s = 0; s < m.size(); ++s)
        if (!(m.flags()[s] & dem::kFixed) && m.y()[s] + m.radius()[s] >= ytop - 2 * R) top.push_back(m.id(s));
      // the surface: the mean top of the highest disc in bins of 4R across the column
      const int nb = std::max(1, static_cast<int>(W / (4 * R)));
      std::vector<double> hi(nb, -1e300);
      for (std::size_t s = 0; s < m.size(); ++s) {
        const int b = std::clamp(static_cast<int>(m.x()[s] / W * nb), 0, nb - 1);
        hi[b] = std::max(hi[b], m.y()[s] + m.radius()[s]);
      }
      double ys = 0;
      for (double h : hi) ys += h;
      r.y_surface = ys / nb;
      r.y_base = ybot;
      double yf = 0;
      int nf = 0;
      for (std::size_t s = 0; s < m.size(); ++s)
        if (m.flags()[s] & dem::kFixed) yf += m.y()[s], ++nf;
      r.y_fixed = nf ? yf / nf : ybot;
      r.discs = static_cast<int>(m.size());
      std::size_t cc = 0;
      for (const auto& c : m.contacts())
        if (c.id_j >= 0) ++cc;
      r.coordination = 2.0 * cc / m.size();
      r.n_achieved = 1.0 - area / (W * (r.y_surface - r.y_base));
      r.gamma_eff = 9.81 * mass_w / (W * (r.y_surface - r.y_base));  // the discs' own (buoyant) weight per volume
      r.bands = dem::stress_profile(m, 1.5, 2 * R, W - 2 * R, ybot, r.y_surface);
      for (const auto& b : r.bands) {
        double w = 0;
        for (std::size_t s = 0; s < m.size(); ++s)
          if (m.y()[s] > b.y_mid) w += m.mass()[s] * m.gravity_scale()[s] * 9.81;
        r.overburden.push_back(w / W);
      }
    }
    if (k++ % every == 0) {
      double a = 0, b = 0;
      int na = 0;
      for (std::size_t s = 0; s < m.size(); ++s)
        if (m.flags()[s] & dem::kFixed) { a += m.vx()[s]; ++na; }
      for (int id : top) b += m.vx()[m.slot(id)];
      vin.push_back(na ? a / na : 0.0);
      vout.push_back(top.empty() ? 0.0 : b / top.size());
    }
  };
  coupling::run_case(cs, o);
  const double dts = every * 1.0;  // in steps
  (void)dts;
  // the sample interval: `every` steps of the shake's dt (read back from the summary: dt_shake_s)
  double dt = 0;
  {
    const std::string js = [&] {
      std::ifstream f(out / name / "summary.json");
      std::stringstream ss;
      ss << f.rdbuf();
      return ss.str();
    }();
    const auto i = js.find("\"dt_shake_s\"");
    if (i != std::string::npos) dt = std::stod(js.substr(js.find(':', i) + 1));
  }
  const auto sp = transfer_function(vin, vout, every * dt, L.segment);
  r.df = sp.df;
  r.segments = sp.segments;
  r.f1 = peak_frequency(sp, L.f_lo, L.f_hi);
  r.f2 = peak_frequency(sp, 1.6 * r.f1, std::min(L.f_hi, 4.0 * r.f1));
  r.sim_s = L.duration;
  std::string csv = "f_Hz,H\n";
  for (std::size_t i = 0; i < sp.f.size(); ++i) csv += fmt::format("{:.5f},{:.6e}\n", sp.f[i], sp.H[i]);
  write_file_atomic(out / (name + "_transfer.csv"), csv);
  (void)gt;
  (void)rep;
  return r;
}

// The surcharged column (issue #20 item 6: the reference at the layer's stress). The calibration's own element (the same
// coupling::layer_element_spec, cut "column" preparation, 6 m high, the same seed and fabric: the specimen `calibrate --case` measured G
// and τ_peak on, with its σ'v at mid-height brought to σ_ini by the platen), then the platen becomes a surcharge without mass:
// its lowest layer of discs (the specimen's top) is freed and each of those discs carries an equal share of the load the
// platen put on the specimen as extra weight (its gravity scale: the force, not the mass, grows), and the discs above the cut
// are moved out of reach (to a sparse lattice far above: no contact, their contact histories left alone; removing them
// would clear every contact's history). After a damped hold to rest the base layer is shaken by the broadband motion (no
// local damping, as the columns' shake). So the column stands at σ'v = σ_ini ± γ'H/2 over its depth with a free top and its
// own mass only, and the first mode of a uniform shear beam, Vs/4H with Vs = √(G_Pa/ρ_t), is its reference.
struct SurchargeResult {
  double f1 = 0, f2 = 0, df = 0, H = 0, q = 0, sigma_mid = 0, hold_ratio = 0, hold_s = 0, G_element = 0;
  double sigma_mid_built = 0, sigma_v_reading = 0, platen_force = 0;
  double sigma_mid_contacts = 0, gamma_rms = 0;  // after the hold: σ'v of the contacts in a 2 m band at mid-height  // the element as built: σ'v in a 1 m band at mid-height; the servo's σ_v
  // the element's small cycles on a copy of the specimen, one per L.element_cycles: band-median interior G, platen secant
  std::vector<double> G_element_median, G_element_secant;
  // the mode shape at f1 (the in-situ G without a height convention): the free discs in bands of equal height from the fixed
  // base discs' mean centre to the surface, each band's mass-weighted mean v_x against the base velocity (transfer_at f1);
  // between two neighbouring bands' mass centres (the base's: y_fixed) the shear force is the inertia of the bands above,
  // ω² Σ m_k u_k, and the strain Δu/Δy, so G = Re(ω² Σ_{above} m_k H_k Δy / (W ΔH)) (H: the complex transfer at f1)
  std::vector<double> mode_y_lo, mode_y_hi, mode_G, mode_gamma_rms;  // per interface, base upwards
  double mode_G_series = 0, mode_G_interior = 0;  // Σ Δy / Σ (Δy / G) over every interface; over all but the lowest and highest
  // the first mode of the shear beam with that measured G(z) (each interface's G from its lower centre to its upper; the
  // highest interface's above it to the surface) and the bands' own mass per height: it should give f1 back (the method's
  // check); the same with the lowest interface's G set to the interior's (what the stiff base layer adds to f1)
  double mode_beam_f1 = 0, mode_beam_f1_soft_base = 0;
  int segments = 0, discs = 0, top = 0;
  double y_surface = 0, y_fixed = 0;
  std::vector<dem::StressBand> bands;
  std::vector<double> weight_above;  // per band: the surcharge plus the free discs' (buoyant) weight above its middle [Pa]
};

SurchargeResult run_surcharge(const Layer& L, double W, int seed, const std::filesystem::path& out, bool with_element) {
  coupling::SimpleShearSpec sp =
      coupling::layer_element_spec(L.lm, L.case_file + " [materials." + L.name + "] (surcharged column)", L.lm.sigma_ini_Pa.value_or(0.0),
                                   "column", L.surcharge_height, W);
  sp.submerged = L.submerged;
  sp.rolling_stiffness = L.rolling;
  sp.pack_placement = L.pack_placement;  // the entry's fabric (Layer::pack_placement)
  sp.seed = static_cast<std::uint64_t>(seed);
  coupling::Specimen S = coupling::build_specimen(sp);
  SurchargeResult r;
  if (with_element) {  // the element's own G on this very specimen (a copy: the test below starts from the same state)
    for (const auto& [amp, hz] : L.element_cycles) {
      coupling::Specimen E = S;
      const auto sc = coupling::run_small_cycles(E, amp, 3, hz);
      r.G_element_median.push_back(sc.G_interior_median_Pa);
      r.G_element_secant.push_back(sc.G_secant_Pa);
    }
    r.G_element = r.G_element_median.front();
  }
  dem::Model& m = S.model;
  const double gb = S.body_force, R = sp.radius;
  {  // σ'v at the element's mid-height as built, from the contacts (a 2 m band about it), and S.sigma_v_now() (the servo's reading)
    const double ym = 0.5 * (S.y_base + S.y_platen0 + m.wall_group_displacement(1).y);
    const auto b = dem::stress_profile(m, 2.0, 2 * R, W - 2 * R, ym - 1.0, ym + 1.0);
    r.sigma_mid_built = b.empty() ? 0.0 : b[0].syy;
    r.sigma_v_reading = S.sigma_v_now();
  }
  // the platen's lowest layer: the platen discs that lay at or below the cut (cut_column: ymin + height) when it was made;
  // the platen has moved by its group's displacement since
  double ymin = 1e300;
  for (std::size_t s = 0; s < m.size(); ++s) ymin = std::min(ymin, m.y()[s] - m.radius()[s]);
  const double y_cut = ymin + sp.height, dy1 = m.wall_group_displacement(1).y;
  std::vector<int> layer, block;
  double f_up = 0, w_layer = 0;
  for (int id : S.platen) {
    const std::size_t s = m.slot(id);
    f_up += m.unbalanced_fy()[s] + m.mass()[s] * m.gravity_scale()[s] * gb;  // the contact force on the platen (its weight out)
    if (m.y()[s] - dy1 <= y_cut) {
      layer.push_back(id);
      w_layer += m.mass()[s] * m.gravity_scale()[s] * gb;
    } else {
      block.push_back(id);
    }
  }
  // the load the layer's discs carry in all: what puts σ'v at the specimen's mid-height (between the base layer's and the
  // platen layer's centres, as the element's σ_v) at σ_ini by the statics, with the free discs' weight above it; not the
  // platen's contact force f_up, which the element's servo sets (a row reports both)
  const double y_mid = 0.5 * (S.y_base + S.y_platen0 + dy1);
  double w_free_mid = 0;
  for (std::size_t s = 0; s < m.size(); ++s)
    if (!(m.flags()[s] & dem::kFixed) && m.y()[s] > y_mid) w_free_mid += m.mass()[s] * m.gravity_scale()[s] * gb;
  const double load = L.lm.sigma_ini_Pa.value_or(0.0) * W - w_free_mid;
  r.platen_force = f_up / W;
  if (layer.size() < 3 || !(load > w_layer))
    throw InputError(sp.source, "surcharge", fmt::format("platen layer of {} discs: σ_ini needs {:.4g} N/m on them, their own weight is {:.4g} N/m",
                                                         layer.size(), load, w_layer),
                     "a specimen whose own weight above mid-height is below σ_ini");
  r.q = (load - w_layer) / W;  // the surcharge on the layer, per width
  const double extra = (load - w_layer) / layer.size();
  for (int id : layer) {
    const std::size_t s = m.slot(id);
    m.set_disc_flags(id, 0);
    m.set_disc_velocity(id, {0.0, 0.0}, 0.0);
    m.set_gravity_scale(id, m.gravity_scale()[s] + extra / (m.mass()[s] * gb));
  }
  // the discs above the cut: a lattice 1 m apart (R_max < 0.5 m: no contact) from 10 m above the top wall, still following
  // the platen's group (held)
  double ytop = -1e300;
  for (std::size_t s = 0; s < m.size(); ++s) ytop = std::max(ytop, m.y()[s] + m.radius()[s]);
  const int per_row = std::max(1, static_cast<int>(W / 1.0));
  m.set_wall_group_velocity(1, {0.0, 0.0});
  for (std::size_t k = 0; k < block.size(); ++k)
    m.set_disc_position(block[k], {0.5 + static_cast<double>(k % per_row), ytop + 10.0 + static_cast<double>(k / per_row)});
  // held to rest under the surcharge (the consolidation's damping), F_b0 kept (the element's)
  m.set_local_damping(sp.damping_consolidation);
  const double dt = m.dt();
  const long cap = static_cast<long>(10.0 / dt), chunk = std::max(1L, static_cast<long>(0.05 / dt));
  long k = 0;
  for (; k < cap; k += chunk) {
    m.step(chunk);
    if (k * dt >= 0.5 && m.unbalanced_ratio() < 1e-3) break;
  }
  r.hold_s = k * dt;
  r.hold_ratio = m.unbalanced_ratio();
  // the free top and the fixed base
  double yf = 0;
  int nf = 0;
  std::vector<char> is_block(m.size(), 0);
  for (int id : block) is_block[m.slot(id)] = 1;
  const int nb = std::max(1, static_cast<int>(W / (4 * R)));
  std::vector<double> hi(nb, -1e300);
  int nd = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (is_block[s]) continue;
    ++nd;
    if (m.flags()[s] & dem::kFixed) {
      yf += m.y()[s];
      ++nf;
      continue;
    }
    const double xw = m.x()[s] - std::floor(m.x()[s] / W) * W;
    const int b = std::clamp(static_cast<int>(xw / W * nb), 0, nb - 1);
    hi[b] = std::max(hi[b], m.y()[s] + m.radius()[s]);
  }
  double ys = 0;
  for (double h : hi) ys += h;
  r.y_surface = ys / nb;
  r.y_fixed = nf ? yf / nf : ymin;
  r.H = r.y_surface - r.y_fixed;
  r.discs = nd;
  r.top = static_cast<int>(layer.size());
  r.bands = dem::stress_profile(m, 1.0, 2 * R, W - 2 * R, ymin, r.y_surface);
  for (const auto& b : r.bands) {
    double w = 0;
    for (std::size_t s = 0; s < m.size(); ++s)
      if (!is_block[s] && !(m.flags()[s] & dem::kFixed) && m.y()[s] > b.y_mid) w += m.mass()[s] * m.gravity_scale()[s] * gb;
    r.weight_above.push_back(w / W);
  }
  {  // σ'v at the specimen's mid-height (between the base and platen layers' centres, as the element's) from the statics
    const double ymid = y_mid;
    double w = 0;
    for (std::size_t s = 0; s < m.size(); ++s)
      if (!is_block[s] && !(m.flags()[s] & dem::kFixed) && m.y()[s] > ymid) w += m.mass()[s] * m.gravity_scale()[s] * gb;
    r.sigma_mid = w / W;
    const auto bm = dem::stress_profile(m, 2.0, 2 * R, W - 2 * R, ymid - 1.0, ymid + 1.0);
    r.sigma_mid_contacts = bm.empty() ? 0.0 : bm[0].syy;
  }
  // the mode-shape bands: the free discs (not the moved block) by height above the fixed base discs' mean centre
  const int nmb = std::max(4, static_cast<int>(std::lround(r.H / (3.0 * R))));
  std::vector<int> band_of(m.size() + block.size() + 16, -2);  // by disc id: −2 none (block), −1 fixed base, else the band
  std::vector<double> mb(nmb, 0.0), myb(nmb, 0.0);
  for (std::size_t s = 0; s < m.size(); ++s) {
    if (is_block[s]) continue;
    const int id = m.id(s);
    if (id < 0) continue;
    if (static_cast<std::size_t>(id) >= band_of.size()) band_of.resize(id + 1, -2);
    if (m.flags()[s] & dem::kFixed) {
      band_of[id] = -1;
      continue;
    }
    const int b = std::clamp(static_cast<int>((m.y()[s] - r.y_fixed) / r.H * nmb), 0, nmb - 1);
    band_of[id] = b;
    mb[b] += m.mass()[s];
    myb[b] += m.mass()[s] * m.y()[s];
  }
  std::vector<std::vector<double>> vband(nmb);
  std::vector<double> pb(nmb, 0.0);  // each sample's band momenta (reused: no allocation in the time loop)
  // the shake: the base layer (and the base wall, group 0) follows the base velocity, the integral of the broadband motion
  const double f_hi = L.surcharge_f_hi, dtm = 0.0025;
  const auto acc = broadband_motion(L.f_lo, f_hi, L.rms, dtm, L.surcharge_duration, 1);
  std::vector<double> vb(acc.size() + 1, 0.0);
  for (std::size_t i = 0; i < acc.size(); ++i) vb[i + 1] = vb[i] + 0.5 * dtm * (acc[i] + acc[std::min(i + 1, acc.size() - 1)]);
  m.set_local_damping(0.0);
  // every ≥ 0.002 s (ceil): a segment of a power of two samples ≥ segment_s is then at most (1 + dt/0.002) × its power of two
  const long every = std::max(1L, static_cast<long>(std::ceil(0.002 / dt - 1e-9)));
  const double t0 = m.time();
  std::vector<double> vin, vout;
  double vrel2 = 0;
  long nrel = 0;
  const long n = static_cast<long>(L.surcharge_duration / dt);
  for (long j = 0; j < n; ++j) {
    const double t = (j + 0.5) * dt;  // the drift's mid-step
    const double u = t / dtm;
    const std::size_t i = std::min(static_cast<std::size_t>(u), vb.size() - 2);
    const double v = vb[i] + (vb[i + 1] - vb[i]) * std::min(1.0, u - i);
    m.set_wall_group_velocity(0, {v, 0.0});
    m.step(1);
    if (j % every == 0) {
      double b = 0;
      for (int id : layer) b += m.vx()[m.slot(id)];
      b /= layer.size();
      vin.push_back(v);
      vout.push_back(b);
      vrel2 += (b - v) * (b - v);
      ++nrel;
      std::fill(pb.begin(), pb.end(), 0.0);
      for (std::size_t s = 0; s < m.size(); ++s) {
        const int id = m.id(s);
        if (id < 0 || static_cast<std::size_t>(id) >= band_of.size()) continue;
        const int bb = band_of[id];
        if (bb >= 0) pb[bb] += m.mass()[s] * m.vx()[s];
      }
      for (int q = 0; q < nmb; ++q) vband[q].push_back(mb[q] > 0 ? pb[q] / mb[q] : 0.0);
    }
  }
  (void)t0;
  const auto spc = transfer_function(vin, vout, every * dt, L.surcharge_segment);
  r.df = spc.df;
  r.segments = spc.segments;
  r.f1 = peak_frequency(spc, L.f_lo, f_hi);
  r.f2 = peak_frequency(spc, 1.6 * r.f1, std::min(f_hi, 4.0 * r.f1));
  // the strain amplitude of a response at f1: √2 rms(v_top − v_base)/(2π f1 H) (the top's relative displacement over H)
  r.gamma_rms = nrel && r.f1 > 0 ? std::sqrt(2.0 * vrel2 / nrel) / (2.0 * M_PI * r.f1 * r.H) : 0.0;
  if (r.f1 > 0) {  // the mode shape at f1 and the G it implies between neighbouring bands
    const double w1 = 2.0 * M_PI * r.f1, dts = every * dt;
    std::vector<std::complex<double>> Hb(nmb);
    std::vector<double> yc(nmb);
    for (int q = 0; q < nmb; ++q) {
      Hb[q] = transfer_at(vin, vband[q], dts, L.surcharge_segment, r.f1);
      yc[q] = mb[q] > 0 ? myb[q] / mb[q] : r.y_fixed + (q + 0.5) * r.H / nmb;
    }
    double sdy = 0, sdyg = 0, idy = 0, idyg = 0;
    for (int q = 0; q < nmb; ++q) {
      const double ylo = q == 0 ? r.y_fixed : yc[q - 1], dy = yc[q] - ylo;
      const std::complex<double> dH = Hb[q] - (q == 0 ? std::complex<double>(1.0, 0.0) : Hb[q - 1]);
      std::complex<double> mu = 0.0;
      for (int k = q; k < nmb; ++k) mu += mb[k] * Hb[k];
      const double G = std::abs(dH) > 0 ? std::real(w1 * w1 * mu * dy / (W * dH)) : 0.0;
      double v2 = 0;
      const auto& lo = q == 0 ? vin : vband[q - 1];
      for (std::size_t i = 0; i < lo.size(); ++i) v2 += (vband[q][i] - lo[i]) * (vband[q][i] - lo[i]);
      r.mode_y_lo.push_back(ylo - r.y_fixed);
      r.mode_y_hi.push_back(yc[q] - r.y_fixed);
      r.mode_G.push_back(G);
      r.mode_gamma_rms.push_back(lo.empty() ? 0.0 : std::sqrt(2.0 * v2 / lo.size()) / (w1 * dy));
      if (G > 0) {
        sdy += dy, sdyg += dy / G;
        if (q > 0 && q + 1 < nmb) idy += dy, idyg += dy / G;
      }
    }
    r.mode_G_series = sdyg > 0 ? sdy / sdyg : 0.0;
    r.mode_G_interior = idyg > 0 ? idy / idyg : 0.0;
    bool all_pos = true;
    for (double g : r.mode_G) all_pos = all_pos && g > 0;
    if (all_pos) {
      const int ne = 400;
      auto beam = [&](double G_lowest) {
        std::vector<double> Gz(ne), rz(ne);
        for (int e = 0; e < ne; ++e) {
          const double y = r.H * (1.0 - (e + 0.5) / ne);  // element e from the top, y above the fixed base's centres
          std::size_t q = 0;
          while (q + 1 < r.mode_G.size() && y > r.mode_y_hi[q]) ++q;
          Gz[e] = q == 0 ? G_lowest : r.mode_G[q];
          const int b = std::clamp(static_cast<int>(y / r.H * nmb), 0, nmb - 1);
          rz[e] = mb[b] / (W * r.H / nmb);
        }
        return shear_beam_frequencies(Gz, rz, r.H, 1)[0];
      };
      r.mode_beam_f1 = beam(r.mode_G[0]);
      if (r.mode_G_interior > 0) r.mode_beam_f1_soft_base = beam(r.mode_G_interior);
    }
  }
  std::filesystem::create_directories(out);
  std::string csv = "f_Hz,H\n";
  for (std::size_t i = 0; i < spc.f.size(); ++i) csv += fmt::format("{:.5f},{:.6e}\n", spc.f[i], spc.H[i]);
  write_file_atomic(out / fmt::format("surcharge_{}_W{:g}_s{}_transfer.csv", L.name, W, seed), csv);
  return r;
}

// The surcharged columns' rows of one layer: per width the seed-mean f1 against Vs/4H (10 %), the resolution, σ'v per band
// against the statics (5 %) and σ'v at mid-height against σ_ini (5 %); the widths against each other (5 %).
void run_surcharge_layer(const Layer& L, Report& rep, const std::filesystem::path& out, const std::string& cn) {
  const double G = L.lm.G_Pa.value_or(0.0), sig = L.lm.sigma_ini_Pa.value_or(0.0), gt = L.lm.unit_weight_N_per_m3.value_or(0.0);
  const double rho = gt / 9.81;
  const std::string sn = cn + "/surcharge";
  rep.info(sn, "column: the calibration's element (cut column preparation) with its platen as a massless surcharge; height (m)", L.surcharge_height);
  rep.info(sn, "  record (s)", L.surcharge_duration);
  rep.info(sn, "  Welch segment (s)", L.surcharge_segment);
  rep.info(sn, "  motion band upper end (Hz)", L.surcharge_f_hi);
  std::vector<double> f1s, f1se;
  for (double W : L.widths) {
    const std::string wn = fmt::format("{}/W{:g}", sn, W);
    std::vector<double> f1, f2, Hs, q, sm, smc, gr, ge, ratio, mratio, mser, mint, mbeam, msoft;
    std::vector<SurchargeResult> rs;
    for (int k = 1; k <= L.column_seeds; ++k) {
      try {
        rs.push_back(run_surcharge(L, W, k, out, L.surcharge_element));
      } catch (const InputError& x) {  // a specimen that does not consolidate: the other seeds still run
        rep.check_true(wn, fmt::format("seed {}: the surcharged column is built", k), false, 0, 1);
        std::fprintf(stderr, "verify ground: the surcharged column W %g seed %d failed: %s\n", W, k, x.what());
        continue;
      }
      const auto& x = rs.back();
      f1.push_back(x.f1);
      f2.push_back(x.f2);
      Hs.push_back(x.H);
      q.push_back(x.q);
      sm.push_back(x.sigma_mid);
      smc.push_back(x.sigma_mid_contacts);
      gr.push_back(x.gamma_rms);
      ge.push_back(x.G_element);
      rep.info(wn, fmt::format("seed {}: f1 (Hz)", k), x.f1);
      rep.info(wn, fmt::format("seed {}: H from the fixed base discs' mean centre to the surface (m)", k), x.H);
      rep.info(wn, fmt::format("seed {}: surcharge q (Pa)", k), x.q);
      rep.info(wn, fmt::format("seed {}: the element as built: sigma'v of the contacts in a 2 m band at mid-height (Pa) vs the servo's sigma_v", k),
               x.sigma_mid_built, x.sigma_v_reading);
      rep.info(wn, fmt::format("seed {}: the element as built: the platen's contact force on the specimen per width (Pa)", k), x.platen_force);
      rep.info(wn, fmt::format("seed {}: hold to rest under it (s)", k), x.hold_s);
      rep.info(wn, fmt::format("seed {}: unbalanced ratio after the hold", k), x.hold_ratio);
      if (L.surcharge_element && x.G_element > 0) {
        // the element's G of this very specimen against the G its f1 implies, ρ_t (4 H f1)²
        const double gi = rho * std::pow(4.0 * x.H * x.f1, 2);
        rep.info(wn, fmt::format("seed {}: G from f1; rho_t (4 H f1)^2 (Pa) vs the element's band-median G of the same specimen", k), gi,
                 x.G_element);
        ratio.push_back(gi / x.G_element);
        for (std::size_t c = 0; c < L.element_cycles.size() && c < x.G_element_median.size(); ++c)
          rep.info(wn, fmt::format("seed {}: the element's small cycles gamma_a {:g} at {:g} Hz: band-median G (Pa) vs its platen secant", k,
                                   L.element_cycles[c].first, L.element_cycles[c].second),
                   x.G_element_median[c], x.G_element_secant[c]);
        if (x.mode_G_interior > 0) {
          rep.info(wn, fmt::format("seed {}: the mode shape's interior G (Pa) vs the element's band-median G of the same specimen", k),
                   x.mode_G_interior, x.G_element);
          mratio.push_back(x.mode_G_interior / x.G_element);
        }
      }
      for (std::size_t i = 0; i < x.mode_G.size(); ++i)
        rep.info(wn, fmt::format("seed {}: the mode shape's G between {:.2f} and {:.2f} m above the fixed base's centres (Pa) vs its shear strain "
                                 "sqrt(2) rms(dv)/(2 pi f1 dy)", k, x.mode_y_lo[i], x.mode_y_hi[i]),
                 x.mode_G[i], x.mode_gamma_rms[i]);
      rep.info(wn, fmt::format("seed {}: the mode shape's G in series over every band (Pa) vs over the interior bands (not the lowest, not the "
                               "highest)", k), x.mode_G_series, x.mode_G_interior);
      rep.info(wn, fmt::format("seed {}: f1 of the shear beam with the mode shape's G(z) and the bands' mass (Hz) vs f1 measured", k),
               x.mode_beam_f1, x.f1);
      rep.info(wn, fmt::format("seed {}: the same beam with its lowest interval at the interior's G (Hz) vs f1 measured", k),
               x.mode_beam_f1_soft_base, x.f1);
      if (x.mode_beam_f1 > 0) mbeam.push_back(x.mode_beam_f1);
      if (x.mode_beam_f1_soft_base > 0) msoft.push_back(x.mode_beam_f1_soft_base);
      mser.push_back(x.mode_G_series);
      mint.push_back(x.mode_G_interior);
    }
    if (rs.empty()) continue;
    const auto fa = coupling::sample_stats(f1), Ha = coupling::sample_stats(Hs);
    const double H = Ha.mean;
    rep.info(wn, fmt::format("f1: mean of {} column seeds (Hz)", fa.n), fa.mean);
    rep.info(wn, "  its sd over the column seeds (Hz)", fa.sd);
    rep.info(wn, "  its se over the column seeds (Hz)", fa.se);
    rep.info(wn, "discs of the column (seed 1)", rs[0].discs);
    rep.info(wn, "  of them the top layer carrying the surcharge (seed 1)", rs[0].top);
    rep.info(wn, "surcharge q: mean (Pa)", coupling::sample_stats(q).mean);
    rep.info(wn, "shear strain amplitude at f1: sqrt(2) rms(v_top - v_base)/(2 pi f1 H): mean over the seeds", coupling::sample_stats(gr).mean);
    // the surcharge is sized by the statics, so that row is σ_ini by construction (it checks the arithmetic); the contacts'
    // stress at mid-height is the measured one
    rep.info(wn, "sigma'v at mid-height from the statics (surcharge + free discs' weight above; mean over the seeds) vs sigma_ini (Pa)",
             coupling::sample_stats(sm).mean, sig);
    rep.check(wn, "sigma'v at mid-height of the contacts (a 2 m band; mean over the seeds) vs sigma_ini (Pa)", coupling::sample_stats(smc).mean,
              sig, 0.05);
    const double vs = std::sqrt(G / rho), fref = vs / (4.0 * H);
    rep.info(wn, "Vs = sqrt(G_Pa/rho_t) (m/s)", vs);
    rep.info(wn, "H: mean over the seeds (m)", H);
    // f1 against Vs/4H is INFO since session 13: the column's lowest interval (the fixed base discs' centres to the first band)
    // reads 3–4 × the interior's G (the fixed discs are rigid above their centres), and the cantilever's strain is largest there,
    // so f1 runs 7–14 % above the uniform beam of the interior's G (No.1; docs/effective-stress.md §10.14); the check is the
    // mode shape's G in the interior below
    rep.info(wn, "first resonance f1 (mean over the column seeds) of surface/base vs Vs/4H; Vs from the layer's G_Pa and gamma_t (Hz)",
             fa.mean, fref);
    if (!msoft.empty())
      rep.info(wn, "  f1 of the mode shape's beam with its lowest interval at the interior's G (mean over the seeds) vs Vs/4H (Hz)",
               coupling::sample_stats(msoft).mean, fref);
    rep.info(wn, "  in-situ G rho_t (4 H f1)^2 (Pa) vs G_Pa", rho * std::pow(4.0 * H * fa.mean, 2), G);
    if (L.calibrated && L.G_achieved > 0)
      rep.info(wn, "  f1 vs the same beam with the calibration's seed-mean G on its element (Hz)", fa.mean, fref * std::sqrt(L.G_achieved / G));
    if (!ratio.empty()) {
      const auto ra = coupling::sample_stats(ratio);
      rep.info(wn, "  G from f1 / the same specimen's element G: mean over the seeds", ra.mean);
      rep.info(wn, "  its se over the seeds", ra.se);
    }
    if (!mint.empty()) {
      // the in-situ G at the layer's stress (issue #20 item 6): the waves' own G over the interior bands (about σ_ini), no height
      // convention, no uniform-beam assumption; the method's check: the beam of the measured G(z) gives the measured f1 back
      const auto a = coupling::sample_stats(mint), b = coupling::sample_stats(mser);
      rep.check(wn, fmt::format("in-situ G: the mode shape's G over the interior bands at f1 (mean of {} column seeds) vs G_Pa (Pa)", a.n), a.mean,
                G, 0.10);
      rep.info(wn, "  its se over the seeds (Pa)", a.se);
      rep.info(wn, "  its sd over the seeds (Pa)", a.sd);
      rep.info(wn, "  the mode shape's G in series over every band: mean over the seeds (Pa) vs G_Pa", b.mean, G);
    }
    if (!mbeam.empty())
      rep.check(wn, "the method: f1 of the shear beam with the mode shape's G(z) and the bands' mass (mean over the seeds) vs f1 measured (Hz)",
                coupling::sample_stats(mbeam).mean, fa.mean, 0.10);
    if (!mratio.empty()) {
      const auto ra = coupling::sample_stats(mratio);
      rep.info(wn, "  the mode shape's interior G / the same specimen's element G: mean over the seeds", ra.mean);
      rep.info(wn, "  its se over the seeds", ra.se);
    }
    {  // the law's profile at the column's stresses, G_Pa σ'v(z)/σ_ini with σ'v = q + γ' z (INFO: the assembly does not follow it)
      const int ne = 400;
      const double qm = coupling::sample_stats(q).mean;
      std::vector<double> Gz(ne), rz(ne, rho);
      for (int e = 0; e < ne; ++e) Gz[e] = G * (qm + L.gamma_eff * (e + 0.5) * H / ne) / sig;
      const auto fr = shear_beam_frequencies(Gz, rz, H, 2);
      rep.info(wn, "  f1 of the shear beam G_Pa (q + gamma' z)/sigma_ini (the law's profile at these stresses) (Hz)", fr[0]);
    }
    rep.info(wn, "f2/f1 measured (mean over the seeds) vs 3 (uniform beam)", coupling::sample_stats(f2).mean / fa.mean, 3.0);
    rep.check_true(wn, "frequency resolution df/f1 <= 0.05 (resolves 10 %)", rs[0].df / fa.mean <= 0.05, rs[0].df / fa.mean, 0.05);
    rep.info(wn, "transfer-function segments (seed 1)", rs[0].segments);
    // σ'v per 1 m band (seed-mean) against the statics, from 1 m below the surface to 1 m above the base
    const auto& b0 = rs[0].bands;
    for (std::size_t i = 0; i < b0.size(); ++i) {
      double z = 0, syy = 0, wa = 0;
      int nz = 0;
      for (const auto& x : rs) {
        if (i >= x.bands.size()) continue;
        z += x.y_surface - x.bands[i].y_mid;
        syy += x.bands[i].syy;
        wa += x.weight_above[i];
        ++nz;
      }
      z /= nz, syy /= nz, wa /= nz;
      if (z < 1.0 || b0[i].y_mid < rs[0].y_fixed + 1.0) continue;
      rep.check(wn, fmt::format("sigma'_v at depth {:.2f} m (mean of {} seeds) vs the surcharge and the discs' weight above (Pa)", z, nz), syy, wa,
                0.05);
    }
    f1s.push_back(fa.mean);
    f1se.push_back(fa.se);
  }
  for (std::size_t i = 0; i + 1 < f1s.size(); ++i) {
    rep.check(sn, fmt::format("f1 at W {:g} m vs W {:g} m (the period does not stiffen the column) (Hz)", L.widths[i], L.widths[i + 1]), f1s[i],
              f1s[i + 1], 0.05);
    rep.info(sn, fmt::format("  the standard error of that difference over the column seeds; relative (W {:g} vs {:g} m)", L.widths[i], L.widths[i + 1]),
             std::sqrt(f1se[i] * f1se[i] + f1se[i + 1] * f1se[i + 1]) / f1s[i + 1]);
  }
}

// The element test's small-strain G at σ_v (docs/effective-stress.md §10.1, §10.5): the layer's contacts (its
// iwan_dry twin) in the 12 m × 12 m periodic specimen (no side walls; walled with RYUDO_VERIFY_GROUND_PERIODIC=0),
// packed with the dike cases' stress relief and loaded to σ_v, strain-controlled cycles of γ_a = 2e-5 at 0.125 Hz
// (at 0.5 Hz the specimen's own inertia reads G low: k H cot k H = 0.97 at 134 kPa, 0.91 at 20 kPa, k = ω/V_s);
// G over the interior strain and the platen secant.
struct ElementG {
  std::vector<double> interior, secant, median, coordination;  // median: G over the band-median interior strain (robust to rattlers)
  std::vector<double> overburden, height;  // column preparation: the free discs' weight above mid-height [Pa], platen − base [m]
};
ElementG element_G(const io::LayerMaterial& mt, const std::string& source, double sigma_v, int seeds, bool periodic, double hz,
                   const std::string& rolling, const std::string& prep, double height, bool submerged,
                   const std::string& pack_placement) {
  // the cut element 24 m wide (its seed sd at 134.1 kPa: 6.9 % against 11.7 % at 12 m, docs/effective-stress.md §10.8);
  // RYUDO_VERIFY_GROUND_ELEMENT_WIDTH (6–96 m); the servo element stays 12 m
  double width = 24.0;
  if (const char* w = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_WIDTH")) {
    width = std::atof(w);
    if (!(width >= 6 && width <= 96)) throw InputError("", "RYUDO_VERIFY_GROUND_ELEMENT_WIDTH", w, "6–96 m");
  }
  coupling::SimpleShearSpec s = coupling::layer_element_spec(mt, source, sigma_v, prep, height, width);
  s.rolling_stiffness = rolling;
  s.periodic = periodic;
  s.submerged = submerged;  // the cut element's column: dry above the case's water table
  s.pack_placement = pack_placement;  // the entry's fabric (Layer::pack_placement)
  ElementG e;
  for (int i = 0; i < seeds; ++i) {
    coupling::SimpleShearSpec si = s;
    si.seed = 1 + static_cast<std::uint64_t>(i);
    coupling::Specimen S = coupling::build_specimen(si);
    std::size_t cc = 0;
    {
      const coupling::Specimen probe = S;  // Model::contacts() moves later steps at round-off: read it on a copy
      for (const auto& c : probe.model.contacts())
        if (c.id_j >= 0) ++cc;
    }
    e.coordination.push_back(2.0 * cc / S.discs);
    const auto r = coupling::run_small_cycles(S, 2e-5, 3, hz);
    e.interior.push_back(r.G_interior_Pa);
    e.secant.push_back(r.G_secant_Pa);
    e.median.push_back(r.G_interior_median_Pa);
    e.overburden.push_back(S.overburden_mid);
    e.height.push_back(S.y_platen0 - S.y_base);
  }
  return e;
}

// The secant a specimen whose G = a σ'^b reads over a vertical stress that grows linearly from σ_top at its top to
// σ_top + 2 w at its base (w: the weight above mid-height), the strain summed over the height (springs in series).
double profile_secant(double a, double b, double sigma_top, double w) {
  const int n = 400;
  double inv = 0;
  for (int i = 0; i < n; ++i) inv += 1.0 / (a * std::pow(std::max(1.0, sigma_top + 2.0 * w * (i + 0.5) / n), b));
  return n / inv;
}
// G = a σ'^b through the slices' secants, each over its own stress profile: least squares in logs (for a given b, a
// in closed form; b by golden section in [0, 2])
std::pair<double, double> fit_profile(const std::vector<double>& G, const std::vector<double>& top, const std::vector<double>& w) {
  auto la = [&](double b) {
    double s = 0;
    for (std::size_t i = 0; i < G.size(); ++i) s += std::log(G[i]) - std::log(profile_secant(1.0, b, top[i], w[i]));
    return s / G.size();
  };
  auto rss = [&](double b) {
    const double l = la(b);
    double r = 0;
    for (std::size_t i = 0; i < G.size(); ++i) {
      const double d = std::log(G[i]) - l - std::log(profile_secant(1.0, b, top[i], w[i]));
      r += d * d;
    }
    return r;
  };
  double lo = 0.0, hi = 2.0;
  const double g = 0.5 * (std::sqrt(5.0) - 1.0);
  for (int it = 0; it < 60; ++it) {
    const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
    (rss(x1) < rss(x2) ? hi : lo) = rss(x1) < rss(x2) ? x2 : x1;
  }
  const double b = 0.5 * (lo + hi);
  return {std::exp(la(b)), b};
}

// One layer: its columns (and, for natural stresses, its element test) and their rows.
void run_layer(const Layer& L, Report& rep, const std::filesystem::path& out) {
  const io::LayerMaterial& mt = L.lm;
  const double G = mt.G_Pa.value_or(0.0), sig = mt.sigma_ini_Pa.value_or(0.0), gt = mt.unit_weight_N_per_m3.value_or(0.0);
  const double kappa = mt.contact_G_factor.value_or(1.0);
  const std::string cn = "ground/" + std::filesystem::path(L.case_file).parent_path().filename().string() + "/" + L.name;
  rep.info(cn, "layer G_Pa (Pa)", G);
  rep.info(cn, "layer sigma_ini_Pa (Pa)", sig);
  rep.info(cn, "contact_G_factor", kappa);
  rep.info(cn, "rolling stiffness of the columns and the element: static k_t (0) or the Iwan stiffness (1)", L.rolling == "iwan" ? 1 : 0);
  rep.info(cn, "lateral boundaries of the columns and the element test: periodic in x (1) or rigid frictionless walls (0)", L.periodic ? 1 : 0);
  rep.info(cn, "contacts: the ground file's calibration (1) or the case's own (0)", L.calibrated ? 1 : 0);
  if (L.calibrated) rep.info(cn, "  the calibration's seed-mean G on its element (Pa) vs G_Pa", L.G_achieved, G);
  rep.info(cn, L.calibrated ? "fabric of the specimens: stratified (1) or random (0); the entry's pack_placement (absent: random)"
                            : "fabric of the specimens: stratified (1) or random (0); the case's stages.pack.placement",
           L.pack_placement == "stratified" ? 1 : 0);
  rep.info(cn, "submerged (1) or dry (0) column: the layer below or above the case's water table", L.submerged ? 1 : 0);
  rep.info(cn, "  the column's sigma'v per depth gamma' (N/m3)", L.gamma_eff);
  rep.info(cn, "columns: surcharged (1) / natural (0) / both (2) (RYUDO_VERIFY_GROUND_MODE)",
           L.mode == "surcharge" ? 1 : L.mode == "natural" ? 0 : 2);
  if (L.mode != "natural") run_surcharge_layer(L, rep, out, cn);
  if (L.mode == "surcharge") return;
  // the element test at three stresses inside the column's range: G(σ') = a σ'^b by least squares in logs
  // over the seed means of the band-median interior G; the shear beam with that profile predicts the column's f1
  // (RYUDO_VERIFY_GROUND_ELEMENT_SEEDS=0 skips it)
  int eseeds = 3;
  if (const char* k = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_SEEDS")) eseeds = std::max(0, std::atoi(k));
  const double gp0 = L.gamma_eff;
  // servo: at 0.25, 0.5, 0.9 γ'H; column: the cut specimen is the column's height, so its mid-height carries at least the
  // column's own mid-height load (≈ 0.5 γ'H): at 0.5, 0.9 and 1.5 γ'H, and the profile fitted through each specimen's
  // own stress range (fit_profile)
  const bool cut = L.element_prep == "column";
  std::vector<double> sv = cut ? std::vector<double>{0.5 * gp0 * L.height, 0.9 * gp0 * L.height, 1.5 * gp0 * L.height}
                               : std::vector<double>{0.25 * gp0 * L.height, 0.5 * gp0 * L.height, 0.9 * gp0 * L.height};
  if (eseeds == 0) sv.clear();
  if (eseeds > 0) rep.info(cn + "/element", "preparation: cut from a settled periodic column (1) or servo-consolidated without gravity (0)", cut ? 1 : 0);
  if (cut && eseeds > 0) {
    const char* w = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_WIDTH");
    rep.info(cn + "/element", "periodic width of the cut element (m)", w ? std::atof(w) : 24.0);
  }
  // the cycles' frequency: 0.125 Hz periodic (0.5 Hz walled, as before); RYUDO_VERIFY_GROUND_ELEMENT_HZ (tests: 0.5, faster)
  double ehz = L.periodic ? 0.125 : 0.5;
  if (const char* f = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_HZ")) ehz = std::atof(f);
  if (!(ehz > 0 && ehz <= 10)) throw InputError("", "RYUDO_VERIFY_GROUND_ELEMENT_HZ", std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_HZ"), "0 < f ≤ 10 Hz");
  if (eseeds > 0) rep.info(cn + "/element", "small-cycle frequency (Hz)", ehz);
  std::vector<double> lx, ly, pg, ptop, pw;
  for (double sigma : sv) {
    ElementG e;
    try {
      e = element_G(mt, L.case_file + " [materials." + L.name + "] (element test)", sigma, eseeds, L.periodic, ehz, L.rolling,
                    L.element_prep, L.height, L.submerged, L.pack_placement);
    } catch (const InputError& x) {  // a specimen that does not consolidate at this stress: the columns still run
      rep.check_true(cn + "/element", fmt::format("element test at sigma_v {:.4g} Pa consolidates", sigma), false, 0, 1);
      std::fprintf(stderr, "verify ground: the element test at sigma_v %.4g Pa failed: %s\n", sigma, x.what());
      continue;
    }
    const auto gi = coupling::sample_stats(e.interior), gs = coupling::sample_stats(e.secant), gm = coupling::sample_stats(e.median);
    rep.info(cn + "/element", fmt::format("G over the interior strain at sigma_v {:.4g} Pa: mean of {} seeds (Pa)", sigma, gi.n), gi.mean);
    rep.info(cn + "/element", fmt::format("  its sd over the seeds (Pa) at sigma_v {:.4g} Pa", sigma), gi.sd);
    rep.info(cn + "/element", fmt::format("G platen secant at sigma_v {:.4g} Pa: mean (Pa)", sigma), gs.mean);
    rep.info(cn + "/element", fmt::format("G over the band-median interior strain at sigma_v {:.4g} Pa: mean (Pa)", sigma), gm.mean);
    rep.info(cn + "/element", fmt::format("  its sd over the seeds (Pa) at sigma_v {:.4g} Pa (band median)", sigma), gm.sd);
    rep.info(cn + "/element", fmt::format("the law's G sigma_v/sigma_ini at sigma_v {:.4g} Pa (Pa)", sigma), G * sigma / sig);
    rep.info(cn + "/element", fmt::format("disc-disc coordination 2C/N after the build at sigma_v {:.4g} Pa: mean", sigma),
             coupling::sample_stats(e.coordination).mean);
    if (cut) {  // the secant over the specimen's own stress range (σ_top … σ_top + 2 w)
      const double w = coupling::sample_stats(e.overburden).mean;
      rep.info(cn + "/element", fmt::format("G platen secant at sigma_v {:.4g} Pa: its sd over the seeds (Pa)", sigma), gs.sd);
      rep.info(cn + "/element", fmt::format("  the specimen's own weight above mid-height at sigma_v {:.4g} Pa (Pa)", sigma), w);
      rep.info(cn + "/element", fmt::format("  platen to base layer height at sigma_v {:.4g} Pa (m)", sigma), coupling::sample_stats(e.height).mean);
      if (gs.mean > 0) {
        pg.push_back(gs.mean);
        ptop.push_back(sigma - w);
        pw.push_back(w);
      }
    }
    // the profile from the band-median interior G (the all-disc regression scatters 29–97 % over seeds, §10.5)
    if (!cut && gm.mean > 0) {
      lx.push_back(std::log(sigma));
      ly.push_back(std::log(gm.mean));
    }
  }
  double ea = 0, eb = 0;
  if (lx.size() >= 2) {
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) mx += lx[i], my += ly[i];
    mx /= lx.size(), my /= ly.size();
    double sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) sxx += (lx[i] - mx) * (lx[i] - mx), sxy += (lx[i] - mx) * (ly[i] - my);
    eb = sxy / sxx;
    ea = std::exp(my - eb * mx);
    rep.info(cn + "/element", "exponent b of G = a sigma'^b (band-median interior G)", eb);
  }
  if (pg.size() >= 2) {
    std::tie(ea, eb) = fit_profile(pg, ptop, pw);
    rep.info(cn + "/element", "exponent b of G = a sigma'^b (platen secants through each specimen's stress range)", eb);
    rep.info(cn + "/element", "  its G at sigma_ini (Pa)", ea * std::pow(sig, eb));
    for (std::size_t i = 0; i < pg.size(); ++i)
      rep.info(cn + "/element", fmt::format("  fit: secant of the profile over specimen {} vs measured (Pa)", i + 1),
               profile_secant(ea, eb, ptop[i], pw[i]), pg[i]);
  }
  std::vector<double> f1s, f1se;  // per width: the seed-mean f1 and its standard error
  for (double W : L.widths) {
    // seed 1 gives every row; f1, f2 and σ'v per band are the means over the column seeds
    auto c = run_column(L, W, out, rep, 1);
    const std::string wn = fmt::format("{}/W{:g}", cn, W);
    {
      std::vector<double> a = {c.f1}, b = {c.f2};
      // σ'v per band: the mean over the column seeds (one 1.5 m band of a 12 m column holds ≈ 50 discs: its force chains
      // scatter its mean stress by ~10 %), each seed's depth and overburden at the band's middle averaged likewise
      std::vector<double> zs(c.bands.size()), sy(c.bands.size()), ob(c.bands.size());
      std::vector<int> nz(c.bands.size(), 0);
      auto take = [&](const ColumnResult& x) {
        for (std::size_t i = 0; i < x.bands.size() && i < zs.size(); ++i) {
          zs[i] += x.y_surface - x.bands[i].y_mid;
          sy[i] += x.bands[i].syy;
          ob[i] += x.overburden[i];
          ++nz[i];
        }
      };
      take(c);
      for (int k = 2; k <= L.column_seeds; ++k) {
        const auto ck = run_column(L, W, out, rep, k);
        a.push_back(ck.f1);
        b.push_back(ck.f2);
        take(ck);
      }
      for (std::size_t i = 0; i < zs.size(); ++i) {
        const double n = std::max(1, nz[i]);
        c.bands[i].y_mid = c.y_surface - zs[i] / n;  // the seeds' mean depth of the band's middle
        c.bands[i].syy = sy[i] / n;
        c.overburden[i] = ob[i] / n;
      }
      for (std::size_t k = 0; k < a.size(); ++k) rep.info(wn, fmt::format("f1 of the column packed with seed {} (Hz)", k + 1), a[k]);
      const auto fa = coupling::sample_stats(a);
      rep.info(wn, fmt::format("f1: mean of {} column seeds (Hz)", fa.n), fa.mean);
      rep.info(wn, "  its sd over the column seeds (Hz)", fa.sd);
      f1se.push_back(fa.se);
      c.f1 = fa.mean;
      c.f2 = coupling::sample_stats(b).mean;
    }
    const double H = c.y_surface - c.y_base;
    const double gp = L.gamma_eff;
    // σ'v(z) in 1.5 m bands over the width less 2R̄ at each wall, from 1.5 m below the surface to 1 m above the base
    // γ'z: z from the surface (the mean top of the highest disc in bins of 4R̄, so rough by ~R̄/2) and the column's γ' from
    // the table (γ_t g/9.81, less γ_w when submerged); the overburden: the discs' own (buoyant) weight above the band (the
    // statics, free of both choices)
    for (std::size_t i = 0; i < c.bands.size(); ++i) {
      const auto& b = c.bands[i];
      const double z = c.y_surface - b.y_mid;
      if (z < 1.5 || b.y_mid < c.y_base + 1.0) continue;
      rep.check(wn, fmt::format("sigma'_v at depth {:.2f} m (mean of {} column seeds) vs gamma' z (Pa)", z, L.column_seeds), b.syy, gp * z, 0.05);
      rep.check(wn, fmt::format("sigma'_v at depth {:.2f} m (mean of {} column seeds) vs the discs' (buoyant) weight above (Pa)", z, L.column_seeds),
                b.syy, c.overburden[i], 0.05);
    }
    // the reference: a shear beam of the column's height with G(z) = G σ'v(z)/σ_ini, σ'v = γ' z, ρ = γ_t/g
    const int ne = 400;
    std::vector<double> Gz(ne), rho(ne, gt / 9.81);
    for (int e = 0; e < ne; ++e) Gz[e] = G * gp * (e + 0.5) * H / ne / sig;
    const auto fr = shear_beam_frequencies(Gz, rho, H, 2);
    rep.info(wn, "discs", c.discs);
    rep.info(wn, "disc-disc coordination 2C/N at the start of the shake", c.coordination);
    rep.info(wn, "column height H from the base to the surface (m)", H);
    rep.info(wn, "porosity achieved (the column's)", c.n_achieved);
    rep.check(wn, "first resonance f1 (mean over the column seeds) of surface/base vs shear beam G(z) = G sigma'v/sigma_ini (Hz)", c.f1, fr[0], 0.10);
    rep.info(wn, "f2/f1 measured vs shear beam", c.f2 / c.f1, fr[1] / fr[0]);
    rep.check_true(wn, "frequency resolution df/f1 <= 0.05 (resolves 10 %)", c.df / c.f1 <= 0.05, c.df / c.f1, 0.05);
    // the in-situ G at the base implied by the measured f1 with the same profile shape (G ∝ depth)
    const double GH_ref = G * gp * H / sig;
    rep.info(wn, "in-situ G at the base from f1 with G ∝ depth (Pa) vs the law's G sigma'v/sigma_ini", GH_ref * std::pow(c.f1 / fr[0], 2),
             GH_ref);
    rep.info(wn, "transfer-function segments (Welch: 8 s Hann with 50 % overlap)", c.segments);
    if (L.calibrated && L.G_achieved > 0)  // the same beam with the G the calibration reached on its element (f1 ∝ √G)
      rep.info(wn, "f1 measured vs the beam with the calibration's seed-mean G at sigma_ini (Hz)", c.f1, fr[0] * std::sqrt(L.G_achieved / G));
    if (ea > 0) {  // the element test's profile: the item-1 target (element G within 10 % of the in-situ G)
      // column preparation: the beam spans what the element's strain spans, from the fixed base discs' centres (the
      // element's base-layer level) to the surface; servo: the column's full height, as before
      const double He = cut ? c.y_surface - c.y_fixed : H;
      if (cut) rep.info(wn, "shear-beam height for the element profile: surface to the fixed base discs' mean centre (m)", He);
      std::vector<double> Ge(ne), rhoe(ne, gt / 9.81);
      for (int e = 0; e < ne; ++e) Ge[e] = ea * std::pow(std::max(1.0, gp * (e + 0.5) * He / ne), eb);
      const auto fe = shear_beam_frequencies(Ge, rhoe, He, 2);
      rep.check(wn, "f1 of the shear beam with the element test's G(sigma') vs the column's f1 (mean over the column seeds) (Hz)", fe[0], c.f1, 0.10);
      rep.info(wn, "f2/f1 of the element test's profile vs measured", fe[1] / fe[0], c.f2 / c.f1);
    }
    f1s.push_back(c.f1);
  }
  for (std::size_t i = 0; i + 1 < f1s.size(); ++i) {
    rep.check(cn, fmt::format("f1 at W {:g} m vs W {:g} m (the side walls do not stiffen the column) (Hz)", L.widths[i], L.widths[i + 1]),
              f1s[i], f1s[i + 1], 0.05);
    // what the column seeds can resolve: the standard error of the difference of the two seed means, relative to the second
    rep.info(cn, fmt::format("  the standard error of that difference over the column seeds, relative (W {:g} vs {:g} m)", L.widths[i],
                             L.widths[i + 1]),
             std::sqrt(f1se[i] * f1se[i] + f1se[i + 1] * f1se[i + 1]) / f1s[i + 1]);
  }
}

void run(Report& rep) {
  const char* root = std::getenv("RYUDO_ROOT");
  Layer L;
  L.case_file = (std::filesystem::path(root ? root : ".") / "cases" / "yodogawa_damaged" / "case.toml").string();
  if (const char* d = std::getenv("RYUDO_VERIFY_GROUND_DURATION_S")) L.duration = L.surcharge_duration = std::atof(d);  // tests: a short record
  if (const char* md = std::getenv("RYUDO_VERIFY_GROUND_MODE")) {
    L.mode = md;
    if (L.mode != "surcharge" && L.mode != "natural" && L.mode != "both")
      throw InputError("", "RYUDO_VERIFY_GROUND_MODE", md, "surcharge (the default), natural or both");
  }
  if (const char* e = std::getenv("RYUDO_VERIFY_GROUND_SURCHARGE_ELEMENT")) {
    if (std::string(e) != "0" && std::string(e) != "1")
      throw InputError("", "RYUDO_VERIFY_GROUND_SURCHARGE_ELEMENT", e, "0 (the default) or 1 (the element's G on each surcharged specimen too)");
    L.surcharge_element = std::string(e) == "1";
  }
  if (const char* c = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_CYCLES")) {  // e.g. "2e-5@0.125,2e-6@0.125,2e-5@2"
    L.element_cycles.clear();
    std::stringstream ss(c);
    for (std::string x; std::getline(ss, x, ',');) {
      const auto at = x.find('@');
      const double a = at == std::string::npos ? 0.0 : std::atof(x.substr(0, at).c_str());
      const double f = at == std::string::npos ? 0.0 : std::atof(x.substr(at + 1).c_str());
      if (!(a > 0 && a < 0.01 && f > 0 && f <= 10))
        throw InputError("", "RYUDO_VERIFY_GROUND_ELEMENT_CYCLES", c, "comma-separated amplitude@frequency pairs, 0 < amplitude < 0.01, 0 < Hz ≤ 10");
      L.element_cycles.emplace_back(a, f);
    }
    if (L.element_cycles.empty()) throw InputError("", "RYUDO_VERIFY_GROUND_ELEMENT_CYCLES", c, "at least one amplitude@frequency pair");
  }
  if (const char* r = std::getenv("RYUDO_VERIFY_GROUND_ROLLING")) {
    L.rolling = r;
    if (L.rolling != "static_kt" && L.rolling != "iwan")
      throw InputError("", "RYUDO_VERIFY_GROUND_ROLLING", r, "static_kt (the default) or iwan (run.rolling_stiffness)");
  }
  if (const char* k = std::getenv("RYUDO_VERIFY_GROUND_COLUMN_SEEDS")) {
    L.column_seeds = std::atoi(k);
    if (!(L.column_seeds >= 1 && L.column_seeds <= 20)) throw InputError("", "RYUDO_VERIFY_GROUND_COLUMN_SEEDS", k, "1–20 column seeds");
  }
  if (const char* p = std::getenv("RYUDO_VERIFY_GROUND_ELEMENT_PREP")) {
    L.element_prep = p;
    if (L.element_prep != "column" && L.element_prep != "servo")
      throw InputError("", "RYUDO_VERIFY_GROUND_ELEMENT_PREP", p, "column (the default: cut from a settled column) or servo (as before)");
  }
  if (const char* p = std::getenv("RYUDO_VERIFY_GROUND_PERIODIC")) {
    if (std::string(p) != "0" && std::string(p) != "1")
      throw InputError("", "RYUDO_VERIFY_GROUND_PERIODIC", p, "1 (periodic columns and element, the default) or 0 (rigid walls)");
    L.periodic = std::string(p) == "1";
    if (!L.periodic) L.widths = {24.0, 48.0};
    if (!L.periodic) L.element_prep = "servo";  // the cut column is periodic
  }
  if (const char* w = std::getenv("RYUDO_VERIFY_GROUND_WIDTHS")) {  // e.g. "24,48,96"
    L.widths.clear();
    std::stringstream ss(w);
    for (std::string x; std::getline(ss, x, ',');) L.widths.push_back(std::atof(x.c_str()));
    for (double x : L.widths)
      if (!(x >= 6 && x <= 1000)) throw InputError("", "RYUDO_VERIFY_GROUND_WIDTHS", w, "comma-separated column widths, 6–1000 m");
  }
  const char* outd = std::getenv("RYUDO_OUT");
  const auto out = std::filesystem::path(outd ? outd : "out") / "verification" / "ground";
  if (const char* c = std::getenv("RYUDO_VERIFY_GROUND_CASE")) L.case_file = c;
  // the calibrations: RYUDO_VERIFY_GROUND_FILE, else the case folder's ground.toml (the file calibrate --case writes; the case
  // need not name it)
  std::filesystem::path gf = std::filesystem::path(L.case_file).parent_path() / "ground.toml";
  if (const char* f = std::getenv("RYUDO_VERIFY_GROUND_FILE")) gf = f;
  std::optional<io::GroundFile> g;
  if (std::filesystem::exists(gf)) g = io::read_ground(gf);
  else if (std::getenv("RYUDO_VERIFY_GROUND_FILE")) throw InputError(gf.string(), "RYUDO_VERIFY_GROUND_FILE", "no such file", "a ground-calibration file");
  // the layers: RYUDO_VERIFY_GROUND_LAYERS (comma-separated materials), else every material of the ground file, else No2_sand
  std::vector<std::string> names;
  if (const char* l = std::getenv("RYUDO_VERIFY_GROUND_LAYERS")) {
    std::stringstream ss(l);
    for (std::string x; std::getline(ss, x, ',');)
      if (!x.empty()) names.push_back(x);
  } else if (g) {
    for (const auto& e : g->entries)
      if (std::find(names.begin(), names.end(), e.material) == names.end()) names.push_back(e.material);
  }
  if (names.empty()) names = {"No2_sand"};
  const std::string case_placement = io::CaseFile::load(L.case_file).str("stages.pack.placement");
  for (const auto& name : names) {
    Layer Li = L;
    Li.name = name;
    Li.lm = layer_material(Li);
    Li.pack_placement = case_placement;
    const double R = Li.lm.radius_m.value_or(0.3);
    if (g)
      for (const auto& e : g->entries) {
        if (e.material != name || std::fabs(e.radius - R) > 1e-12 * R) continue;
        for (const auto& v : e.set) {
          if (v.key == "alpha" || v.key == "beta" || v.key == "gamma_tv") continue;  // the sand pore law's: not the dry twin's
          auto& lm = Li.lm;
          if (v.key == "contact_G_factor") lm.contact_G_factor = v.value;
          else if (v.key == "kn_N_per_m") lm.kn_N_per_m = v.value;
          else if (v.key == "ks_N_per_m") lm.ks_N_per_m = v.value;
          else if (v.key == "rolling_friction") lm.rolling_friction = v.value;
          else if (v.key == "tan_phi_max") lm.tan_phi_max = v.value;
          else if (v.key == "friction_deg") lm.friction_deg = v.value;
          else
            throw InputError(gf.string(), e.where + ".set." + v.key, "not a contact parameter of the column",
                             "contact_G_factor, kn_N_per_m, ks_N_per_m, rolling_friction, tan_phi_max, friction_deg, alpha, beta, gamma_tv");
          Li.overrides.push_back(fmt::format("materials.{}.{}={}", name, v.key, coupling::exact_number(v.value)));
        }
        Li.calibrated = true;
        Li.pack_placement = e.fabric();
        Li.G_achieved = e.G_mean;
        Li.G_achieved_se = e.G_se;
      }
    const LayerWater w = layer_water(Li.case_file, name);
    Li.submerged = w.submerged;
    const double gt = Li.lm.unit_weight_N_per_m3.value_or(0.0), sig = Li.lm.sigma_ini_Pa.value_or(0.0);
    if (!(gt > 0 && sig > 0))
      throw InputError(Li.case_file, "materials." + name, "no unit_weight_N_per_m3 or sigma_ini_Pa", "both, > 0 (the column's stresses)");
    Li.gamma_eff = gt - (Li.submerged ? kGammaW : 0.0);
    rep.info("ground/" + std::filesystem::path(Li.case_file).parent_path().filename().string() + "/" + name,
             "share of the layer's region below the case's water table", w.share_below);
    run_layer(Li, rep, out);
  }
}

VerifyRegistrar reg("ground", "in-situ check: a settled column of a layer, surface/base transfer function vs a 1-D shear beam", run);

}  // namespace
}  // namespace ryudo::verification::ground
