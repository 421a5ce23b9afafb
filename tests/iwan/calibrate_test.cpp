// ryudo calibrate (verification/element/calibrate.hpp): a synthetic target made with known α, β is
// recovered; an unreachable target is reported; the command writes a TOML snippet and exits 2 on
// a non-sand material.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>

#include "core/atomic_file.hpp"
#include "io/ground.hpp"
#include "tests/test_util.hpp"
#include "verification/element/calibrate.hpp"

using namespace ryudo::verification::element;
using ryudo::test::run_ryudo;

TEST_CASE("calibrate α: a target made with α = 0.14 is recovered (its N_L plateau contains 0.14)", "[calibrate]") {
  for (double tv : {0.0, 1e-4}) {
    Options o;
    o.gamma_tv = tv;
    Material m;  // Table 1/2, α = 0.14, β = 1.02
    const double N = cycles_to_liquefaction(m, o, 0.21);
    if (tv == 0) CHECK(N == 18.5);  // theory.md §2.6 [UT]
    m.alpha = 0.05;                 // start elsewhere
    const auto r = calibrate_alpha(m, o, {0.21, N});
    std::printf("γ_tv %g: target N_L(0.21) = %g from α = 0.14; fitted α = %.6g, plateau [%.6g, %.6g], %zu runs\n", tv, N,
                r.alpha, r.alpha_lo, r.alpha_hi, r.steps.size());
    REQUIRE(r.ok);
    CHECK(r.N_at[0] == N);
    CHECK(r.alpha_lo <= 0.14);
    CHECK(r.alpha_hi >= 0.14);
    CHECK(std::fabs(r.alpha - 0.14) <= r.alpha_hi - r.alpha_lo);
  }
}

TEST_CASE("calibrate α, β: two synthetic targets are both met; β near the one that made them", "[calibrate]") {
  Options o;
  Material m;
  const double N1 = cycles_to_liquefaction(m, o, 0.21), N2 = cycles_to_liquefaction(m, o, 0.30);
  m.alpha = 0.3;
  m.beta = 0.5;
  const auto r = calibrate_alpha_beta(m, o, {0.21, N1}, {0.30, N2}, 0.0, 2.0, 0.05);
  std::printf("targets N_L(0.21) = %g, N_L(0.30) = %g from (0.14, 1.02): fitted α = %.5g, β = %.4g, N_L %g / %g\n", N1, N2,
              r.alpha, r.beta, r.N_at.size() > 0 ? r.N_at[0] : -1, r.N_at.size() > 1 ? r.N_at[1] : -1);
  REQUIRE(r.ok);
  CHECK(r.N_at[0] == N1);
  CHECK(r.N_at[1] == N2);
  CHECK(std::fabs(r.beta - 1.02) <= 0.5);
  // unreachable within the α range: N_L(0.21) < 18.5 already at α = 0.5
  const auto u = calibrate_alpha(m, o, {0.21, N1}, 0.5, 10.0);
  std::printf("unreachable: %s\n", u.message.c_str());
  CHECK_FALSE(u.ok);
  CHECK_FALSE(u.message.empty());
}

TEST_CASE("ryudo calibrate writes a snippet and the --set lines; a clay layer exits 2", "[calibrate][cli]") {
  const auto out = std::filesystem::temp_directory_path() / "ryudo_calibrate_test";
  std::filesystem::remove_all(out);
  const auto r = run_ryudo("calibrate --quiet --fix-beta --out " + out.string());
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK(r.output.find("PASS") != std::string::npos);
  CHECK(r.output.find("--set materials.table2.alpha=") != std::string::npos);
  CHECK(std::filesystem::exists(out / "calibrate" / "table2.toml"));
  const std::string bad = (out / "clay.toml").string();
  ryudo::write_file_atomic(bad, "[materials.c]\nlaw = \"iwan_clay\"\nG_Pa = 3e7\nK_Pa = 3e8\ntau_max_Pa = 5e4\n"
                                "sigma_ini_Pa = 2e5\nR_L20 = 0.2\n");
  const auto b = run_ryudo("calibrate --material " + bad + " --out " + out.string());
  CHECK(b.rc == 2);
  CHECK(b.output.find("materials.c.law") != std::string::npos);
  std::filesystem::remove_all(out);
}

