#include "io/geometry.hpp"

#include <fmt/format.h>
#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.hpp"
#include "io/paths.hpp"

namespace ryudo::io {

bool Region::contains(Vec2 p) const {
  bool in = false;
  for (const auto& loop : loops) {
    const size_t n = loop.size();
    for (size_t i = 0, j = n - 1; i < n; j = i++) {
      const Vec2 a = loop[i], b = loop[j];
      if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) in = !in;
    }
  }
  return in;
}

double Region::area() const {
  double s = 0;
  for (const auto& loop : loops) {
    double a = 0;
    for (size_t i = 0, n = loop.size(); i < n; ++i) a += cross(loop[i], loop[(i + 1) % n]);
    s += std::fabs(a) / 2 * (&loop == &loops.front() ? 1 : -1);
  }
  return s;
}

const Region* Geometry::region(const std::string& name) const {
  for (const auto& r : regions)
    if (r.name == name) return &r;
  return nullptr;
}

std::vector<std::string> Geometry::region_names() const {
  std::vector<std::string> v;
  for (const auto& r : regions) v.push_back(r.name);
  return v;
}

namespace {

std::mutex g_gmsh;

Polyline sample_curve(int tag, int samples) {
  std::string type;
  gmsh::model::getType(1, tag, type);
  std::vector<double> lo, hi;
  gmsh::model::getParametrizationBounds(1, tag, lo, hi);
  const int n = type == "Line" ? 1 : samples;
  std::vector<double> par(n + 1), xyz;
  for (int i = 0; i <= n; ++i) par[i] = lo[0] + (hi[0] - lo[0]) * i / n;
  gmsh::model::getValue(1, tag, par, xyz);
  Polyline out;
  for (int i = 0; i <= n; ++i) out.push_back({xyz[3 * i], xyz[3 * i + 1]});
  return out;
}

double dist(Vec2 a, Vec2 b) { return norm(a - b); }

}  // namespace

Geometry load_geometry(const std::filesystem::path& file, int samples) {
  const std::string text = read_input_file(file, "geometry file", kMaxGeoBytes, "a gmsh .geo file");
  return build_geometry(parse_geo(text, file.string()), file, samples);
}

Geometry build_geometry(const GeoScript& geo, const std::filesystem::path& file, int samples) {
  std::lock_guard<std::mutex> lock(g_gmsh);
  Geometry g;
  g.file = file;
  // no configuration files: ~/.gmshrc and ~/.gmsh-options are scripts in gmsh's language
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  struct Finalize {
    ~Finalize() { gmsh::finalize(); }
  } fin;
  // The entities as gmsh's parser would make them from the same statements (the built-in kernel, in
  // file order; a named physical group takes the largest physical tag so far + 1), so the regions and
  // curves are those gmsh::open gave (tests/io/geo_script_test.cpp compares them bit for bit).
  try {
    for (const auto& p : geo.points) gmsh::model::geo::addPoint(p.x, p.y, p.z, p.size > 0 ? p.size : 0, p.tag);
    for (const auto& l : geo.lines) gmsh::model::geo::addLine(l.start, l.end, l.tag);
    for (const auto& c : geo.loops) gmsh::model::geo::addCurveLoop(c.curves, c.tag);
    for (const auto& s : geo.surfaces) gmsh::model::geo::addPlaneSurface(s.loops, s.tag);
    gmsh::model::geo::synchronize();
    for (const auto& ph : geo.physicals) {
      gmsh::model::addPhysicalGroup(ph.dim, ph.entities, ph.tag);
      if (!ph.name.empty()) gmsh::model::setPhysicalName(ph.dim, ph.tag, ph.name);
    }
  } catch (const std::exception& e) {
    throw InputError(file.string(), "", std::string("gmsh cannot build the geometry: ") + e.what(), "a valid geometry");
  } catch (...) {
    throw InputError(file.string(), "", "gmsh cannot build the geometry", "a valid geometry");
  }
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (auto [dim, tag] : groups) {
    Region r;
    gmsh::model::getPhysicalName(dim, tag, r.name);
    if (r.name.empty()) r.name = "surface_" + std::to_string(tag);
    std::vector<int> ents;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, ents);
    for (int s : ents) {
      gmsh::vectorpair bnd;
      gmsh::model::getBoundary({{2, s}}, bnd, false, true, false);
      Polyline loop;
      for (auto [cd, ct] : bnd) {
        Polyline c = sample_curve(std::abs(ct), samples);
        if (ct < 0) std::reverse(c.begin(), c.end());
        const double tol = 1e-9 * (1 + norm(c.front()));
        if (!loop.empty() && dist(loop.back(), c.front()) > tol) {
          // a new loop starts (a hole)
          if (dist(loop.front(), loop.back()) <= tol) loop.pop_back();
          r.loops.push_back(loop);
          loop.clear();
        }
        if (!loop.empty()) loop.pop_back();
        loop.insert(loop.end(), c.begin(), c.end());
      }
      if (!loop.empty()) {
        if (dist(loop.front(), loop.back()) <= 1e-9 * (1 + norm(loop.front()))) loop.pop_back();
        r.loops.push_back(loop);
      }
    }
    double zero_loop = -1;  // a loop enclosing no area (collinear points, a line there and back)
    for (const auto& l : r.loops) {
      double a = 0, ext = 0;
      for (size_t i = 0, n = l.size(); i < n; ++i) {
        a += cross(l[i], l[(i + 1) % n]);
        ext = std::max(ext, norm(l[i] - l[0]));
      }
      if (!(std::fabs(a) / 2 > 1e-12 * ext * ext)) zero_loop = std::fabs(a) / 2;
    }
    if (r.loops.empty() || zero_loop >= 0) {
      int line = 0;
      for (const auto& ph : geo.physicals)
        if (ph.dim == 2 && ph.tag == tag) line = ph.line;
      throw InputError(file.string(), "line " + std::to_string(line),
                       fmt::format("Physical Surface \"{}\" has a loop enclosing no area ({:g} m²)", r.name, std::max(zero_loop, 0.0)),
                       "surfaces whose outer loop encloses a positive area");
    }
    for (auto& l : r.loops)
      for (auto p : l) {
        g.lo = {std::min(g.lo.x, p.x), std::min(g.lo.y, p.y)};
        g.hi = {std::max(g.hi.x, p.x), std::max(g.hi.y, p.y)};
      }
    g.regions.push_back(std::move(r));
  }
  gmsh::model::getPhysicalGroups(groups, 1);
  for (auto [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty()) name = "curve_" + std::to_string(tag);
    std::vector<int> ents;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, ents);
    for (int c : ents) g.curves[name].push_back(sample_curve(c, samples));
  }
  if (g.regions.empty())
    throw InputError(file.string(), "", "no physical surface is defined",
                     "Physical Surface(\"name\") = {...}; for every layer");
  return g;
}

Geometry box_geometry(double w, double h, const std::string& name) {
  Geometry g;
  Region r;
  r.name = name;
  r.loops.push_back({{0, 0}, {w, 0}, {w, h}, {0, h}});
  g.regions.push_back(r);
  g.lo = {0, 0};
  g.hi = {w, h};
  g.curves["base"] = {{{0, 0}, {w, 0}}};
  g.curves["left"] = {{{0, h}, {0, 0}}};
  g.curves["right"] = {{{w, 0}, {w, h}}};
  return g;
}

}  // namespace ryudo::io
