// Run-level checkpoints: a run killed (SIGKILL) right after a checkpoint and resumed gives the same
// history.csv, snapshots and summary as an uninterrupted run; a run branched from the settled
// checkpoint with the same motion ends where the straight run ends; branching from a case with other
// materials, from a checkpoint past settling, or resuming a truncated checkpoint is refused (exit 2).
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>

#include "core/atomic_file.hpp"
#include "coupling/pipeline.hpp"
#include "tests/reliability/resume_util.hpp"

using namespace ryudo;
using test::compare_runs;
using test::run_killed;
using test::summary;
namespace fs = std::filesystem;

namespace {

const std::string kTiny = test::source("tests/coupling/tiny.toml").string();
const std::string kCp = " --set outputs.checkpoint_interval_s=0.1";

}  // namespace

TEST_CASE("a run killed after a checkpoint and resumed ends with the same outputs as an uninterrupted run",
          "[reliability][resume]") {
  auto s = test::run_ryudo("run " + kTiny + " --out test_out/res_straight --threads 1" + kCp);
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const fs::path straight = "test_out/res_straight/tiny";
  for (const char* f : {"checkpoint_pack.bin", "checkpoint_settle.bin", "checkpoint_shake.bin"})
    CHECK(fs::exists(straight / f));
  // the periodic checkpoints at 0.1 and 0.2 s of shaking: the last two kept
  CHECK(fs::exists(straight / "checkpoint_shake_00002.bin"));
  CHECK(fs::exists(straight / "checkpoint_shake_00003.bin"));
  int passed = 0;
  // killed after the settle checkpoint (2), the first periodic (3), the second periodic (4)
  for (int after : {2, 3, 4}) {
    const std::string out = "test_out/res_kill" + std::to_string(after);
    auto k = run_killed("run " + kTiny + " --out " + out + " --threads 1" + kCp, after);
    INFO(k.output);
    CHECK((k.rc == 137 || k.rc == -1));  // SIGKILL
    CHECK(!fs::exists(fs::path(out) / "tiny/summary.json"));
    const std::string cp = after == 2   ? out + "/tiny/checkpoint_settle.bin"
                           : after == 3 ? out + "/tiny/checkpoint_shake_00002.bin"
                                        : out + "/tiny/checkpoint_shake_00003.bin";
    REQUIRE(fs::exists(cp));
    if (after == 4) CHECK(fs::exists(out + "/tiny/checkpoint_shake_00002.bin"));  // the one before
    auto r = test::run_ryudo("resume " + cp + " --threads " + (after == 3 ? "2" : "1"));
    INFO(r.output);
    REQUIRE(r.rc == 0);
    int files = 0;
    const int d = compare_runs(straight, fs::path(out) / "tiny", files);
    std::printf("resume after checkpoint %d (%s): %d files compared, differences measured %d reference 0\n", after,
                cp.c_str(), files, d);
    CHECK(d == 0);
    passed += d == 0;
  }
  CHECK(passed == 3);
  // no temporary file left behind
  for (auto& e : fs::recursive_directory_iterator("test_out/res_kill3"))
    CHECK(e.path().string().find(".tmp.") == std::string::npos);
}

