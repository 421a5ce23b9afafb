// Ground motions: the 16 shared motion files read with their PROVENANCE figures, malformed files
// exit 2 with clear messages, processing (window, baseline, scale, polarity, resampling), the CSV
// round trip, the `motion` and `spectrum` commands, and the `spectra` / `motions` verification rows.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <sys/wait.h>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/motion.hpp"
#include "io/motion_spectrum.hpp"
#include "io/paths.hpp"
#include "verification/report.hpp"
#include "verification/spectra/motion_refs.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

fs::path motions_dir() { return io::shared_root() / "data" / "ground_motions"; }
fs::path bad_dir() { return fs::path(RYUDO_SOURCE_DIR) / "tests" / "bad_inputs" / "motions"; }
fs::path out_dir() {
  fs::path p = fs::path("test_out") / "motion";
  fs::create_directories(p);
  return p;
}

struct RunResult {
  int rc;
  std::string output;
};

RunResult run_ryudo(const std::string& args) {
  const fs::path log = out_dir() / "cmd_output.txt";
  const std::string cmd = std::string("'") + RYUDO_BINARY + "' " + args + " > '" + log.string() + "' 2>&1";
  const int st = std::system(cmd.c_str());
  RunResult r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, read_file(log)};
  return r;
}

std::string trim(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  size_t a = 0;
  while (a < s.size() && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  return s.substr(a);
}

const verification::Case& find_case(const std::string& name) {
  for (const auto& c : verification::registry())
    if (c.name == name) return c;
  FAIL("no verification case " << name);
  throw std::logic_error("unreachable");
}

}  // namespace

TEST_CASE("each of the 16 motion files reads with its PROVENANCE dt, NPTS and PGA", "[motion][readers]") {
  REQUIRE(verification::motion_refs().size() == 16);
  for (const auto& r : verification::motion_refs()) {
    INFO(r.path);
    const auto rec = io::read_motion(motions_dir() / r.path, "auto", r.units);
    const auto st = io::motion_stats(rec.acc, rec.dt);
    CHECK(rec.dt == Approx(r.dt_s).epsilon(1e-12));
    CHECK(long(rec.acc.size()) == r.npts);
    const double gal = st.pga_m_per_s2 * 100.0;
    CHECK(std::fabs(gal - r.pga_gal) / r.pga_gal <= verification::kPgaRelTol);
    if (r.sign != 0) CHECK((st.pga_signed > 0 ? 1 : -1) == r.sign);
    // PROVENANCE prints t at PGA to 0.01 s
    CHECK(std::fabs(st.t_pga_s - r.t_pga_s) <= 0.0051);
  }
}

TEST_CASE("the formats are detected and the header variants parsed", "[motion][readers]") {
  const auto old_at2 = io::read_motion(motions_dir() / "kobe_1995" / "NIS090.AT2");
  CHECK(old_at2.format == "at2");
  CHECK(old_at2.units == "g");
  CHECK(old_at2.component.find("NISHI-AKASHI") != std::string::npos);
  const auto fixed = io::read_motion(motions_dir() / "el_centro_1940" / "elCentro.AT2");
  CHECK(fixed.acc.size() == 1559);
  CHECK(fixed.acc[0] == Approx(0.00630 * io::kGravity).epsilon(1e-12));
  const auto chichi = io::read_motion(motions_dir() / "chi_chi_1999_deepsoil_input" / "ChiChi.txt");
  CHECK(chichi.format == "deepsoil");
  CHECK(chichi.acc[0] == Approx(9.029319e-06 * io::kGravity).epsilon(1e-12));
  const auto eq = io::read_motion(motions_dir() / "eqsig_test_motion" / "test_motion_dt0p01.txt", "auto", "m/s2");
  CHECK(eq.format == "eqsig");
  CHECK(eq.component == "test-motion");
  // Fixed-width fields that touch: 8F10.5 values with no blank between them.
  const std::string touching =
      "title\nformat 8F10.5\nThe units are (g)\nNPTS=  4, DT= .01000 SEC\n  -0.12345-0.23456   0.00100   0.50000\n";
  const auto t = io::parse_motion(touching, "touching.AT2");
  REQUIRE(t.acc.size() == 4);
  CHECK(t.acc[1] == Approx(-0.23456 * io::kGravity));
  // CSV with the units in the column name; gal.
  const auto c = io::parse_motion("time_s,accel_gal\n0,10\n0.02,-20\n0.04,5\n", "x.csv");
  CHECK(c.dt == Approx(0.02));
  CHECK(c.acc[1] == Approx(-0.2));
}

