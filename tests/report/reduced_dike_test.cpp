// End to end on a real dike section: the reduced Yodo-gawa case (cases/yodogawa_reduced, ≈ 2,600
// discs) packed, settled and shaken briefly, its end-of-run circular slip beside the DEM settlement,
// and `ryudo report` on the result.
#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <string>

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
}
