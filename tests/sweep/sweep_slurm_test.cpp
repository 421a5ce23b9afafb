// `ryudo sweep slurm --submit` on a real Slurm: tests/sweep/slurm_test.sh starts a one-node cluster on
// localhost (munged, slurmctld, slurmd as root; installs slurm-wlm and munge where missing), submits the
// four-row tiny sweep, checks every row finished and equals the local run, and stops its daemons. Where
// the packages cannot be installed the script fails saying so; this test fails with it.
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

#include "tests/test_util.hpp"

TEST_CASE("a four-row sweep on a one-node Slurm cluster equals the local run", "[sweep][slurm]") {
  const std::string cmd = "/bin/bash \"" + ryudo::test::source("tests/sweep/slurm_test.sh").string() + "\" \"" + RYUDO_BINARY +
                          "\" test_out/sweep_slurm 2>&1";
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) out.append(buf.data(), n);
  const int st = pclose(p);
  const int rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  std::printf("%s", out.c_str());
  INFO(out);
  CHECK(rc == 0);
  CHECK(out.find("slurm_test: 4 rows on Slurm vs the local sweep: differences measured 0, reference 0") != std::string::npos);
  CHECK(out.find("slurm_test: PASS") != std::string::npos);
}
