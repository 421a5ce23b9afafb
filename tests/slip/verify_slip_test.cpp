// `ryudo verify slip` runs in ctest (so scripts/test runs the circular-slip verification rows):
// exit 0, and every row of the closed forms, Taylor, ACADS 1(a) and Table 4 is in summary.csv.
#include <sys/wait.h>

#include <catch2/catch.hpp>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tests/test_util.hpp"

TEST_CASE("ryudo verify slip passes and writes its rows", "[slip][verify]") {
  const std::string out = "test_out/verify_slip";
  std::filesystem::remove_all(out);
  const auto r = ryudo::test::run_ryudo("verify slip --out " + out);
  const std::string& text = r.output;
  INFO(text);
  CHECK(r.rc == 0);
  std::ifstream in(out + "/verification/summary.csv");
  std::stringstream s;
  s << in.rdbuf();
  const std::string csv = s.str();
  for (const char* c : {"slip/infinite_slope", "slip/taylor", "slip/acads_1a", "slip/bishop_ge_fellenius",
                        "slip/kh_monotonic", "slip/table4", "slip/nakagawa_existing"})
    CHECK_THAT(csv, Catch::Contains(c));
  CHECK_THAT(csv, !Catch::Contains(",FAIL"));
  CHECK_THAT(text, Catch::Contains("interval rule"));
}
