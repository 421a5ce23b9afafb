// Instability detection in the run loop (decisions.md H): each criterion provoked on the tiny box
// stops the run with exit code 3 naming the step, the time, the disc and the last good checkpoint.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <regex>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "coupling/pipeline.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

const std::string kTiny = test::source("tests/coupling/tiny.toml").string();

// Runs the tiny case through the API with a per-step hook; returns the instability message ("" if none).
std::string run_with(const std::string& out, const std::function<void(dem::Model&)>& hook, int& code) {
  auto cs = io::CaseFile::load(kTiny, {"stages.shake.duration_s=0.2"});
  coupling::RunOptions o;
  o.out_root = out;
  o.threads = 1;
  o.test_shake_hook = hook;
  code = 0;
  try {
    coupling::run_case(cs, o);
  } catch (const Error& e) {
    code = static_cast<int>(e.code());
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("kinetic energy growing without an energy source stops the run (exit 3)", "[reliability][unstable]") {
  int code = 0;
  const std::string msg = run_with("test_out/unstable_energy", [](dem::Model& m) {
    for (std::size_t s = 0; s < m.size(); ++s)
      if (!(m.flags()[s] & dem::kFixed))
        m.set_disc_velocity(m.id(s), {1.1 * m.vx()[s], 1.1 * m.vy()[s]}, 1.1 * m.omega()[s]);
  }, code);
  INFO(msg);
  CHECK(code == 3);
  CHECK(msg.find("kinetic energy") != std::string::npos);
  CHECK(std::regex_search(msg, std::regex("step [0-9]+, t = [0-9.e-]+ s")));
  CHECK(msg.find("fastest disc") != std::string::npos);
  CHECK(msg.find("last good checkpoint: test_out/unstable_energy/tiny/checkpoint_settle.bin") != std::string::npos);
  CHECK(fs::exists("test_out/unstable_energy/tiny/checkpoint_settle.bin"));
  CHECK(!fs::exists("test_out/unstable_energy/tiny/summary.json"));
}

TEST_CASE("a disc leaving the domain stops the run (exit 3) naming it", "[reliability][unstable]") {
  int code = 0, calls = 0, launched = -1;
  const std::string msg = run_with("test_out/unstable_domain", [&](dem::Model& m) {
    if (++calls == 25) {
      for (std::size_t s = 0; s < m.size(); ++s)
        if (!(m.flags()[s] & dem::kFixed)) {
          launched = m.id(s);
          m.set_disc_position(launched, {1.5, 40.0});
          break;
        }
    }
  }, code);
  INFO(msg);
  CHECK(code == 3);
  CHECK(msg.find("disc " + std::to_string(launched) + " left the domain") != std::string::npos);
  CHECK(std::regex_search(msg, std::regex("step [0-9]+, t = [0-9.e-]+ s")));
  CHECK(msg.find("last good checkpoint") != std::string::npos);
}

TEST_CASE("a user dt just under dt_crit blows up: exit 3 naming step, discs and the last good checkpoint",
          "[reliability][unstable]") {
  // dt_crit of the tiny box, from a run's own summary
  auto r0 = test::run_ryudo("run " + kTiny + " --out test_out/unstable_dt0 --threads 1 --t-end 0.001");
  REQUIRE(r0.rc == 0);
  const std::string sum = read_file("test_out/unstable_dt0/tiny/summary.json");
  std::smatch mt;
  REQUIRE(std::regex_search(sum, mt, std::regex("\"dt_crit_s\"\\s*:\\s*([0-9.eE+-]+)")));
  const double crit = std::stod(mt[1]);
  char dt[64];
  std::snprintf(dt, sizeof dt, "%.6g", 0.99 * crit);
  auto r = test::run_ryudo("run " + kTiny + " --out test_out/unstable_dt --threads 1 --set run.dt_s=" + dt);
  INFO(r.output);
  CHECK(r.rc == 3);
  CHECK(std::regex_search(r.output, std::regex("step [0-9]+, t = [0-9.e-]+ s")));
  CHECK(r.output.find("disc") != std::string::npos);
  CHECK(r.output.find("last good checkpoint: test_out/unstable_dt/tiny/checkpoint_pack.bin") != std::string::npos);
  // the checkpoint named is good: resuming it stops at the same place, again with exit 3
  auto again = test::run_ryudo("resume test_out/unstable_dt/tiny/checkpoint_pack.bin --threads 1");
  CHECK(again.rc == 3);
  // and a dt above dt_crit is bad input (2), found before the run
  std::snprintf(dt, sizeof dt, "%.6g", 1.01 * crit);
  auto bad = test::run_ryudo("run " + kTiny + " --out test_out/unstable_dt2 --set run.dt_s=" + dt);
  CHECK(bad.rc == 2);
}
