// The seed statistics of `ryudo compare` against a hand computation on a small fixed table of runs
// (run folders written by the test: resolved.toml and summary.json), with the t quantiles of a
// textbook table (t(0.975, ν): ν = 2: 4.303, ν = 4: 2.776, ν = 6: 2.447; e.g. Montgomery & Runger,
// Applied Statistics and Probability for Engineers, Table V).
//
//   group A, seeds 1 2 3:  1.0 2.0 4.0   own settled states
//   group B, seeds 1 2 3:  4.0 5.0 7.0   own settled states           -> B − A unpaired (Welch)
//   group C, seeds 1 2 3:  4.1 4.9 7.3   branched from A's settled states -> C − A paired by seed
//   group D, seed 1:       9.0           one seed: no interval
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {

void write_run(const fs::path& root, const std::string& group, int amp, int seed, double v, const std::string& branched_from = "") {
  const std::string name = group + "-s" + std::to_string(seed);
  const fs::path d = root / name;
  fs::create_directories(d);
  std::ofstream(d / "resolved.toml") << "# resolved case: every default filled in\n# source: none\n[run]\nname = \"" << name
                                     << "\"\nseed = " << seed << "\nthreads = 0\n[motion]\namplitude_m_per_s2 = " << amp << ".0\n";
  std::ofstream s(d / "summary.json");
  s << "{\n  \"version\": \"0.1.0\",\n  \"case\": \"" << name << "\",\n  \"crest_settlement_m\": " << v
    << ",\n  \"H_m\": 1,\n  \"wall_time_s\": " << 10 + seed << ",\n  \"table4_fs_du_class\": \"" << (v > 4.5 ? "Fs <= 0.6" : "0.6 < Fs <= 0.8")
    << "\"";
  if (!branched_from.empty()) s << ",\n  \"branched_from\": \"" << branched_from << "\"";
  s << "\n}\n";
}

std::string fmt_name(const char* g, int s) {
  std::string n = g;
  n += "-s";
  n += std::to_string(s);
  return n;
}

std::vector<std::map<std::string, std::string>> csv(const fs::path& p) { return test::csv_table(test::slurp(p)); }

std::map<std::string, std::string> find(const std::vector<std::map<std::string, std::string>>& rows, const std::string& group) {
  for (const auto& r : rows)
    if (r.at("group") == group && r.at("metric") == "crest_settlement_m") return r;
  FAIL("no row for group " << group);
  return {};
}

double num(const std::map<std::string, std::string>& r, const std::string& k) { return std::stod(r.at(k)); }

}  // namespace

