// The `ryudo pile-check` and `ryudo verify chang|beam|steel` commands, run as the user runs them.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>

#include <cmath>

#include "beam/beam.hpp"
#include "beam/profile_csv.hpp"
#include "beam/section.hpp"
#include "core/atomic_file.hpp"

namespace fs = std::filesystem;

static const fs::path kDir = "test_out/beam/cli";
static const char* kHeader = "time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m\n";

static int run(const std::string& args, std::string* err = nullptr, const std::string& env = "") {
  const fs::path e = kDir / "stderr.txt";
  const std::string cmd = env + std::string(RYUDO_BINARY) + " " + args + " > " + (kDir / "stdout.txt").string() + " 2> " + e.string();
  const int rc = std::system(cmd.c_str());
  if (err) *err = ryudo::read_file(e);
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

static std::string write(const std::string& name, const std::string& text) {
  ryudo::write_file_atomic(kDir / name, text);
  return (kDir / name).string();
}

TEST_CASE("pile-check prints the utilisation and exits 0 or 1") {
  fs::create_directories(kDir);
  const auto p = write("ok.csv", std::string(kHeader) + "0,0,0,0,0,0,0\n25,5,0.1,0.01,0,2.0e6,0\n25,6,0.1,0.01,-1e5,1.5e6,0\n");
  CHECK(run("pile-check " + p + " --grade SKY400 --seismic --A 5.79e-2 --Z 1.138e-2") == 0);
  const std::string out = ryudo::read_file(kDir / "stdout.txt");
  CHECK(out.find("175.7469") != std::string::npos);
  CHECK(out.find("0.8369") != std::string::npos);  // 175.7469 / 210
  CHECK(run("pile-check " + p + " --grade SKY400 --A 5.79e-2 --Z 1.138e-2") == 1);  // normal: 140
  const auto csv = (kDir / "table.csv").string();
  CHECK(run("pile-check " + p + " --grade all --seismic --sky490-280 --A 5.79e-2 --Z 1.138e-2 --csv " + csv) == 0);
  const std::string t = ryudo::read_file(csv);
  CHECK(t.find("SKY490,JIS A 5530,seismic,175746924") != std::string::npos);
  CHECK(t.find(",280000000,") != std::string::npos);
  // the section from a case file: tests/pile/pile_check_cases_test.cpp (every case in cases/ with piles)
}

TEST_CASE("a profile written by the beam module is read back by pile-check") {
  using namespace ryudo::beam;
  fs::create_directories(kDir);
  // Table 6 pile, 18 m, on springs, 300 kN/m at the head: free head, h = 0
  Beam b(straight_nodes({0, 0}, {0, -18}, 36), {kSteelE * 5.79e-2, kSteelE * 5.69e-3, 455});
  b.set_lateral_springs([](double) { return 2e7; });
  b.fix(36, Dof::Y);
  b.set_load(0, Dof::X, 3e5);
  b.set_load(0, Dof::Y, -1e5);  // compression 100 kN/m
  const Profile p = recover(b, solve_static(b));
  std::string csv = std::string(kProfileCsvHeader) + "\n";
  append_profile_csv(csv, 25.0, p);
  const auto path = write("beam_profile.csv", csv);
  const auto out = (kDir / "beam_profile_check.csv").string();
  CHECK(run("pile-check " + path + " --grade SKY400 --seismic --A 5.79e-2 --Z 1.138e-2 --csv " + out) == 0);
  double smax = 0;
  for (size_t i = 0; i < p.s.size(); ++i) smax = std::max(smax, std::fabs(p.N[i]) / 5.79e-2 + std::fabs(p.M[i]) / 1.138e-2);
  const std::string t = ryudo::read_file(out);
  CHECK(t.find(fmt::format(",{:.9g},", smax)) != std::string::npos);
  CHECK(std::fabs(p.N.front() + 1e5) < 1e-6 * 1e5);  // compression at the head
}

TEST_CASE("pile-check bad input exits 2 with a message naming the problem") {
  fs::create_directories(kDir);
  std::string err;
  const auto good = write("good.csv", std::string(kHeader) + "0,1,0,0,0,1e5,0\n");
  const auto miss = write("missing.csv", "time_s,depth_m,w_m,theta_rad,N_N_per_m,V_N_per_m\n0,1,0,0,0,0\n");
  CHECK(run("pile-check " + miss + " --A 0.05 --Z 0.01", &err) == 2);
  CHECK(err.find("missing column 'M_Nm_per_m'") != std::string::npos);
  CHECK(err.find("missing.csv") != std::string::npos);
  CHECK(run("pile-check " + good + " --D 1.0 --t -0.01", &err) == 2);
  CHECK(err.find("--t") != std::string::npos);
  CHECK(err.find("-0.01") != std::string::npos);
  CHECK(run("pile-check " + good + " --grade SKY999 --A 0.05 --Z 0.01", &err) == 2);
  CHECK(err.find("SKY999") != std::string::npos);
  const auto nan = write("text.csv", std::string(kHeader) + "0,1,0,0,abc,1e5,0\n");
  CHECK(run("pile-check " + nan + " --A 0.05 --Z 0.01", &err) == 2);
  CHECK(err.find("line 2 column N_N_per_m") != std::string::npos);
  CHECK(run("pile-check " + good, &err) == 2);  // no section
  CHECK(run("pile-check " + good + " --A 0.05", &err) == 2);
  CHECK(run("pile-check " + (kDir / "absent.csv").string() + " --A 0.05 --Z 0.01", &err) == 2);
  // a case's pipe with a wall thicker than D/2: refused naming the case file and the pile's key
  std::string text = ryudo::read_file(std::string(RYUDO_SOURCE_DIR) + "/tests/reliability/pile_resume.toml");
  const auto at = text.find("I_m4_per_m = 1.49e-4");
  REQUIRE(at != std::string::npos);
  text.replace(at, std::string("I_m4_per_m = 1.49e-4").size(), "D_m = 0.3\nt_m = 0.19");
  const auto badcase = write("bad.toml", text);
  CHECK(run("pile-check " + good + " --case " + badcase, &err) == 2);
  CHECK(err.find("bad.toml") != std::string::npos);
  // the case reader refuses it (io/case_checks.cpp) before any section is built: the wall key, its line, the rule
  CHECK(err.find("piles.pile.t_m (line 37)") != std::string::npos);
  CHECK(err.find("t_m < D_m / 2") != std::string::npos);
}

TEST_CASE("verify chang, beam and steel exit 0 and write their rows") {
  const fs::path out = kDir / "verify";
  fs::remove_all(out);
  // RYUDO_OUT also receives the depth profiles that tools/fig_chang.py plots
  CHECK(run("verify chang", nullptr, "RYUDO_OUT=" + out.string() + " ") == 0);
  CHECK(fs::exists(out / "verification" / "chang" / "profile_B=0.30m_L10_free_h0.csv"));
  // the Figure-17-like plot from those profiles
  const std::string py = std::string("/usr/bin/python3 ") + RYUDO_SOURCE_DIR + "/tools/fig_chang.py --out " + out.string();
  CHECK(std::system((py + " > " + (kDir / "fig.txt").string() + " 2>&1").c_str()) == 0);
  CHECK(fs::exists(out / "verification" / "chang" / "fig_chang.png"));
  CHECK(run("verify steel --out " + out.string()) == 0);
  const std::string s = ryudo::read_file(out / "verification" / "summary.csv");
  CHECK(s.rfind("case,quantity,measured,reference,rel_error,tolerance,status\n", 0) == 0);
  CHECK(s.find("chang/fe B=0.30m L=10m n=80") != std::string::npos);
  CHECK(s.find("steel/table6 SKY490") != std::string::npos);
  CHECK(s.find(",FAIL") == std::string::npos);
  // running one case again replaces its rows, it does not append
  const size_t n1 = std::count(s.begin(), s.end(), '\n');
  CHECK(run("verify steel --out " + out.string()) == 0);
  const std::string s2 = ryudo::read_file(out / "verification" / "summary.csv");
  CHECK(static_cast<size_t>(std::count(s2.begin(), s2.end(), '\n')) == n1);
}
