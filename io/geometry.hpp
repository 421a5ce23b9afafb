#pragma once
// Geometry from gmsh .geo files (a whitelist reader, then gmsh's C++ API): physical surfaces become regions (polygons with
// holes), physical curves become polylines (walls, base, water table, pile axes).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "core/vec2.hpp"
#include "io/geo_script.hpp"

namespace ryudo::io {

using Polyline = std::vector<Vec2>;

struct Region {
  std::string name;
  std::vector<Polyline> loops;  // closed loops (first point not repeated); even-odd rule
  bool contains(Vec2 p) const;
  double area() const;
};

struct Geometry {
  std::filesystem::path file;
  std::vector<Region> regions;                  // physical surfaces, in tag order
  std::map<std::string, std::vector<Polyline>> curves;  // physical curves: one polyline per curve entity
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};    // bounding box of all regions
  const Region* region(const std::string& name) const;
  std::vector<std::string> region_names() const;
};

// Loads a .geo file of the subset io/geo_script.hpp reads (gmsh's parser never sees it: nothing in it
// can run). Throws InputError naming the file (and the line) when it is not a regular file, too large,
// outside the subset, or has no physical surface. Curved edges are sampled with `samples_per_curve` segments.
Geometry load_geometry(const std::filesystem::path& file, int samples_per_curve = 16);
// The geometry from parsed entities, built through gmsh's API (`file` only names it in messages).
Geometry build_geometry(const GeoScript& geo, const std::filesystem::path& file, int samples_per_curve = 16);

// A rectangle [0, w] × [0, h] as one region named `name`.
Geometry box_geometry(double width, double height, const std::string& name = "box");

}  // namespace ryudo::io
