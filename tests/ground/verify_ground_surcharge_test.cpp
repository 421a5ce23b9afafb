// `ryudo verify ground` with its surcharged column (the default mode; issue #20 item 6, docs/effective-stress.md §10.12) end
// to end on a short record (12 s, one 24 m column, one seed, No.2 on its calibration): the column is the calibration's
// element with its platen turned into a massless surcharge sized by the statics to put σ'v at its mid-height at σ_ini, and the
// contacts' σ'v in a 2 m band there is σ_ini within 10 % (one seed); the band stresses of the contacts follow the statics (their mean
// error within 5 %); the reference row is Vs/4H from the layer's G_Pa and γ_t with the column's own H (closed form); the
// surcharge is σ_ini − γ'H/2 within 15 % (H runs to the surface, not to the platen layer's centres); the measured f1 lies in
// the analysed band and the frequency resolution resolves 10 %. The in-situ G from the mode shape at f1 (the check row since
// session 13): its row is there with a 10 % tolerance, and the shear beam built from the measured G(z) and the bands' mass gives
// the measured f1 back within 10 % (the method's check; a mode-shape G that counted the surcharge as mass, or took the strain
// over the wrong height, misses it by far more). (Whether the in-situ G PASSes is the ground's calibration, not this test's.)
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "io/ground.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

namespace {
// one summary.csv line into its fields (quoted fields may hold commas and doubled quotes)
std::vector<std::string> csv_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  bool q = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (q) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') f += '"', ++i;
      else if (c == '"') q = false;
      else f += c;
    } else if (c == '"') q = true;
    else if (c == ',') out.push_back(f), f.clear();
    else f += c;
  }
  out.push_back(f);
  return out;
}
}  // namespace

