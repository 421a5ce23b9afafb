// ryudo slip: the circular-slip (limit equilibrium) method on a dike section — Fs(kh) with the
// seismic coefficient and Fs(Δu) with excess pore pressure, the critical circles, and the
// Table 4 classes beside the DEM result.
//
// Sample runs:
//   ryudo slip cases/nakagawa_existing/case.toml --kh 0.18 --method bishop
//   ryudo slip --builtin yodogawa_damaged
//   ryudo slip --section my_section.toml --du out/nakagawa_existing
//   ryudo slip --builtin nakagawa_existing --write-section nakagawa.toml
// Results go to OUT/<name>/slip/ (slip.json, report.md, section.csv, centres_kh.csv,
// centres_du.csv, slices_kh.csv, slices_du.csv); `python3 tools/fig_slip.py OUT/<name>/slip`
// draws the section with the critical circles and the Fs contour of centres.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "io/case.hpp"
#include "io/geometry.hpp"
#include "io/json.hpp"
#include "io/slip_section.hpp"
#include "ryudo/version.hpp"
#include "slip/circular.hpp"
#include "verification/slip/run_slip.hpp"
#include "verification/slip/sections.hpp"
#include "verification/table4.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = M_PI / 180;

struct Opts {
  std::string case_file, section_file, builtin, du_dir, method = "fellenius", out, write_section, rule = "interval",
      structures = "walls";
  std::vector<std::string> cut;
  double kh = 0.18, min_depth = 1.0, crest_x = kNaN, H = kNaN, settlement = kNaN;
  int slices = 100;
  bool no_crest = false;
  std::vector<double> circle;
  std::vector<std::string> set;
};
Opts opts;

// Everything the command needs besides the section itself.
struct Setup {
  slip::Section section;
  std::string name;
  double H = kNaN, crest_x = kNaN;
  slip::SearchOptions search;
};

// ---- the section file (TOML, read by io::read_slip_section) ------------------------------------------
Setup read_section_file(const fs::path& path) {
  const io::SlipSectionFile f = io::read_slip_section(path);
  Setup s;
  s.section.name = f.file;
  s.name = f.name.value_or(path.stem().string());
  s.section.unit_weight_water = f.unit_weight_water_N_per_m3;
  s.section.kh_liquefaction = f.kh_liquefaction;
  s.section.water_table = f.water_table;
  s.section.river_water = f.river_water;
  s.H = f.H_m.value_or(kNaN);
  s.crest_x = f.crest_x_m.value_or(kNaN);
  int i = 0;
  for (const auto& lt : f.layers) {
    slip::Layer L;
    L.name = lt.name.value_or(fmt::format("layer{}", i++));
    L.polygon = lt.polygon;
    L.unit_weight = lt.unit_weight_N_per_m3.value_or(kNaN);
    L.phi = lt.phi_deg.value_or(kNaN) * kDeg;
    L.c = lt.c_Pa.value_or(kNaN);
    if (std::isnan(L.phi) && !std::isnan(L.c)) L.phi = 0;  // c only: φ = 0
    if (std::isnan(L.c) && !std::isnan(L.phi)) L.c = 0;    // φ only: c = 0
    L.du_ratio = lt.du_ratio.value_or(-1);
    L.R_L = lt.R_L20.value_or(0);
    s.section.layers.push_back(std::move(L));
  }
  i = 0;
  for (const auto& b : f.barriers) s.section.barriers.push_back({b.name.value_or(fmt::format("barrier{}", i++)), b.line});
  i = 0;
  for (const auto& b : f.structures)  // piles: crossed and not counted
    s.section.structures.push_back({b.name.value_or(fmt::format("structure{}", i++)), b.line, false});
  for (const auto& name : f.improved) s.section.improved.push_back(name);
  if (f.search) {
    auto& so = s.search;
    so.xc_min = f.search->xc_min_m.value_or(kNaN);
    so.xc_max = f.search->xc_max_m.value_or(kNaN);
    so.yc_min = f.search->yc_min_m.value_or(kNaN);
    so.yc_max = f.search->yc_max_m.value_or(kNaN);
    so.yt_min = f.search->yt_min_m.value_or(kNaN);
    so.yt_max = f.search->yt_max_m.value_or(kNaN);
    so.nx = static_cast<int>(f.search->nx.value_or(so.nx));
    so.ny = static_cast<int>(f.search->ny.value_or(so.ny));
    so.nt = static_cast<int>(f.search->nt.value_or(so.nt));
  }
  return s;
}