TEST_CASE("run --from the settled checkpoint: settle once, shake many; refused where the settled state differs",
          "[reliability][resume]") {
  const fs::path straight = "test_out/res_straight/tiny";
  if (!fs::exists(straight / "checkpoint_settle.bin")) {
    auto s = test::run_ryudo("run " + kTiny + " --out test_out/res_straight --threads 1" + kCp);
    REQUIRE(s.rc == 0);
  }
  const std::string from = " --from " + (straight / "checkpoint_settle.bin").string();
  // the same motion: the last snapshot equals the straight run's last snapshot
  auto b = test::run_ryudo("run " + kTiny + " --out test_out/res_branch --threads 2" + from);
  INFO(b.output);
  REQUIRE(b.rc == 0);
  std::string last_a, last_b;
  for (auto& e : fs::directory_iterator(straight / "vtu")) last_a = std::max(last_a, e.path().string());
  for (auto& e : fs::directory_iterator("test_out/res_branch/tiny/vtu")) last_b = std::max(last_b, e.path().string());
  REQUIRE(!last_b.empty());
  CHECK(read_file(last_a) == read_file(last_b));
  CHECK(read_file(straight / "summary.json").find("\"crest_settlement_m\"") != std::string::npos);
  CHECK(summary(straight / "summary.json")["crest_settlement_m"] ==
        summary("test_out/res_branch/tiny/summary.json")["crest_settlement_m"]);
  CHECK(read_file("test_out/res_branch/tiny/summary.json").find("\"branched_from\"") != std::string::npos);
  // another motion is allowed and gives another result
  auto c = test::run_ryudo("run " + kTiny + " --out test_out/res_branch2 --threads 1 --set motion.amplitude_m_per_s2=4" + from);
  INFO(c.output);
  REQUIRE(c.rc == 0);
  CHECK(summary(straight / "summary.json")["crest_settlement_m"] !=
        summary("test_out/res_branch2/tiny/summary.json")["crest_settlement_m"]);
  // other materials: refused, naming the key
  auto d = test::run_ryudo("run " + kTiny + " --out test_out/res_branch3 --set materials.sand.friction_deg=25" + from);
  INFO(d.output);
  CHECK(d.rc == 2);
  CHECK(d.output.find("materials.sand.friction_deg") != std::string::npos);
  // a checkpoint past settling: refused
  auto e = test::run_ryudo("run " + kTiny + " --out test_out/res_branch4 --from " +
                           (straight / "checkpoint_shake.bin").string());
  INFO(e.output);
  CHECK(e.rc == 2);
  CHECK(e.output.find("end of settling") != std::string::npos);
  // into the folder of the run it starts from: refused
  auto f = test::run_ryudo("run " + kTiny + " --out test_out/res_straight" + from);
  CHECK(f.rc == 2);
  CHECK(fs::exists(straight / "checkpoint_settle.bin"));
}

TEST_CASE("a truncated or altered checkpoint is refused by resume (exit 2) and nothing is written",
          "[reliability][resume]") {
  const fs::path straight = "test_out/res_straight/tiny";
  if (!fs::exists(straight / "checkpoint_settle.bin")) {
    auto s = test::run_ryudo("run " + kTiny + " --out test_out/res_straight --threads 1" + kCp);
    REQUIRE(s.rc == 0);
  }
  const std::string whole = read_file(straight / "checkpoint_settle.bin");
  fs::create_directories("test_out/res_bad/tiny");
  int refused = 0, tried = 0;
  for (double frac : {0.0, 0.001, 0.3, 0.75, 0.9999}) {
    ++tried;
    write_file_atomic("test_out/res_bad/tiny/cut.bin", whole.substr(0, static_cast<size_t>(frac * whole.size())));
    auto r = test::run_ryudo("resume test_out/res_bad/tiny/cut.bin");
    refused += r.rc == 2 && r.output.find("cut.bin") != std::string::npos;
  }
  std::string flipped = whole;
  flipped[whole.size() / 2] ^= 0x10;
  write_file_atomic("test_out/res_bad/tiny/flip.bin", flipped);
  ++tried;
  auto r = test::run_ryudo("resume test_out/res_bad/tiny/flip.bin");
  INFO(r.output);
  refused += r.rc == 2 && r.output.find("checksum") != std::string::npos;
  CHECK(refused == tried);
  CHECK(!fs::exists("test_out/res_bad/tiny/summary.json"));
  CHECK(!fs::exists("test_out/res_bad/tiny/history.csv"));
  auto m = test::run_ryudo("resume test_out/res_bad/tiny/missing.bin");
  CHECK(m.rc == 2);
}
