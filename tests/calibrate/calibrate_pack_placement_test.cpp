// `ryudo calibrate --case --stage alpha` runs on the fabric of the entry it starts from (GroundCalibration::pack_placement,
// absent: random): --pack-placement may name it, not change it; the α stage's seeds of the two fabrics are kept apart in one
// seed cache (the seed-result key and the column key hold pack_placement when it is not random).
// One seed, a one-cycle cap: two columns prepared (≈ 10 s CPU in all).
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>

#include "core/atomic_file.hpp"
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

// the ground file with No5_sand's entry's own pack_placement line (if any) taken out and `line` after its radius_m line
void mark_No5(const std::string& line) {
  std::string g = ryudo::read_file(source("cases/yodogawa_damaged/ground.toml"));
  const size_t e = g.find("material = \"No5_sand\"");
  REQUIRE(e != std::string::npos);
  const size_t end = g.find("[[calibration]]", e);  // the entry's end (npos: the last entry)
  if (const size_t p = g.find("\npack_placement = ", e); p != std::string::npos && p < end) g.erase(p + 1, g.find('\n', p + 1) - p);
  REQUIRE(g.find("\npack_placement = ", e) >= end);
  const size_t r = g.find("radius_m = ", e);
  REQUIRE(r != std::string::npos);
  g.insert(g.find('\n', r) + 1, line);
  ryudo::write_file_atomic(kDir / "ground.toml", g);
}
}  // namespace

TEST_CASE("calibrate --case --stage alpha runs on its entry's fabric and keys it into the seed and column caches") {
  fs::remove_all(kDir);
  fs::create_directories(kDir);
  const std::string ran = "seeds 1–1: 0 from the cache, 1 run", read = "seeds 1–1: 1 from the cache, 0 run";

  // the entry without pack_placement: the random start
  mark_No5("");
  const auto r1 = run_ryudo(alpha_args(""));
  INFO(r1.output);
  REQUIRE(r1.output.find(ran) != std::string::npos);
  CHECK(r1.output.find(", pack placement random") != std::string::npos);

  const auto r2 = run_ryudo(alpha_args("--pack-placement random"));  // naming it: the same seed
  INFO(r2.output);
  CHECK(r2.output.find(read) != std::string::npos);

  const auto r3 = run_ryudo(alpha_args("--pack-placement stratified"));  // not the entry's: refused before any seed runs
  INFO(r3.output);
  CHECK(r3.rc != 0);
  CHECK(r3.output.find(".pack_placement") != std::string::npos);
  CHECK(r3.output.find("(absent: random)") != std::string::npos);
  CHECK(count(kDir / "cache", ".json") == 1);

  // the entry measured on the stratified fabric: its own seed and column
  mark_No5("pack_placement = \"stratified\"\n");
  const auto r4 = run_ryudo(alpha_args(""));
  INFO(r4.output);
  CHECK(r4.output.find(ran) != std::string::npos);  // not random's seed
  CHECK(r4.output.find(", pack placement stratified") != std::string::npos);
  CHECK(count(kDir / "cache", ".json") == 2);
  CHECK(count(kDir / "cache" / "columns", ".column") == 2);

  const auto r5 = run_ryudo(alpha_args("--pack-placement stratified"));
  INFO(r5.output);
  CHECK(r5.output.find(read) != std::string::npos);
  CHECK(run_ryudo(alpha_args("--pack-placement random")).rc != 0);

  const auto r6 = run_ryudo(alpha_args("--pack-placement regular"));
  CHECK(r6.rc != 0);
  CHECK(r6.output.find(" run in child processes") == std::string::npos);
  CHECK(count(kDir / "cache", ".json") == 2);
}