std::string pts_toml(const std::vector<Vec2>& p) {
  std::string s = "[";
  for (size_t i = 0; i < p.size(); ++i) s += fmt::format("{}[{:.9g}, {:.9g}]", i ? ", " : "", p[i].x, p[i].y);
  return s + "]";
}

std::string section_toml(const Setup& s) {
  std::string t = fmt::format("# ryudo slip section file (docs/slip.md); SI units, angles in degrees\n");
  t += fmt::format("name = \"{}\"\nunit_weight_water_N_per_m3 = {:.9g}\nkh_liquefaction = {:.9g}\n", s.name,
                   s.section.unit_weight_water, s.section.kh_liquefaction);
  if (!s.section.water_table.empty()) t += "water_table = " + pts_toml(s.section.water_table) + "\n";
  if (!s.section.river_water.empty()) t += "river_water = " + pts_toml(s.section.river_water) + "\n";
  if (std::isfinite(s.H)) t += fmt::format("H_m = {:.9g}\n", s.H);
  if (std::isfinite(s.crest_x)) t += fmt::format("crest_x_m = {:.9g}\n", s.crest_x);
  if (!s.section.improved.empty()) {
    t += "improved = [";
    for (size_t i = 0; i < s.section.improved.size(); ++i) t += fmt::format("{}\"{}\"", i ? ", " : "", s.section.improved[i]);
    t += "]   # ground improvement: counted with its c, phi; named where a slip surface cuts it\n";
  }
  for (const auto& L : s.section.layers) {
    t += fmt::format("\n[[layers]]\nname = \"{}\"\npolygon = {}\nunit_weight_N_per_m3 = {:.9g}\nphi_deg = {:.9g}\n"
                     "c_Pa = {:.9g}\n",
                     L.name, pts_toml(L.polygon), L.unit_weight, L.phi / kDeg, L.c);
    if (L.du_ratio >= 0) t += fmt::format("du_ratio = {:.9g}\n", L.du_ratio);
    if (L.R_L > 0) t += fmt::format("R_L20 = {:.9g}\n", L.R_L);
  }
  for (const auto& b : s.section.barriers) t += fmt::format("\n[[barriers]]\nname = \"{}\"\nline = {}\n", b.name, pts_toml(b.line));
  for (const auto& b : s.section.structures)
    t += fmt::format("\n[[structures]]\nname = \"{}\"\nline = {}\n", b.name, pts_toml(b.line));
  const auto& so = s.search;
  t += "\n[search]\n";
  for (auto [k, v] : {std::pair{"xc_min_m", so.xc_min}, {"xc_max_m", so.xc_max}, {"yc_min_m", so.yc_min},
                      {"yc_max_m", so.yc_max}, {"yt_min_m", so.yt_min}, {"yt_max_m", so.yt_max}})
    if (std::isfinite(v)) t += fmt::format("{} = {:.9g}\n", k, v);
  t += fmt::format("nx = {}\nny = {}\nnt = {}\n", so.nx, so.ny, so.nt);
  return t;
}

// ---- the case file (the same case and geometry as the DEM run) --------------------------------
Setup from_case(const fs::path& path) {
  const io::CaseFile cf = io::CaseFile::load(path, opts.set);
  auto c = verification::sliprun::from_case(cf);
  Setup s;
  s.section = std::move(c.section);
  s.name = c.name;
  s.H = c.H;
  s.crest_x = c.crest_x;
  s.search = c.search;
  return s;
}

double json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  const std::regex re("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)");
  if (std::regex_search(text, m, re)) return std::stod(m[1]);
  return kNaN;
}

// ---- outputs --------------------------------------------------------------------------------
std::string section_csv(const slip::Section& s) {
  std::string t = "kind,name,loop,x_m,y_m\n";
  for (const auto& L : s.layers) {
    for (auto v : L.polygon) t += fmt::format("layer,{},0,{:.9g},{:.9g}\n", L.name, v.x, v.y);
    for (size_t h = 0; h < L.holes.size(); ++h)
      for (auto v : L.holes[h]) t += fmt::format("layer,{},{},{:.9g},{:.9g}\n", L.name, h + 1, v.x, v.y);
  }
  for (auto v : s.river_water) t += fmt::format("river_water,water,0,{:.9g},{:.9g}\n", v.x, v.y);
  for (auto v : s.water_table) t += fmt::format("water_table,water_table,0,{:.9g},{:.9g}\n", v.x, v.y);
  for (size_t k = 0; k < s.barriers.size(); ++k)  // loop: one polyline each (a wall may have several)
    for (auto v : s.barriers[k].line) t += fmt::format("barrier,{},{},{:.9g},{:.9g}\n", s.barriers[k].name, k, v.x, v.y);
  for (size_t k = 0; k < s.structures.size(); ++k)
    for (auto v : s.structures[k].line)
      t += fmt::format("structure,{},{},{:.9g},{:.9g}\n", s.structures[k].name, k, v.x, v.y);
  return t;
}

