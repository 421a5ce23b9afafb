#include "io/case_checks.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "core/error.hpp"
#include "dem/law_names.hpp"
#include "io/geometry.hpp"

namespace ryudo::io {

namespace {

std::string g(double v) { return fmt::format("{:g}", v); }

// Keys whose schema range starts at 0 but where 0 (or a negative) makes no run: the time step, the
// stage time caps, the embankment height, sizes of discs and piles.
const char* kPositive[] = {
    "run.dt_s", "stages.settle.t_max_s", "stages.settle.iwan_t_max_s", "stages.load.t_max_s", "outputs.H_m",
    "geometry.width_m", "geometry.height_m", "materials.*.radius_m", "materials.*.kn_N_per_m",
    "piles.*.proxy_radius_m", "piles.*.E_Pa", "piles.*.I_m4_per_m", "piles.*.A_m2_per_m", "piles.*.Z_m3_per_m",
    "piles.*.D_m", "piles.*.t_m", "piles.*.spacing_m", "modifiers.*.band_m"};

std::vector<std::string> expand(const CaseFile& c, const std::string& pattern) {
  const auto star = pattern.find(".*.");
  if (star == std::string::npos) return {pattern};
  std::vector<std::string> out;
  const std::string parent = pattern.substr(0, star), rest = pattern.substr(star + 3);
  for (const auto& n : c.table_names(parent)) out.push_back(parent + "." + n + "." + rest);
  return out;
}

const KeySpec* spec(const std::string& path) {
  for (const auto& k : case_schema())
    if (k.path == path) return &k;
  return nullptr;
}

// A unit-slip hint from the ratio of two keys of one material: `key` is outside [lo, hi] × `other`.
void ratio(const CaseFile& c, const std::string& m, const char* key, const char* other, double lo, double hi,
           const char* what, const char* hint_low, const char* hint_high) {
  const std::string a = "materials." + m + "." + key, b = "materials." + m + "." + other;
  if (!c.has(a) || !c.has(b)) return;
  const double va = c.num(a), vb = c.num(b);
  if (!(vb > 0) || !(va > 0)) return;
  const double r = va / vb;
  if (r >= lo && r <= hi) return;
  const KeySpec* s = spec(std::string("materials.*.") + key);
  const std::string u = s && !s->unit.empty() && s->unit != "-" ? " " + s->unit : "";
  c.fail(a,
         fmt::format("{}{} is implausible against {} = {:g}: {} = {:.3g}{}", g(va), u, b, vb, what, r,
                     r < lo ? (*hint_low ? std::string(": ") + hint_low : "") : (*hint_high ? std::string(": ") + hint_high : "")),
         fmt::format("{} within [{:g}, {:g}]", what, lo, hi));
}

}  // namespace

void check_case(const CaseFile& c) {
  // ground.required asks for a calibration of every material: it needs the file that holds them
  if (c.flag("ground.required") && (!c.has("ground.file") || c.str("ground.file").empty()))
    c.fail("ground.required", "true, but the case names no ground.file",
           "ground.file = \"ground.toml\" (the calibration file) beside it, or ground.required = false");
  // run.name: one plain folder name inside --out
  if (c.has("run.name")) {
    const std::string n = c.str("run.name");
    std::string why;
    if (n.empty()) why = "an empty name";
    else if (n == "." || n == "..") why = "'" + n + "' (a folder name that leaves --out or is --out itself)";
    else if (n.find('/') != std::string::npos || n.find('\\') != std::string::npos) why = "'" + n + "' (contains a path separator)";
    else if (n.size() > 200) why = fmt::format("a name of {} characters", n.size());
    else
      for (unsigned char ch : n)
        if (ch < 0x20 || ch == 0x7f) {
          why = fmt::format("a name with the control character 0x{:02x}", ch);
          break;
        }
    if (!why.empty())
      c.fail("run.name", "found " + why,
             "a plain folder name of at most 200 characters: no '/', '\\', control characters, not \"\", \".\" or \"..\" "
             "(results go to OUT/<name>/)");
  }
  // strictly positive keys
  for (const char* p : kPositive)
    for (const auto& key : expand(c, p))
      if (c.has(key) && !(c.num(key) > 0)) {
        const KeySpec* s = spec(p);
        const std::string u = s && !s->unit.empty() && s->unit != "-" ? " " + s->unit : "";
        c.fail(key, "found " + g(c.num(key)) + u + ", out of range",
               "> 0" + u + (std::string(p) == "run.dt_s" ? " (or leave it out for the automatic time step)" : ""));
      }
  // the keys each contact law needs (dem::make_law asks for them only when it builds the model)
  for (const auto& m : c.table_names("materials")) {
    const std::string k = "materials." + m + ".";
    const std::string law = c.str(k + "law");
    std::vector<const char*> need;
    if (dem::is_effective_stress_law(law)) need = {"G_Pa", "tau_max_Pa", "sigma_ini_Pa"};
    if (law == "iwan_sand") need.insert(need.end(), {"K_Pa", "alpha", "beta"});
    for (const char* key : need)
      if (!c.has(k + key)) {
        const KeySpec* s = spec(std::string("materials.*.") + key);
        throw InputError(c.path().string(), k + key,
                         "missing; " + c.where(k + "law").substr(c.path().string().size() + 2) + " is \"" + law + "\", which needs it",
                         s ? s->description + (s->unit.empty() || s->unit == "-" ? "" : " in " + s->unit) : "a value");
      }
    // unit slips that fall inside each key's own range, found from the material's other keys
    ratio(c, m, "G_Pa", "tau_max_Pa", 20, 1e5, "G/τ_max (1 / the reference strain)", "G given in kPa (or τ_max in Pa for kPa·1000)?",
          "τ_max given in kPa, or G in Pa for MPa·1000?");
    ratio(c, m, "K_Pa", "G_Pa", 0.5, 1000, "K/G", "K given in kPa, or G in Pa for MPa?", "G given in kPa, or K in Pa for MPa?");
    ratio(c, m, "K_pp_Pa", "K_Pa", 1e-2, 100, "K_pp/K", "K_pp given in kPa?", "K given in kPa?");
    ratio(c, m, "tau_max_Pa", "sigma_ini_Pa", 0.01, 20, "τ_max/σ_ini (tan φ_max)", "τ_max given in kPa (or σ_ini in Pa for kPa)?",
          "σ_ini given in kPa (or τ_max in Pa for kPa)?");
    ratio(c, m, "kn_N_per_m", "G_Pa", 0.05, 2000, "K_n/G (per metre of thickness)", "K_n given in MN/m, or G in Pa for kPa?",
          "G given in kPa (or MPa), or K_n in N/m for kN/m?");
    ratio(c, m, "ks_N_per_m", "kn_N_per_m", 1e-3, 10, "K_s/K_n", "K_s given in MN/m?", "K_n given in MN/m?");
    ratio(c, m, "bond_ks_N_per_m", "bond_kn_N_per_m", 1e-3, 10, "bond K_s/K_n", "bond_ks given in MN/m?", "bond_kn given in MN/m?");
    ratio(c, m, "c_Pa", "sigma_ini_Pa", 0, 20, "c/σ_ini", "", "c given in Pa for kPa·1000, or σ_ini in kPa?");
  }
  if (c.has("walls.kn_N_per_m") && c.has("walls.ks_N_per_m")) {
    const double r = c.num("walls.ks_N_per_m") / c.num("walls.kn_N_per_m");
    if (c.num("walls.kn_N_per_m") > 0 && !(r >= 1e-3 && r <= 10))
      c.fail("walls.ks_N_per_m", fmt::format("K_s/K_n = {:.3g} is implausible: given in MN/m?", r), "K_s/K_n within [0.001, 10]");
  }
  // two materials in one region: which fills it would depend on the order of the tables
  {
    std::map<std::string, std::string> owner;
    for (const auto& m : c.table_names("materials")) {
      const std::string grp = c.str("materials." + m + ".group");
      if (grp.empty()) continue;  // "": an improve modifier's target, no region (several may have none)
      auto [it, fresh] = owner.emplace(grp, m);
      if (!fresh && c.integer("materials." + m + ".priority") == c.integer("materials." + it->second + ".priority"))
        c.fail("materials." + m + ".group",
               fmt::format("'{}' is already the group of materials.{} (same priority)", grp, it->second),
               "one material per region (or different materials.*.priority where regions overlap)");
    }
  }
  // a modifier's pile must be a pile of the case
  for (const auto& md : c.table_names("modifiers")) {
    const std::string key = "modifiers." + md + ".pile";
    if (!c.has(key)) continue;
    const auto piles = c.table_names("piles");
    if (std::find(piles.begin(), piles.end(), c.str(key)) == piles.end()) {
      std::string have;
      for (const auto& p : piles) have += (have.empty() ? "" : ", ") + p;
      c.fail(key, "no pile named '" + c.str(key) + "' in the case", piles.empty() ? "a [piles.NAME] table" : "one of: " + have);
    }
  }
  // piles: an axis of at least two distinct points; a pipe's wall thinner than its radius
  for (const auto& p : c.table_names("piles")) {
    const std::string k = "piles." + p + ".";
    const auto ax = c.points(k + "axis");
    if (!ax.empty() && ax.size() < 2) c.fail(k + "axis", fmt::format("{} point", ax.size()), "a polyline of at least 2 points");
    for (size_t i = 1; i < ax.size(); ++i)
      if (norm(ax[i] - ax[i - 1]) <= 0) c.fail(k + "axis", fmt::format("points {} and {} coincide", i - 1, i), "distinct points");
    if (c.has(k + "D_m") && c.has(k + "t_m") && !(2 * c.num(k + "t_m") < c.num(k + "D_m")))
      c.fail(k + "t_m", fmt::format("a wall of {:g} m in a pipe of diameter {:g} m", c.num(k + "t_m"), c.num(k + "D_m")),
             "t_m < D_m / 2");
    if (c.has(k + "D_m") && c.has(k + "spacing_m") && c.num(k + "spacing_m") < c.num(k + "D_m"))
      c.fail(k + "spacing_m", fmt::format("{:g} m, less than the diameter D_m = {:g} m", c.num(k + "spacing_m"), c.num(k + "D_m")),
             "a centre-to-centre spacing ≥ D_m");
  }
  // crest window: [x_min, x_max], x_min < x_max (inside the model: check_case_geometry)
  if (c.has("outputs.crest")) {
    const auto w = c.nums("outputs.crest");
    if (w.size() != 2) c.fail("outputs.crest", fmt::format("{} number(s)", w.size()), "[x_min, x_max]");
    if (!(w[0] < w[1])) c.fail("outputs.crest", fmt::format("[{:g}, {:g}] (backwards or empty)", w[0], w[1]), "[x_min, x_max] with x_min < x_max");
  }
}

namespace {

// every material's group names a region of the geometry (gmsh cases; "" has none); the crest window
// lies inside the model
void check_region_names(const CaseFile& c, const Geometry& geo) {
  if (c.str("geometry.kind") == "gmsh")
    for (const auto& m : c.table_names("materials")) {
      const std::string key = "materials." + m + ".group";
      if (c.str(key).empty() || geo.region(c.str(key))) continue;  // "": an improve modifier's target (no region)
      std::string have;
      for (const auto& n : geo.region_names()) have += (have.empty() ? "" : ", ") + n;
      c.fail(key, "no physical surface named '" + c.str(key) + "' in the geometry", "one of: " + have);
    }
  if (c.has("outputs.crest")) {
    const auto w = c.nums("outputs.crest");
    if (w[0] < geo.lo.x - 1e-9 || w[1] > geo.hi.x + 1e-9)
      c.fail("outputs.crest", fmt::format("[{:g}, {:g}] reaches outside the model (x from {:g} to {:g} m)", w[0], w[1], geo.lo.x, geo.hi.x),
             "a window inside the model");
  }
}

void check_sigma_ini(const CaseFile& c, const Geometry& geo) {
  // σ_ini against the weight of the soil above the layer's mid-depth: between the depth below the layer's
  // own top (a lower bound, with the buoyant weight) and below the model's top (an upper bound)
  for (const auto& m : c.table_names("materials")) {
    const std::string k = "materials." + m + ".";
    if (!c.has(k + "sigma_ini_Pa") || !c.has(k + "unit_weight_N_per_m3")) continue;
    const Region* r = geo.region(c.str(k + "group"));
    if (!r || r->loops.empty()) continue;
    double ylo = 1e300, yhi = -1e300;
    for (auto p : r->loops.front()) ylo = std::min(ylo, p.y), yhi = std::max(yhi, p.y);
    const double gt = c.num(k + "unit_weight_N_per_m3"), gb = std::max(gt - 9810.0, 0.25 * gt);
    const double lo = gb * 0.5 * (yhi - ylo), hi = gt * (geo.hi.y - ylo);
    const double s = c.num(k + "sigma_ini_Pa");
    if (s < 0.1 * lo)
      c.fail(k + "sigma_ini_Pa",
             fmt::format("{:g} Pa is implausible against {}unit_weight_N_per_m3 = {:g} for a layer {:g}-{:g} m below the "
                         "model's top: the soil above its mid-depth weighs at least {:.3g} Pa (γ' × half its thickness): given in kPa?",
                         s, k, gt, geo.hi.y - yhi, geo.hi.y - ylo, lo),
             fmt::format("σ_ini within [{:.3g}, {:.3g}] Pa (0.1 × γ' × half the layer's thickness to 10 × γ_t × its "
                         "bottom's depth)", 0.1 * lo, 10 * hi));
    if (s > 10 * hi)
      c.fail(k + "sigma_ini_Pa",
             fmt::format("{:g} Pa is implausible against {}unit_weight_N_per_m3 = {:g}: 10 × γ_t × the depth of the layer's "
                         "bottom is {:.3g} Pa", s, k, gt, 10 * hi),
             fmt::format("σ_ini within [{:.3g}, {:.3g}] Pa", 0.1 * lo, 10 * hi));
  }
}

void check_overlaps(const CaseFile& c, const Geometry& geo) {
  // two material regions overlapping at one priority: which material a disc there gets would be arbitrary
  // (the packer then overfills the overlap). A grid of points over the two regions' common box, each
  // kept away from both boundaries, finds an overlap of more than about 1/40 of the box's side.
  struct Mat { std::string name; const Region* r; long prio; };
  std::vector<Mat> mats;
  for (const auto& m : c.table_names("materials")) {
    const Region* r = geo.region(c.str("materials." + m + ".group"));
    if (r && !r->loops.empty()) mats.push_back({m, r, c.integer("materials." + m + ".priority")});
  }
  auto box = [](const Region* r, Vec2& lo, Vec2& hi) {
    lo = {1e300, 1e300}, hi = {-1e300, -1e300};
    for (auto p : r->loops.front()) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y)}, hi = {std::max(hi.x, p.x), std::max(hi.y, p.y)};
  };
  auto edge_dist = [](const Region* r, Vec2 p) {
    double d = 1e300;
    for (const auto& l : r->loops)
      for (size_t i = 0, n = l.size(); i < n; ++i) {
        const Vec2 a = l[i], b = l[(i + 1) % n], ab = b - a;
        const double L2 = dot(ab, ab), t = L2 > 0 ? std::clamp(dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
        d = std::min(d, norm(p - (a + ab * t)));
      }
    return d;
  };
  for (size_t i = 0; i < mats.size(); ++i)
    for (size_t j = i + 1; j < mats.size(); ++j) {
      if (mats[i].prio != mats[j].prio || mats[i].r == mats[j].r) continue;
      Vec2 alo, ahi, blo, bhi;
      box(mats[i].r, alo, ahi);
      box(mats[j].r, blo, bhi);
      const Vec2 lo{std::max(alo.x, blo.x), std::max(alo.y, blo.y)}, hi{std::min(ahi.x, bhi.x), std::min(ahi.y, bhi.y)};
      if (!(hi.x > lo.x && hi.y > lo.y)) continue;
      const int n = 40;
      const double eps = 1e-6 * (1 + norm(geo.hi - geo.lo));
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          const Vec2 p{lo.x + (hi.x - lo.x) * (a + 0.5) / n, lo.y + (hi.y - lo.y) * (b + 0.5) / n};
          if (mats[i].r->contains(p) && mats[j].r->contains(p) && edge_dist(mats[i].r, p) > eps && edge_dist(mats[j].r, p) > eps)
            c.fail("materials." + mats[j].name + ".group",
                   fmt::format("the region '{}' overlaps the region '{}' of materials.{} (both at priority {}; e.g. at "
                               "({:.4g}, {:.4g}) m)",
                               mats[j].r->name, mats[i].r->name, mats[i].name, mats[i].prio, p.x, p.y),
                   "regions that do not overlap, or different materials.*.priority (the higher wins)");
        }
    }
}

