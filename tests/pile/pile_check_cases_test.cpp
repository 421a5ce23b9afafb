// `ryudo pile-check --case` on every case in cases/ that has piles ([piles.<name>]): the section the
// run uses (coupling::pile_section), by pile name and by index; σ of a hand-made profile against
// σ = |N|/A + |M|/Z computed here from the case's own keys; a pile without Z refused naming the key.
#include <catch2/catch.hpp>

#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "core/atomic_file.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;

TEST_CASE("pile-check --case reads the section of every pile of every case in cases/", "[pile][pile-check]") {
  const fs::path dir = "test_out/pile_check_cases";
  fs::create_directories(dir);
  // one row: N = -2e5 N/m (compression), M = 1.5e6 N m/m at 5 m depth
  const double N = -2e5, M = 1.5e6;
  ryudo::write_file_atomic(dir / "profile.csv", "time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m\n"
                                                "1,5,0.01,0.001,-2e5,1.5e6,0\n");
  const std::string prof = (dir / "profile.csv").string();
  int cases = 0, piles = 0, checked = 0, refused = 0;
  for (auto& e : fs::recursive_directory_iterator(ryudo::test::source("cases"))) {
    if (e.path().extension() != ".toml") continue;
    const toml::table t = toml::parse_file(e.path().string());
    const auto* pt = t["piles"].as_table();
    if (!pt || pt->empty()) continue;
    ++cases;
    int index = 0;
    for (const auto& [name, v] : *pt) {
      ++piles;
      const auto& p = *v.as_table();
      const std::string n(name.str());
      // by name and by index: the same section
      auto a = ryudo::test::run_ryudo("pile-check " + prof + " --grade SKY400 --seismic --case " + e.path().string() + " --pile " + n);
      auto b = ryudo::test::run_ryudo("pile-check " + prof + " --grade SKY400 --seismic --case " + e.path().string() + " --pile " +
                                      std::to_string(index));
      INFO(e.path().string() << " piles." << n << "\n" << a.output);
      const auto sec_a = a.output.substr(0, a.output.find("sigma")), sec_b = b.output.substr(0, b.output.find("sigma"));
      CHECK(sec_a == sec_b);
      const auto Z = p["Z_m3_per_m"].value<double>(), A = p["A_m2_per_m"].value<double>();
      if (!Z && !p["D_m"]) {
        CHECK(a.rc == 2);
        CHECK(a.output.find("piles." + n + ".Z_m3_per_m") != std::string::npos);
        ++refused;
      } else {
        REQUIRE(Z);  // no case gives a pipe (D_m, t_m) today
        const double sigma = (A ? std::fabs(N) / *A : 0.0) + std::fabs(M) / *Z;
        CHECK((a.rc == 0 || a.rc == 1));
        std::smatch m;
        REQUIRE(std::regex_search(a.output, m, std::regex("sigma = \\|N\\|/A \\+ \\|M\\|/Z, max ([0-9.]+) N/mm2")));
        const double printed = std::stod(m[1]) * 1e6;
        CHECK(printed == Approx(sigma).epsilon(1e-6));
        ++checked;
      }
      ++index;
    }
    // a pile index past the end: refused naming the piles
    auto c = ryudo::test::run_ryudo("pile-check " + prof + " --case " + e.path().string() + " --pile " + std::to_string(index));
    CHECK(c.rc == 2);
    CHECK(c.output.find("--pile") != std::string::npos);
  }
  std::printf("pile-check --case: %d cases with piles, %d piles: %d checked against |N|/A + |M|/Z, %d refused (no Z)\n",
              cases, piles, checked, refused);
  CHECK(cases >= 20);
  CHECK(checked >= 1);
}