// The layers' properties (for the figure's legend): name, γ, φ, c, R_L20, improved ground.
std::string layers_csv(const slip::Section& s) {
  std::string t = "name,unit_weight_N_per_m3,phi_deg,c_Pa,R_L20,improved\n";
  for (const auto& L : s.layers)
    t += fmt::format("{},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", L.name, L.unit_weight, L.phi / kDeg, L.c, L.R_L,
                     std::find(s.improved.begin(), s.improved.end(), L.name) != s.improved.end() ? 1 : 0);
  return t;
}

std::string centres_csv(const slip::SearchResult& r) {
  std::string t = "xc_m,yc_m,fs_min\n";
  for (size_t j = 0; j < r.ys.size(); ++j)
    for (size_t i = 0; i < r.xs.size(); ++i) {
      const double f = r.fs_grid[j * r.xs.size() + i];
      t += fmt::format("{:.9g},{:.9g},{}\n", r.xs[i], r.ys[j], std::isfinite(f) ? fmt::format("{:.9g}", f) : "");
    }
  return t;
}

std::string slices_csv(const slip::Result& r, const slip::Section& s) {
  std::string t = fmt::format("# circle xc_m={:.9g} yc_m={:.9g} R_m={:.9g} Fs={:.9g} direction={}\n", r.circle.xc,
                              r.circle.yc, r.circle.R, r.Fs, r.direction > 0 ? "toward -x" : "toward +x");
  t += "x_m,b_m,y_base_m,y_top_m,alpha_rad,W_N_per_m,u_Pa,du_Pa,sigma_v_eff_Pa,F_L,c_Pa,phi_rad,layer\n";
  for (const auto& q : r.slices)
    t += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{},{:.9g},{:.9g},{}\n", q.x, q.b,
                     q.y_base, q.y_top, q.alpha, q.W, q.u, q.du, q.sigma_v_eff,
                     std::isfinite(q.F_L) ? fmt::format("{:.6g}", q.F_L) : "", q.c, q.phi,
                     q.layer >= 0 ? s.layers[q.layer].name : "water");
  return t;
}

void circle_json(io::JsonObject& j, const std::string& tag, const slip::Result& r) {
  const std::string p = "fs_" + tag + "_";
  j.set("fs_" + tag, r.Fs);
  j.set(p + "xc_m", r.circle.xc);
  j.set(p + "yc_m", r.circle.yc);
  j.set(p + "R_m", r.circle.R);
  j.set(p + "x_entry_m", r.x_entry);
  j.set(p + "x_exit_m", r.x_exit);
  j.set(p + "direction", r.direction > 0 ? "toward -x (river side)" : "toward +x (land side)");
}

std::string unique_names(const std::vector<slip::Barrier>& v) {
  std::vector<std::string> seen;
  std::string n;
  for (const auto& b : v)
    if (std::find(seen.begin(), seen.end(), b.name) == seen.end()) {
      seen.push_back(b.name);
      n += (n.empty() ? "" : ", ") + b.name;
    }
  return n;
}

// The rule for countermeasures, printed with every result (docs/slip.md, "Countermeasures").
std::string structures_note(const slip::Section& s) {
  std::string t;
  if (!s.improved.empty()) {
    std::string n;
    for (const auto& m : s.improved) n += (n.empty() ? "" : ", ") + m;
    t += fmt::format("Improved ground ({}) counts with its own strength (c, φ of the material) where a slip surface "
                     "cuts it.\n",
                     n);
  }
  if (!s.structures.empty())
    t += fmt::format("NOTE: {} NOT COUNTED: a slip surface may cross it and gets no resisting force from it "
                     "(--structures barrier: no circle may cross it, the other bound).\n",
                     unique_names(s.structures));
  if (!s.barriers.empty())
    t += fmt::format("Barriers (no slip surface may cross them): {}.\n", unique_names(s.barriers));
  return t.empty() ? t : t + "\n";
}

