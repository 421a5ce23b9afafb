// The .geo whitelist reader (io/geo_script.hpp): every geometry of the repository gives, bit for bit,
// the regions and curves that gmsh's own parser gave; every construct of gmsh's language that reaches
// outside the geometry is refused with the file, the line and the construct, and nothing runs; files
// that would hang or exhaust memory (a folder, a FIFO, /dev/zero, a huge file) are refused before reading.
#include <catch2/catch.hpp>
#include <gmsh.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "io/geometry.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

// The reference: the file read by gmsh's own parser (gmsh::open; the repository's files only, which are
// trusted), then the regions and curves extracted as io/geometry.cpp did before the whitelist reader.
io::Geometry reference_by_gmsh_parser(const fs::path& file, int samples = 16) {
  io::Geometry g;
  gmsh::initialize(0, nullptr, false);
  gmsh::option::setNumber("General.Terminal", 0);
  gmsh::option::setNumber("General.Verbosity", 0);
  gmsh::open(file.string());
  auto sample = [&](int tag) {
    std::string type;
    gmsh::model::getType(1, tag, type);
    std::vector<double> lo, hi;
    gmsh::model::getParametrizationBounds(1, tag, lo, hi);
    const int n = type == "Line" ? 1 : samples;
    std::vector<double> par(n + 1), xyz;
    for (int i = 0; i <= n; ++i) par[i] = lo[0] + (hi[0] - lo[0]) * i / n;
    gmsh::model::getValue(1, tag, par, xyz);
    io::Polyline out;
    for (int i = 0; i <= n; ++i) out.push_back({xyz[3 * i], xyz[3 * i + 1]});
    return out;
  };
  gmsh::vectorpair groups;
  gmsh::model::getPhysicalGroups(groups, 2);
  for (auto [dim, tag] : groups) {
    io::Region r;
    gmsh::model::getPhysicalName(dim, tag, r.name);
    if (r.name.empty()) r.name = "surface_" + std::to_string(tag);
    std::vector<int> ents;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, ents);
    for (int s : ents) {
      gmsh::vectorpair bnd;
      gmsh::model::getBoundary({{2, s}}, bnd, false, true, false);
      io::Polyline loop;
      for (auto [cd, ct] : bnd) {
        io::Polyline c = sample(std::abs(ct));
        if (ct < 0) std::reverse(c.begin(), c.end());
        const double tol = 1e-9 * (1 + norm(c.front()));
        if (!loop.empty() && norm(loop.back() - c.front()) > tol) {
          if (norm(loop.front() - loop.back()) <= tol) loop.pop_back();
          r.loops.push_back(loop);
          loop.clear();
        }
        if (!loop.empty()) loop.pop_back();
        loop.insert(loop.end(), c.begin(), c.end());
      }
      if (!loop.empty()) {
        if (norm(loop.front() - loop.back()) <= 1e-9 * (1 + norm(loop.front()))) loop.pop_back();
        r.loops.push_back(loop);
      }
    }
    g.regions.push_back(r);
  }
  gmsh::model::getPhysicalGroups(groups, 1);
  for (auto [dim, tag] : groups) {
    std::string name;
    gmsh::model::getPhysicalName(dim, tag, name);
    if (name.empty()) name = "curve_" + std::to_string(tag);
    std::vector<int> ents;
    gmsh::model::getEntitiesForPhysicalGroup(dim, tag, ents);
    for (int c : ents) g.curves[name].push_back(sample(c));
  }
  gmsh::finalize();
  return g;
}

bool same_bits(const io::Polyline& a, const io::Polyline& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec2)) == 0);
}

size_t compare(const io::Geometry& a, const io::Geometry& b) {
  REQUIRE(a.regions.size() == b.regions.size());
  size_t n = 0;
  for (size_t i = 0; i < a.regions.size(); ++i) {
    CHECK(a.regions[i].name == b.regions[i].name);
    REQUIRE(a.regions[i].loops.size() == b.regions[i].loops.size());
    for (size_t k = 0; k < a.regions[i].loops.size(); ++k) {
      CHECK(same_bits(a.regions[i].loops[k], b.regions[i].loops[k]));
      n += a.regions[i].loops[k].size();
    }
  }
  REQUIRE(a.curves.size() == b.curves.size());
  for (const auto& [name, cs] : a.curves) {
    REQUIRE(b.curves.count(name));
    REQUIRE(cs.size() == b.curves.at(name).size());
    for (size_t k = 0; k < cs.size(); ++k) {
      CHECK(same_bits(cs[k], b.curves.at(name)[k]));
      n += cs[k].size();
    }
  }
  return n;
}