TEST_CASE("a units argument that contradicts the file is refused", "[motion][readers]") {
  CHECK_THROWS_AS(io::read_motion(motions_dir() / "kobe_1995" / "NIS090.AT2", "auto", "gal"), InputError);
  // gal magnitudes declared m/s2: a PGA of 300 m/s² is refused, naming the units that fit
  CHECK_THROWS_WITH(io::parse_motion("name\n4 0.01\n12.5\n-300\n140\n2\n", "gal_as_mps2.txt", "auto", "m/s2"),
                    Catch::Contains("the magnitude fits gal"));
  // the same values in gal read
  CHECK(io::parse_motion("name\n4 0.01\n12.5\n-300\n140\n2\n", "x.txt", "auto", "gal").acc[1] == Approx(-3.0));
}

TEST_CASE("malformed motion files exit 2 with clear messages", "[motion][bad_inputs]") {
  std::ifstream in(bad_dir() / "expected.txt");
  REQUIRE(in.good());
  std::string line;
  int n = 0;
  std::set<std::string> files;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto p1 = line.find('|'), p2 = line.find('|', p1 + 1);
    REQUIRE(p2 != std::string::npos);
    const std::string file = trim(line.substr(0, p1)), args = trim(line.substr(p1 + 1, p2 - p1 - 1)),
                      frag = trim(line.substr(p2 + 1));
    INFO(file << " " << args);
    const auto r = run_ryudo("motion info '" + (bad_dir() / file).string() + "' " + args);
    CHECK(r.rc == 2);
    CHECK_THAT(r.output, Catch::Contains(frag));
    CHECK_THAT(r.output, Catch::Contains(file));  // the message names the file
    files.insert(file);
    ++n;
  }
  CHECK(files.size() >= 10);
  // every file in the folder is listed
  for (const auto& e : fs::directory_iterator(bad_dir()))
    if (e.path().filename() != "expected.txt") CHECK(files.count(e.path().filename().string()) == 1);
}

TEST_CASE("processed Yodo-gawa stand-in: 25 s max-Arias window, 138 gal, ends at rest", "[motion][process]") {
  io::MotionSpec sp;
  sp.file = motions_dir() / "eqsig_test_motion" / "test_motion_dt0p01.txt";
  sp.units = "m/s2";
  sp.scale_to_pga_m_per_s2 = 1.38;
  const auto m = io::process_motion(sp);
  const auto& p = m.provenance;
  CHECK(p.window_rule == "max_arias");
  CHECK(p.window_length_s == Approx(25.0).epsilon(1e-12));
  CHECK(m.duration() == Approx(25.0).epsilon(1e-12));
  // the window holds the most Arias intensity of all 25 s windows
  const auto rec = io::read_motion(sp.file, "auto", "m/s2");
  const auto c = io::cumulative_arias(rec.acc, rec.dt);
  const size_t i0 = size_t(std::lround(p.window_start_s / rec.dt)), nw = 2501;
  for (size_t s = 0; s + nw <= rec.acc.size(); s += 7) CHECK(c[s + nw - 1] - c[s] <= c[i0 + nw - 1] - c[i0]);
  CHECK(p.pga_m_per_s2 == Approx(1.38).epsilon(1e-12));
  CHECK(p.pga_signed_m_per_s2 < 0);  // the paper's peak is -138 gal; polarity +1 keeps the record's sign
  // Baseline: end velocity and displacement below 1e-6 m/s and 1e-6 m (docs/motions.md).
  CHECK(std::fabs(m.vel.back()) < 1e-6);
  CHECK(std::fabs(m.disp.back()) < 1e-6);
  CHECK(std::fabs(p.residual_end_velocity_m_per_s) < 1e-6);
  CHECK(std::fabs(p.residual_end_displacement_m) < 1e-6);
  // without correction the same window drifts (so the bound above is a real check)
  io::MotionSpec raw = sp;
  raw.baseline = "none";
  const auto r = io::process_motion(raw);
  CHECK(std::fabs(r.disp.back()) > 1e-3);
  // the acceleration starts and ends at zero (taper) and the correction is small
  CHECK(m.acc.front() == 0.0);
  CHECK(std::fabs(m.acc.back()) < 1e-12);
  CHECK(p.end_closure_peak_m_per_s2 < 0.01 * p.pga_m_per_s2);
  // provenance is complete
  const std::string js = io::to_json(p);
  for (const char* k : {"\"file\"", "\"component\": \"test-motion\"", "\"window_start_s\"", "\"window_length_s\": 25",
                        "\"scale_factor\"", "\"polarity\": 1", "\"stand_in\": false", "\"residual_end_velocity_m_per_s\"",
                        "\"residual_end_displacement_m\""})
    CHECK_THAT(js, Catch::Contains(k));
}

