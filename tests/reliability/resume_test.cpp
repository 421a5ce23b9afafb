// Run-level checkpoints: a run killed (SIGKILL) right after a checkpoint and resumed gives the same
// history.csv, snapshots and summary as an uninterrupted run; a run branched from the settled
// checkpoint with the same motion ends where the straight run ends; branching from a case with other
// materials, from a checkpoint past settling, or resuming a truncated checkpoint is refused (exit 2).
#include <chrono>
#include <fstream>
#include <thread>
#include <catch2/catch.hpp>

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <regex>

#include "core/atomic_file.hpp"
#include "coupling/pipeline.hpp"
#include "io/checkpoint.hpp"
#include "tests/reliability/resume_util.hpp"

using namespace ryudo;
using test::compare_runs;
using test::run_killed;
using test::summary;
namespace fs = std::filesystem;

namespace {

// tiny with a 1.5 s shake and a checkpoint every 0.5 s (the periodic ones at 0.5 and 1.0 s, the end at 1.5 s): at least
// 0.5 s of shaking follows every checkpoint a run is killed at, so on a loaded machine the run is still going when the
// SIGKILL lands (with the case's own 0.3 s shake and 0.1 s checkpoints it could end first)
const std::string kTiny = test::source("tests/coupling/tiny.toml").string() + " --set stages.shake.duration_s=1.5";
const std::string kCp = " --set outputs.checkpoint_interval_s=0.5";

}  // namespace