TEST_CASE("compare's seed statistics equal a hand computation with textbook t quantiles", "[sweep][compare]") {
  const fs::path root = fs::absolute("test_out/seed_stats");
  fs::remove_all(root);
  const double A[] = {1.0, 2.0, 4.0}, B[] = {4.0, 5.0, 7.0}, C[] = {4.1, 4.9, 7.3};
  std::string dirs;
  for (int s = 1; s <= 3; ++s) write_run(root, "A", 1, s, A[s - 1]);
  for (int s = 1; s <= 3; ++s) write_run(root, "B", 2, s, B[s - 1]);
  for (int s = 1; s <= 3; ++s) write_run(root, "C", 3, s, C[s - 1], (root / ("A-s" + std::to_string(s)) / "checkpoint_settle.bin").string());
  write_run(root, "D", 4, 1, 9.0);
  for (const char* g : {"A", "B", "C"})
    for (int s = 1; s <= 3; ++s) {
      dirs += ' ';
      dirs += (root / fmt_name(g, s)).string();
    }
  dirs += ' ';
  dirs += (root / "D-s1").string();
  auto r = test::run_ryudo("compare" + dirs + " -o " + (root / "cmp").string());
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const auto st = csv(root / "cmp_seeds.csv");
  const auto df = csv(root / "cmp_diff.csv");

  // group A by hand: mean 7/3; squared deviations 16/9 + 1/9 + 25/9 = 42/9, /2 = 7/3; sd = √(7/3); se = sd/√3
  const double t2 = 4.303, t4 = 2.776, t6 = 2.447;
  const double mA = 7.0 / 3.0, sdA = std::sqrt(7.0 / 3.0), seA = sdA / std::sqrt(3.0);
  const auto a = find(st, "A");
  CHECK(num(a, "n") == 3);
  CHECK(num(a, "mean") == Approx(mA).epsilon(1e-5));
  CHECK(num(a, "sd") == Approx(sdA).epsilon(1e-5));
  CHECK(num(a, "se") == Approx(seA).epsilon(1e-5));
  CHECK(num(a, "t975") == Approx(t2).epsilon(2e-4));
  // the textbook t has 4 digits (relative rounding ≤ 1.8e-4): the half-width to that, the centre exactly
  CHECK((num(a, "ci95_hi") - num(a, "ci95_lo")) / 2 == Approx(t2 * seA).epsilon(2e-4));
  CHECK((num(a, "ci95_hi") + num(a, "ci95_lo")) / 2 == Approx(mA).epsilon(1e-5));
  std::printf("group A: interval measured [%s, %s], hand [%.5f, %.5f]\n", a.at("ci95_lo").c_str(), a.at("ci95_hi").c_str(), mA - t2 * seA,
              mA + t2 * seA);
  // with 3 seeds the interval is ±2.48 sd (t/√3)
  CHECK((num(a, "ci95_hi") - num(a, "mean")) / num(a, "sd") == Approx(t2 / std::sqrt(3.0)).epsilon(2e-4));
  const auto b = find(st, "B");
  CHECK(num(b, "mean") == Approx(16.0 / 3.0).epsilon(1e-5));
  CHECK(num(b, "sd") == Approx(sdA).epsilon(1e-5));
  // one seed: a mean, no interval
  const auto d = find(st, "D");
  CHECK(num(d, "n") == 1);
  CHECK(num(d, "mean") == Approx(9.0));
  CHECK(d.at("ci95_lo").empty());

  // B − A, unpaired (separate settled states): Welch with equal sd and n gives ν = 2n − 2 = 4
  std::map<std::string, std::string> ba, ca;
  for (const auto& x : df) {
    if (x.at("metric") != "crest_settlement_m") continue;
    CHECK(x.at("reference") == "A");
    if (x.at("group") == "B") ba = x;
    if (x.at("group") == "C") ca = x;
  }
  REQUIRE(!ba.empty());
  REQUIRE(!ca.empty());
  const double seBA = std::sqrt(2.0 * (7.0 / 3.0) / 3.0);
  CHECK(ba.at("pairing") == "welch");
  CHECK(num(ba, "difference") == Approx(3.0).epsilon(1e-5));
  CHECK(num(ba, "se") == Approx(seBA).epsilon(1e-5));
  CHECK(num(ba, "df") == Approx(4.0).epsilon(1e-5));
  // the textbook t has 4 digits (relative rounding ≤ 1.8e-4): the half-width to that, the centre exactly
  CHECK((num(ba, "ci95_hi") - num(ba, "ci95_lo")) / 2 == Approx(t4 * seBA).epsilon(2e-4));
  CHECK((num(ba, "ci95_hi") + num(ba, "ci95_lo")) / 2 == Approx(3.0).epsilon(1e-5));
  CHECK(ba.at("exceeds_scatter") == "no");  // [−0.46, 6.46] holds 0
  // seeds needed: n = 3: 2.776·√(14/9) = 3.46 > 3; n = 4: t(0.975, 6)·√(14/12) = 2.447·1.080 = 2.64 < 3
  CHECK(t4 * std::sqrt(14.0 / 9.0) > 3.0);
  CHECK(t6 * std::sqrt(14.0 / 12.0) < 3.0);
  CHECK(ba.at("seeds_needed") == "4");
  std::printf("B - A (Welch): interval measured [%s, %s], hand [%.5f, %.5f]; seeds needed %s, hand 4\n", ba.at("ci95_lo").c_str(),
              ba.at("ci95_hi").c_str(), 3.0 - t4 * seBA, 3.0 + t4 * seBA, ba.at("seeds_needed").c_str());

  // C − A, paired by seed (C branched from A's settled states): d = 3.1, 2.9, 3.3; mean 3.1, sd 0.2, ν = 2
  const double seCA = 0.2 / std::sqrt(3.0);
  CHECK(ca.at("pairing") == "paired");
  CHECK(num(ca, "n") == 3);
  CHECK(num(ca, "difference") == Approx(3.1).epsilon(1e-5));
  CHECK(num(ca, "se") == Approx(seCA).epsilon(1e-4));
  // the textbook t has 4 digits (relative rounding ≤ 1.8e-4): the half-width to that, the centre exactly
  CHECK((num(ca, "ci95_hi") - num(ca, "ci95_lo")) / 2 == Approx(t2 * seCA).epsilon(2e-4));
  CHECK((num(ca, "ci95_hi") + num(ca, "ci95_lo")) / 2 == Approx(3.1).epsilon(1e-5));
  CHECK(ca.at("exceeds_scatter") == "yes");
  CHECK(ca.at("seeds_needed") == "2");  // t(0.975, 1)·0.2/√2 = 12.706·0.141 = 1.80 < 3.1
  std::printf("C - A (paired): interval measured [%s, %s], hand [%.5f, %.5f]\n", ca.at("ci95_lo").c_str(), ca.at("ci95_hi").c_str(),
              3.1 - t2 * seCA, 3.1 + t2 * seCA);

  // the classes are tallied, the cost keys are not metrics, the figure shows the intervals
  const std::string md = test::slurp(root / "cmp.md");
  CHECK(md.find("| A | table4_fs_du_class | 0.6 < Fs <= 0.8: 3 of 3 |") != std::string::npos);
  CHECK(md.find("| B | table4_fs_du_class | 0.6 < Fs <= 0.8: 1 of 3; Fs <= 0.6: 2 of 3 |") != std::string::npos);
  for (const auto& x : st) CHECK(x.at("metric") != "wall_time_s");
  CHECK(fs::file_size(root / "cmp_seeds.png") > 1000);
  // another reference group
  auto r2 = test::run_ryudo("compare" + dirs + " -o " + (root / "cmp2").string() + " --reference B");
  CHECK(r2.rc == 0);
  CHECK(test::slurp(root / "cmp2_diff.csv").find("A,B,crest_settlement_m,welch") != std::string::npos);
  auto r3 = test::run_ryudo("compare" + dirs + " -o " + (root / "cmp3").string() + " --reference Z");
  CHECK(r3.rc == 2);
  CHECK(r3.output.find("--reference: no group named 'Z'; expected one of: A, B, C, D") != std::string::npos);
}