TEST_CASE("scaling, polarity and the explicit window", "[motion][process]") {
  io::MotionSpec a;
  a.file = motions_dir() / "kobe_1995" / "NIS090.AT2";
  a.window_s = 10;
  a.window_start_s = 5;
  a.scale = 2.0;
  const auto m1 = io::process_motion(a);
  CHECK(m1.provenance.window_rule == "given");
  CHECK(m1.provenance.window_start_s == Approx(5.0));
  CHECK(m1.size() == 1001);
  auto b = a;
  b.polarity = -1;
  const auto m2 = io::process_motion(b);
  for (size_t i = 0; i < m1.size(); i += 97) CHECK(m2.acc[i] == -m1.acc[i]);
  auto c = a;
  c.scale = 1.0;
  const auto m3 = io::process_motion(c);
  for (size_t i = 0; i < m1.size(); i += 97) CHECK(m1.acc[i] == Approx(2.0 * m3.acc[i]).margin(1e-15));
  auto bad = a;
  bad.window_start_s = 35;
  CHECK_THROWS_WITH(io::process_motion(bad), Catch::Contains("runs past the record's end"));
  bad = a;
  bad.polarity = 0;
  CHECK_THROWS_AS(io::process_motion(bad), InputError);
  bad = a;
  bad.scale_to_pga_m_per_s2 = 7.17;
  CHECK_THROWS_WITH(io::process_motion(bad), Catch::Contains("either a target PGA or a scale factor"));
}

TEST_CASE("accel_at, vel_at, disp_at interpolate consistently", "[motion][process]") {
  io::MotionSpec sp;
  sp.file = motions_dir() / "kobe_1995" / "NIS090.AT2";
  const auto m = io::process_motion(sp);
  for (size_t i = 0; i < m.size(); i += 113) {
    const double t = m.dt * double(i);
    CHECK(m.accel_at(t) == Approx(m.acc[i]).margin(1e-12));
    CHECK(m.vel_at(t) == Approx(m.vel[i]).margin(1e-12));
    CHECK(m.disp_at(t) == Approx(m.disp[i]).margin(1e-12));
  }
  // derivative of disp_at is vel_at, of vel_at is accel_at (central differences inside a step)
  const double h = 1e-5;
  for (double t : {1.2345, 7.0913, 14.5551, 22.2222}) {
    CHECK((m.disp_at(t + h) - m.disp_at(t - h)) / (2 * h) == Approx(m.vel_at(t)).margin(1e-8));
    CHECK((m.vel_at(t + h) - m.vel_at(t - h)) / (2 * h) == Approx(m.accel_at(t)).margin(1e-6));
  }
  CHECK(m.accel_at(-1) == 0.0);
  CHECK(m.vel_at(-1) == 0.0);
  CHECK(m.accel_at(m.duration() + 1) == 0.0);
  CHECK(m.vel_at(m.duration() + 1) == m.vel.back());
  // resampling to a DEM step: samples of the same interpolant
  const auto r = m.resample_accel(1e-3);
  CHECK(r.size() == size_t(std::floor(m.duration() / 1e-3 + 1e-9)) + 1);
  CHECK(r[12345] == Approx(m.accel_at(12.345)).margin(1e-12));
}

TEST_CASE("a processed motion CSV reads back", "[motion][csv]") {
  io::MotionSpec sp;
  sp.file = motions_dir() / "eqsig_test_motion" / "test_motion_dt0p01.txt";
  sp.units = "m/s2";
  auto m = io::process_motion(sp);
  m.provenance.stand_in = true;
  m.provenance.stand_in_for = "Yodo-gawa GL-30 m";
  const auto path = out_dir() / "yodo_processed.csv";
  write_file_atomic(path, io::motion_csv(m));
  const auto back = io::read_motion(path);
  CHECK(back.format == "csv");
  CHECK(back.units == "m/s2");
  CHECK(back.component == "test-motion");
  REQUIRE(back.acc.size() == m.size());
  CHECK(back.dt == Approx(m.dt).epsilon(1e-9));
  double err = 0;
  for (size_t i = 0; i < m.size(); ++i) err = std::max(err, std::fabs(back.acc[i] - m.acc[i]));
  CHECK(err < 1e-11);
  CHECK_THAT(read_file(path), Catch::Contains("# stand_in = true"));
}

