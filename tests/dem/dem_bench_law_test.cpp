// The bench law on the shared 10k bed against LAMMPS gran/hooke/history: the kinetic energy of the
// first 2,000 steps to 1e-6 (same physics, term by term), and over the first 10,000 timed shaking
// steps the mean contact count and the mean kinetic energy within 3 % of LAMMPS's
// (tests/dem/data/lammps_bed10k_thermo.txt, written by scripts/bench --write-reference).
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "dem/bench_setup.hpp"
#include "io/paths.hpp"

using namespace ryudo;

TEST_CASE("bench law on the shared 10k bed matches LAMMPS", "[dem][bench]") {
  std::map<long, std::pair<double, double>> ref;
  {
    std::ifstream f(std::string(RYUDO_SOURCE_DIR) + "/tests/dem/data/lammps_bed10k_thermo.txt");
    REQUIRE(f.good());
    std::string line;
    while (std::getline(f, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::istringstream is(line);
      long s; double ke, c;
      is >> s >> ke >> c;
      ref[s] = {ke, c};
    }
  }
  const auto bedfile = io::shared_root() / "bench" / "bed10k.txt";
  std::ifstream in(bedfile);
  REQUIRE(in.good());
  std::string header;
  std::getline(in, header);
  std::vector<std::array<double, 3>> discs;
  double x, y, r;
  while (in >> x >> y >> r) discs.push_back({x, y, r});
  REQUIRE(discs.size() == 10000);
  dem::Model m;
  dem::bench::setup_bed(m, discs, 60.0);
  m.update_forces();
  double worst = 0;
  for (long s = 100; s <= 2000; s += 100) {
    m.step(100);
    const double ke = m.translational_kinetic_energy(), k_ref = ref.at(s).first;
    worst = std::max(worst, std::fabs(ke - k_ref) / k_ref);
    CHECK(static_cast<double>(m.contact_count()) == ref.at(s).second);
  }
  std::printf("untimed steps 100-2000: max rel. difference of KE to LAMMPS measured %.3e tolerance 1e-6 %s\n", worst,
              worst <= 1e-6 ? "PASS" : "FAIL");
  CHECK(worst <= 1e-6);
  dem::bench::start_shaking(m);
  double ke = 0, kr = 0, c = 0, cr = 0;
  int n = 0;
  for (long s = 2100; s <= 12000; s += 100) {
    m.step(100);
    ke += m.translational_kinetic_energy();
    c += static_cast<double>(m.contact_count());
    kr += ref.at(s).first;
    cr += ref.at(s).second;
    ++n;
  }
  ke /= n; kr /= n; c /= n; cr /= n;
  const double eke = std::fabs(ke - kr) / kr, ec = std::fabs(c - cr) / cr;
  std::printf("timed steps 2100-12000 (%d samples): mean KE measured %.6g J/m reference (LAMMPS) %.6g rel_error %.3e "
              "tolerance 0.03 %s\n", n, ke, kr, eke, eke <= 0.03 ? "PASS" : "FAIL");
  std::printf("timed steps 2100-12000: mean contacts measured %.1f reference (LAMMPS) %.1f rel_error %.3e tolerance "
              "0.03 %s\n", c, cr, ec, ec <= 0.03 ? "PASS" : "FAIL");
  CHECK(eke <= 0.03);
  CHECK(ec <= 0.03);
}
