// `ryudo verify ground` end to end on a short record (20 s, one 12 m column, two seeds, No.2 on its calibration): the rows
// exist with measured, reference, error, tolerance, status; the column is submerged (No.2 lies below the water table) and
// the reference f1 equals the closed form of a shear beam with G ∝ depth, j_0,1/(4π) √(G_H/ρ)/H, G_H = G_Pa γ'H/σ_ini (the
// law's profile); the measured f1 lies in the analysed band; the contacts are the ground file's. (Whether it PASSes is the
// ground's calibration, not this test's.)
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <vector>
#include <string>

#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("verify ground writes its rows and its reference is the G ∝ depth shear beam") {
  ::setenv("RYUDO_VERIFY_GROUND_MODE", "natural", 1);  // the settled columns under their own weight (the surcharged: verify_ground_surcharge_test)
  ::setenv("RYUDO_VERIFY_GROUND_DURATION_S", "20", 1);  // ≥ 2 × the 8 s segment at any dt (a segment is a power of two samples)
  ::setenv("RYUDO_VERIFY_GROUND_WIDTHS", "12", 1);
  ::setenv("RYUDO_VERIFY_GROUND_LAYERS", "No2_sand", 1);
  ::setenv("RYUDO_VERIFY_GROUND_ELEMENT_SEEDS", "1", 1);
  ::setenv("RYUDO_VERIFY_GROUND_ELEMENT_HZ", "0.5", 1);  // the default 0.125 Hz costs 4x
  ::setenv("RYUDO_VERIFY_GROUND_COLUMN_SEEDS", "2", 1);  // the default 3 costs 3x the columns
  ::setenv("RYUDO_ROOT", RYUDO_SOURCE_DIR, 1);
  const auto r = test::run_ryudo("verify ground --out test_out/verify_ground");
  INFO(r.output);
  REQUIRE((r.rc == 0 || r.rc == 1));  // 1: a FAIL row (an uncalibrated ground)
  const std::string csv = test::slurp("test_out/verify_ground/verification/summary.csv");
  std::istringstream in(csv);
  std::string line;
  double f1 = -1, fref = -1, H = -1, f1_mean = -1;
  std::vector<double> f1_seeds;
  int sigma_rows = 0;
  double submerged = -1, calibrated = -1;
  while (std::getline(in, line)) {
    if (line.rfind("ground/", 0) != 0) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) c.push_back(x);
    REQUIRE(c.size() == 7);
    if (c[1].find("first resonance f1") != std::string::npos) {
      f1 = std::stod(c[2]);
      fref = std::stod(c[3]);
      CHECK(std::stod(c[5]) == Approx(0.10));
      CHECK((c[6] == "PASS" || c[6] == "FAIL"));
    }
    if (c[1].find("column height H") != std::string::npos) H = std::stod(c[2]);
    if (c[1].find("f1 of the column packed with seed") != std::string::npos) f1_seeds.push_back(std::stod(c[2]));
    if (c[1].find("f1: mean of 2 column seeds") != std::string::npos) f1_mean = std::stod(c[2]);
    if (c[1].find("sigma'_v at depth") != std::string::npos) ++sigma_rows;
    if (c[1].find("submerged (1) or dry (0) column") != std::string::npos) submerged = std::stod(c[2]);
    if (c[1].find("contacts: the ground file's calibration") != std::string::npos) calibrated = std::stod(c[2]);
  }
  REQUIRE(H > 4.0);
  CHECK(calibrated == 1.0);  // No.2's entry in cases/yodogawa_damaged/ground.toml
  CHECK(submerged == 1.0);
  const double G = 58.83e6, sig = 134.1e3, gt = 19000.0, gp = gt - 9.81e3, rho = gt / 9.81;
  const double GH = G * gp * H / sig;
  CHECK(fref == Approx(2.404825557695773 / (4 * 3.14159265358979323846) * std::sqrt(GH / rho) / H).epsilon(3e-3));
  CHECK(f1 > 0.5);
  CHECK(f1 < 20.0);
  CHECK(sigma_rows >= 2);
  // f1 is the mean over the column seeds (two here), and the checked row uses it
  REQUIRE(f1_seeds.size() == 2);
  CHECK(f1_seeds[0] != f1_seeds[1]);
  CHECK(f1_mean == Approx(0.5 * (f1_seeds[0] + f1_seeds[1])).epsilon(1e-6));
  CHECK(f1 == Approx(f1_mean).epsilon(1e-6));
}