// "Fs(kh): slip surface in ...; crosses ..." with the same in slip.json.
std::string where_text(io::JsonObject& j, const std::string& label, const std::string& tag, const slip::Result& r,
                       const slip::Section& s) {
  const auto cuts = slip::layer_cuts(r, s);
  const auto xs = slip::crossings(r, s.structures);
  bool improved = false;
  for (const auto& c : cuts) improved = improved || c.improved;
  j.set("fs_" + tag + "_cuts", slip::cuts_text(cuts));
  j.set("fs_" + tag + "_cuts_improved_ground", improved);
  j.set("fs_" + tag + "_crosses_uncounted", slip::crossings_text(xs));
  std::string t = fmt::format("{} slip surface: {}", label, slip::cuts_text(cuts));
  if (!s.structures.empty()) t += fmt::format("; crosses (not counted): {}", slip::crossings_text(xs));
  return t + "\n";
}

// exactly one section source, and k_h in [0, 1]
void check_opts() {
  const int sources = !opts.case_file.empty() + !opts.section_file.empty() + !opts.builtin.empty();
  if (sources != 1)
    throw InputError("", "ryudo slip", fmt::format("{} section sources", sources),
                     "exactly one of CASE.toml, --section FILE, --builtin NAME");
  if (!(opts.kh >= 0 && opts.kh <= 1))
    throw InputError("", "--kh", fmt::format("{}", opts.kh), "a horizontal seismic coefficient in [0, 1]");
}

// The section from its source (a case, a section file, a built-in dike) with the command line's
// structures rule, H and crest.
Setup section_from_opts() {
  Setup st;
  if (!opts.case_file.empty()) st = from_case(opts.case_file);
  else if (!opts.section_file.empty()) st = read_section_file(opts.section_file);
  else {
    auto d = verification::slipref::dike(opts.builtin);
    st.section = d.section;
    st.name = d.name;
    st.H = d.H;
    st.crest_x = d.crest_x;
    st.search = d.search;
  }
  if (opts.structures != "walls" && opts.structures != "ignore" && opts.structures != "barrier")
    throw InputError("", "--structures", "'" + opts.structures + "'", "walls (default), ignore or barrier");
  slip::apply_structures(st.section, opts.structures);
  if (std::isfinite(opts.H)) st.H = opts.H;
  if (std::isfinite(opts.crest_x)) st.crest_x = opts.crest_x;
  if (opts.no_crest) st.crest_x = kNaN;
  return st;
}

// --du RUN: the excess pore pressure from a DEM run's last state (and its settlement and H, unless given)
void du_from_run(Setup& st, double& settlement) {
  auto P = verification::sliprun::du_points_from_run(opts.du_dir);
  log::info("slip: du from {} ({} discs)", P->source, P->p.size());
  st.section.excess_pressure = [P](Vec2 q, const slip::Layer&, double sv) { return std::max(0.0, P->at(q)) * sv; };
  const fs::path sj = fs::path(opts.du_dir) / "summary.json";
  if (fs::exists(sj)) {
    const std::string text = read_file(sj);
    if (std::isnan(settlement)) settlement = json_number(text, "crest_settlement_m");
    if (std::isnan(st.H)) st.H = json_number(text, "H_m");
  }
}

// slip.json's and report.md's head: how the factors are computed
std::string report_head(const Setup& st, slip::Method method, io::JsonObject& j) {
  j.set("version", kVersion);
  j.set("section", st.name);
  j.set("method", slip::to_string(method));
  j.set("kh", opts.kh);
  j.set("kh_liquefaction", st.section.kh_liquefaction);
  j.set("min_depth_m", opts.min_depth);
  j.set("slices", opts.slices);
  j.set("du_source", !opts.du_dir.empty() ? "DEM run " + opts.du_dir : "L_u from F_L or per-layer du_ratio");
  if (std::isfinite(st.crest_x)) j.set("through_x_m", st.crest_x);
  std::string md = fmt::format("# Circular slip: {}\n\nmethod {}, k_h = {:g}, minimum slip depth {:g} m{}\n\n", st.name,
                               slip::to_string(method), opts.kh, opts.min_depth,
                               std::isfinite(st.crest_x) ? fmt::format(", circles through x = {:g} m (crest)", st.crest_x)
                                                         : std::string());
  if (!opts.cut.empty()) {
    std::string c;
    for (const auto& p : opts.cut) c += (c.empty() ? "" : ", ") + p;
    md += fmt::format("Only circles whose slip surface cuts {} (--cut).\n\n", c);
    j.set("must_cut", c);
  }
  md += structures_note(st.section);
  j.set("structures", opts.structures);
  return md;
}