TEST_CASE("verify ground's surcharged column stands at sigma_ini and its reference is Vs/4H") {
  ::setenv("RYUDO_VERIFY_GROUND_MODE", "surcharge", 1);
  ::setenv("RYUDO_VERIFY_GROUND_DURATION_S", "12", 1);  // ≥ 2 × the 4 s segment
  ::setenv("RYUDO_VERIFY_GROUND_WIDTHS", "24", 1);  // the calibration's element width
  ::setenv("RYUDO_VERIFY_GROUND_LAYERS", "No2_sand", 1);
  ::setenv("RYUDO_VERIFY_GROUND_COLUMN_SEEDS", "1", 1);
  ::setenv("RYUDO_ROOT", RYUDO_SOURCE_DIR, 1);
  const auto r = test::run_ryudo("verify ground --out test_out/verify_ground_surcharge");
  INFO(r.output);
  REQUIRE((r.rc == 0 || r.rc == 1));  // 1: a FAIL row
  const std::string csv = test::slurp("test_out/verify_ground_surcharge/verification/summary.csv");
  std::istringstream in(csv);
  std::string line;
  double f1 = -1, fref = -1, H = -1, q = -1, smid = -1, smid_ref = -1, df_ok = -1, natural_rows = 0, vs = -1;
  std::string df_status, method_status;
  double Gm = -1, Gm_ref = -1, beam_f1 = -1, beam_f1_ref = -1;
  int band_rows = 0;
  double fabric = -1;  // the specimens' fabric row: stratified (1) or random (0)
  double band_err = 0;  // the mean signed relative error of the band rows
  while (std::getline(in, line)) {
    if (line.rfind("ground/", 0) != 0) continue;
    const auto c = csv_fields(line);
    REQUIRE(c.size() == 7);
    if (c[0] == "ground/yodogawa_damaged/No2_sand" && c[1].rfind("fabric of the specimens", 0) == 0) {
      fabric = std::stod(c[2]);
      CHECK(c[1].find("the entry's pack_placement") != std::string::npos);  // No.2 is calibrated: its entry's fabric
    }
    if (c[0].find("/surcharge") == std::string::npos) {
      if (c[1].find("first resonance") != std::string::npos) ++natural_rows;
      continue;
    }
    if (c[1].find("first resonance f1") != std::string::npos) {
      f1 = std::stod(c[2]);
      fref = std::stod(c[3]);
      CHECK(c[6] == "INFO");  // the uniform beam's Vs/4H misreads the column's rigid base (docs §10.14)
    }
    if (c[1].rfind("in-situ G: the mode shape's G over the interior bands", 0) == 0) {
      Gm = std::stod(c[2]);
      Gm_ref = std::stod(c[3]);
      CHECK(std::stod(c[5]) == Approx(0.10));
      CHECK((c[6] == "PASS" || c[6] == "FAIL"));
    }
    if (c[1].rfind("the method: f1 of the shear beam with the mode shape's G(z)", 0) == 0) {
      beam_f1 = std::stod(c[2]);
      beam_f1_ref = std::stod(c[3]);
      CHECK(std::stod(c[5]) == Approx(0.10));
      method_status = c[6];
    }
    if (c[1].rfind("H: mean over the seeds", 0) == 0) H = std::stod(c[2]);
    if (c[1].rfind("Vs = sqrt(G_Pa/rho_t)", 0) == 0) vs = std::stod(c[2]);
    if (c[1].rfind("surcharge q: mean", 0) == 0) q = std::stod(c[2]);
    if (c[1].rfind("sigma'v at mid-height of the contacts", 0) == 0) {
      smid = std::stod(c[2]);
      smid_ref = std::stod(c[3]);
      CHECK(std::stod(c[5]) == Approx(0.05));
    }
    if (c[1].rfind("frequency resolution", 0) == 0) {
      df_ok = std::stod(c[2]);
      df_status = c[6];
    }
    if (c[1].rfind("sigma'_v at depth", 0) == 0) {
      ++band_rows;
      band_err += (std::stod(c[2]) - std::stod(c[3])) / std::stod(c[3]);
    }
  }
  CHECK(natural_rows == 0);  // the surcharge mode runs no natural column
  // the column packs on the fabric No.2's entry was measured on (its pack_placement; absent: random), not the case's
  const io::GroundFile g = io::read_ground(test::source("cases/yodogawa_damaged/ground.toml"));
  std::string entry_fabric;
  for (const auto& e : g.entries)
    if (e.material == "No2_sand") entry_fabric = e.fabric();
  REQUIRE(!entry_fabric.empty());
  CHECK(fabric == (entry_fabric == "stratified" ? 1 : 0));
  const double G = 58.83e6, sig = 134.1e3, gt = 19000.0, gp = gt - 9.81e3, rho = gt / 9.81;
  REQUIRE(H > 4.5);
  REQUIRE(H < 7.0);
  // (summary.csv carries 9 significant digits)
  CHECK(vs == Approx(std::sqrt(G / rho)).epsilon(1e-7));
  CHECK(fref == Approx(std::sqrt(G / rho) / (4.0 * H)).epsilon(1e-7));
  // σ'v of the contacts at mid-height at σ_ini under the surcharge
  CHECK(smid_ref == Approx(sig));
  // one seed's 2 m band scatters by ≈ 5 % (the report's row is the 3-seed mean, 5 %): 10 % here; the platen's own weight
  // counted twice (the cut element before the fix) reads ≈ +90 %, a surcharge the contacts do not carry ≈ −80 %
  CHECK(std::fabs(smid / sig - 1.0) <= 0.10);
  CHECK(q == Approx(sig - 0.5 * gp * H).epsilon(0.15));
  CHECK(band_rows >= 2);
  // one seed's 1 m bands scatter by up to ≈ 8 % about the statics (the report's rows are 3-seed means, 5 %); their mean
  // error within 5 %: a surcharge that the contacts do not carry (or carry twice) reads ≥ 30 % off
  CHECK(std::fabs(band_err / std::max(1, band_rows)) <= 0.05);
  CHECK(df_status == "PASS");
  CHECK(df_ok <= 0.05);
  CHECK(f1 > 0.5);
  CHECK(f1 < 40.0);
  // the in-situ G row against the layer's G_Pa, and the mode shape's beam reproducing the measured f1
  CHECK(Gm_ref == Approx(G));
  CHECK(Gm > 0);
  CHECK(beam_f1_ref == Approx(f1).epsilon(1e-7));
  CHECK(method_status == "PASS");
  CHECK(std::fabs(beam_f1 / f1 - 1.0) <= 0.10);
}
