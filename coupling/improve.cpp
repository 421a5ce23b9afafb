#include "coupling/improve.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/bond_params.hpp"
#include "coupling/stages.hpp"
#include "io/checkpoint.hpp"
#include "io/spec_pile.hpp"
#include "io/spec_run.hpp"

namespace ryudo::coupling {

namespace {

constexpr double kBondGap = 0.05;  // pairs within 0.05 R̄ of touching are bonded (as the bond modifier)

// The side of c from the line ab: +1 left, -1 right, 0 on it within rounding (|cross| <= 1e-12 |ab| |ac|: a
// collinear triple written in decimals, e.g. [0.1, 0.1], [0.2, 0.2], [0.3, 0.3], is not exactly collinear in binary).
int orient(Vec2 a, Vec2 b, Vec2 c) {
  const double o = cross(b - a, c - a);
  if (std::fabs(o) <= 1e-12 * norm(b - a) * norm(c - a)) return 0;
  return o > 0 ? 1 : -1;
}
bool on_segment(Vec2 a, Vec2 b, Vec2 p) {
  return std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}
// Segments ab and cd share a point (crossing, touching or overlapping).
bool segments_meet(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return (o1 == 0 && on_segment(a, b, c)) || (o2 == 0 && on_segment(a, b, d)) || (o3 == 0 && on_segment(c, d, a)) ||
         (o4 == 0 && on_segment(c, d, b));
}

// A zone or a region as closed loops (first point not repeated), even-odd rule as io::Region::contains.
using Loops = std::vector<std::vector<Vec2>>;
bool loops_contain(const Loops& L, Vec2 q) {
  bool in = false;
  for (const auto& p : L)
    for (size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++)
      if ((p[i].y > q.y) != (p[j].y > q.y) && q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x) in = !in;
  return in;
}
double boundary_distance(const Loops& L, Vec2 q) {
  double d = INFINITY;
  for (const auto& p : L)
    for (size_t i = 0, n = p.size(); i < n; ++i) {
      const Vec2 a = p[i], e = p[(i + 1) % n] - a;
      const double ee = dot(e, e), t = ee > 0 ? std::clamp(dot(q - a, e) / ee, 0.0, 1.0) : 0.0;
      d = std::min(d, norm(q - (a + e * t)));
    }
  return d;
}
// Whether the interiors of A and B share an area (more than an edge or a point; A and B simple, each loop
// closed): an edge of one properly crosses an edge of the other, or a point of A's interior lies inside B farther
// than h from B's boundary (or the other way round). The points tried: A's vertices (A's interior comes
// arbitrarily close to them), the midpoint of every edge moved h to its inner side, and a 16 × 16 grid over A's
// bounding box. An overlap that crosses no edge and is narrower than the grid and than h may pass; the install
// still gives every disc to one zone (taken in file order).
bool interiors_meet(const Loops& A, const Loops& B, double h) {
  for (const auto& p : A)
    for (size_t i = 0; i < p.size(); ++i)
      for (const auto& q : B)
        for (size_t j = 0; j < q.size(); ++j) {
          const Vec2 a = p[i], b = p[(i + 1) % p.size()], c = q[j], d = q[(j + 1) % q.size()];
          if (orient(a, b, c) * orient(a, b, d) < 0 && orient(c, d, a) * orient(c, d, b) < 0) return true;
        }
  const auto strictly_in = [](const Loops& Y, Vec2 v, double gap) { return loops_contain(Y, v) && boundary_distance(Y, v) > gap; };
  for (int pass = 0; pass < 2; ++pass) {
    const Loops& X = pass == 0 ? A : B;
    const Loops& Y = pass == 0 ? B : A;
    Vec2 lo{INFINITY, INFINITY}, hi{-INFINITY, -INFINITY};
    for (const auto& p : X)
      for (size_t i = 0; i < p.size(); ++i) {
        const Vec2 a = p[i], b = p[(i + 1) % p.size()];
        lo = {std::min(lo.x, a.x), std::min(lo.y, a.y)};
        hi = {std::max(hi.x, a.x), std::max(hi.y, a.y)};
        if (strictly_in(Y, a, h)) return true;
        const Vec2 m = (a + b) * 0.5, e = b - a;
        const double le = norm(e);
        if (!(le > 0)) continue;
        const Vec2 nrm{-e.y / le, e.x / le};
        for (double sgn : {1.0, -1.0}) {
          const Vec2 t = m + nrm * (sgn * h);
          if (loops_contain(X, t) && strictly_in(Y, t, 0.5 * h)) return true;
        }
      }
    constexpr int kGrid = 16;
    for (int i = 0; i < kGrid; ++i)
      for (int j = 0; j < kGrid; ++j) {
        const Vec2 t{lo.x + (hi.x - lo.x) * (i + 0.5) / kGrid, lo.y + (hi.y - lo.y) * (j + 0.5) / kGrid};
        if (loops_contain(X, t) && boundary_distance(X, t) > 0.5 * h && strictly_in(Y, t, 0.5 * h)) return true;
      }
  }
  return false;
}

// The zone's vertical extent at x (the total length of the vertical line x inside the loops, even-odd), for an x
// that is no vertex's x.
double height_at(const Loops& L, double x) {
  std::vector<double> ys;
  for (const auto& p : L)
    for (size_t i = 0, n = p.size(); i < n; ++i) {
      const Vec2 a = p[i], b = p[(i + 1) % n];
      if ((a.x < x) != (b.x < x)) ys.push_back(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
    }
  std::sort(ys.begin(), ys.end());
  double h = 0;
  for (size_t i = 0; i + 1 < ys.size(); i += 2) h += ys[i + 1] - ys[i];
  return h;
}
// The area of the loops between x = a and x = b: between consecutive vertex x the height is linear in x (the edges of
// a simple polygon do not cross), so the midpoint rule on each piece is exact.
double area_between(const Loops& L, double a, double b) {
  std::vector<double> xs{a, b};
  for (const auto& p : L)
    for (Vec2 v : p)
      if (v.x > a && v.x < b) xs.push_back(v.x);
  std::sort(xs.begin(), xs.end());
  double area = 0;
  for (size_t i = 0; i + 1 < xs.size(); ++i)
    if (xs[i + 1] > xs[i]) area += (xs[i + 1] - xs[i]) * height_at(L, 0.5 * (xs[i] + xs[i + 1]));
  return area;
}

// pattern = "walls" (area_ratio < 1): vertical walls (in the section: the walls of a wall- or lattice-type Deep Mixing
// layout that run along the dike) over the zone's x extent [x0, x0 + W]. n = the integer nearest to area_ratio × W /
// wall_width_m (at least 1) walls of width w = area_ratio × W / n (wall_width_m adjusted so that the walls cover
// area_ratio of the width exactly), one centred in each of n equal bays of width s = W / n (spacing = w / area_ratio).
// The discs whose centres lie in a wall [a_k, a_k + w) (and in the zone) are improved.
struct WallLayout {
  bool walls = false;            // false: the whole zone
  double ratio = 1;              // requested (area_ratio)
  double width = 0, spacing = 0; // w, s (m)
  std::vector<double> a;         // the walls' left edges (m)
  double geometric = 1;          // the area of the zone inside the walls / the zone's area
  bool contains(double x) const {
    if (!walls) return true;
    for (double ak : a)
      if (ak <= x && x < ak + width) return true;
    return false;
  }
};
WallLayout wall_layout(const Loops& L, double ratio, double nominal_width, bool walls) {
  WallLayout w;
  w.ratio = ratio;
  if (!walls || ratio >= 1) return w;
  double x0 = INFINITY, x1 = -INFINITY;
  for (const auto& p : L)
    for (Vec2 v : p) {
      x0 = std::min(x0, v.x);
      x1 = std::max(x1, v.x);
    }
  const double W = x1 - x0;
  const long n = std::max<long>(1, std::lround(ratio * W / nominal_width));
  w.walls = true;
  w.width = ratio * W / static_cast<double>(n);
  w.spacing = W / static_cast<double>(n);
  for (long k = 0; k < n; ++k) w.a.push_back(x0 + static_cast<double>(k) * w.spacing + 0.5 * (w.spacing - w.width));
  double in = 0;
  for (double ak : w.a) in += area_between(L, ak, ak + w.width);
  w.geometric = in / area_between(L, x0, x1);
  return w;
}

// The zone's area_ratio / pattern / wall_width_m, checked (every error names the file and the key) and laid out;
// `radius`: the improved material's radius_m (= the host soil's, checked before).
WallLayout zone_walls(const io::CaseFile& cs, const io::ModifierKeys& mk, const Loops& zl, double radius) {
  const std::string k = "modifiers." + mk.name + ".";
  double ratio = 1;
  if (mk.area_ratio) {
    ratio = *mk.area_ratio;
    if (!(ratio > 0 && ratio <= 1))
      cs.fail(k + "area_ratio", fmt::format("{:g}", ratio), "a number in (0, 1]: the improved share of the zone's area (1: the whole zone)");
  }
  const bool walls = mk.pattern == "walls";
  if (ratio < 1 && !walls)
    cs.fail(k + "area_ratio", fmt::format("area_ratio = {:g} without pattern = \"walls\"", ratio),
            "pattern = \"walls\" and wall_width_m for an area ratio below 1 (area_ratio = 1: the whole zone)");
  if (mk.wall_width_m && !walls)
    cs.fail(k + "wall_width_m", "wall_width_m without pattern = \"walls\"", "pattern = \"walls\" (with area_ratio < 1)");
  if (walls && !mk.wall_width_m)
    cs.fail(k + "wall_width_m", "missing key", "the walls' width in m (pattern = \"walls\")");
  const double nominal = walls ? *mk.wall_width_m : 0;
  if (walls && !(nominal > 0)) cs.fail(k + "wall_width_m", fmt::format("{:g} m", nominal), "a width > 0 m");
  WallLayout w = wall_layout(zl, ratio, nominal, walls);
  if (!w.walls) return w;
  // resolvable at the disc size: a wall and a gap between walls at least two mean disc diameters across (a wall one
  // disc wide is a chain of discs, not a wall)
  const double d = 4 * radius, W = w.spacing * static_cast<double>(w.a.size()), d_tol = d * (1 - 1e-9);  // d itself passes
  if (w.width < d_tol)
    cs.fail(k + "wall_width_m",
            fmt::format("{} wall(s) {:.4g} m wide (area_ratio {:g} × the zone's width {:.4g} m / {}, the count nearest to wall_width_m = "
                        "{:g} m) are narrower than two disc diameters of the soil (4 × radius_m = {:.4g} m): not resolved by the discs",
                        w.a.size(), w.width, ratio, W, w.a.size(), nominal, d),
            fmt::format("walls at least {:.4g} m wide: a larger wall_width_m or area_ratio, or a wider zone", d));
  if (w.spacing - w.width < d_tol)
    cs.fail(k + "area_ratio",
            fmt::format("area_ratio {:g}: the gaps between the {} wall(s) ({:.4g} m wide at {:.4g} m spacing) are {:.4g} m, narrower than two "
                        "disc diameters of the soil (4 × radius_m = {:.4g} m): not resolved by the discs",
                        ratio, w.a.size(), w.width, w.spacing, w.spacing - w.width, d),
            fmt::format("gaps at least {:.4g} m: a smaller area_ratio, or fewer, wider walls (a larger wall_width_m), or area_ratio = 1", d));
  return w;
}

bool enabled(const io::ModifierKeys& mk) { return mk.enabled.value_or(true); }

std::string pt(Vec2 p) { return fmt::format("[{:g}, {:g}]", p.x, p.y); }

struct Zone {
  std::string name;
  std::vector<Vec2> polygon;        // empty: the group's region
  const io::Region* region = nullptr;
  int material = -1;                // index in plan.materials
  double tensile = INFINITY, shear = INFINITY, bond_kn = -1, bond_ks = -1;
  WallLayout layout;                // area_ratio < 1: the walls
  bool include_pile = true;         // bond to the proxies of a pile inside the zone's improved part
  std::vector<bool> pile_inside;    // per [piles.*] (file order): its axis, as drawn, passes through the zone's interior
};

// The distance from q to a polyline.
double polyline_distance(const std::vector<Vec2>& p, Vec2 q) {
  double d = p.size() == 1 ? norm(q - p[0]) : INFINITY;
  for (size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec2 a = p[i], e = p[i + 1] - a;
    const double ee = dot(e, e), t = ee > 0 ? std::clamp(dot(q - a, e) / ee, 0.0, 1.0) : 0.0;
    d = std::min(d, norm(q - (a + e * t)));
  }
  return d;
}

// What the rest of the run reads after install (checkpointed).
struct ZoneResult {
  std::string name;
  long discs = 0, skipped = 0;  // skipped: inside but left out (fixed, or another modifier's material)
  double area = 0;
  // pattern = "walls" (state version 3): area_ratio requested, the zone's area inside the walls / its area, the improved
  // disc area / the disc area the zone holds; the walls: how many, their width and spacing (m)
  double ratio = 1, geometric = 1, achieved = 1, wall_width = 0, wall_spacing = 0;
  long walls = 0;
  std::uint64_t bond_first = 0, bonds = 0;  // bonds: soil–soil first, then the pile_bonds soil–proxy ones
  std::uint64_t pile_bonds = 0;             // (state version 3)
  double shear = INFINITY;
};

class Improve final : public RunExtension {
 public:
  explicit Improve(std::vector<Zone> zones) : zones_(std::move(zones)) {}
  const char* name() const override { return "improve"; }

  void install(Built& b, const Plan& plan) override {
    dem::Model& m = b.model;
    results_.clear();
    m.update_forces();
    take_strengths(plan);
    const double ratio_before = m.unbalanced_ratio();  // the state the improvement starts from (settled, piles seated)
    std::vector<std::vector<int>> zone_ids, zone_proxies;
    take_zones(b, plan, zone_ids, zone_proxies);
    relax(m, plan.specs.stages, ratio_before);
    bond_zones(m, plan, zone_ids, zone_proxies);
  }

 private:
  // 0 and 1: the rough base, then every zone's discs take the improved material; per zone the ids improved
  // (`zone_ids`) and the pile proxies inside its improved part (`zone_proxies`, include_pile)
  void take_zones(Built& b, const Plan& plan, std::vector<std::vector<int>>& zone_ids, std::vector<std::vector<int>>& zone_proxies) {
    dem::Model& m = b.model;
    const auto& cs = *plan.cs;
    const int nm = static_cast<int>(plan.materials.size());
    // 0. the rough base is chosen now, in the host soil, by the rule the shake's start applies (stages.cpp
    // rough_base_choice), and the shake fixes exactly these discs: the base set is the one a case without the zone
    // gets, and no zone disc becomes a prescribed base disc (chosen at the shake's start, after the install, 10 of 24
    // zone discs of the pile box did, and their bonds tied the zone to the base). Those base discs stay host soil.
    b.rough_base = rough_base_choice(b, plan);
    std::vector<char> base(m.size(), 0);
    if (b.rough_base)
      for (int id : *b.rough_base) base[m.slot(id)] = 1;
    // 1. every zone's discs take the improved material
    // a proxy belongs to the pile whose axis (as drawn) is nearest its centre; a pile lies inside a zone when its axis
    // passes through the zone's interior (make_improve): a pile along a zone's edge (the Naka-gawa sheet pile on the
    // river-side zones' right edge) is not inside it, however its proxies have moved while seating
    const auto pile_of = [&](Vec2 q) {
      int best = -1;
      double bd = INFINITY;
      for (size_t p = 0; p < plan.piles.size(); ++p)
        if (const double d = polyline_distance(plan.piles[p].axis, q); d < bd) {
          bd = d;
          best = static_cast<int>(p);
        }
      return best;
    };
    std::vector<char> taken(m.size(), 0);  // a disc on an edge two zones share goes to the first (file order) only
    for (const Zone& z : zones_) {
      const std::string k = "modifiers." + z.name + ".";
      std::vector<int> ids;
      double area = 0;
      long skipped = 0, skipped_fixed = 0, skipped_base = 0;
      double area_all = 0;  // the disc area of every disc the zone holds (improved, or in a gap between walls)
      std::vector<int> proxies;  // pile proxies whose centres lie in the zone's improved part (include_pile)
      for (size_t s = 0; s < m.size(); ++s) {
        if (taken[s]) continue;  // an earlier zone's (they may share an edge)
        const bool fixed = m.flags()[s] & dem::kFixed, soil = m.material()[s] < nm;
        const Vec2 q{m.x()[s], m.y()[s]};
        if (fixed && !soil) {  // pile proxies: not soil; bonded to the zone when their pile lies inside it (below)
          if (z.include_pile && pile_of(q) >= 0 && z.pile_inside[pile_of(q)] &&
              (z.region ? z.region->contains(q) : polygon_contains(z.polygon, q)) && z.layout.contains(q.x))
            proxies.push_back(m.id(s));
          continue;
        }
        if (!(z.region ? z.region->contains(q) : polygon_contains(z.polygon, q))) continue;
        // left out (review finding 4: counted, logged, summary improved_discs_skipped): the rough base's discs (step 0),
        // fixed soil discs (none in a packed model today) and discs another modifier gave a material of its own
        // (scale_stiffness copies)
        if (base[s] || fixed || !soil) {
          ++skipped;
          skipped_fixed += fixed;
          skipped_base += base[s] && !fixed && soil;  // a base disc another modifier took counts as that modifier's
          continue;
        }
        taken[s] = 1;  // the zone's, improved or in a gap between its walls (the first zone's, as any disc on a shared edge)
        const double a = M_PI * m.radius()[s] * m.radius()[s];
        area_all += a;
        if (!z.layout.contains(q.x)) continue;
        ids.push_back(m.id(s));
        area += a;
      }
      if (skipped > 0)
        log::warn("modifier {}: {} disc(s) inside the zone are left out: {} of the rough base (they stay host soil), {} fixed "
                  "(trench or other prescribed discs), {} given a material of their own by another modifier (scale_stiffness)",
                  z.name, skipped, skipped_base, skipped_fixed, skipped - skipped_fixed - skipped_base);
      if (ids.empty())
        cs.fail(k + (z.region ? "group" : "polygon"),
                z.layout.walls ? "no settled soil disc has its centre inside the zone's walls" : "no settled soil disc has its centre inside the zone",
                "a zone that holds settled soil discs");
      std::sort(ids.begin(), ids.end());
      for (int id : ids) m.set_disc_material(id, z.material);
      ZoneResult r;
      r.name = z.name;
      r.discs = static_cast<long>(ids.size());
      r.area = area;
      r.skipped = skipped;
      r.ratio = z.layout.ratio;
      r.geometric = z.layout.geometric;
      r.achieved = area_all > 0 ? area / area_all : 0;
      r.walls = static_cast<long>(z.layout.a.size());
      r.wall_width = z.layout.width;
      r.wall_spacing = z.layout.spacing;
      if (z.layout.walls)
        log::info("modifier {}: area ratio {:g} as {} wall(s) {:.4g} m wide at {:.4g} m spacing: {:.4f} of the zone's area "
                  "inside the walls, {:.4f} of its disc area improved", z.name, z.layout.ratio, z.layout.a.size(), z.layout.width,
                  z.layout.spacing, z.layout.geometric, r.achieved);
      r.shear = z.shear;
      results_.push_back(r);
      zone_ids.push_back(std::move(ids));
      zone_proxies.push_back(std::move(proxies));
    }
  }

  // 2. the section comes to rest under the improved material before the bonds form: the same overlaps under a
  // stiffer law carry larger forces (and a contact whose law kind changes, sand -> the improved clay law, starts
  // its history afresh), so bonds made at once would start in a section out of equilibrium and break in the first
  // milliseconds (measured: 18 of 60 bonds within 5 ms on the reduced Naka-gawa section). As the pile extension
  // seats its proxies: local damping stages.load.local_damping, until the unbalanced ratio is back at what it was
  // before (or stages.settle.tolerance if larger), at most stages.load.t_max_s / 2. Not the settle's tolerance
  // alone: where the pile seating ended above it (reduced section settled to 1e-3: seated at 0.0132) a rest of
  // the full 5 s crept the soil at the sheet pile's foot into an overlap the shake then refused (exit 3).
  void relax(dem::Model& m, const io::StagesSpec& st, double ratio_before) {
    const double alpha0 = m.local_damping();
    m.set_local_damping(st.load.local_damping);
    // back to the unbalanced ratio the section had before (the pile seating may leave it above the settle's)
    const double tol = std::max(st.settle.tolerance, ratio_before), t_max = 0.5 * st.load.t_max_s;
    const double dt = m.dt();
    const long check = std::max<long>(1, static_cast<long>(0.01 / dt));
    double t = 0;
    long n = 0;
    while (t < t_max) {
      m.step(1);
      t += dt;
      if (++n % check == 0 && t > 0.1 && m.unbalanced_ratio() < tol) break;
    }
    relax_s_ = t;
    relax_ratio_ = m.unbalanced_ratio();
    m.set_local_damping(alpha0);
    if (relax_ratio_ >= tol)
      log::warn("improved ground: the section did not come back to its unbalanced ratio before the improvement ({:.3g}, or "
                "the settle's tolerance) within {:.3g} s (reached {:.3g}); the bonds form now", tol, t_max, relax_ratio_);
    else
      log::info("improved ground: at rest again under the improved material after {:.3f} s (unbalanced ratio {:.3g})", t,
                relax_ratio_);
  }

  // The zones' materials: τ_max and the packing's porosity (the soil-contact metric of finish()), per zone.
  void take_strengths(const Plan& plan) {
    zone_tau_max_.clear();
    zone_porosity_.clear();
    for (const Zone& z : zones_) {
      const auto& mt = plan.materials[z.material];
      zone_tau_max_.push_back(mt.spec.tau_max.value_or(0.0));
      zone_porosity_.push_back(mt.porosity);
    }
  }

  // The soil inside each zone at the end: the Love–Weber mean stress of the contact laws' forces on its discs (bonds apart),
  // σ = (1/A) Σ_discs Σ_contacts (x_c − x_p) ⊗ f_c over the discs that carry the zone's material now (zones sharing one
  // material are pooled), A = their disc area / (1 − the material's porosity); τ = √(((σxx − σyy)/2)² + σxy²), its largest
  // shear stress, and τ over the material's τ_max (NaN without one). Per zone, in zones_ order.
  struct SoilStress {
    double sxx = NAN, syy = NAN, sxy = NAN, tau = NAN, ratio = NAN;
  };
  std::vector<SoilStress> soil_stress(const dem::Model& m) const {
    std::vector<SoilStress> out(zones_.size());
    std::map<int, std::vector<size_t>> by_material;  // material -> zones
    for (size_t i = 0; i < zones_.size(); ++i) by_material[zones_[i].material].push_back(i);
    const auto cs = m.contacts();
    for (const auto& [mat, zs] : by_material) {
      double sxx = 0, syy = 0, sxy = 0, syx = 0, area = 0;
      for (size_t s = 0; s < m.size(); ++s)
        if (m.material()[s] == mat) area += M_PI * m.radius()[s] * m.radius()[s];
      if (!(area > 0)) continue;
      auto add = [&](int id, Vec2 c, Vec2 f) {
        const dem::Disc d = m.disc(id);
        if (d.material != mat) return;
        const double lx = c.x - d.x, ly = c.y - d.y;
        sxx += lx * f.x, syy += ly * f.y, sxy += lx * f.y, syx += ly * f.x;
      };
      for (const auto& k : cs) {
        const Vec2 n{k.nx, k.ny}, c{k.cx, k.cy};
        const Vec2 f = n * k.fn + perp(n) * k.ft;  // on i
        add(k.id_i, c, f);
        if (k.id_j >= 0) add(k.id_j, c, Vec2{-f.x, -f.y});
      }
      const double A = area / (1.0 - zone_porosity_[zs.front()]);
      SoilStress st;
      // compression positive (the contact forces push on the discs: f · l < 0 in compression)
      st.sxx = -sxx / A, st.syy = -syy / A, st.sxy = -0.5 * (sxy + syx) / A;
      st.tau = std::sqrt(0.25 * (st.sxx - st.syy) * (st.sxx - st.syy) + st.sxy * st.sxy);
      for (size_t i : zs) {
        out[i] = st;
        if (zone_tau_max_[i] > 0) out[i].ratio = st.tau / zone_tau_max_[i];
      }
    }
    return out;
  }

  // 3. the bonds, unloaded in the relaxed configuration
  void bond_zones(dem::Model& m, const Plan& plan, const std::vector<std::vector<int>>& zone_ids,
                  const std::vector<std::vector<int>>& zone_proxies) {
    int max_id = 0;
    for (size_t s = 0; s < m.size(); ++s) max_id = std::max(max_id, m.id(s));
    for (size_t i = 0; i < zones_.size(); ++i) {
      const Zone& z = zones_[i];
      const auto& mt = plan.materials[z.material];
      std::vector<char> in(max_id + 1, 0);
      for (int id : zone_ids[i]) in[id] = 1;
      const dem::BondParams bp = bond_params(z.bond_kn, z.bond_ks, mt.kn, mt.radius, z.tensile, z.shear);
      ZoneResult& r = results_[i];
      r.bond_first = m.bond_count(false);
      r.bonds = static_cast<std::uint64_t>(m.bond_pairs([&](int a, int c) { return in[a] && in[c]; }, bp, kBondGap * mt.radius));
      // a pile inside the improved ground: the treated soil grips it. The zone's discs within 0.05 R̄ of touching a proxy
      // that lies in the zone's improved part are bonded to it (parallel bonds with the zone's keys, as the bond
      // modifier's include_pile); after the soil–soil bonds, so a zone holding no pile makes the bonds it made before
      if (!zone_proxies[i].empty()) {
        std::vector<char> proxy(max_id + 1, 0);
        for (int id : zone_proxies[i]) proxy[id] = 1;
        r.pile_bonds = static_cast<std::uint64_t>(
            m.bond_pairs([&](int a, int c) { return (in[a] && proxy[c]) || (proxy[a] && in[c]); }, bp, kBondGap * mt.radius));
        r.bonds += r.pile_bonds;
      }
      log::info("modifier {}: improved ground, {} disc(s) ({:.3f} m² of discs) take material {}, {} bond(s) (k̄_n {:.4g} Pa/m, "
                "tensile {:.4g} Pa, shear {:.4g} Pa){}",
                z.name, r.discs, r.area, mt.name, r.bonds, bp.kn_per_area, bp.tensile_Pa, bp.shear_Pa,
                zone_proxies[i].empty() ? std::string()
                                        : fmt::format(", {} of them to {} pile proxies inside the zone", r.pile_bonds, zone_proxies[i].size()));
    }
  }

 public:
  void finish(Built& b, const std::filesystem::path&, io::JsonObject& sum) override {
    long discs = 0, skipped = 0, bonds = 0, broken = 0, rated = 0, pile_bonds = 0;
    double area = 0, rmax = 0, rsum = 0;
    const auto all = b.model.bonds();
    for (const ZoneResult& r : results_) {
      discs += r.discs;
      skipped += r.skipped;
      pile_bonds += static_cast<long>(r.pile_bonds);
      area += r.area;
      for (std::uint64_t k = r.bond_first; k < r.bond_first + r.bonds && k < all.size(); ++k) {
        ++bonds;
        if (!all[k].intact) ++broken;
        if (!std::isfinite(r.shear)) continue;
        const double q = all[k].intact ? all[k].tau / r.shear : 1.0;
        rmax = std::max(rmax, q);
        rsum += q;
        ++rated;
      }
    }
    sum.set("improved_discs", discs);
    sum.set("improved_discs_skipped", skipped);
    sum.set("improved_area_m2", area);
    sum.set("improved_bonds", bonds);
    sum.set("improved_bonds_broken", broken);
    if (pile_bonds > 0) sum.set("improved_pile_bonds", pile_bonds);  // of improved_bonds: zone disc–pile proxy
    sum.set("improved_relax_s", relax_s_);
    sum.set("improved_relax_unbalanced_ratio", relax_ratio_);
    for (const ZoneResult& r : results_) {  // pattern = "walls": the area ratio achieved against the one asked for
      if (r.walls == 0) continue;
      const std::string k = "improved." + r.name + ".";
      sum.set(k + "area_ratio_requested", r.ratio);
      sum.set(k + "area_ratio_geometric", r.geometric);
      sum.set(k + "area_ratio_achieved", r.achieved);
      sum.set(k + "walls", r.walls);
      sum.set(k + "wall_width_m", r.wall_width);
      sum.set(k + "wall_spacing_m", r.wall_spacing);
    }
    if (rated > 0) {
      sum.set("improved_tau_ratio_max", rmax);
      sum.set("improved_tau_ratio_mean", rsum / static_cast<double>(rated));
    }
    // the soil inside the zones (their contacts' forces, bonds apart): per zone τ (Pa) and τ/τ_max; over the zones the
    // largest ratio and the disc-area-weighted mean
    const std::vector<SoilStress> soil = soil_stress(b.model);
    double smax = -1, ssum = 0, sarea = 0;
    for (size_t i = 0; i < results_.size() && i < soil.size(); ++i) {
      const SoilStress& q = soil[i];
      if (!std::isfinite(q.tau)) continue;
      const std::string k = "improved." + results_[i].name + ".";
      sum.set(k + "soil_tau_Pa", q.tau);
      log::info("modifier {}: the zone's soil at the end (contact forces, bonds apart): σxx {:.4g} Pa, σyy {:.4g} Pa, σxy {:.4g} Pa "
                "(compression > 0), τ {:.4g} Pa{}", results_[i].name, q.sxx, q.syy, q.sxy, q.tau,
                std::isfinite(q.ratio) ? fmt::format(" = {:.4g} τ_max", q.ratio) : std::string(" (the material has no τ_max)"));
      if (!std::isfinite(q.ratio)) continue;
      sum.set(k + "soil_tau_ratio", q.ratio);
      smax = std::max(smax, q.ratio);
      ssum += q.ratio * results_[i].area;
      sarea += results_[i].area;
    }
    if (smax >= 0) {
      sum.set("improved_soil_tau_ratio_max", smax);
      if (sarea > 0) sum.set("improved_soil_tau_ratio_mean", ssum / sarea);
    }
  }

  bool save_state(const Built&, std::string& out) const override {
    io::ByteWriter w;
    // version 3 only with walls or pile bonds: a case without them writes the bytes it wrote before
    const bool any_walls =
        std::any_of(results_.begin(), results_.end(), [](const ZoneResult& r) { return r.walls > 0 || r.pile_bonds > 0; });
    const std::uint32_t version = any_walls ? 3 : 2;
    w.put<std::uint32_t>(version);
    w.put<std::uint64_t>(results_.size());
    for (const ZoneResult& r : results_) {
      w.put_string(r.name);
      w.put<long>(r.discs);
      w.put<double>(r.area);
      w.put<std::uint64_t>(r.bond_first);
      w.put<std::uint64_t>(r.bonds);
      w.put<double>(r.shear);
      w.put<long>(r.skipped);
      if (version == 3) {
        w.put<double>(r.ratio);
        w.put<double>(r.geometric);
        w.put<double>(r.achieved);
        w.put<long>(r.walls);
        w.put<double>(r.wall_width);
        w.put<double>(r.wall_spacing);
        w.put<std::uint64_t>(r.pile_bonds);
      }
    }
    w.put<double>(relax_s_);
    w.put<double>(relax_ratio_);
    out = w.bytes();
    return true;
  }
  bool load_state(Built& b, const Plan& plan, const std::string& in) override {
    take_strengths(plan);
    io::ByteReader r(in, "checkpoint section ext.improve");
    const auto version = r.get<std::uint32_t>();
    if (version < 1 || version > kStateVersion)
      throw InputError("checkpoint section ext.improve", "", fmt::format("state version {}", version), "version 1, 2 or 3");
    const auto n = r.get<std::uint64_t>();
    if (n != zones_.size())
      throw InputError("checkpoint section ext.improve", "", fmt::format("{} improved zone(s)", n),
                       fmt::format("the case's {} enabled improve modifier(s)", zones_.size()));
    std::vector<ZoneResult> v(n);
    for (auto& z : v) {
      z.name = r.get_string();
      z.discs = r.get<long>();
      z.area = r.get<double>();
      z.bond_first = r.get<std::uint64_t>();
      z.bonds = r.get<std::uint64_t>();
      z.shear = r.get<double>();
      z.skipped = version >= 2 ? r.get<long>() : 0;  // version 1 (before improved_discs_skipped): none counted
      if (version >= 3) {  // walls (versions 1 and 2: every zone whole)
        z.ratio = r.get<double>();
        z.geometric = r.get<double>();
        z.achieved = r.get<double>();
        z.walls = r.get<long>();
        z.wall_width = r.get<double>();
        z.wall_spacing = r.get<double>();
        z.pile_bonds = r.get<std::uint64_t>();
      }
    }
    relax_s_ = r.get<double>();
    relax_ratio_ = r.get<double>();
    // review finding 11: the zones in the case's order, and the bonds they made in the model
    for (size_t i = 0; i < v.size(); ++i)
      if (v[i].name != zones_[i].name)
        throw InputError("checkpoint section ext.improve", "", fmt::format("improved zone {} is modifiers.{}", i, v[i].name),
                         fmt::format("modifiers.{}, the case's enabled improve modifier {} (in file order)", zones_[i].name, i));
    const std::uint64_t nb = b.model.bond_count(false);
    for (const ZoneResult& z : v)
      if (z.bond_first + z.bonds > nb)
        throw InputError("checkpoint section ext.improve", "",
                         fmt::format("modifiers.{}'s bonds {} to {} (the model holds {} bond(s))", z.name, z.bond_first,
                                     z.bond_first + z.bonds, nb),
                         "the bonds of the zones in the checkpoint's model");
    results_ = std::move(v);
    return true;
  }

 private:
  static constexpr std::uint32_t kStateVersion = 3;  // 2: ZoneResult::skipped; 3: walls, pile bonds (written only with either)
  std::vector<Zone> zones_;
  std::vector<ZoneResult> results_;
  double relax_s_ = 0, relax_ratio_ = 0;  // the rest after the material change (install step 2)
  std::vector<double> zone_tau_max_, zone_porosity_;  // per zone: its material's τ_max (Pa) and porosity (take_strengths)
};

}  // namespace

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

bool polygon_contains(const std::vector<Vec2>& p, Vec2 q) {
  bool in = false;
  for (size_t i = 0, n = p.size(), j = n - 1; i < n; j = i++)
    if ((p[i].y > q.y) != (p[j].y > q.y) && q.x < (p[j].x - p[i].x) * (q.y - p[i].y) / (p[j].y - p[i].y) + p[i].x) in = !in;
  return in;
}

bool polygon_self_intersects(const std::vector<Vec2>& p, std::size_t* ea, std::size_t* eb) {
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 1; j < n; ++j) {
      const Vec2 a = p[i], b = p[(i + 1) % n], c = p[j], d = p[(j + 1) % n];
      const bool adjacent = j == i + 1 || (i == 0 && j == n - 1);
      bool meet;
      if (adjacent) {
        // adjacent edges share one end; they meet elsewhere only when they fold back on each other
        const Vec2 shared = j == i + 1 ? b : a, u = j == i + 1 ? a : b, w = j == i + 1 ? d : c;
        meet = orient(shared, u, w) == 0 && dot(u - shared, w - shared) > 0;  // within rounding (orient)
      } else {
        meet = segments_meet(a, b, c, d);
      }
      if (meet) {
        if (ea) *ea = i;
        if (eb) *eb = j;
        return true;
      }
    }
  return false;
}

void check_improve_modifiers(const io::CaseFile& cs, const io::Geometry& geo, bool warn_unused) {
  check_improve_modifiers(cs, io::read_modifier_keys(cs), io::read_materials(cs), io::read_geometry_spec(cs).periodic_x,
                          !io::read_pile_keys(cs).empty(), geo, warn_unused);
}

void check_improve_modifiers(const io::CaseFile& cs, const std::vector<io::ModifierKeys>& mods,
                             const std::vector<io::MaterialSpec>& mats, bool periodic_x, bool has_piles, const io::Geometry& geo,
                             bool warn_unused) {
  const auto material = [&](const std::string& n) -> const io::MaterialSpec* {
    for (const auto& m : mats)
      if (m.name == n) return &m;
    return nullptr;
  };
  std::vector<std::string> named;
  const double h = 1e-6 * (1 + norm(geo.hi - geo.lo));  // "inside, not on the boundary" (m)
  struct Shape {
    std::string name, key;
    Loops loops;
  };
  std::vector<Shape> zones;  // the enabled zones
  for (const io::ModifierKeys& mk : mods) {
    const std::string k = "modifiers." + mk.name + ".";
    if (mk.kind != "improve") {
      for (const std::string& key : mk.other_kind_keys)
        cs.fail(k + key, fmt::format("{} on a modifier of kind \"{}\"", key, mk.kind),
                "polygon, material, area_ratio, pattern and wall_width_m only with kind = \"improve\"");
      // the bond and scale_stiffness modifiers are applied by the pile extension, which a case without piles does not
      // have: the modifier would do nothing, silently
      if (!has_piles && enabled(mk))
        cs.fail(k + "kind", fmt::format("\"{}\" in a case without piles (it would do nothing: the pile extension applies it)", mk.kind),
                "a [piles.NAME] table, or kind = \"improve\" for a zone of improved ground");
      continue;
    }
    // review finding 3: a zone is a polygon in x (no image across a periodic seam), positions may lie past the seam
    // between rebuilds and the zone's bonds would not join discs across it
    if (periodic_x)
      cs.fail(k + "kind", "kind = \"improve\" with geometry.periodic_x = true (an improve zone does not follow the periodic seam yet)",
              "geometry.periodic_x = false, or no improve modifier");
    for (const std::string& key : mk.other_kind_keys)
      cs.fail(k + key, fmt::format("{}, a key of the bond and scale_stiffness modifiers", key),
              "for kind = \"improve\": polygon or group, material, area_ratio, pattern, wall_width_m, bond_tensile_Pa, "
              "bond_shear_Pa, bond_kn_N_per_m, bond_ks_N_per_m, include_pile, enabled");
    const bool has_poly = mk.polygon.has_value(), has_group = mk.group_given;
    if (has_poly == has_group)
      cs.fail(k + (has_poly ? "group" : "polygon"), has_poly ? "both polygon and group" : "neither polygon nor group",
              "the zone: polygon = [[x, y], ...] (m) or group = a gmsh physical surface, one of the two");
    if (has_poly) {
      const auto& p = *mk.polygon;
      if (p.size() < 3) cs.fail(k + "polygon", fmt::format("{} point(s)", p.size()), "at least 3 points [[x, y], ...]");
      for (size_t i = 0; i < p.size(); ++i) {
        if (p[i].x < geo.lo.x - 1e-9 || p[i].x > geo.hi.x + 1e-9 || p[i].y < geo.lo.y - 1e-9 || p[i].y > geo.hi.y + 1e-9)
          cs.fail(k + "polygon",
                  fmt::format("point {} {} lies outside the model (x from {:g} to {:g} m, y from {:g} to {:g} m)", i, pt(p[i]),
                              geo.lo.x, geo.hi.x, geo.lo.y, geo.hi.y),
                  "every point inside the model's bounding box");
        if (p[i].x == p[(i + 1) % p.size()].x && p[i].y == p[(i + 1) % p.size()].y)
          cs.fail(k + "polygon", fmt::format("points {} and {} coincide ({})", i, (i + 1) % p.size(), pt(p[i])), "distinct consecutive points");
      }
      // no area first (all points on one line; such edges would also read as folding onto each other), within
      // rounding (orient); a bow tie's signed area is 0 too, but it is self-intersecting, below
      size_t far = 0;
      for (size_t i = 1; i < p.size(); ++i)
        if (norm(p[i] - p[0]) > norm(p[far] - p[0])) far = i;
      bool collinear = true;
      for (Vec2 q : p) collinear = collinear && orient(p[0], p[far], q) == 0;
      if (collinear) cs.fail(k + "polygon", "a polygon of no area (its points lie on one line)", "a polygon enclosing an area");
      size_t ea = 0, eb = 0;
      if (polygon_self_intersects(p, &ea, &eb))
        cs.fail(k + "polygon",
                fmt::format("a self-intersecting polygon: edge {} ({} to {}) meets edge {} ({} to {})", ea, pt(p[ea]), pt(p[(ea + 1) % p.size()]),
                            eb, pt(p[eb]), pt(p[(eb + 1) % p.size()])),
                "a simple polygon (its edges meet only at their shared corners)");
      // the zone must share an area with some packed region (else it holds no disc): touching one along an edge or
      // at a point is not enough (review finding 5: that was refused only after packing and settling)
      bool overlaps = false;
      for (const auto& mt : mats) {
        const io::Region* r = geo.region(mt.group);
        if (r && interiors_meet({p}, r->loops, h)) {
          overlaps = true;
          break;
        }
      }
      if (!overlaps)
        cs.fail(k + "polygon", "a zone that shares no area with any packed material region (touching one along an edge holds no disc)",
                "a polygon over the packed soil");
    } else if (!geo.region(mk.group)) {
      std::string have;
      for (const auto& n : geo.region_names()) have += (have.empty() ? "" : ", ") + n;
      cs.fail(k + "group", "no physical surface named '" + mk.group + "' in the geometry", "one of: " + have);
    }
    if (!mk.material)
      cs.fail(k + "material", "missing key", "the [materials.NAME] the improved discs take (a material with group = \"\")");
    const std::string& mn = *mk.material;
    const io::MaterialSpec* im = material(mn);
    if (!im) {
      std::string have;
      for (const auto& mt : mats) have += (have.empty() ? "" : ", ") + mt.name;
      cs.fail(k + "material", "no table [materials." + mn + "] in the case",
              "a [materials.NAME] table with group = \"\" (the improved material; tables: " + have + ")");
    }
    if (!im->group.empty())
      cs.fail(k + "material", fmt::format("materials.{} fills the region '{}' (it is packed there)", mn, im->group),
              "a material with group = \"\": the improved material has no packing region of its own");
    named.push_back(mn);
    const Loops zl = has_poly ? Loops{*mk.polygon} : geo.region(mk.group)->loops;
    // review finding 6: the improved discs keep their radii, and the bonds' stiffness per area and their gap use the
    // improved material's radius_m: it must be the soil's the zone lies in (radius_m and radius_range)
    {
      const auto same = [](double a, double b) { return std::fabs(a - b) <= 1e-12 * std::max(std::fabs(a), std::fabs(b)); };
      const std::string imk = "materials." + mn + ".";
      for (const auto& hs : mats) {
        const io::Region* r = geo.region(hs.group);
        if (!r || !interiors_meet(zl, r->loops, h)) continue;
        const std::string hm = "materials." + hs.name + ".";
        if (!same(im->radius, hs.radius))
          cs.fail(k + "material",
                  fmt::format("{}radius_m = {:g} m, but the zone lies in materials.{} ({}radius_m = {:g} m): the improved discs keep "
                              "their radii, the bonds' stiffness and gap would use {:g} m", imk, im->radius, hs.name, hm,
                              hs.radius, im->radius),
                  "an improved material with the radius_m and radius_range of the soil it improves");
        const std::vector<double> ri{im->r_lo, im->r_hi}, rh{hs.r_lo, hs.r_hi};
        if (!std::equal(ri.begin(), ri.end(), rh.begin(), same))
          cs.fail(k + "material",
                  fmt::format("{}radius_range = [{}], but the zone lies in materials.{} ({}radius_range = [{}])", imk,
                              fmt::join(ri, ", "), hs.name, hm, fmt::join(rh, ", ")),
                  "an improved material with the radius_m and radius_range of the soil it improves");
      }
    }
    zone_walls(cs, mk, zl, im->radius);
    for (auto [key, v] : {std::pair{"bond_tensile_Pa", mk.bond_tensile_Pa}, std::pair{"bond_shear_Pa", mk.bond_shear_Pa}})
      if (v && !(*v > 0)) cs.fail(k + key, fmt::format("{:g} Pa", *v), "a bond strength > 0 Pa (leave it out: unbreakable)");
    for (auto [key, v] : {std::pair{"bond_kn_N_per_m", mk.bond_kn_N_per_m}, std::pair{"bond_ks_N_per_m", mk.bond_ks_N_per_m}})
      if (v && !(*v > 0)) cs.fail(k + key, fmt::format("{:g} N/m", *v), "a bond stiffness > 0 N/m (leave it out: the material's kn)");
    if (enabled(mk)) zones.push_back({mk.name, has_poly ? "polygon" : "group", zl});
  }
  // review finding 2: two enabled zones that share an area would both take the discs there (the second zone's material
  // over the first's bonds, counted twice); zones may share an edge (a layer boundary): the install gives a disc on it
  // to one zone only
  for (size_t i = 0; i < zones.size(); ++i)
    for (size_t j = i + 1; j < zones.size(); ++j)
      if (interiors_meet(zones[i].loops, zones[j].loops, h))
        cs.fail("modifiers." + zones[j].name + "." + zones[j].key,
                fmt::format("the zone overlaps the zone of modifiers.{}.{} (both enabled)", zones[i].name, zones[i].key),
                "improve zones that share no area (they may share an edge), or one of them with enabled = false");
  for (const auto& mt : mats)
    if (warn_unused && mt.group.empty() && std::find(named.begin(), named.end(), mt.name) == named.end())
      log::warn("{}: materials.{} has group = \"\" (no packing region) and no improve modifier names it now: it is unused "
                "(a spare improved material a sweep variant may name; else give it a region)", cs.path().string(), mt.name);
}

void check_improve_modifiers(const io::CaseFile& cs) {
  const auto mods = io::read_modifier_keys(cs);
  if (mods.empty()) return;
  const io::GeometrySpec gs = io::read_geometry_spec(cs);
  io::Geometry geo;
  if (gs.kind == "box") {
    geo = io::box_geometry(gs.width_m, gs.height_m);
  } else {
    try {
      geo = io::load_geometry(cs.file("geometry.file"));
    } catch (const Error& e) {
      cs.fail("geometry.file", e.what(), "");
    }
  }
  check_improve_modifiers(cs, mods, io::read_materials(cs), gs.periodic_x, !io::read_pile_keys(cs).empty(), geo, false);
}

std::unique_ptr<RunExtension> make_improve(const Plan& plan) {
  const auto& cs = *plan.cs;
  const std::vector<io::ModifierKeys> mods = io::read_modifier_keys(cs);
  // the case's materials as it gives them (the checks' radius_m and radius_range are the case's keys)
  check_improve_modifiers(cs, mods, io::read_materials(cs), plan.specs.geometry.periodic_x, !plan.piles.empty(), plan.geometry);
  std::vector<Zone> zones;
  bool any = false;
  for (const io::ModifierKeys& mk : mods) {
    const std::string k = "modifiers." + mk.name + ".";
    if (mk.kind != "improve") continue;
    any = true;
    if (!enabled(mk)) continue;
    Zone z;
    z.name = mk.name;
    if (mk.polygon) z.polygon = *mk.polygon;
    else z.region = plan.geometry.region(mk.group);
    const std::string& mn = *mk.material;
    for (size_t i = 0; i < plan.materials.size(); ++i)
      if (plan.materials[i].name == mn) z.material = static_cast<int>(i);
    if (z.material < 0) cs.fail(k + "material", "no material " + mn + " in the plan", "a [materials.NAME] table");
    z.tensile = mk.bond_tensile_Pa.value_or(INFINITY);
    z.shear = mk.bond_shear_Pa.value_or(INFINITY);
    z.bond_kn = mk.bond_kn_N_per_m.value_or(-1);
    z.bond_ks = mk.bond_ks_N_per_m.value_or(-1);
    z.include_pile = mk.include_pile;
    {
      const Loops zl = z.region ? z.region->loops : Loops{z.polygon};
      const double h = 1e-6 * (1 + norm(plan.geometry.hi - plan.geometry.lo));
      for (const PileSpec& pile : plan.piles) {
        const auto& ax = pile.axis;
        bool inside = false;  // a point of the axis inside the zone, farther than h from its edge
        for (size_t i = 0; i + 1 < ax.size() && !inside; ++i)
          for (int t = 0; t <= 256 && !inside; ++t) {
            const Vec2 q = ax[i] + (ax[i + 1] - ax[i]) * (t / 256.0);
            inside = loops_contain(zl, q) && boundary_distance(zl, q) > h;
          }
        z.pile_inside.push_back(inside);
      }
    }
    z.layout = zone_walls(cs, mk, z.region ? z.region->loops : Loops{z.polygon}, plan.materials[z.material].radius);
    zones.push_back(std::move(z));
  }
  // every improve modifier switched off: the extension still runs its rest at install (step 2), so the rows of a
  // layout set (one of them without any zone) differ only in their zones
  if (!any) return nullptr;
  return std::make_unique<Improve>(std::move(zones));
}

}  // namespace ryudo::coupling