TEST_CASE("ryudo motion info / process and ryudo spectrum", "[motion][cli]") {
  const auto kobe = (motions_dir() / "kobe_1995" / "NIS090.AT2").string();
  auto r = run_ryudo("motion info '" + kobe + "'");
  REQUIRE(r.rc == 0);
  for (const char* k : {"dt            0.01 s", "PGA ", "at t = 7.090 s", "f at max FAS", "Arias", "D5-95"})
    CHECK_THAT(r.output, Catch::Contains(k));
  const auto csv = (out_dir() / "kobe_717.csv").string(), js = (out_dir() / "kobe_717.json").string();
  r = run_ryudo("motion process '" + kobe + "' --scale-to-pga-gal 717 --stand-in-for 'Kobe Port Island GL-83 m' -o '" +
                csv + "' --json '" + js + "'");
  REQUIRE(r.rc == 0);
  CHECK_THAT(r.output, Catch::Contains("max_arias from 3.810 s"));
  CHECK_THAT(read_file(js), Catch::Contains("\"stand_in\": true"));
  const auto back = io::read_motion(csv);
  CHECK(io::motion_stats(back.acc, back.dt).pga_m_per_s2 == Approx(7.17).epsilon(1e-9));
  // polarity flip from the command line
  const auto csvf = (out_dir() / "kobe_717_flipped.csv").string();
  REQUIRE(run_ryudo("motion process '" + kobe + "' --scale-to-pga-gal 717 --polarity -1 -o '" + csvf + "'").rc == 0);
  const auto flipped = io::read_motion(csvf);
  REQUIRE(flipped.acc.size() == back.acc.size());
  for (size_t i = 0; i < back.acc.size(); i += 101) CHECK(flipped.acc[i] == Approx(-back.acc[i]).margin(1e-9));
  // resampled output
  const auto csv2 = (out_dir() / "kobe_dt1e-3.csv").string();
  r = run_ryudo("motion process '" + kobe + "' --dt 0.001 -o '" + csv2 + "'");
  REQUIRE(r.rc == 0);
  CHECK(io::read_motion(csv2).dt == Approx(0.001).epsilon(1e-9));
  // spectrum at given periods: columns and units in the header; PSA = ω² S_d
  const auto sp = (out_dir() / "kobe_spectrum.csv").string();
  r = run_ryudo("spectrum '" + kobe + "' --periods 0.1,0.5,1,2 -o '" + sp + "'");
  REQUIRE(r.rc == 0);
  std::istringstream s(read_file(sp));
  std::string line, header;
  std::vector<std::vector<double>> rows;
  while (std::getline(s, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header.empty()) { header = line; continue; }
    std::vector<double> v;
    std::stringstream ls(line);
    std::string f;
    while (std::getline(ls, f, ',')) v.push_back(std::stod(f));
    rows.push_back(v);
  }
  CHECK(header == "period_s,psa_m_per_s2,psa_g,sd_m,sv_m_per_s,sa_abs_m_per_s2");
  REQUIRE(rows.size() == 4);
  for (const auto& v : rows) {
    const double w = 2 * M_PI / v[0];
    CHECK(v[1] == Approx(w * w * v[3]).epsilon(1e-8));
    CHECK(v[2] == Approx(v[1] / io::kGravity).epsilon(1e-8));
  }
  // default periods: 121 log-spaced from 0.01 to 10 s
  const auto sp2 = (out_dir() / "kobe_default.csv").string();
  r = run_ryudo("spectrum '" + kobe + "' -o '" + sp2 + "'");
  REQUIRE(r.rc == 0);
  CHECK_THAT(read_file(sp2), Catch::Contains("\n0.01,") && Catch::Contains("\n10,"));
  // bad periods and damping exit 2
  CHECK(run_ryudo("spectrum '" + kobe + "' --periods 0.1,abc -o '" + sp2 + "'").rc == 2);
  CHECK(run_ryudo("spectrum '" + kobe + "' --damping 1.5 -o '" + sp2 + "'").rc == 2);
}

TEST_CASE("verification: SDOF checks and PSA against PEER (ryudo verify spectra)", "[motion][spectra][verify]") {
  verification::Report rep("spectra");
  find_case("spectra").run(rep);
  rep.print();
  verification::write_summary("test_out", rep);
  CHECK(rep.failures() == 0);
  int peer_rows = 0, rotd_rows = 0;
  for (const auto& r : rep.rows()) {
    if (r.status == verification::Status::INFO) continue;
    if (r.case_name.find("_h1_5pct") != std::string::npos || r.case_name.find("_h2_5pct") != std::string::npos) {
      ++peer_rows;
      CHECK(r.tolerance == 1e-4);
    }
    if (r.case_name.find("rotd50_2pct") != std::string::npos) ++rotd_rows;
  }
  CHECK(peer_rows >= 4 * 50);  // the four components at PEER's periods within 0.05-5 s
  CHECK(rotd_rows >= 2 * 50);
}

TEST_CASE("verification: readers and processed inputs (ryudo verify motions)", "[motion][verify]") {
  verification::Report rep("motions");
  find_case("motions").run(rep);
  verification::write_summary("test_out", rep);
  CHECK(rep.failures() == 0);
  int pga_rows = 0;
  for (const auto& r : rep.rows()) pga_rows += r.quantity == "PGA (gal) vs PROVENANCE";
  CHECK(pga_rows == 16);
}
