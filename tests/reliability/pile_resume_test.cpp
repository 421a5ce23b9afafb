// Checkpoints of a coupled pile run (tests/reliability/pile_resume.toml: settle, pile install with a
// bonded band, load stage, 0.3 s of shaking): a run killed (SIGKILL) right after a shake checkpoint
// and resumed, with 1 or 2 threads, ends with the same history, snapshots, pile outputs (profiles,
// p-y, stresses, energies) and summary as the uninterrupted run, byte for byte; a run branched from
// the settled checkpoint installs the pile afresh and ends where the straight run ends.
#include <catch2/catch.hpp>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>

#include "core/atomic_file.hpp"
#include "coupling/pipeline.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

const std::string kCase = test::source("tests/reliability/pile_resume.toml").string();

std::map<std::string, std::string> summary(const fs::path& p) {
  std::map<std::string, std::string> m;
  const std::string s = read_file(p);
  std::regex kv("\"([^\"]+)\"\\s*:\\s*(\"[^\"]*\"|[^,}\\n]+)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), kv); it != std::sregex_iterator(); ++it)
    m[(*it)[1]] = (*it)[2];
  return m;
}

// Every output file byte for byte (history, PVD, VTUs, pile CSVs), the summary field by field
// except the cost and provenance fields. Returns the number of differences.
int compare_runs(const fs::path& a, const fs::path& b, int& files) {
  int d = 0;
  files = 0;
  std::vector<fs::path> names;
  for (auto& e : fs::directory_iterator(a)) {
    const std::string f = e.path().filename().string();
    if (e.is_regular_file() && (f.rfind("pile_", 0) == 0 || f == "history.csv" || f == "particles.pvd")) names.push_back(f);
  }
  for (auto& e : fs::directory_iterator(a / "vtu")) names.push_back(fs::path("vtu") / e.path().filename());
  int nb = 0;
  for (auto& e : fs::directory_iterator(b / "vtu")) (void)e, ++nb;
  for (const auto& f : names) {
    ++files;
    if (!fs::exists(b / f) || read_file(a / f) != read_file(b / f)) {
      ++d;
      UNSCOPED_INFO(f.string() << " differs");
    }
  }
  int na = 0;
  for (auto& e : fs::directory_iterator(a / "vtu")) (void)e, ++na;
  d += na != nb;
  auto sa = summary(a / "summary.json"), sb = summary(b / "summary.json");
  for (const char* k : {"wall_time_s", "peak_rss_bytes", "threads", "resumed_from"}) {
    sa.erase(k);
    sb.erase(k);
  }
  for (const auto& [k, v] : sa)
    if (!sb.count(k) || sb[k] != v) {
      ++d;
      UNSCOPED_INFO("summary " << k << ": " << v << " vs " << (sb.count(k) ? sb[k] : "absent"));
    }
  d += sa.size() != sb.size();
  return d;
}

test::Run run_killed(const std::string& args, int after) {
  setenv(coupling::kKillAfterCheckpointEnv, std::to_string(after).c_str(), 1);
  auto r = test::run_ryudo(args);
  unsetenv(coupling::kKillAfterCheckpointEnv);
  return r;
}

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
  // checkpoints: 1 pack, 2 settle (before install), 3 and 4 the periodic ones at 0.1 and 0.2 s of
  // shaking, 5 the end
  struct Kill {
    int after, run_threads, resume_threads;
    const char* cp;
  };
  int passed = 0, tried = 0;
  for (const Kill k : {Kill{2, 1, 2, "checkpoint_settle.bin"}, Kill{3, 1, 1, "checkpoint_shake_00002.bin"},
                       Kill{4, 1, 2, "checkpoint_shake_00003.bin"}, Kill{4, 2, 1, "checkpoint_shake_00003.bin"},
                       Kill{5, 2, 2, "checkpoint_shake.bin"}}) {
    const std::string out = fmt::format("test_out/pres_kill{}_{}{}", k.after, k.run_threads, k.resume_threads);
    auto r = run_killed(fmt::format("run {} --out {} --threads {}", kCase, out, k.run_threads), k.after);
    INFO(r.output);
    CHECK((r.rc == 137 || r.rc == -1));  // SIGKILL
    CHECK(!fs::exists(fs::path(out) / "pile_resume/summary.json"));
    const fs::path cp = fs::path(out) / "pile_resume" / k.cp;
    REQUIRE(fs::exists(cp));
    auto q = test::run_ryudo(fmt::format("resume {} --threads {}", cp.string(), k.resume_threads));
    INFO(q.output);
    REQUIRE(q.rc == 0);
    int files = 0;
    const int d = compare_runs(straight, fs::path(out) / "pile_resume", files);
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
