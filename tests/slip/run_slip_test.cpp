// The circular slip at the end of a dike run (verification/slip/run_slip): Δu read back from the
// run's own particle snapshot, and the summary.json block `ryudo run` writes.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/case.hpp"
#include "io/json.hpp"
#include "io/vtu.hpp"
#include "tests/test_util.hpp"
#include "verification/slip/run_slip.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {
const fs::path kOut = fs::path("test_out") / "run_slip";

// A snapshot of discs on a 0.5 m lattice over the small dike's extent (x 0-40, y 0-9), each displaced
// by (dx, dy) since settling, with U/σ_ini = ru(settled x, settled y).
template <class F>
void write_snapshot(const fs::path& file, double dx, double dy, F ru) {
  std::vector<double> x, y, disp, u, r;
  for (int i = 0; i <= 80; ++i)
    for (int j = 0; j <= 18; ++j) {
      const double x0 = 0.5 * i, y0 = 0.5 * j;
      x.push_back(x0 + dx);
      y.push_back(y0 + dy);
      disp.insert(disp.end(), {dx, dy, 0.0});
      u.push_back(ru(x0, y0));
      r.push_back(0.2);
    }
  io::write_vtu(file, x, y, {{"radius_m", 1, r}, {"displacement_m", 3, disp}, {"u_ratio", 1, u}});
}

void write_pvd(const fs::path& dir, const std::vector<std::string>& files) {
  std::string s = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t k = 0; k < files.size(); ++k)
    s += "  <DataSet timestep=\"" + std::to_string(k) + "\" group=\"\" part=\"0\" file=\"" + files[k] + "\"/>\n";
  write_file_atomic(dir / "particles.pvd", s + "</Collection>\n</VTKFile>\n");
}

double value(const io::JsonObject& j, const std::string& key) {
  for (const auto& [k, v] : j.items())
    if (k == key) {
      if (const double* d = std::get_if<double>(&v)) return *d;
      return std::nan("");  // null or not a number
    }
  return -1e300;  // absent
}
bool has(const io::JsonObject& j, const std::string& key) { return value(j, key) != -1e300; }
}  // namespace

TEST_CASE("run slip: Δu points from the last snapshot sit at the settled positions", "[slip][run]") {
  const fs::path dir = kOut / "points";
  fs::create_directories(dir / "vtu");
  write_snapshot(dir / "vtu" / "a.vtu", 0.0, 0.0, [](double, double) { return 0.9; });
  write_snapshot(dir / "vtu" / "b.vtu", 0.3, -0.7, [](double x, double) { return x < 20 ? 0.25 : 0.75; });
  write_pvd(dir, {"vtu/a.vtu", "vtu/b.vtu"});
  auto P = verification::sliprun::du_points_from_run(dir);
  REQUIRE(P->p.size() == 81u * 19u);
  CHECK(P->source.find("b.vtu") != std::string::npos);  // the last snapshot
  // disc (i, j) = (10, 4): settled at (5, 2), drawn at (5.3, 1.3)
  const size_t k = 10 * 19 + 4;
  CHECK(P->p[k].x == Approx(5.0).margin(1e-12));
  CHECK(P->p[k].y == Approx(2.0).margin(1e-12));
  CHECK(P->ru[k] == 0.25);
  CHECK(P->at({5.0, 2.0}) == Approx(0.25));
  CHECK(P->at({35.0, 2.0}) == Approx(0.75));
  // a truncated snapshot names the file and the array
  {
    const std::string whole = read_file(dir / "vtu" / "b.vtu");
    write_file_atomic(dir / "vtu" / "b.vtu", whole.substr(0, whole.size() / 2));
  }
  try {
    verification::sliprun::du_points_from_run(dir);
    FAIL("a truncated snapshot was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(std::string(e.what()), Catch::Contains("b.vtu"));
  }
  fs::remove_all(dir);  // the truncated file must not reach tools/check_outputs.py (scripts/test)
  // no snapshot at all: says how to make the points file
  fs::create_directories(kOut / "nothing");
  CHECK_THROWS_WITH(verification::sliprun::du_points_from_run(kOut / "nothing"), Catch::Contains("du-from-run"));
}

TEST_CASE("run slip: the summary block of a dike run", "[slip][run]") {
  const auto cf = io::CaseFile::load(test::source("tests/slip/dike_case.toml"));
  const fs::path d0 = kOut / "u0", d1 = kOut / "u1";
  for (auto [dir, ru] : {std::pair{d0, 0.0}, std::pair{d1, 1.0}}) {
    fs::create_directories(dir / "vtu");
    write_snapshot(dir / "vtu" / "s.vtu", 0.0, -0.1, [ru = ru](double, double) { return ru; });
    write_pvd(dir, {"vtu/s.vtu"});
  }
  io::JsonObject j0, j1, jkh0;
  verification::sliprun::add_to_run_summary(cf, d0, j0);
  verification::sliprun::add_to_run_summary(cf, d1, j1);
  for (const char* k : {"slip_fs_kh", "slip_fs_du", "slip_fs_du_FL", "slip_fs_kh_xc_m", "slip_fs_du_R_m",
                        "table4_settlement_from_fs_kh_over_H", "table4_settlement_from_fs_du_over_H",
                        "table4_settlement_from_fs_du_FL_over_H", "slip_wall_time_s"}) {
    INFO(k);
    CHECK(has(j0, k));
  }
  CHECK_FALSE(has(j0, "slip_error"));
  // U/σ_ini = 0: Fs(Δu) of the run is the static Fs, above Fs(kh = 0.18); F_L's Δu lowers it
  const double fs_static = value(j0, "slip_fs_du");
  CHECK(fs_static > value(j0, "slip_fs_kh"));
  CHECK(value(j0, "slip_fs_du_FL") < fs_static);
  // with k_h = 0 the seismic Fs is the same static Fs
  const auto cf0 = io::CaseFile::load(test::source("tests/slip/dike_case.toml"), {"outputs.slip_kh=0"});
  verification::sliprun::add_to_run_summary(cf0, d0, jkh0);
  CHECK(value(jkh0, "slip_fs_kh") == Approx(fs_static).epsilon(1e-9));
  // U/σ_ini = 1 everywhere: the sand keeps no friction, only the fill's cohesion resists
  CHECK(value(j1, "slip_fs_du") < 0.5 * fs_static);
  CHECK(value(j1, "slip_fs_kh") == Approx(value(j0, "slip_fs_kh")).epsilon(1e-12));  // Δu plays no part in Fs(kh)
  // the switch and a case without strength: skipped with the reason, never an error
  io::JsonObject joff, jnone;
  verification::sliprun::add_to_run_summary(
      io::CaseFile::load(test::source("tests/slip/dike_case.toml"), {"outputs.slip=false"}), d0, joff);
  CHECK(has(joff, "slip_skipped"));
  CHECK_FALSE(has(joff, "slip_fs_kh"));
  verification::sliprun::add_to_run_summary(io::CaseFile::load(test::source("tests/report/box/case.toml")), d0, jnone);
  CHECK(has(jnone, "slip_skipped"));
  // a run folder without snapshots: the error goes into the summary, the run is not failed
  io::JsonObject jerr;
  fs::create_directories(kOut / "no_snapshots");
  verification::sliprun::add_to_run_summary(cf, kOut / "no_snapshots", jerr);
  CHECK(has(jerr, "slip_error"));
}
