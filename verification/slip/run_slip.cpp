#include "verification/slip/run_slip.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "core/error.hpp"
#include "core/log.hpp"
#include "io/case.hpp"
#include "io/spec_material.hpp"
#include "io/spec_modifier.hpp"
#include "io/spec_pile.hpp"
#include "io/spec_run.hpp"
#include "io/geometry.hpp"
#include "io/json.hpp"
#include "verification/table4.hpp"

namespace fs = std::filesystem;

namespace ryudo::verification::sliprun {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = M_PI / 180;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(p.string(), "", "cannot be read", "a readable file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

// ---- the section of a case ----------------------------------------------------------------------
std::string material_without_strength(const io::CaseFile& cf) {
  for (const auto& m : io::read_materials(cf))
    if (!m.phi_deg) return m.where;
  return "";
}

CaseSection from_case(const io::CaseFile& cf, const io::Geometry* geometry) {
  CaseSection s;
  s.name = cf.name();
  s.section.name = cf.path().string();
  const io::GeometrySpec gs = io::read_geometry_spec(cf);
  const io::Geometry g = geometry ? *geometry
                         : gs.kind == "box" ? io::box_geometry(gs.width_m, gs.height_m)
                                            : io::load_geometry(cf.file("geometry.file"));
  const std::vector<io::MaterialSpec> materials = io::read_materials(cf);
  for (const auto& mt : materials) {
    const std::string& k = mt.where;
    const std::string& group = mt.group;
    const io::Region* r = g.region(group);
    if (!r) cf.fail(k + ".group", "no physical surface '" + group + "' in the geometry", "one of the geometry's regions");
    if (!mt.phi_deg && !mt.c_Pa)
      cf.fail(k, "a layer without strength (no phi_deg, no c_Pa)",
              "phi_deg and c_Pa for the circular-slip method (docs/case-format.md)");
    if (!mt.phi_deg)
      cf.fail(k + ".phi_deg", "missing", "the friction angle for the circular-slip method (0 for a clay with c_Pa)");
    if (r->loops.empty()) continue;
    slip::Layer L;
    L.name = mt.name;
    L.polygon = r->loops[0];
    for (size_t h = 1; h < r->loops.size(); ++h) L.holes.push_back(r->loops[h]);  // further loops are holes
    L.unit_weight = mt.unit_weight;
    L.phi = *mt.phi_deg * kDeg;
    L.c = mt.c_Pa.value_or(0.0);
    L.R_L = mt.R_L20.value_or(0.0);
    s.section.layers.push_back(std::move(L));
  }
  if (gs.water_table) {
    s.section.water_table = *gs.water_table;
  } else if (gs.water_level_m) {
    const double y = *gs.water_level_m;
    s.section.water_table = {{g.lo.x, y}, {g.hi.x, y}};
  } else if (gs.water_table_curve) {
    const std::string c = *gs.water_table_curve;
    auto it = g.curves.find(c);
    if (it == g.curves.end() || it->second.empty())
      cf.fail("geometry.water_table_curve", "no physical curve '" + c + "'", "a physical curve of the geometry");
    auto w = it->second.front();
    if (w.size() > 1 && w.front().x > w.back().x) std::reverse(w.begin(), w.end());
    s.section.water_table = w;
  }
  // Countermeasures (docs/slip.md, "Countermeasures"). Improved ground: a material whose group a
  // bond modifier covers (the DMM zones) is a layer like any other, counted with its c and φ; it is
  // listed so the results can say whether a slip surface cuts it. Piles (piles.*.axis) and walls
  // inside the section (geometry.walls other than its outline, e.g. the sheet pile) are structures:
  // ignored by the slip (no resisting force) and reported where a critical circle crosses them.
  std::map<std::string, bool> bonded_groups;
  for (const auto& m : io::read_modifier_keys(cf))
    if (m.kind == "bond" && m.group_given) bonded_groups[m.group] = true;
  for (const auto& mt : materials)
    if (bonded_groups.count(mt.group)) s.section.improved.push_back(mt.name);
  // (the base: geometry.base, else the first wall, as the run takes it)
  if (!gs.walls.empty()) {
    const double eps = 1e-6 * std::max(1.0, g.hi.x - g.lo.x);
    for (const auto& w : gs.walls) {
      if (w == gs.base) continue;
      auto it = g.curves.find(w);
      if (it == g.curves.end()) continue;
      for (const auto& line : it->second) {
        bool inside = false;
        for (auto v : line) inside = inside || (v.x > g.lo.x + eps && v.x < g.hi.x - eps && v.y > g.lo.y + eps);
        if (inside && line.size() >= 2) s.section.structures.push_back({"wall " + w, line, true});
      }
    }
  }
  for (const auto& p : io::read_pile_keys(cf))  // (piles.*.axis is required)
    s.section.structures.push_back({"pile " + p.name, p.axis, false});
  const io::OutputsSpec out = io::read_outputs_spec(cf);
  if (out.H_m) s.H = *out.H_m;
  if (out.crest) s.crest_x = 0.5 * (out.crest->first + out.crest->second);
  return s;
}

// ---- Δu points ------------------------------------------------------------------------------------
void DuPoints::build_grid() {
  double xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
  for (auto q : p) xmin = std::min(xmin, q.x), xmax = std::max(xmax, q.x), ymin = std::min(ymin, q.y), ymax = std::max(ymax, q.y);
  x0 = xmin;
  y0 = ymin;
  nx = static_cast<int>((xmax - xmin) / cell) + 1;
  ny = static_cast<int>((ymax - ymin) / cell) + 1;
  grid.assign(static_cast<size_t>(nx) * ny, {});
  for (size_t k = 0; k < p.size(); ++k) {
    const int i = static_cast<int>((p[k].x - xmin) / cell), j = static_cast<int>((p[k].y - ymin) / cell);
    grid[static_cast<size_t>(j) * nx + i].push_back(static_cast<int>(k));
  }
}

double DuPoints::at(Vec2 q) const {
  const int ci = static_cast<int>(std::floor((q.x - x0) / cell)), cj = static_cast<int>(std::floor((q.y - y0) / cell));
  double sum = 0, best = 1e300, best_ru = 0;
  int n = 0;
  for (int ring = 1; ring <= 4 && n == 0; ++ring)
    for (int j = cj - ring; j <= cj + ring; ++j)
      for (int i = ci - ring; i <= ci + ring; ++i) {
        if (i < 0 || j < 0 || i >= nx || j >= ny) continue;
        for (int k : grid[static_cast<size_t>(j) * nx + i]) {
          const double d = norm(p[k] - q);
          if (d <= cell) { sum += ru[k]; ++n; }
          if (d < best) { best = d; best_ru = ru[k]; }
        }
      }
  return n ? sum / n : best_ru;
}

namespace {
std::shared_ptr<DuPoints> from_csv(const fs::path& f) {
  std::ifstream in(f);
  std::string line;
  std::getline(in, line);
  if (line.rfind("x_m,y_m,u_ratio", 0) != 0)
    throw InputError(f.string(), "line 1", "header '" + line + "'", "x_m,y_m,u_ratio");
  auto P = std::make_shared<DuPoints>();
  P->source = f.string();
  int ln = 1;
  while (std::getline(in, line)) {
    ++ln;
    if (line.empty()) continue;
    double x, y, r;
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf", &x, &y, &r) != 3 || !std::isfinite(r) || !std::isfinite(x) ||
        !std::isfinite(y))
      throw InputError(f.string(), fmt::format("line {}", ln), "'" + line + "'", "three numbers x_m,y_m,u_ratio");
    P->p.push_back({x, y});
    P->ru.push_back(r);
  }
  if (P->p.empty()) throw InputError(f.string(), "", "no discs", "one row per disc");
  P->build_grid();
  return P;
}

std::string attr(const std::string& tag, const std::string& name) {
  const auto k = tag.find(" " + name + "=\"");
  if (k == std::string::npos) return "";
  const auto a = k + name.size() + 3, b = tag.find('"', a);
  return b == std::string::npos ? "" : tag.substr(a, b - a);
}
}  // namespace

std::shared_ptr<DuPoints> du_points_from_vtu(const fs::path& vtu) {
  const std::string text = slurp(vtu);
  const std::string marker = "<AppendedData encoding=\"raw\">";
  const auto am = text.find(marker);
  const auto us = am == std::string::npos ? am : text.find('_', am + marker.size());
  if (us == std::string::npos || text.find("header_type=\"UInt64\"") == std::string::npos)
    throw InputError(vtu.string(), "AppendedData", "not found",
                     "a particle snapshot written by ryudo (raw appended data, UInt64 headers)");
  const size_t blob = us + 1;
  const std::string head = text.substr(0, am);
  size_t n = 0;
  {
    const auto pk = head.find("<Piece ");
    if (pk != std::string::npos) n = std::stoul("0" + attr(head.substr(pk, head.find('>', pk) - pk), "NumberOfPoints"));
  }
  // DataArray name → (offset, type, components); the Points array is named "Points".
  struct Arr { size_t offset; std::string type; int comps; };
  std::map<std::string, Arr> arrays;
  const auto points_at = head.find("<Points>");
  size_t pos = 0;
  while ((pos = head.find("<DataArray ", pos)) != std::string::npos) {
    const auto end = head.find('>', pos);
    const std::string tag = head.substr(pos, end - pos);
    std::string name = attr(tag, "Name");
    if (name.empty() && points_at != std::string::npos && pos > points_at && arrays.count("Points") == 0) name = "Points";
    const std::string off = attr(tag, "offset"), nc = attr(tag, "NumberOfComponents");
    if (!name.empty() && !off.empty()) arrays[name] = {std::stoul(off), attr(tag, "type"), nc.empty() ? 1 : std::stoi(nc)};
    pos = end;
  }
  auto doubles = [&](const std::string& name, int comps) {
    auto it = arrays.find(name);
    if (it == arrays.end() || it->second.type != "Float64" || it->second.comps != comps)
      throw InputError(vtu.string(), name, "point array missing or of another type",
                       fmt::format("Float64 with {} component(s) (docs/outputs.md)", comps));
    const size_t at = blob + it->second.offset;
    uint64_t bytes = 0;
    if (at + sizeof(bytes) > text.size()) throw InputError(vtu.string(), name, "truncated", "a whole snapshot");
    std::memcpy(&bytes, text.data() + at, sizeof(bytes));
    if (bytes != n * comps * sizeof(double) || at + sizeof(bytes) + bytes > text.size())
      throw InputError(vtu.string(), name, fmt::format("{} bytes", bytes),
                       fmt::format("{} values of 8 bytes", n * comps));
    std::vector<double> v(n * comps);
    std::memcpy(v.data(), text.data() + at + sizeof(bytes), bytes);
    return v;
  };
  const auto pts = doubles("Points", 3), disp = doubles("displacement_m", 3), ru = doubles("u_ratio", 1);
  auto P = std::make_shared<DuPoints>();
  P->source = vtu.string();
  for (size_t i = 0; i < n; ++i) {
    P->p.push_back({pts[3 * i] - disp[3 * i], pts[3 * i + 1] - disp[3 * i + 1]});
    P->ru.push_back(ru[i]);
  }
  if (P->p.empty()) throw InputError(vtu.string(), "", "no discs", "a particle snapshot with discs");
  P->build_grid();
  return P;
}

std::shared_ptr<DuPoints> du_points_from_run(const fs::path& dir) {
  const fs::path csv = dir / "slip_du_points.csv";
  if (fs::exists(csv)) return from_csv(csv);
  const fs::path pvd = dir / "particles.pvd";
  if (!fs::exists(pvd))
    throw InputError(dir.string(), "", "neither particles.pvd nor slip_du_points.csv found",
                     "a run folder OUT/<name>/ of `ryudo run`, or x_m,y_m,u_ratio per disc in slip_du_points.csv "
                     "(python3 tools/fig_slip.py du-from-run RUN_DIR writes it from a snapshot)");
  const std::string text = slurp(pvd);
  std::string last;
  for (size_t pos = 0; (pos = text.find("<DataSet ", pos)) != std::string::npos; ++pos)
    last = attr(text.substr(pos, text.find('>', pos) - pos), "file");
  if (last.empty()) throw InputError(pvd.string(), "DataSet", "no snapshot", "at least one DataSet file=...");
  return du_points_from_vtu(dir / last);
}

// ---- the run's summary block ------------------------------------------------------------------------
namespace {
void circle_keys(io::JsonObject& j, const std::string& p, const slip::Result& r) {
  j.set(p, r.Fs);
  j.set(p + "_xc_m", r.circle.xc);
  j.set(p + "_yc_m", r.circle.yc);
  j.set(p + "_R_m", r.circle.R);
  j.set(p + "_x_entry_m", r.x_entry);
  j.set(p + "_x_exit_m", r.x_exit);
  j.set(p + "_direction", r.direction > 0 ? "toward -x (river side)" : "toward +x (land side)");
}
}  // namespace

namespace {
void add_block(const io::CaseFile& cf, const fs::path& run_dir, io::JsonObject& j, const io::Geometry* geometry) {
  auto skip = [&](const std::string& why) {
    log::info("slip: not computed for this run: {}", why);
    j.set("slip_skipped", why);
  };
  const io::OutputsSpec out = io::read_outputs_spec(cf);
  if (!out.slip) return skip("outputs.slip = false");
  if (!out.crest || !out.H_m) return;  // not a dike: nothing to say
  if (const std::string m = material_without_strength(cf); !m.empty())
    return skip(m + " has no phi_deg (and c_Pa) for the circular-slip method");
  const auto t0 = std::chrono::steady_clock::now();
  CaseSection cs = from_case(cf, geometry);
  slip::apply_structures(cs.section, "walls");  // as `ryudo slip` does by default (docs/slip.md)
  const std::string& mname = out.slip_method;
  const slip::Method method = slip::method_from_string(mname);
  const double kh = out.slip_kh;
  slip::Options okh, odu;
  okh.method = odu.method = method;
  okh.kh = kh;
  odu.excess_pressure = true;
  okh.through_x = odu.through_x = cs.crest_x;
  slip::validate(okh);

  j.set("slip_method", slip::to_string(method));
  j.set("slip_kh", kh);
  j.set("slip_min_depth_m", okh.min_depth);
  j.set("slip_through_x_m", cs.crest_x);
  {
    std::string b, n, im;
    for (const auto& x : cs.section.barriers)
      if (b.find(x.name) == std::string::npos) b += (b.empty() ? "" : ", ") + x.name;
    for (const auto& x : cs.section.structures)
      if (n.find(x.name) == std::string::npos) n += (n.empty() ? "" : ", ") + x.name;
    for (const auto& m : cs.section.improved) im += (im.empty() ? "" : ", ") + m;
    j.set("slip_structures",
          "barriers (never crossed): " + (b.empty() ? std::string("none") + "" : b) +
              "; crossed and not counted: " + (n.empty() ? std::string("none") : n) +
              "; improved ground counted with its c, phi: " + (im.empty() ? std::string("none") : im));
    if (!n.empty()) log::info("slip: {} not counted (a slip surface may cross it with no resisting force)", n);
  }
  double fs[3] = {kNaN, kNaN, kNaN};
  const char* keys[3] = {"slip_fs_kh", "slip_fs_du", "slip_fs_du_FL"};
  std::shared_ptr<DuPoints> P = du_points_from_run(run_dir);
  for (int pass = 0; pass < 3; ++pass) {
    slip::Section sec = cs.section;
    if (pass == 1) sec.excess_pressure = [P](Vec2 q, const slip::Layer&, double sv) { return std::max(0.0, P->at(q)) * sv; };
    const slip::Analyzer a(sec);
    const auto r = slip::search(a, pass == 0 ? okh : odu, cs.search);
    if (!r.critical.valid) {
      log::warn("slip: {}: {}; the section does not slide (Fs = inf)", keys[pass], r.critical.reason);
      j.set_null(keys[pass]);
      continue;
    }
    circle_keys(j, keys[pass], r.critical);
    j.set(std::string(keys[pass]) + "_cuts", slip::cuts_text(slip::layer_cuts(r.critical, a.section())));
    j.set(std::string(keys[pass]) + "_crosses_uncounted",
          slip::crossings_text(slip::crossings(r.critical, a.section().structures)));
    fs[pass] = r.critical.Fs;
  }
  table4::add_safety_factors(j, fs[0], fs[1]);
  if (std::isfinite(fs[2]))
    j.set("table4_settlement_from_fs_du_FL_over_H",
          table4::from_fs(table4::Method::du, fs[2]).settlement_over_H);
  j.set("slip_du_source", "U/sigma_ini at the end of this run, discs at their settled positions (" + P->source + ")");
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  j.set("slip_wall_time_s", secs);
  auto txt = [](double f) { return std::isfinite(f) ? fmt::format("{:.3f}", f) : std::string("inf"); };
  log::info("slip ({}, circles through x = {:.2f} m): Fs(kh = {:g}) = {}, Fs(du from this run) = {}, "
            "Fs(du from F_L) = {}  ({:.1f} s)",
            slip::to_string(method), cs.crest_x, kh, txt(fs[0]), txt(fs[1]), txt(fs[2]), secs);
}
}  // namespace

void add_to_run_summary(const io::CaseFile& cf, const fs::path& run_dir, io::JsonObject& j, const io::Geometry* geometry) {
  // The DEM results are already computed: a slip failure is reported, never fatal to the run.
  try {
    add_block(cf, run_dir, j, geometry);
  } catch (const std::exception& e) {
    log::warn("slip: not computed: {}", e.what());
    j.set("slip_error", std::string(e.what()));
  }
}

}  // namespace ryudo::verification::sliprun