// Fs(kh) and Fs(du): on the --circle given, or the critical circles of the search; their rows of the
// report's table (md), what they cut and cross (where), their files in `out`
void factors(const Setup& st, slip::Analyzer& a, const slip::Options& okh, const slip::Options& odu, const fs::path& out,
             io::JsonObject& j, std::string& md, std::string& where, double& fs_kh, double& fs_du) {
  if (opts.circle.size() == 3) {
    const slip::Circle c{opts.circle[0], opts.circle[1], opts.circle[2]};
    for (auto [label, o, tag] : {std::tuple{"Fs(kh)", okh, "kh"}, std::tuple{"Fs(du)", odu, "du"}}) {
      auto r = a.evaluate_or_throw(c, o);
      circle_json(j, tag, r);
      where += where_text(j, label, tag, r, st.section);
      write_file_atomic(out / fmt::format("slices_{}.csv", tag), slices_csv(r, st.section));
      (std::string(tag) == "kh" ? fs_kh : fs_du) = r.Fs;
      const auto cls = verification::table4::from_fs(
          std::string(tag) == "kh" ? verification::table4::Method::kh : verification::table4::Method::du, r.Fs);
      md += fmt::format("| {} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f}–{:.2f} | {} ({}) |\n", label, r.Fs, r.circle.xc,
                        r.circle.yc, r.circle.R, r.x_entry, r.x_exit, cls.settlement_text, cls.fs_text);
      log::info("slip: {} = {:.4f} on the given circle", label, r.Fs);
    }
  } else if (!opts.circle.empty()) {
    throw InputError("", "--circle", fmt::format("{} numbers", opts.circle.size()), "xc,yc,R in m");
  } else {
    for (auto [label, o, tag] : {std::tuple{"Fs(kh)", okh, "kh"}, std::tuple{"Fs(du)", odu, "du"}}) {
      auto r = slip::search(a, o, st.search);
      const auto& c = r.critical;
      if (!c.valid) {
        log::warn("slip: {}: {}; the section does not slide (Fs = inf)", label, c.reason);
        j.set_null("fs_" + std::string(tag));
        md += fmt::format("| {} | inf | – | – | – | – | 0 ({}) |\n", label, c.reason);
        continue;
      }
      circle_json(j, tag, c);
      where += where_text(j, label, tag, c, st.section);
      j.set(std::string("fs_") + tag + "_circles_tried", r.circles_tried);
      const auto cls = verification::table4::from_fs(
          std::string(tag) == "kh" ? verification::table4::Method::kh : verification::table4::Method::du, c.Fs);
      md += fmt::format("| {} | {:.3f} | {:.2f} | {:.2f} | {:.2f} | {:.2f}–{:.2f} | {} ({}) |\n", label, c.Fs, c.circle.xc,
                        c.circle.yc, c.circle.R, c.x_entry, c.x_exit, cls.settlement_text, cls.fs_text);
      write_file_atomic(out / fmt::format("centres_{}.csv", tag), centres_csv(r));
      write_file_atomic(out / fmt::format("slices_{}.csv", tag), slices_csv(c, st.section));
      (std::string(tag) == "kh" ? fs_kh : fs_du) = c.Fs;
      log::info("slip: {} = {:.4f}, critical circle ({:.2f}, {:.2f}) m, R = {:.2f} m, {} circles", label, c.Fs,
                c.circle.xc, c.circle.yc, c.circle.R, r.circles_tried);
    }
  }
}

// the DEM settlement (given, or the --du run's) against Table 4
void settlement_class(const Setup& st, double settlement, verification::table4::Rule rule, io::JsonObject& j, std::string& md) {
  if (std::isfinite(settlement)) {
    j.set("crest_settlement_m", settlement);
    if (std::isfinite(st.H) && st.H > 0) {
      const double sh = settlement / st.H;
      j.set("crest_settlement_over_H", sh);
      verification::table4::add_settlement(j, sh, rule);
      const auto c = verification::table4::from_settlement(verification::table4::Method::du, sh, rule);
      md += fmt::format("\nDEM crest settlement {:.3f} m = {:.3f} H ⇒ {} ({} rule)\n", settlement, sh, c.fs_text,
                        verification::table4::to_string(rule));
    }
  }
}

