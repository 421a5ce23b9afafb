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

TEST_CASE("ryudo verify slip passes and writes its rows", "[slip][verify]") {
  const std::string out = "test_out/verify_slip";
  std::filesystem::remove_all(out);
  const std::string cmd = std::string("\"") + RYUDO_BINARY + "\" verify slip --out " + out + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string text;
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) text.append(buf.data(), n);
  const int st = pclose(p);
  INFO(text);
  REQUIRE(WIFEXITED(st));
  CHECK(WEXITSTATUS(st) == 0);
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
