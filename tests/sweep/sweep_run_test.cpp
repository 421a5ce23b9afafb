// A tiny sweep (tests/sweep/tiny.toml: 2 amplitudes × 2 packing seeds of the ~300-disc box, 0.8 s of
// shaking) planned, run with -j 2, rerun (every row kept), and run again from scratch with
// interruptions — a row's run killed once it wrote a shake checkpoint, the sweep process killed (SIGKILL)
// mid-way, a SIGTERM forwarded to the running rows — then rerun to the end: the finished rows are
// kept, the interrupted ones resumed, and every row's outputs equal the uninterrupted sweep's. The
// seed statistics of `ryudo compare` over the sweep are checked against a hand computation from the
// rows' summaries with the textbook t quantile t(0.975, 1) = 12.706.
#include <catch2/catch.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>
#include <thread>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {

const std::string kSweep = test::source("tests/sweep/tiny.toml").string();
const char* kRows[] = {"tiny-amp1-s3", "tiny-amp1-s4", "tiny-amp2-s3", "tiny-amp2-s4"};

pid_t start_bg(const std::string& args, const fs::path& log) {
  const std::string cmd = std::string("exec \"") + RYUDO_BINARY + "\" " + args;
  const pid_t p = fork();
  if (p == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  return p;
}

int wait_rc(pid_t p) {
  int st = 0;
  waitpid(p, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : WIFSIGNALED(st) ? 128 + WTERMSIG(st) : -1;
}

bool alive(long pid) {
  const std::string s = test::slurp("/proc/" + std::to_string(pid) + "/stat");
  if (s.empty()) return false;
  const auto rp = s.rfind(')');
  return rp != std::string::npos && rp + 2 < s.size() && s[rp + 2] != 'Z' && s[rp + 2] != 'X';
}

std::map<std::string, std::string> summary(const fs::path& p) {
  std::map<std::string, std::string> m;
  const std::string s = test::slurp(p);
  std::regex kv("\"([^\"]+)\"\\s*:\\s*(\"[^\"]*\"|[^,}\\n]+)");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), kv); it != std::sregex_iterator(); ++it) m[(*it)[1]] = (*it)[2];
  return m;
}

// history.csv, particles.pvd and every snapshot byte for byte, the summary except cost and provenance
int differences(const fs::path& a, const fs::path& b, int& files) {
  int d = 0;
  files = 0;
  std::vector<fs::path> names = {"history.csv", "particles.pvd"};
  for (auto& e : fs::directory_iterator(a / "vtu")) names.push_back(fs::path("vtu") / e.path().filename());
  for (const auto& f : names) {
    ++files;
    if (!fs::exists(b / f) || test::slurp(a / f) != test::slurp(b / f)) {
      ++d;
      UNSCOPED_INFO(f.string() << " differs");
    }
  }
  auto sa = summary(a / "summary.json"), sb = summary(b / "summary.json");
  for (const char* k : {"wall_time_s", "peak_rss_bytes", "threads", "threads_used", "resumed_from", "branched_from"}) sa.erase(k), sb.erase(k);
  for (const auto& [k, v] : sa)
    if (!sb.count(k) || sb[k] != v) {
      ++d;
      UNSCOPED_INFO("summary " << k << ": " << v << " vs " << (sb.count(k) ? sb[k] : "absent"));
    }
  d += sa.size() != sb.size();
  return d;
}

size_t count(const std::string& s, const std::string& sub) {
  size_t n = 0;
  for (size_t i = s.find(sub); i != std::string::npos; i = s.find(sub, i + 1)) ++n;
  return n;
}

std::vector<std::map<std::string, std::string>> csv(const fs::path& p) { return test::csv_table(test::slurp(p)); }

}  // namespace