TEST_CASE("a run killed after a checkpoint and resumed ends with the same outputs as an uninterrupted run",
          "[reliability][resume]") {
  auto s = test::run_ryudo("run " + kTiny + " --out test_out/res_straight --threads 1" + kCp);
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const fs::path straight = "test_out/res_straight/tiny";
  for (const char* f : {"checkpoint_pack.bin", "checkpoint_settle.bin", "checkpoint_shake.bin"})
    CHECK(fs::exists(straight / f));
  // the periodic checkpoints at 0.5 and 1.0 s of shaking: the last two kept
  CHECK(fs::exists(straight / "checkpoint_shake_00002.bin"));
  CHECK(fs::exists(straight / "checkpoint_shake_00003.bin"));
  int passed = 0;
  // killed as the settle checkpoint (2nd), the first periodic (3rd), the second periodic (4th) appears
  for (int after : {2, 3, 4}) {
    const std::string out = "test_out/res_kill" + std::to_string(after);
    fs::remove_all(out);
    const std::string cp = after == 2   ? out + "/tiny/checkpoint_settle.bin"
                           : after == 3 ? out + "/tiny/checkpoint_shake_00002.bin"
                                        : out + "/tiny/checkpoint_shake_00003.bin";
    auto k = run_killed("run " + kTiny + " --out " + out + " --threads 1" + kCp, cp);
    INFO(k.output);
    CHECK(k.rc == 128 + SIGKILL);
    CHECK(!fs::exists(fs::path(out) / "tiny/summary.json"));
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
  // a branched run killed and resumed: it still says what it was branched from
  fs::remove_all("test_out/res_branch5");
  auto k = run_killed("run " + kTiny + " --out test_out/res_branch5 --threads 1" + kCp + from,
                      "test_out/res_branch5/tiny/checkpoint_shake_00000.bin");
  INFO(k.output);
  CHECK(k.rc == 128 + SIGKILL);
  auto kr = test::run_ryudo("resume test_out/res_branch5/tiny/checkpoint_shake_00000.bin --threads 1");
  INFO(kr.output);
  CHECK(kr.rc == 0);
  CHECK(summary("test_out/res_branch5/tiny/summary.json")["branched_from"] ==
        "\"" + (straight / "checkpoint_settle.bin").string() + "\"");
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

// ---- a run owns its folder, and uses only what it was started with (#23) ------------------------
namespace {

const fs::path kOnceDir = test::source("tests/reliability/once");
const std::string kOnce = (kOnceDir / "case.toml").string();

// the straight run of the read-once case, made once
const fs::path& once_reference() {
  static const fs::path ref = [] {
    auto r = test::run_ryudo("run " + kOnce + " --out test_out/once_ref --threads 1");
    INFO(r.output);
    REQUIRE(r.rc == 0);
    return fs::path("test_out/once_ref/once");
  }();
  return ref;
}

// a copy of the case, its geometry and its motion in DIR/src
fs::path copy_once(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "src");
  for (const char* f : {"case.toml", "box.geo", "motion.csv"}) fs::copy_file(kOnceDir / f, dir / "src" / f);
  return dir / "src" / "case.toml";
}

std::string host() {
  char b[256] = {};
  gethostname(b, sizeof b - 1);
  return b;
}

}  // namespace

TEST_CASE("two runs into one folder: the second is refused (exit 2) naming the first, whose outputs are whole",
          "[reliability][resume][lock]") {
  const fs::path ref = once_reference();
  fs::remove_all("test_out/lock");
  setenv("SLURM_JOB_ID", "4242", 1);
  const pid_t a = test::start_ryudo("run " + kOnce + " --out test_out/lock --threads 1", "test_out/lock_a.log");
  unsetenv("SLURM_JOB_ID");
  REQUIRE(test::wait_for_file("test_out/lock/once/run.lock", a));
  auto b = test::run_ryudo("run " + kOnce + " --out test_out/lock --threads 1 --set motion.scale=0.5");
  INFO(b.output);
  CHECK(b.rc == 2);
  CHECK(b.output.find("in use by process " + std::to_string(a) + " on host " + host()) != std::string::npos);
  CHECK(b.output.find("Slurm job 4242") != std::string::npos);
  // a resume into the running folder is refused the same way
  if (test::wait_for_file("test_out/lock/once/checkpoint_settle.bin", a)) {
    auto c = test::run_ryudo("resume test_out/lock/once/checkpoint_settle.bin");
    INFO(c.output);
    CHECK(c.rc == 2);
    CHECK(c.output.find("in use by process " + std::to_string(a)) != std::string::npos);
  }
  CHECK(test::wait_ryudo(a) == 0);
  int files = 0;
  const int d = compare_runs(ref, "test_out/lock/once", files, [](const std::string& f) { return f == "resolved.toml"; });
  std::printf("two runs into one folder: second refused (rc %d); first's outputs: %d files compared, %d differences\n",
              b.rc, files, d);
  CHECK(d == 0);
  CHECK(read_file("test_out/lock/once/run.log").find("motion.scale=0.5") == std::string::npos);
  CHECK(!fs::exists("test_out/lock/once/run.lock"));  // released at the end
}

TEST_CASE("a stale lock (dead process on this host) is replaced with a message; another host's is never broken",
          "[reliability][resume][lock]") {
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  waitpid(dead, nullptr, 0);
  fs::remove_all("test_out/lock_stale");
  fs::create_directories("test_out/lock_stale/once");
  write_file_atomic("test_out/lock_stale/once/run.lock",
                    "pid = " + std::to_string(dead) + "\nhost = " + host() + "\nslurm_job = \ncommand = run\n");
  auto r = test::run_ryudo("run " + kOnce + " --out test_out/lock_stale --threads 1");
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK(r.output.find("stale lock of process " + std::to_string(dead)) != std::string::npos);
  CHECK(!fs::exists("test_out/lock_stale/once/run.lock"));

  // a run killed and not yet reaped by its parent (a zombie: kill(pid, 0) still answers, as for the rows of
  // a sweep killed with them) holds no lock: its resume goes ahead
  fs::remove_all("test_out/lock_zombie");
  const pid_t z = test::start_ryudo("run " + kOnce + " --out test_out/lock_zombie --threads 1", "test_out/lock_zombie.log");
  REQUIRE(test::wait_for_file("test_out/lock_zombie/once/checkpoint_settle.bin", z));
  kill(z, SIGKILL);
  for (int i = 0; i < 500; ++i) {  // until it is a zombie (state Z), at most 5 s
    std::ifstream st("/proc/" + std::to_string(z) + "/stat");
    std::string line;
    std::getline(st, line);
    const auto close = line.rfind(')');
    if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(fs::exists("test_out/lock_zombie/once/run.lock"));
  auto zr = test::run_ryudo("resume test_out/lock_zombie/once/checkpoint_settle.bin --threads 1");
  INFO(zr.output);
  CHECK(zr.rc == 0);
  CHECK(zr.output.find("stale lock of process " + std::to_string(z)) != std::string::npos);
  CHECK(test::wait_ryudo(z) == 128 + SIGKILL);  // reaped only now

  fs::remove_all("test_out/lock_other");
  fs::create_directories("test_out/lock_other/once");
  write_file_atomic("test_out/lock_other/once/run.lock", "pid = 1\nhost = some-other-node\nslurm_job = 77\ncommand = run\n");
  auto o = test::run_ryudo("run " + kOnce + " --out test_out/lock_other --threads 1");
  INFO(o.output);
  CHECK(o.rc == 2);
  CHECK(o.output.find("process 1 on host some-other-node (Slurm job 77)") != std::string::npos);
  CHECK(o.output.find("remove") != std::string::npos);
  CHECK(fs::exists("test_out/lock_other/once/run.lock"));
  CHECK(!fs::exists("test_out/lock_other/once/run.log"));
  CHECK(!fs::exists("test_out/lock_other/once/history.csv"));
}

TEST_CASE("the case, its geometry and its motion deleted mid-run: the run and its resume use what they started with",
          "[reliability][resume][once]") {
  const fs::path ref = once_reference();
  const fs::path c = copy_once("test_out/once_del");
  const pid_t a = test::start_ryudo("run " + c.string() + " --out test_out/once_del/out --threads 1", "test_out/once_del/a.log");
  REQUIRE(test::wait_for_file("test_out/once_del/out/once/checkpoint_settle.bin", a));
  fs::remove_all(c.parent_path());
  const int rc = test::wait_ryudo(a);
  INFO(read_file("test_out/once_del/a.log"));
  CHECK(rc == 0);
  int files = 0;
  int d = compare_runs(ref, "test_out/once_del/out/once", files, {}, true);
  std::printf("files deleted mid-run: %d files compared, %d differences\n", files, d);
  CHECK(d == 0);
  // and a resume from the settled checkpoint, the files still gone, from another folder
  auto r = test::run_ryudo("resume " + fs::absolute("test_out/once_del/out/once/checkpoint_settle.bin").string(),
                           fs::temp_directory_path());
  INFO(r.output);
  CHECK(r.rc == 0);
  d = compare_runs(ref, "test_out/once_del/out/once", files, {}, true);
  std::printf("resumed with the files gone, from %s: %d files compared, %d differences\n",
              fs::temp_directory_path().c_str(), files, d);
  CHECK(d == 0);
}

TEST_CASE("the case, its geometry and its motion edited mid-run: results, resolved.toml and resume follow the case "
          "the run started with; a branch from the edited case is refused",
          "[reliability][resume][once]") {
  const fs::path ref = once_reference();
  const fs::path c = copy_once("test_out/once_edit");
  const fs::path src = c.parent_path();
  const std::string original = read_file(c), geo = read_file(src / "box.geo");
  const pid_t a = test::start_ryudo("run " + c.string() + " --out test_out/once_edit/out --threads 1", "test_out/once_edit/a.log");
  REQUIRE(test::wait_for_file("test_out/once_edit/out/once/checkpoint_settle.bin", a));
  std::string edited = std::regex_replace(original, std::regex("friction_deg = 30.0"), "friction_deg = 10.0");
  REQUIRE(edited != original);
  write_file_atomic(c, edited);
  write_file_atomic(src / "box.geo", std::regex_replace(geo, std::regex("Point\\(2\\) = \\{3,"), "Point(2) = {3.5,"));
  write_file_atomic(src / "motion.csv", std::regex_replace(read_file(src / "motion.csv"), std::regex("\n(-?)0\\."), "\n$011."));
  const int rc = test::wait_ryudo(a);
  INFO(read_file("test_out/once_edit/a.log"));
  CHECK(rc == 0);
  const fs::path out = "test_out/once_edit/out/once";
  int files = 0;
  int d = compare_runs(ref, out, files, {}, true);
  std::printf("files edited mid-run: %d files compared, %d differences\n", files, d);
  CHECK(d == 0);
  CHECK(read_file(out / "resolved.toml").find("friction_deg = 30.0") != std::string::npos);
  // resume from the settled checkpoint with the edited files on disk: the run's own case
  auto r = test::run_ryudo("resume " + (out / "checkpoint_settle.bin").string());
  INFO(r.output);
  CHECK(r.rc == 0);
  d = compare_runs(ref, out, files, {}, true);
  std::printf("resumed with the files edited: %d files compared, %d differences\n", files, d);
  CHECK(d == 0);
  CHECK(read_file(out / "resolved.toml").find("friction_deg = 30.0") != std::string::npos);
  // a branch: the edited case is refused (friction), so is the true case on the edited geometry
  const std::string from = " --from " + (out / "checkpoint_settle.bin").string();
  auto e = test::run_ryudo("run " + c.string() + " --out test_out/once_edit/b1 --threads 1" + from);
  INFO(e.output);
  CHECK(e.rc == 2);
  CHECK(e.output.find("materials.sand.friction_deg") != std::string::npos);
  write_file_atomic(c, original);
  auto g = test::run_ryudo("run " + c.string() + " --out test_out/once_edit/b2 --threads 1" + from);
  INFO(g.output);
  CHECK(g.rc == 2);
  CHECK(g.output.find("geometry file differs") != std::string::npos);
  write_file_atomic(src / "box.geo", geo);
  auto t = test::run_ryudo("run " + c.string() + " --out test_out/once_edit/b3 --threads 1" + from);
  INFO(t.output);
  CHECK(t.rc == 0);  // the true case and geometry; the motion may change for a branch (the edited one is used)
}

TEST_CASE("a checkpoint of the earlier format (1) is refused, saying which", "[reliability][resume][once]") {
  const fs::path ref = once_reference();
  std::string b = read_file(ref / "checkpoint_settle.bin");
  const std::uint32_t one = 1;
  std::memcpy(b.data() + 8, &one, 4);
  const std::uint32_t crc = io::crc32(b.data(), b.size() - 4);
  std::memcpy(b.data() + b.size() - 4, &crc, 4);
  fs::create_directories("test_out/once_old");
  write_file_atomic("test_out/once_old/checkpoint_settle.bin", b);
  auto r = test::run_ryudo("resume test_out/once_old/checkpoint_settle.bin");
  INFO(r.output);
  CHECK(r.rc == 2);
  CHECK(r.output.find("checkpoint format 1") != std::string::npos);
  CHECK(!fs::exists("test_out/once_old/summary.json"));
}