const char* kTwoLayer = R"(// two layers
lc = 0.5;
Point(1) = {0, 0, 0, lc}; Point(2) = {10, 0, 0, lc}; Point(3) = {10, 2, 0, lc}; Point(4) = {0, 2, 0, lc};
Point(5) = {10, 4, 0, lc}; Point(6) = {0, 4, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Line(5) = {3, 5}; Line(6) = {5, 6}; Line(7) = {6, 4};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Curve Loop(2) = {-3, 5, 6, 7}; Plane Surface(2) = {2};
Physical Surface("base_layer") = {1};
Physical Surface("sand") = {2};
Physical Curve("base") = {1};
Physical Curve("sides") = {2, 4, 5, 7};
)";

std::string write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p.string();
}

std::string refusal(const fs::path& file) {
  try {
    io::load_geometry(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("every .geo of the repository reads bit for bit as gmsh's own parser read it", "[io][geometry]") {
  std::vector<fs::path> files;
  for (const char* dir : {"cases", "tests"})
    for (auto& e : fs::recursive_directory_iterator(test::source(dir)))
      // the bad inputs are never given to gmsh's parser (some would write files); their one valid geometry is
      // the fuzz seeds and corpus (tests/fuzz/) are hostile by design and are never given to gmsh's parser either
      if (e.path().extension() == ".geo" && e.path().string().find("/tests/fuzz/") == std::string::npos &&
          (e.path().string().find("bad_inputs") == std::string::npos || e.path().filename() == "two_layer.geo"))
        files.push_back(e.path());
  // the Naka-gawa layouts make_geometry.py writes for the layout study
  const fs::path lay = fs::absolute("test_out/geo_layouts");
  fs::create_directories(lay);
  for (const char* args : {"--dmm-width 4 --land-width 12", "--dmm-width 0.6 --land-width 28"}) {
    const fs::path out = lay / (std::string("nakagawa_") + std::to_string(files.size()) + ".geo");
    const std::string cmd = "/usr/bin/python3 " + test::source("cases/nakagawa_common/make_geometry.py").string() + " " +
                            args + " -o " + out.string() + " >/dev/null";
    REQUIRE(std::system(cmd.c_str()) == 0);
    files.push_back(out);
  }
  REQUIRE(files.size() >= 9);
  size_t points = 0;
  for (const auto& f : files) {
    INFO(f.string());
    points += compare(io::load_geometry(f), reference_by_gmsh_parser(f));
  }
  std::printf("geo whitelist reader: %zu files, %zu polyline points, all bit for bit as gmsh::open\n", files.size(), points);
}

TEST_CASE("every gmsh construct that reaches outside the geometry is refused with file, line and construct; nothing runs",
          "[io][geometry]") {
  const fs::path dir = fs::absolute("test_out/geo_hostile");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string owned = (dir / "owned.txt").string();
  // {statement on line 3, the construct the message must name}
  const std::vector<std::pair<std::string, std::string>> hostile = {
      {"SystemCall \"touch " + owned + "\";", "SystemCall"},
      {"NonBlockingSystemCall \"touch " + owned + "\";", "NonBlockingSystemCall"},
      {"OnelabRun(\"x\", \"touch " + owned + "\");", "OnelabRun("},
      {"Include \"/etc/passwd\";", "Include"},
      {"Merge \"/etc/passwd\";", "Merge"},
      {"ShapeFromFile(\"/etc/passwd\");", "ShapeFromFile("},
      {"Save \"" + owned + "\";", "Save"},
      {"Print \"" + owned + "\";", "Print"},
      {"Printf(\"x\") > \"" + owned + "\";", "Printf("},
      {"Printf(\"x\") >> \"" + owned + "\";", "Printf("},
      {"Printf(\"x\");", "Printf("},
      {"Error(\"x\");", "Error("},
      {"Delete Model;", "Delete"},
      {"Delete Physicals;", "Delete"},
      {"Recursive Delete { Point{1}; }", "Recursive"},
      {"Exit;", "Exit"},
      {"Abort;", "Abort"},
      {"Sleep 100;", "Sleep"},
      {"CreateDir \"" + (dir / "made").string() + "\";", "CreateDir"},
      {"SetName \"other\";", "SetName"},
      {"SetFactory(\"OpenCASCADE\");", "SetFactory("},
      {"Plugin(Eval).Run;", "Plugin("},
      {"Plugin(Eval).Expression0 = \"v0\";", "Plugin("},
      {"Macro M SystemCall \"id\"; Return", "Macro"},
      {"Function M SystemCall \"id\"; Return", "Function"},
      {"Call M;", "Call"},
      {"If (1) SystemCall \"id\"; EndIf", "If("},
      {"For i In {1:3} EndFor", "For"},
      {"DefineConstant[ a = {1, Name \"x\"} ];", "DefineConstant["},
      {"SetNumber(\"ONELAB/x\", 1);", "SetNumber("},
      {"SetString(\"ONELAB/x\", \"y\");", "SetString("},
      {"a = GetNumber(\"ONELAB/x\");", "GetNumber("},
      {"a = GetValue(\"prompt\", 1);", "GetValue("},
      {"a = FileExists(\"/etc/passwd\");", "FileExists("},
      {"a = StrLen(GetEnv(\"HOME\"));", "StrLen("},
      {"a = StrFind(\"a\", \"b\");", "StrFind("},
      {"a = Str(\"x\");", "Str("},
      {"s = StrCat(\"a\", \"b\");", "StrCat("},
      {"s = Sprintf(\"%g\", 1);", "Sprintf("},
      {"s = DirName(\"/etc/passwd\");", "DirName("},
      {"s = AbsolutePath(\"x\");", "AbsolutePath("},
      {"s = \"a string\";", "the string \"a string\""},
      {"a = newp;", "'newp' is not defined"},
      {"a = General.Version;", "General...."},
      {"General.Terminal = 1;", "General...."},
      {"Mesh.Algorithm = 6;", "Mesh...."},
      {"Print.Format = 1;", "Print...."},
      {"Geometry.AutoCoherence = 0;", "Geometry...."},
      {"Coherence;", "Coherence"},
      {"BoundingBox;", "BoundingBox"},
      {"Mesh 2;", "Mesh"},
      {"RefineMesh;", "RefineMesh"},
      {"Extrude {0, 1, 0} { Curve{1}; }", "Extrude"},
      {"Translate {1, 0, 0} { Point{1}; }", "Translate"},
      {"View \"v\" { SP(0,0,0){1}; };", "View"},
      {"Field[1] = Box;", "Field["},
      {"Background Field = 1;", "Background"},
      {"Circle(90) = {1, 2, 3};", "Circle("},
      {"Spline(90) = {1, 2, 3};", "Spline("},
      {"Surface(90) = {1};", "Surface("},
      {"Volume(90) = {1};", "Volume("},
      {"Physical Point(\"p\") = {1};", "Physical Point"},
      {"Physical Volume(\"v\") = {1};", "Physical Volume"},
      {"Transfinite Curve {1} = 10;", "Transfinite"},
      {"Point{1} In Surface{1};", "'Point' ... "},
      {"Hide {Point{1};}", "Hide"},
      {"x[] = {1, 2};", "x[..."},
      {"a = #x[];", "found '#'"},
      {"a = 1; a += 1;", "'a'"},
      {"Include \"other.geo\"", "Include"},
  };
  int refused = 0;
  for (size_t i = 0; i < hostile.size(); ++i) {
    const auto& [stmt, construct] = hostile[i];
    std::string text = kTwoLayer;
    text.insert(text.find("lc = 0.5;"), stmt + "\n");  // on line 2
    const fs::path f = dir / ("hostile_" + std::to_string(i) + ".geo");
    write(f, text);
    const std::string msg = refusal(f);
    INFO(stmt << "\n -> " << msg);
    CHECK(msg.find(f.string() + ": line 2: ") == 0);
    if (construct.rfind("'Point' ... ", 0) != 0) CHECK(msg.find(construct) != std::string::npos);
    refused += msg.find(f.string() + ": line 2: ") == 0;
  }
  CHECK(!fs::exists(owned));
  CHECK(!fs::exists(dir / "made"));
  std::printf("hostile .geo constructs: %zu tried, %d refused naming file and line\n", hostile.size(), refused);
  CHECK(refused == int(hostile.size()));
}

TEST_CASE("malformed geometry in the subset is refused with the line and what was expected", "[io][geometry]") {
  const fs::path dir = fs::absolute("test_out/geo_bad");
  fs::create_directories(dir);
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = kTwoLayer;
    const auto at = t.find(from);
    REQUIRE(at != std::string::npos);
    return t.replace(at, from.size(), to);
  };
  const std::vector<std::pair<std::string, std::string>> bad = {
      {with("Line(7) = {6, 4};", "Line(7) = {6, 9};"), "line 6: Line(7) uses Point(9), which is not defined above"},
      {with("Curve Loop(2) = {-3, 5, 6, 7};", "Curve Loop(2) = {3, 5, 6, 7};"), "line 8: Curve Loop(2) is not closed in the order given"},
      {with("Point(6) = {0, 4, 0, lc};", "Point(6) = {0, 4, 1, lc};"), "line 4: Point(6) has z = 1"},
      {with("Point(6) = {0, 4, 0, lc};", "Point(5) = {0, 4, 0, lc};"), "line 4: Point(5) defined again (first on line 4)"},
      {with("Point(6) = {0, 4, 0, lc};", "Point(6) = {0, 4 / 0, 0, lc};"), "line 4: the coordinate is not finite"},
      {with("Point(6) = {0, 4, 0, lc};", "Point(6) = {0, 4, 0, lc2};"), "line 4: the variable 'lc2' is not defined above"},
      {with("Point(6) = {0, 4, 0, lc};", "Point(6.5) = {0, 4, 0, lc};"), "line 4: point tag 6.5"},
      {with("Physical Surface(\"sand\") = {2};", "Physical Surface(\"sand\") = {3};"), "line 10: Physical Surface uses Plane Surface(3)"},
      {with("Physical Surface(\"sand\") = {2};", "Physical Surface(\"base_layer\") = {2};"), "line 10: Physical Surface(\"base_layer\") defined again"},
      {with("// two layers", "/* never closed"), "line 1: a /* comment that is never closed"},
      {with("lc = 0.5;", "lc = 0.5; \xc2\xa7"), "line 2: the byte 0xc2"},
      {with("Line(1) = {1, 2};", "Line(1) = {1, 1};"), "line 5: Line(1) starts and ends at Point(1)"},
      {with("Line(3) = {3, 4};", "Line(3) = {3, 4}"), "line 5: found 'Line'; expected ';'"},
      // a surface whose loop encloses nothing: 1 -> 2 -> 1
      {std::string(kTwoLayer) + "Line(8) = {2, 1};\nCurve Loop(3) = {1, 8};\nPlane Surface(3) = {3};\nPhysical Surface(\"flat\") = {3};\n",
       "line 16: Physical Surface \"flat\" has a loop enclosing no area"},
  };
  for (size_t i = 0; i < bad.size(); ++i) {
    const fs::path f = dir / ("bad_" + std::to_string(i) + ".geo");
    write(f, bad[i].first);
    const std::string msg = refusal(f);
    INFO(bad[i].second << "\n -> " << msg);
    CHECK(msg.find(f.string() + ": " + bad[i].second) == 0);
  }
  // expressions of the subset
  const fs::path ok = dir / "expr.geo";
  write(ok, with("Point(5) = {10, 4, 0, lc};", "w = 2 * 5; h = Sqrt(4) ^ 2 / 2 + (1 - 1) * Pi; Point(5) = {w, h * 2, 0, -lc + 2 * lc};"));
  CHECK(compare(io::load_geometry(ok), io::load_geometry(write(dir / "plain.geo", kTwoLayer))) > 0);
}

TEST_CASE("a folder, a FIFO, a device or a huge file as the geometry is refused before reading, without hanging",
          "[io][geometry]") {
  const fs::path dir = fs::absolute("test_out/geo_files");
  fs::remove_all(dir);
  fs::create_directories(dir / "a_folder.geo");
  const fs::path fifo = dir / "fifo.geo";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  const fs::path huge = dir / "huge.geo";
  { std::ofstream(huge) << "lc = 1;\n"; }
  fs::resize_file(huge, io::kMaxGeoBytes + 1);  // sparse: no disk used
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {dir / "a_folder.geo", "is a folder, not a geometry file"},
      {fifo, "is not a regular file (a FIFO)"},
      {"/dev/zero", "is not a regular file (a device)"},
      {huge, "is " + std::to_string(io::kMaxGeoBytes + 1) + " bytes, larger than the 16 MiB a geometry file may be"},
      {dir / "missing.geo", "the geometry file does not exist"},
  };
  for (const auto& [f, expect] : cases) {
    const std::string msg = refusal(f);
    INFO(f.string() << " -> " << msg);
    CHECK(msg.find(f.string() + ": " + expect) == 0);
  }
}