TEST_CASE("a tiny sweep: planned, run with -j 2, interrupted and rerun to the same results; seed statistics", "[sweep]") {
  const fs::path ref = "test_out/sweep_ref", intr = "test_out/sweep_int", term = "test_out/sweep_term";
  for (const auto& d : {ref, intr, term}) fs::remove_all(d);

  // ---- plan
  auto p = test::run_ryudo("sweep plan " + kSweep + " --out " + ref.string());
  INFO(p.output);
  REQUIRE(p.rc == 0);
  CHECK(p.output.find("4 run(s): 1 base case(s) × 2 amp × 2 seed(s)") != std::string::npos);
  CHECK(p.output.find("settle runs: 2 (pack + settle), 2 row(s) branch") != std::string::npos);
  CHECK(p.output.find("CPU estimate (ryudo info's rate, one thread)") != std::string::npos);
  const std::string man = test::slurp(ref / "tiny_sweep/manifest.toml");
  CHECK(count(man, "[[row]]") == 4);
  CHECK(count(man, "branch_of = -1") == 2);
  CHECK(man.find("branch_of = 0") != std::string::npos);
  CHECK(man.find("branch_of = 1") != std::string::npos);
  CHECK(count(man, "hash = \"") == 4);

  // ---- the uninterrupted sweep, then a rerun that keeps every row
  auto r = test::run_ryudo("sweep run " + kSweep + " -j 2 --out " + ref.string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  CHECK(r.output.find("4 run now, 0 done before") != std::string::npos);
  CHECK(count(r.output, "from row 0's settled state") == 1);
  CHECK(count(r.output, "from row 1's settled state") == 1);
  for (const char* row : kRows) {
    CHECK(fs::exists(ref / "tiny_sweep" / row / "summary.json"));
    CHECK(fs::exists(ref / "tiny_sweep" / row / "stdout.txt"));
    CHECK(test::slurp(ref / "tiny_sweep" / row / "sweep_row.json").find("\"rc\": 0") != std::string::npos);
  }
  // the branched rows start from their settle row's checkpoint and did not pack
  CHECK(!fs::exists(ref / "tiny_sweep/tiny-amp2-s3/checkpoint_pack.bin"));
  CHECK(test::slurp(ref / "tiny_sweep/tiny-amp2-s3/summary.json").find("tiny-amp1-s3/checkpoint_settle.bin") != std::string::npos);
  auto again = test::run_ryudo("sweep run " + kSweep + " -j 2 --out " + ref.string());
  INFO(again.output);
  CHECK(again.rc == 0);
  CHECK(count(again.output, "done before, kept") == 4);
  CHECK(again.output.find("0 run now, 4 done before") != std::string::npos);
  auto st = test::run_ryudo("sweep status " + kSweep + " --out " + ref.string());
  CHECK(st.output.find("done 4, running 0, failed 0, left 0") != std::string::npos);

  // ---- interrupted: row 0 finished; row 1's run killed (SIGKILL) once it has written a shake checkpoint
  REQUIRE(test::run_ryudo("sweep run " + kSweep + " --index 0 --out " + intr.string()).rc == 0);
  {
    const fs::path log0 = intr / "kill_row.log", d = intr / "tiny_sweep/tiny-amp1-s4";
    const pid_t sp1 = start_bg("sweep run " + kSweep + " --index 1 --out " + intr.string(), log0);
    long child = -1;
    for (int i = 0; i < 30000 && child < 0; ++i) {  // ≤ 60 s
      const std::string j = test::slurp(d / "sweep_row.json");
      std::smatch m;
      if (!fs::exists(d / "summary.json") && j.find("\"running\"") != std::string::npos &&
          std::regex_search(j, m, std::regex("\"pid\": ([0-9]+)")) &&
          (fs::exists(d / "checkpoint_shake_00002.bin") || fs::exists(d / "checkpoint_shake_00003.bin")))
        child = std::stol(m[1]);
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    REQUIRE(child > 0);
    kill(static_cast<pid_t>(child), SIGKILL);
    CHECK(wait_rc(sp1) == 1);
    const std::string k1 = test::slurp(log0);
    INFO(k1);
    CHECK(k1.find("row 1 tiny-amp1-s4: interrupted (signal 9)") != std::string::npos);
  }
  auto s1 = test::run_ryudo("sweep status " + kSweep + " --out " + intr.string());
  INFO(s1.output);
  CHECK(s1.output.find("done 1, running 0, failed 0, left 3 (1 of them interrupted, resumable)") != std::string::npos);
  CHECK(s1.output.find("resumable from checkpoint_shake_0000") != std::string::npos);

  // ---- the sweep process killed mid-way (SIGKILL): its rows die with it
  const fs::path log1 = intr / "kill.log";
  const pid_t sp = start_bg("sweep run " + kSweep + " -j 2 --out " + intr.string(), log1);
  bool mid = false;
  for (int i = 0; i < 30000 && !mid; ++i) {  // ≤ 60 s
    for (const char* row : {"tiny-amp2-s3", "tiny-amp2-s4"}) {
      const fs::path d = intr / "tiny_sweep" / row;
      if (!fs::exists(d / "summary.json") && test::slurp(d / "sweep_row.json").find("\"running\"") != std::string::npos &&
          (fs::exists(d / "checkpoint_shake_00000.bin") || fs::exists(d / "checkpoint_shake_00001.bin")))
        mid = true;
    }
    if (!mid) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(sp, SIGKILL);
  CHECK(wait_rc(sp) == 128 + SIGKILL);
  const std::string l1 = test::slurp(log1);
  INFO(l1);
  CHECK(mid);
  CHECK(l1.find("row 0 tiny-amp1-s3: done before, kept") != std::string::npos);
  CHECK(l1.find("row 1 tiny-amp1-s4: started (resume from checkpoint_shake_0000") != std::string::npos);
  // the rows it ran died with it (PR_SET_PDEATHSIG)
  int orphans = 0;
  for (const char* row : kRows) {
    const std::string j = test::slurp(intr / "tiny_sweep" / row / "sweep_row.json");
    std::smatch m;
    if (j.find("\"running\"") == std::string::npos || !std::regex_search(j, m, std::regex("\"pid\": ([0-9]+)"))) continue;
    const long pid = std::stol(m[1]);
    for (int i = 0; i < 250 && alive(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    orphans += alive(pid);
  }
  CHECK(orphans == 0);
  auto s2 = test::run_ryudo("sweep status " + kSweep + " --out " + intr.string());
  INFO(s2.output);
  CHECK(s2.output.find("running 0") != std::string::npos);

  // ---- rerun to the end: finished rows kept, the interrupted ones resumed
  auto fin = test::run_ryudo("sweep run " + kSweep + " -j 2 --out " + intr.string());
  INFO(fin.output);
  REQUIRE(fin.rc == 0);
  CHECK(fin.output.find("row 0 tiny-amp1-s3: done before, kept") != std::string::npos);
  CHECK(count(fin.output, "started (resume from checkpoint_") + count(fin.output, "started (branch") >= 1);
  auto s3 = test::run_ryudo("sweep status " + kSweep + " --out " + intr.string());
  CHECK(s3.output.find("done 4, running 0, failed 0, left 0") != std::string::npos);
  int identical = 0;
  for (const char* row : kRows) {
    int files = 0;
    const int d = differences(ref / "tiny_sweep" / row, intr / "tiny_sweep" / row, files);
    std::printf("sweep row %s: interrupted sweep vs uninterrupted: %d files compared, differences measured %d reference 0\n", row, files, d);
    CHECK(d == 0);
    CHECK(files >= 5);
    identical += d == 0;
  }
  CHECK(identical == 4);
  // row 1 was resumed from its checkpoint, not rerun
  CHECK(test::slurp(intr / "tiny_sweep/tiny-amp1-s4/summary.json").find("\"resumed_from\"") != std::string::npos);

  // ---- SIGTERM is forwarded to the running rows; they are left interrupted, resumable
  const fs::path log2 = term / "term.log";
  fs::create_directories(term);
  const pid_t tp = start_bg("sweep run " + kSweep + " --index 0 --out " + term.string(), log2);
  bool started = false;
  for (int i = 0; i < 30000 && !started; ++i) {
    started = fs::exists(term / "tiny_sweep/tiny-amp1-s3/checkpoint_pack.bin");
    if (!started) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  kill(tp, SIGTERM);
  const int trc = wait_rc(tp);
  const std::string l2 = test::slurp(log2);
  INFO(l2);
  CHECK(started);
  if (!fs::exists(term / "tiny_sweep/tiny-amp1-s3/summary.json")) {  // (not finished before the signal came)
    CHECK(trc == 128 + SIGTERM);
    CHECK(l2.find("signal 15: forwarded to 1 running row(s)") != std::string::npos);
    CHECK(test::slurp(term / "tiny_sweep/tiny-amp1-s3/sweep_row.json").find("\"interrupted\"") != std::string::npos);
  }

  // ---- a branch row whose settle row is done but lost its checkpoint_settle.bin packs and settles itself
  {
    const fs::path st = "test_out/sweep_straight";
    fs::remove_all(st);
    REQUIRE(test::run_ryudo("sweep run " + kSweep + " --index 1 --out " + st.string()).rc == 0);
    fs::remove(st / "tiny_sweep/tiny-amp1-s4/checkpoint_settle.bin");
    auto s4 = test::run_ryudo("sweep run " + kSweep + " --index 3 --out " + st.string());
    INFO(s4.output);
    CHECK(s4.rc == 0);
    CHECK(s4.output.find("is done but has no checkpoint_settle.bin: running it straight") != std::string::npos);
    // the same history and summary; the straight run's snapshot series also holds the packed state (t = 0), so
    // its shake snapshots are one index later: the last ones are equal
    const fs::path a = ref / "tiny_sweep/tiny-amp2-s4", b = st / "tiny_sweep/tiny-amp2-s4";
    int d = test::slurp(a / "history.csv") != test::slurp(b / "history.csv");
    auto sa = summary(a / "summary.json"), sb = summary(b / "summary.json");
    for (const char* k : {"wall_time_s", "peak_rss_bytes", "threads", "threads_used", "resumed_from", "branched_from"}) sa.erase(k), sb.erase(k);
    d += sa != sb;
    d += test::slurp(a / "vtu/particles_00003.vtu") != test::slurp(b / "vtu/particles_00004.vtu");
    std::printf("sweep row tiny-amp2-s4 run straight vs branched: history, summary, last snapshot: differences measured %d reference 0\n", d);
    CHECK(d == 0);
  }

  // ---- seed statistics over the sweep, against a hand computation
  auto c = test::run_ryudo("compare " + (ref / "tiny_sweep").string() + " -o " + (ref / "cmp").string());
  INFO(c.output);
  REQUIRE(c.rc == 0);
  CHECK(fs::file_size(ref / "cmp_seeds.png") > 1000);
  CHECK(test::slurp(ref / "cmp.md").find("## Seed statistics") != std::string::npos);
  const double t1 = 12.706;  // t(0.975, 1 degree of freedom), e.g. Montgomery & Runger, Table V
  std::map<std::string, double> v;
  for (const char* row : kRows) v[row] = test::json_key(test::slurp(ref / "tiny_sweep" / row / "summary.json"), "crest_settlement_m");
  for (const auto& [g, a, b] : {std::tuple{"tiny-amp1", "tiny-amp1-s3", "tiny-amp1-s4"}, std::tuple{"tiny-amp2", "tiny-amp2-s3", "tiny-amp2-s4"}}) {
    const double mean = (v[a] + v[b]) / 2, sd = std::fabs(v[a] - v[b]) / std::sqrt(2.0), se = sd / std::sqrt(2.0);
    bool found = false;
    for (auto& row : csv(ref / "cmp_seeds.csv"))
      if (row["group"] == g && row["metric"] == "crest_settlement_m") {
        found = true;
        CHECK(std::stod(row["n"]) == 2);
        CHECK(std::stod(row["mean"]) == Approx(mean).epsilon(1e-5));
        CHECK(std::stod(row["sd"]) == Approx(sd).epsilon(1e-5));
        CHECK(std::stod(row["se"]) == Approx(se).epsilon(1e-5));
        // the textbook t has 5 digits: the half-width to that, the centre exactly
        CHECK((std::stod(row["ci95_hi"]) - std::stod(row["ci95_lo"])) / 2 == Approx(t1 * se).epsilon(2e-4));
        CHECK((std::stod(row["ci95_hi"]) + std::stod(row["ci95_lo"])) / 2 == Approx(mean).epsilon(1e-5));
        std::printf("%s crest settlement: mean %.6g m, measured interval [%s, %s], hand [%.6g, %.6g] (t = 12.706)\n", g, mean,
                    row["ci95_lo"].c_str(), row["ci95_hi"].c_str(), mean - t1 * se, mean + t1 * se);
      }
    CHECK(found);
  }
  // the amplitudes branch from one settled state per seed: the difference is paired by seed
  const double d3 = v["tiny-amp2-s3"] - v["tiny-amp1-s3"], d4 = v["tiny-amp2-s4"] - v["tiny-amp1-s4"];
  const double dm = (d3 + d4) / 2, dse = std::fabs(d3 - d4) / std::sqrt(2.0) / std::sqrt(2.0);
  bool found = false;
  for (auto& row : csv(ref / "cmp_diff.csv"))
    if (row["metric"] == "crest_settlement_m") {
      found = true;
      CHECK(row["group"] == "tiny-amp2");
      CHECK(row["reference"] == "tiny-amp1");
      CHECK(row["pairing"] == "paired");
      CHECK(std::stod(row["difference"]) == Approx(dm).epsilon(1e-5));
      CHECK((std::stod(row["ci95_hi"]) - std::stod(row["ci95_lo"])) / 2 == Approx(t1 * dse).epsilon(2e-4));
      CHECK((std::stod(row["ci95_hi"]) + std::stod(row["ci95_lo"])) / 2 == Approx(dm).epsilon(1e-5));
      CHECK(row["exceeds_scatter"] == ((dm - t1 * dse > 0 || dm + t1 * dse < 0) ? "yes" : "no"));
    }
  CHECK(found);
}