void check_floating(const CaseFile& c, const Geometry& geo) {
  // a floating layer: a material region none of whose downward-facing edges rests on the base (or a
  // wall) or on another material's region would fall through empty space while settling
  std::vector<const Region*> filled;
  for (const auto& m : c.table_names("materials"))
    if (const Region* r = geo.region(c.str("materials." + m + ".group"))) filled.push_back(r);
  std::vector<Polyline> support;
  const std::string kind = c.str("geometry.kind");
  if (kind == "box") {
    support.push_back({{geo.lo.x, geo.lo.y}, {geo.hi.x, geo.lo.y}});
  } else {
    std::vector<std::string> names = c.strs("geometry.walls");
    if (c.has("geometry.base")) names.push_back(c.str("geometry.base"));
    for (const auto& n : names)
      if (auto it = geo.curves.find(n); it != geo.curves.end()) support.insert(support.end(), it->second.begin(), it->second.end());
  }
  const double eps = 1e-6 * (1 + norm(geo.hi - geo.lo));
  auto on_support = [&](Vec2 p) {
    for (const auto& l : support)
      for (size_t i = 0; i + 1 < l.size(); ++i) {
        const Vec2 a = l[i], ab = l[i + 1] - l[i];
        const double L2 = dot(ab, ab), t = L2 > 0 ? std::clamp(dot(p - a, ab) / L2, 0.0, 1.0) : 0.0;
        if (norm(p - (a + ab * t)) <= eps) return true;
      }
    return false;
  };
  for (const auto& m : c.table_names("materials")) {
    const Region* r = geo.region(c.str("materials." + m + ".group"));
    if (!r || r->loops.empty()) continue;
    const auto& l = r->loops.front();
    double area2 = 0;
    for (size_t i = 0, n = l.size(); i < n; ++i) area2 += cross(l[i], l[(i + 1) % n]);
    const double orient = area2 > 0 ? 1.0 : -1.0;  // counter-clockwise: the outward normal of edge ab is (dy, -dx)
    bool any_down = false, rests = false;
    for (size_t i = 0, n = l.size(); i < n && !rests; ++i) {
      const Vec2 a = l[i], b = l[(i + 1) % n], ab = b - a;
      const double len = norm(ab);
      if (!(len > 0)) continue;
      const double ny = -ab.x / len * orient;
      if (ny > -0.2) continue;  // not facing down
      any_down = true;
      for (double f : {0.25, 0.5, 0.75}) {
        const Vec2 p = a + ab * f, below{p.x, p.y - std::max(eps, 1e-4 * len)};
        bool ok = on_support(p);
        for (const Region* o : filled)
          if (!ok && o != r && o->contains(below)) ok = true;
        if (ok) { rests = true; break; }
      }
    }
    if (any_down && !rests)
      c.fail("materials." + m + ".group",
             fmt::format("the region '{}' rests on nothing: below its bottom edges is neither the base, a wall nor "
                         "another material's region (a floating layer)", r->name),
             "every material region resting on the base or on another material's region (give the region below a material)");
  }
}

void check_modifier_regions(const CaseFile& c, const Geometry& geo) {
  // modifiers and materials name regions of the geometry
  for (const auto& md : c.table_names("modifiers")) {
    const std::string key = "modifiers." + md + ".group";
    if (c.has(key) && !geo.region(c.str(key))) {
      std::string have;
      for (const auto& n : geo.region_names()) have += (have.empty() ? "" : ", ") + n;
      c.fail(key, "no physical surface named '" + c.str(key) + "' in the geometry", "one of: " + have);
    }
  }
}

}  // namespace

void check_case_geometry(const CaseFile& c, const Geometry& geo) {
  check_region_names(c, geo);
  check_sigma_ini(c, geo);
  check_overlaps(c, geo);
  check_floating(c, geo);
  check_modifier_regions(c, geo);
}

}  // namespace ryudo::io