TEST_CASE("ryudo calibrate --case refuses a missing or unknown material before any DEM work", "[calibrate][cli]") {
  const std::string cs = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";
  const auto out = std::filesystem::temp_directory_path() / "ryudo_calibrate_case_test";
  const auto a = run_ryudo("calibrate --case " + cs + " --write-ground " + (out / "g.toml").string());
  INFO(a.output);
  CHECK(a.rc == 2);
  CHECK(a.output.find("--name") != std::string::npos);
  const auto b = run_ryudo("calibrate --case " + cs + " --name No9_sand --write-ground " + (out / "g.toml").string());
  INFO(b.output);
  CHECK(b.rc == 2);
  CHECK(b.output.find("No9_sand") != std::string::npos);
  CHECK(!std::filesystem::exists(out / "g.toml"));
}

TEST_CASE("ryudo calibrate --case writes no entry when its confirmation fails", "[calibrate][cli]") {
  // G passes (--tol-G 100), τ_peak cannot (--tol-tau 1e-9): one seed of a 6 m wide element of No.2; the ground file stays absent
  // (a failed confirmation written over a good entry of the same material and radius would replace it)
  const std::string cs = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";
  const auto out = std::filesystem::temp_directory_path() / "ryudo_calibrate_case_fail_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const auto r = run_ryudo("calibrate --case " + cs + " --name No2_sand --stage g --kappa 1.5 --rolling-friction 0 --tan-phi-max 0.25 "
                           "--seeds 1 --confirm-seeds 1 --max-runs 1 --tol-G 100 --tol-tau 1e-9 --element-width 6 --write-ground " +
                           (out / "g.toml").string());
  INFO(r.output);
  CHECK(r.rc == 1);
  CHECK(r.output.find("FAIL") != std::string::npos);
  CHECK(r.output.find("not written") != std::string::npos);
  CHECK(!std::filesystem::exists(out / "g.toml"));
  std::filesystem::remove_all(out);
}

TEST_CASE("ryudo calibrate --case --stage g writes the fabric it measured on into the entry", "[calibrate][cli]") {
  // one seed of a 6 m wide element of No.2, tolerances wide open so that the entry is written: the case's own fabric by default
  // (stages.pack.placement, stratified), the named one with --pack-placement, with a note that the case does not run on it
  const std::string cs = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";
  const auto out = std::filesystem::temp_directory_path() / "ryudo_calibrate_case_fabric_test";
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  const std::string cmd = "calibrate --case " + cs + " --name No2_sand --stage g --kappa 1.5 --rolling-friction 0 --tan-phi-max 0.25 "
                          "--seeds 1 --confirm-seeds 1 --max-runs 1 --tol-G 100 --tol-tau 100 --element-width 6 --threads 1 ";
  auto fabric = [&](const std::filesystem::path& g) {
    for (const auto& e : ryudo::io::read_ground(g).entries)
      if (e.material == "No2_sand") return e.pack_placement.value_or("(absent)");
    return std::string("(no entry)");
  };
  const auto a = run_ryudo(cmd + "--write-ground " + (out / "a.toml").string());
  INFO(a.output);
  REQUIRE(a.rc == 0);
  CHECK(a.output.find("pack placement stratified") != std::string::npos);
  CHECK(fabric(out / "a.toml") == "stratified");
  const auto b = run_ryudo(cmd + "--pack-placement random --write-ground " + (out / "b.toml").string());
  INFO(b.output);
  REQUIRE(b.rc == 0);
  CHECK(b.output.find("is not the case's stages.pack.placement (stratified)") != std::string::npos);
  CHECK(fabric(out / "b.toml") == "random");
  std::filesystem::remove_all(out);
}
