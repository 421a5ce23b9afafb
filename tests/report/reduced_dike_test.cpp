// End to end on a real dike section: the reduced Yodo-gawa case (cases/yodogawa_reduced, ≈ 2,600
// discs) packed, settled and shaken briefly, its end-of-run circular slip beside the DEM settlement,
// and `ryudo report` on the result. Then the quiet start on it (issue #20 item 4): the same settled section branched
// (`run --from` its settle checkpoint) into 2 s of a zero motion stays at rest and builds no pore pressure.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "core/atomic_file.hpp"
#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using ryudo::test::run_ryudo;

namespace {
double json_number(const std::string& text, const std::string& key) {
  std::smatch m;
  if (std::regex_search(text, m, std::regex("\"" + key + "\"\\s*:\\s*(-?[0-9.eE+-]+)"))) return std::stod(m[1]);
  return -1e300;
}
}  // namespace

TEST_CASE("reduced Yodo-gawa dike: run, slip beside the DEM, report", "[report][dike]") {
  const std::string c = ryudo::test::source("cases/yodogawa_reduced/case.toml").string();
  const std::string out = "test_out/reduced_dike";
  auto run = run_ryudo("-q run " + c + " --out " + out + " --threads 1 --t-end 0.5");
  INFO(run.output);
  REQUIRE(run.rc == 0);
  const fs::path dir = fs::path(out) / "yodogawa_reduced";
  const std::string sum = ryudo::read_file(dir / "summary.json");
  INFO(sum);
  // the slip block: Fs(kh) does not depend on the run, so it equals `ryudo slip CASE.toml`'s
  auto slip = run_ryudo("-q slip " + c + " --out " + out + "/slip_alone");
  REQUIRE(slip.rc == 0);
  const std::string alone = ryudo::read_file(fs::path(out) / "slip_alone" / "yodogawa_reduced" / "slip" / "slip.json");
  CHECK(json_number(sum, "slip_fs_kh") == Approx(json_number(alone, "fs_kh")).epsilon(1e-12));
  CHECK(json_number(sum, "slip_fs_du_FL") == Approx(json_number(alone, "fs_du")).margin(1e-12));
  // Fs(Δu) from the run's own U/σ_ini: a number (≥ 0) with its circle and Table 4 class
  CHECK(json_number(sum, "slip_fs_du") >= 0.0);
  // directions that must hold: excess pore pressure (U ≥ 0, negative_u off) only lowers the effective
  // stress on the slip surface, so Fs(Δu from the run) ≤ the static Fs of the same search (kh 0, Δu 0)
  auto st = run_ryudo("-q slip " + c + " --kh 0 --out " + out + "/slip_static");
  REQUIRE(st.rc == 0);
  const double fs_static =
      json_number(ryudo::read_file(fs::path(out) / "slip_static" / "yodogawa_reduced" / "slip" / "slip.json"), "fs_kh");
  std::printf("reduced Yodo-gawa: Fs static %.4f, Fs(du from the run) %.4f, Fs(kh 0.18) %.4f\n", fs_static,
              json_number(sum, "slip_fs_du"), json_number(sum, "slip_fs_kh"));
  CHECK(json_number(sum, "slip_fs_du") <= fs_static + 1e-12);
  CHECK(json_number(sum, "slip_fs_kh") < fs_static);
  // the DEM result: the base shaken at the case's target PGA (motion.scale_to_pga_m_per_s2 = 1.38);
  // the U/σ_ini figures ordered as their definitions require; the crest's maximum settlement at
  // least its mean
  CHECK(json_number(sum, "base_pga_m_per_s2") == Approx(1.38).epsilon(1e-3));
  const double umax = json_number(sum, "u_ratio_max"), umean = json_number(sum, "u_ratio_mean");
  CHECK(umean >= 0.0);
  CHECK(umax >= umean);
  const double a08 = json_number(sum, "ru_ge_0p8_area"), a095 = json_number(sum, "liquefied_ge_0p95");
  CHECK(a08 >= 0.0);
  CHECK(a08 <= 1.0);
  CHECK(a095 <= a08);
  CHECK(json_number(sum, "crest_settlement_m") >= json_number(sum, "crest_settlement_mean_m"));
  CHECK(json_number(sum, "slip_fs_du_R_m") > 0.0);
  CHECK(json_number(sum, "table4_settlement_from_fs_du_over_H") >= 0.0);
  CHECK_THAT(sum, Catch::Contains("\"table4_fs_du_class\""));
  CHECK_THAT(sum, Catch::Contains("\"table4_rule\""));
  CHECK(sum.find("slip_error") == std::string::npos);
  CHECK(json_number(sum, "slip_wall_time_s") < json_number(sum, "wall_time_s"));
  // the report shows them side by side
  auto rep = run_ryudo("report " + dir.string());
  INFO(rep.output);
  REQUIRE(rep.rc == 0);
  const std::string md = ryudo::read_file(dir / "report.md");
  CHECK_THAT(md, Catch::Contains("## Circular slip beside the DEM (Table 4)"));
  CHECK_THAT(md, Catch::Contains("| DEM crest settlement, maximum over the crest discs |"));
  CHECK_THAT(md, Catch::Contains("area fraction U/σ_ini ≥ 0.8 under the crest"));
  CHECK_THAT(md, Catch::Contains("area fraction U/σ_ini ≥ 0.8 under the riverbed"));
  CHECK_THAT(md, Catch::Contains("**stand-in record**"));
  for (const char* f : {"deformed_u_ratio.png", "crest_settlement.png", "horizontal_displacement.png", "base_motion.png",
                        "base_spectrum.png"})
    CHECK(fs::file_size(dir / "png" / f) > 10000);

  // The quiet start on the case's own hold (the ratio test to 1e-6, then every free disc ≤ 1e-6 m/s for 1 s; the
  // default shear_update = slip_area): 2 s of a zero motion from the settled state. Measured (seed 1; 45 s CPU for the
  // whole run): hold 12.34 s, then kinetic energy 3.9e-12 J/m after the first step and 2.2e-14 at 2 s, crest 2.1e-10 m,
  // U/σ_ini 0. Bounds as the quiet dike's (tests/ground/quiet_dike_test): crest < 1 mm, mean U/σ_ini < 1e-3, largest
  // disc U/σ_ini < 1e-2, and KE < 1e-5 J/m, an rms speed of about 3.5e-6 m/s over the section's ≈ 1.6e6 kg/m of discs
  // (2,593 × π (0.3 m)² × ≈ 2,300 kg/m³), inside the quiet dike's 1e-5 m/s. On the incremental form seed 2 of this case is
  // refused (a clay disc oscillating in place at 2.9e-3 m/s, docs/effective-stress.md §10.15); before the quiet-start
  // fixes (§10.2) the kinetic energy rose 25 → 3,750 J/m and U/σ_ini to 0.12 in 2 s. The history's row at the shake's
  // t = 0 repeats the settle stage's last row (its kinetic energy and unbalanced ratio are the linear settle's), so rows
  // from the first step on are read.
  const std::string rest = out + "/rest";
  auto br = run_ryudo("-q run " + c + " --from " + (dir / "checkpoint_settle.bin").string() + " --out " + rest +
                      " --threads 1 --set motion.kind=sine --set motion.amplitude_m_per_s2=0 --set stages.shake.duration_s=2");
  INFO(br.output);
  REQUIRE(br.rc == 0);
  std::ifstream h(fs::path(rest) / "yodogawa_reduced" / "history.csv");
  std::string line;
  std::getline(h, line);
  std::vector<std::string> cols;
  {
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) cols.push_back(x);
  }
  auto col = [&](const char* name) { return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin()); };
  const std::size_t iT = col("time_s"), iS = col("stage"), iK = col("kinetic_energy_J_per_m"), iV = col("base_vel_x_m_per_s"),
                    iC = col("crest_settlement_max_m"), iUx = col("u_ratio_max"), iUm = col("u_ratio_mean");
  REQUIRE(iUm < cols.size());
  double ke = 0, crest = 0, ux = 0, um = 0, v = 0, t_end = 0;
  long rows = 0;
  while (std::getline(h, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string x; std::getline(ss, x, ',');) f.push_back(x);
    if (f.size() < cols.size() || f[iS] != "shake" || !(std::stod(f[iT]) > 0.0)) continue;
    ++rows;
    t_end = std::stod(f[iT]);
    ke = std::max(ke, std::stod(f[iK]));
    v = std::max(v, std::fabs(std::stod(f[iV])));
    crest = std::max(crest, std::fabs(std::stod(f[iC])));
    ux = std::max(ux, std::stod(f[iUx]));
    um = std::max(um, std::stod(f[iUm]));
  }
  std::printf("reduced Yodo-gawa at rest (zero motion, %ld rows to t = %.3f s): kinetic energy <= %.3g J/m, |crest| <= %.3g m, "
              "U/sigma_ini mean <= %.3g, disc max <= %.3g, |base velocity| <= %.3g m/s\n",
              rows, t_end, ke, crest, um, ux, v);
  CHECK(t_end > 1.99);
  CHECK(v == 0.0);
  CHECK(ke < 1e-5);
  CHECK(crest < 1e-3);
  CHECK(um < 1e-3);
  CHECK(ux < 1e-2);
}
