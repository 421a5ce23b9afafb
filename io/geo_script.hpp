#pragma once
// A whitelist reader of the subset of gmsh's .geo language that a case's geometry needs: variables and
// arithmetic, Point, Line, Curve Loop (Line Loop), Plane Surface and physical surfaces and curves. Any
// other statement (SystemCall, Include, Merge, Save, Printf, Exit, OnelabRun, Plugin, Macro/Call, an
// option such as General.X = ..., string functions that read files or the environment, ...) is refused
// with the file, the line and the construct. gmsh's own parser never sees the file: the geometry is
// built through gmsh's API from the parsed entities (io/geometry.cpp), so no .geo can run anything.
#include <cstddef>
#include <string>
#include <vector>

namespace ryudo::io {

struct GeoScript {
  struct Point { int tag; double x, y, z, size; int line; };
  struct Line { int tag; int start, end; int line; };
  struct Loop { int tag; std::vector<int> curves; int line; };      // signed line tags, closed in order
  struct Surface { int tag; std::vector<int> loops; int line; };    // the first loop the outer one
  struct Physical { int dim; int tag; std::string name; std::vector<int> entities; int line; };
  std::vector<Point> points;
  std::vector<Line> lines;
  std::vector<Loop> loops;
  std::vector<Surface> surfaces;
  std::vector<Physical> physicals;  // in file order; tags as gmsh's parser gives them
};

// Largest .geo file read (bytes); a larger one is refused before it is read.
inline constexpr std::size_t kMaxGeoBytes = std::size_t(16) << 20;

// Parses and checks the subset (every referenced entity defined, each tag defined once, each curve loop
// closed in the order given, z = 0). Throws InputError "<file>: line N: <found>; expected <expected>".
GeoScript parse_geo(const std::string& text, const std::string& file);

}  // namespace ryudo::io
