// `ryudo calibrate --case --pack-placement`: the α stage's seeds of the two fabrics are kept apart in one seed cache (the
// seed-result key and the column key hold pack_placement when it is not random), and random is the default's key.
// One seed, a one-cycle cap: two columns prepared (≈ 10 s CPU in all).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using ryudo::test::run_ryudo;
using ryudo::test::source;

namespace {
const fs::path kDir = "test_out/calibrate/pack_placement";

std::string alpha_args(const std::string& extra) {
  return "calibrate --case \"" + source("cases/yodogawa_damaged/case.toml").string() +
         "\" --name No5_sand --stage alpha --alpha-start 0.4025 --alpha-seeds 1 --max-runs 1 --dem-max-cycles 1 -j 1 --threads 1"
         " --seed-cache \"" + (kDir / "cache").string() + "\" --write-ground \"" + (kDir / "ground.toml").string() + "\" " + extra;
}

size_t count(const fs::path& dir, const std::string& ext) {
  size_t n = 0;
  if (fs::exists(dir))
    for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ext;
  return n;
}
}  // namespace

TEST_CASE("calibrate --case --pack-placement keys the fabric into the α stage's seed and column caches") {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  fs::copy_file(source("cases/yodogawa_damaged/ground.toml"), kDir / "ground.toml");
  const std::string ran = "seeds 1–1: 0 from the cache, 1 run", read = "seeds 1–1: 1 from the cache, 0 run";

  const auto r1 = run_ryudo(alpha_args("--pack-placement random"));
  INFO(r1.output);
  REQUIRE(r1.output.find(ran) != std::string::npos);
  CHECK(r1.output.find("pack placement") == std::string::npos);  // random is not named: its output is the default's

  const auto r2 = run_ryudo(alpha_args(""));  // the default: random's key
  INFO(r2.output);
  CHECK(r2.output.find(read) != std::string::npos);

  const auto r3 = run_ryudo(alpha_args("--pack-placement stratified"));
  INFO(r3.output);
  CHECK(r3.output.find(ran) != std::string::npos);  // not random's seed
  CHECK(r3.output.find(", pack placement stratified") != std::string::npos);
  CHECK(count(kDir / "cache", ".json") == 2);
  CHECK(count(kDir / "cache" / "columns", ".column") == 2);  // its own column

  const auto r4 = run_ryudo(alpha_args("--pack-placement stratified"));
  INFO(r4.output);
  CHECK(r4.output.find(read) != std::string::npos);

  const auto r5 = run_ryudo(alpha_args("--pack-placement regular"));
  CHECK(r5.rc != 0);
  CHECK(r5.output.find(" run in child processes") == std::string::npos);
  CHECK(count(kDir / "cache", ".json") == 2);
}
