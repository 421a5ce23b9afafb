// A resume into the shake where fixing the rough base changed the time step (the lightest free disc
// was one of the base's): the sine motion is sampled at dt, so a run that built its motion before the
// fix and a resume that builds it after (its model already has the base fixed) disagree and the resume
// was refused ("the base motion rebuilt from the case differs"). The motion is now built after the
// fix on a fresh start too. tiny.toml's seed 2 (random placement, pinned) is such a packing: the test
// requires it (summary's dt_s ≠ dt_shake_s), so a packing change that loses the case fails here
// instead of passing without testing anything.
#include <catch2/catch.hpp>

#include <csignal>
#include <filesystem>
#include <string>

#include "tests/reliability/resume_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

TEST_CASE("a resume into the shake builds the motion the run shook with when the rough base changed dt",
          "[reliability][resume]") {
  const std::string kCase = test::source("tests/coupling/tiny.toml").string() +
                            " --set run.seed=2 --set stages.pack.placement=random --set stages.shake.duration_s=1.5"
                            " --set outputs.checkpoint_interval_s=0.5";
  auto s = test::run_ryudo("run " + kCase + " --out test_out/resdt_straight --threads 1");
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const fs::path straight = "test_out/resdt_straight/tiny";
  auto sum = test::summary(straight / "summary.json");
  INFO("dt_s " << sum["dt_s"] << ", dt_shake_s " << sum["dt_shake_s"]);
  REQUIRE(sum["dt_s"] != sum["dt_shake_s"]);  // the precondition: the rough base changed the step

  const std::string out = "test_out/resdt_kill";
  fs::remove_all(out);
  const std::string cp = out + "/tiny/checkpoint_shake_00002.bin";  // the first periodic one, 0.5 s into the shake
  auto k = test::run_killed("run " + kCase + " --out " + out + " --threads 1", cp);
  INFO(k.output);
  CHECK(k.rc == 128 + SIGKILL);
  REQUIRE(fs::exists(cp));
  auto r = test::run_ryudo("resume " + cp + " --threads 1");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  int files = 0;
  const int d = test::compare_runs(straight, fs::path(out) / "tiny", files);
  std::printf("resume into the shake after the rough base changed dt: %d files compared, differences measured %d reference 0\n",
              files, d);
  CHECK(files > 0);
  CHECK(d == 0);
}
