#include <catch2/catch.hpp>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "io/json.hpp"
#include "io/vtu.hpp"

using namespace ryudo;

TEST_CASE("a VTU written by ryudo is read back by meshio with its values, and the PVD times parse") {
  const auto dir = std::filesystem::path("test_out/io_vtu");
  std::filesystem::remove_all(dir);
  std::vector<double> x{0.0, 1.5, 3.25}, y{0.0, -2.0, 4.5};
  io::PvdSeries pvd(dir / "particles.pvd");
  for (int k = 0; k < 2; ++k) {
    std::vector<double> r{0.1, 0.2, 0.3 + k}, v{1, 2, 0, 3, 4, 0, 5, 6, 0};
    const std::string rel = "vtu/p_" + std::to_string(k) + ".vtu";
    io::write_vtu(dir / rel, x, y, {{"radius_m", 1, r}, {"velocity_m_per_s", 3, v}}, {{"id", {7, 8, 9}}});
    pvd.add(0.25 * (k + 1), rel);
  }
  io::write_vtu(dir / "pile.vtu", x, y, {{"M_Nm_per_m", 1, {1.0, -2.0, 3.0}}}, {}, true);
  const std::string py = R"(
import meshio, sys, xml.etree.ElementTree as ET
d = sys.argv[1]
m = meshio.read(d + '/vtu/p_1.vtu')
assert m.points.shape == (3, 3), m.points.shape
assert abs(m.points[2][0] - 3.25) < 1e-15 and abs(m.points[1][1] + 2.0) < 1e-15
assert abs(m.point_data['radius_m'][2] - 1.3) < 1e-15
assert m.point_data['velocity_m_per_s'].shape == (3, 3)
assert abs(m.point_data['velocity_m_per_s'][2][1] - 6) < 1e-15
assert list(m.point_data['id']) == [7, 8, 9]
p = meshio.read(d + '/pile.vtu')
assert p.cells[0].type == 'line' and len(p.cells[0].data) == 2
t = [float(e.get('timestep')) for e in ET.parse(d + '/particles.pvd').iter('DataSet')]
assert t == [0.25, 0.5], t
print('meshio ok')
)";
  write_file_atomic(dir / "check.py", py);
  const int rc = std::system(("/usr/bin/python3 " + (dir / "check.py").string() + " " + dir.string()).c_str());
  CHECK(rc == 0);
}

TEST_CASE("summary JSON is flat, escaped, and writes non-finite numbers as null") {
  io::JsonObject j;
  j.set("crest_settlement_m", 2.5);
  j.set("discs", 10432L);
  j.set("case", "a\"b");
  j.set("x", std::nan(""));
  j.set("crest_settlement_m", 3.0);  // replaced, not duplicated
  CHECK(j.dump() == "{\n  \"crest_settlement_m\": 3,\n  \"discs\": 10432,\n  \"case\": \"a\\\"b\",\n  \"x\": null\n}\n");
}

TEST_CASE("a run or resume clears the temporary files a killed writer left (particles.pvd.tmp.PID)", "[io][vtu]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::absolute("test_out/io_vtu_stale");
  fs::remove_all(dir);
  fs::create_directories(dir / "vtu");
  const std::string dead = "999999999";  // above any pid_max: no such process
  const std::string live = std::to_string(::getpid());
  for (const fs::path& p : {dir / ("particles.pvd.tmp." + dead), dir / "vtu" / ("particles_00003.vtu.tmp." + dead),
                            dir / ("particles.pvd.tmp." + live), dir / ("notes.txt.tmp." + dead)})
    std::ofstream(p) << "partial";
  io::PvdSeries pvd(dir / "particles.pvd");
  CHECK(!fs::exists(dir / ("particles.pvd.tmp." + dead)));
  CHECK(!fs::exists(dir / "vtu" / ("particles_00003.vtu.tmp." + dead)));
  CHECK(fs::exists(dir / ("particles.pvd.tmp." + live)));  // a writer that still runs keeps its file
  CHECK(fs::exists(dir / ("notes.txt.tmp." + dead)));     // not a file of the series
}