int run() {
  check_opts();
  const slip::Method method = slip::method_from_string(opts.method);
  const auto rule = verification::table4::rule_from_string(opts.rule);
  Setup st = section_from_opts();
  if (!opts.write_section.empty()) {
    slip::validate(st.section);
    write_file_atomic(opts.write_section, section_toml(st));
    log::info("slip: section '{}' written to {}", st.name, opts.write_section);
    return 0;
  }
  double settlement = opts.settlement;
  if (!opts.du_dir.empty()) du_from_run(st, settlement);
  slip::Analyzer a(st.section);
  slip::Options okh, odu;
  okh.method = odu.method = method;
  okh.kh = opts.kh;
  okh.slices = odu.slices = opts.slices;
  okh.min_depth = odu.min_depth = opts.min_depth;
  odu.excess_pressure = true;
  okh.through_x = odu.through_x = st.crest_x;
  okh.must_cut = odu.must_cut = opts.cut;
  slip::validate(okh);
  a.check_layers(okh);
  const fs::path out = fs::path(opts.out.empty() ? app::default_out_dir() : opts.out) / st.name / "slip";
  io::JsonObject j;
  std::string md = report_head(st, method, j);
  md += "| quantity | Fs | x_c (m) | y_c (m) | R (m) | entry–exit (m) | expected settlement (Table 4) |\n|---|---|---|---|---|---|---|\n";
  std::string where;  // what each critical slip surface cuts and crosses
  double fs_kh = kNaN, fs_du = kNaN;
  factors(st, a, okh, odu, out, j, md, where, fs_kh, fs_du);
  md += "\n" + where;
  verification::table4::add_safety_factors(j, fs_kh, fs_du);
  if (std::isfinite(st.H)) j.set("H_m", st.H);
  settlement_class(st, settlement, rule, j, md);
  md += "\n" + verification::table4::rule_text(verification::table4::Method::du, rule) + "\n";
  write_file_atomic(out / "section.csv", section_csv(st.section));
  write_file_atomic(out / "layers.csv", layers_csv(st.section));
  write_file_atomic(out / "slip.json", j.dump());
  write_file_atomic(out / "report.md", md);
  fmt::print("{}", md);
  log::info("slip: results in {}", out.string());
  return 0;
}

app::CommandRegistrar reg("slip", [](CLI::App& root) {
  auto* sub = root.add_subcommand("slip", "circular-slip safety factors Fs(kh) and Fs(du) with Table 4 classes");
  sub->add_option("case", opts.case_file, "case file (the same case and geometry as the DEM run)");
  sub->add_option("--section", opts.section_file, "a section file (TOML, docs/slip.md) instead of a case");
  sub->add_option("--builtin", opts.builtin, "a built-in section: yodogawa_damaged, yodogawa_undamaged, nakagawa_existing");
  sub->add_option("--kh", opts.kh, "horizontal seismic coefficient for Fs(kh), in [0, 1] (default 0.18)");
  sub->add_option("--method", opts.method, "fellenius (modified, default) or bishop (simplified, iterated)");
  sub->add_option("--du", opts.du_dir,
                  "take du from a finished DEM run folder (its last particle snapshot, or slip_du_points.csv)");
  sub->add_option("--set", opts.set, "override a case key: --set key=value (repeatable; with CASE.toml)");
  sub->add_option("--min-depth", opts.min_depth, "minimum slip depth in m (default 1)");
  sub->add_option("--slices", opts.slices, "slices per circle (default 100)");
  sub->add_option("--through-x", opts.crest_x, "only circles whose slip mass reaches under this x (m); default: the crest");
  sub->add_flag("--all-circles", opts.no_crest, "do not require the circle to pass under the crest");
  sub->add_option("--circle", opts.circle, "evaluate one circle: xc yc R (m) instead of searching")->expected(3);
  sub->add_option("--cut", opts.cut,
                  "only circles whose slip surface cuts this layer (repeatable; NAME* matches by prefix, e.g. DMM_*)");
  sub->add_option("--structures", opts.structures,
                  "walls (default: inner walls such as the sheet pile are never crossed, piles are crossed and not counted), "
                  "ignore (nothing counted) or barrier (nothing crossed)");
  sub->add_option("--H", opts.H, "embankment height H in m (Table 4)");
  sub->add_option("--settlement", opts.settlement, "a DEM crest settlement in m (Table 4 class it implies)");
  sub->add_option("--rule", opts.rule, "Table 4 inverse rule: interval (default) or nearest");
  sub->add_option("--write-section", opts.write_section, "write the section as a section file and stop");
  sub->add_option("--out", opts.out, "output root (default: $RYUDO_OUT or ./out)");
  return []() -> int { return run(); };
});
}  // namespace
