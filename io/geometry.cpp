#include "io/geometry.hpp"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <mutex>

#include "core/error.hpp"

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
  if (!std::filesystem::exists(file))
    throw InputError(file.string(), "", "the geometry file does not exist", "a gmsh .geo file");
  std::lock_guard<std::mutex> lock(g_gmsh);
  Geometry g;
  g.file = file;
  gmsh::initialize();
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  struct Finalize {
    ~Finalize() { gmsh::finalize(); }
  } fin;
  try {
    gmsh::open(file.string());
  } catch (const std::exception& e) {
    throw InputError(file.string(), "", std::string("gmsh cannot read it: ") + e.what(), "a valid gmsh .geo file");
  } catch (...) {
    throw InputError(file.string(), "", "gmsh cannot read it", "a valid gmsh .geo file");
  }
  std::vector<std::string> errs;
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
