// Checkpoints of a coupled pile run (tests/reliability/pile_resume.toml: settle, pile install with a
// bonded band, load stage; 0.9 s of shaking here): a run killed (SIGKILL) right after a shake checkpoint
// and resumed, with 1 or 2 threads, ends with the same history, snapshots, pile outputs (profiles,
// p-y, stresses, energies) and summary as the uninterrupted run, byte for byte; a run branched from
// the settled checkpoint installs the pile afresh and ends where the straight run ends.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <csignal>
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

// the case with a 0.9 s shake and a checkpoint every 0.3 s (periodic at 0.3 and 0.6 s, the end at 0.9 s): at least 0.3 s
// of shaking follows every checkpoint a run is killed at before the end, so on a loaded machine the run is still going
// when the SIGKILL lands (with the file's 0.3 s shake and 0.1 s checkpoints it could end first)
const std::string kCase = test::source("tests/reliability/pile_resume.toml").string() +
                          " --set stages.shake.duration_s=0.9 --set outputs.checkpoint_interval_s=0.3";

}  // namespace

TEST_CASE("a coupled pile run killed after a checkpoint and resumed ends with the same outputs, 1 and 2 threads",
          "[reliability][resume][pile]") {
  auto s = test::run_ryudo("run " + kCase + " --out test_out/pres_straight --threads 1");
  INFO(s.output);
  REQUIRE(s.rc == 0);
  const fs::path straight = "test_out/pres_straight/pile_resume";
  for (const char* f : {"checkpoint_pack.bin", "checkpoint_settle.bin", "checkpoint_shake.bin", "checkpoint_shake_00002.bin",
                        "checkpoint_shake_00003.bin", "pile_0.csv", "pile_0_py.csv", "pile_0_stress.csv", "pile_0_energy.csv"})
    CHECK(fs::exists(straight / f));
  CHECK(s.output.find("cannot save its state") == std::string::npos);
  const auto ss = summary(straight / "summary.json");
  REQUIRE(ss.count("pile_top_dx_m"));
  CHECK(ss.at("pile_stress_samples") != "0");
  CHECK(std::stod(ss.at("peak_rss_bytes")) > 1e6);  // peak memory is reported
  // checkpoints: 1 pack, 2 settle (before install), 3 and 4 the periodic ones at 0.3 and 0.6 s of
  // shaking, 5 the end; the run is killed as the named one appears
  struct Kill {
    int after, run_threads, resume_threads;
    const char* cp;
  };
  int passed = 0, tried = 0;
  for (const Kill k : {Kill{2, 1, 2, "checkpoint_settle.bin"}, Kill{3, 1, 1, "checkpoint_shake_00002.bin"},
                       Kill{4, 1, 2, "checkpoint_shake_00003.bin"}, Kill{4, 2, 1, "checkpoint_shake_00003.bin"},
                       Kill{5, 2, 2, "checkpoint_shake.bin"}}) {
    const std::string out = fmt::format("test_out/pres_kill{}_{}{}", k.after, k.run_threads, k.resume_threads);
    fs::remove_all(out);
    const fs::path cp = fs::path(out) / "pile_resume" / k.cp;
    auto r = run_killed(fmt::format("run {} --out {} --threads {}", kCase, out, k.run_threads), cp);
    INFO(r.output);
    // The final checkpoint is written a few milliseconds before the run's last outputs; on a fast
    // machine the run can end before the kill lands. Then the resume below runs over a finished
    // folder and must still end with the same outputs. Every earlier checkpoint has at least 0.3 s of
    // shaking (about 5,000 steps) after it, so those runs must die by the kill.
    const bool final_cp = std::string(k.cp) == "checkpoint_shake.bin";
    if (final_cp && r.rc == 0)
      std::printf("pile resume after checkpoint %d: the run ended before the kill landed; resuming over the finished folder\n",
                  k.after);
    else {
      CHECK(r.rc == 128 + SIGKILL);
      CHECK(!fs::exists(fs::path(out) / "pile_resume/summary.json"));
    }
    REQUIRE(fs::exists(cp));
    auto q = test::run_ryudo(fmt::format("resume {} --threads {}", cp.string(), k.resume_threads));
    INFO(q.output);
    REQUIRE(q.rc == 0);
    int files = 0;
    const int d = compare_runs(straight, fs::path(out) / "pile_resume", files,
                                 [](const std::string& f) { return f.rfind("pile_", 0) == 0; });
    std::printf("pile resume after checkpoint %d (%s; run %d thread(s), resume %d): %d files compared, differences measured %d "
                "reference 0\n",
                k.after, k.cp, k.run_threads, k.resume_threads, files, d);
    CHECK(d == 0);
    ++tried;
    passed += d == 0;
  }
  CHECK(passed == tried);
  // branched from the settled checkpoint: the pile installed afresh, the same pile outputs and
  // pile figures (its snapshot series starts anew, so only the pile's files are compared)
  auto b = test::run_ryudo("run " + kCase + " --out test_out/pres_branch --threads 2 --from " +
                           (straight / "checkpoint_settle.bin").string());
  INFO(b.output);
  REQUIRE(b.rc == 0);
  const fs::path br = "test_out/pres_branch/pile_resume";
  int d = 0, files = 0;
  for (const char* f : {"pile_0.csv", "pile_0_py.csv", "pile_0_stress.csv", "pile_0_energy.csv"}) {
    ++files;
    if (read_file(straight / f) != read_file(br / f)) ++d, UNSCOPED_INFO(f << " differs");
  }
  auto sb = summary(br / "summary.json");
  for (const auto& [k, v] : ss)
    if (k.rfind("pile_", 0) == 0 || k.rfind("utilisation.", 0) == 0 || k == "crest_settlement_m") {
      ++files;
      if (!sb.count(k) || sb[k] != v) ++d, UNSCOPED_INFO("summary " << k << ": " << v << " vs " << (sb.count(k) ? sb[k] : "absent"));
    }
  std::printf("pile run --from the settled checkpoint: %d files and pile figures compared, differences measured %d reference 0\n",
              files, d);
  CHECK(d == 0);
}
