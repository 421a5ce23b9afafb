// A sweep row finished by one build of ryudo is kept by that build and by an identical copy of it, and run
// again by another build (here the same executable with one byte appended: any rebuild that changes the
// binary), which records its own identity in sweep_row.json and the manifest; the first build then runs the
// row again too. The rerun's results equal the first run's (the same code).
#include <catch2/catch.hpp>

#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <string>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {

const std::string kSweep = test::source("tests/sweep/tiny.toml").string();

test::Run run_with(const fs::path& exe, const std::string& args) {
  test::Run r;
  const std::string cmd = "\"" + exe.string() + "\" " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p != nullptr);
  char buf[4096];
  size_t k;
  while ((k = fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, k);
  const int st = pclose(p);
  r.rc = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

std::string json_str(const std::string& json, const std::string& key) {
  std::smatch m;
  if (std::regex_search(json, m, std::regex("\"" + key + "\": \"([^\"]*)\""))) return m[1];
  return "";
}

}  // namespace

TEST_CASE("a sweep row finished by another build of ryudo runs again; the same build keeps it", "[sweep]") {
  const fs::path root = fs::absolute("test_out/sweep_build");
  fs::remove_all(root);
  fs::create_directories(root);
  const fs::path a = root / "a/ryudo", copy = root / "copy/ryudo", b = root / "b/ryudo", out = root / "out";
  for (const auto& p : {a, copy, b}) {
    fs::create_directories(p.parent_path());
    fs::copy_file(RYUDO_BINARY, p);
  }
  {
    std::ofstream f(b, std::ios::app | std::ios::binary);
    f << '\n';  // another build: the executable's bytes differ (it still runs: the loader ignores trailing bytes)
  }
  const std::string args = "sweep run " + kSweep + " --index 0 --out " + out.string() + " --threads 1";
  const fs::path row = out / "tiny_sweep/tiny-amp1-s3";

  auto r1 = run_with(a, args);
  INFO(r1.output);
  REQUIRE(r1.rc == 0);
  CHECK(r1.output.find("row 0 tiny-amp1-s3: started (run)") != std::string::npos);
  const std::string ja = test::slurp(row / "sweep_row.json");
  const std::string id_a = json_str(ja, "build");
  CHECK(id_a.size() == 32);
  CHECK(test::slurp(out / "tiny_sweep/manifest.toml").find("build = \"" + id_a + "\"") != std::string::npos);
  const std::string hist_a = test::slurp(row / "history.csv");
  REQUIRE(!hist_a.empty());

  // the same build, and an identical copy of it elsewhere: kept
  for (const auto& exe : {a, copy}) {
    auto k = run_with(exe, args);
    INFO(exe.string() << "\n" << k.output);
    CHECK(k.rc == 0);
    CHECK(k.output.find("row 0 tiny-amp1-s3: done before, kept") != std::string::npos);
  }

  // another build: status says so, run starts the row again and records its own identity
  auto s = run_with(b, "sweep status " + kSweep + " --out " + out.string());
  INFO(s.output);
  CHECK(s.rc == 0);
  CHECK(s.output.find("done 0, running 0, failed 0, left 4") != std::string::npos);
  CHECK(s.output.find("finished by another build of ryudo (" + id_a.substr(0, 16)) != std::string::npos);
  auto r2 = run_with(b, args);
  INFO(r2.output);
  REQUIRE(r2.rc == 0);
  CHECK(r2.output.find("row 0 tiny-amp1-s3: started (run)") != std::string::npos);
  CHECK(r2.output.find("done before, kept") == std::string::npos);
  const std::string id_b = json_str(test::slurp(row / "sweep_row.json"), "build");
  CHECK(id_b.size() == 32);
  CHECK(id_b != id_a);
  CHECK(test::slurp(out / "tiny_sweep/manifest.toml").find("build = \"" + id_b + "\"") != std::string::npos);
  CHECK(test::slurp(row / "history.csv") == hist_a);

  // and back: the first build does not keep the other build's row either
  auto r3 = run_with(a, args);
  INFO(r3.output);
  CHECK(r3.rc == 0);
  CHECK(r3.output.find("row 0 tiny-amp1-s3: started (run)") != std::string::npos);
  CHECK(json_str(test::slurp(row / "sweep_row.json"), "build") == id_a);

  // a folder written before builds were recorded (no "build" in sweep_row.json) is not kept
  {
    std::string j = test::slurp(row / "sweep_row.json");
    j = std::regex_replace(j, std::regex("  \"build\": \"[0-9a-f]*\",\n"), "");
    REQUIRE(j.find("\"build\"") == std::string::npos);
    std::ofstream(row / "sweep_row.json") << j;
  }
  auto s2 = run_with(a, "sweep status " + kSweep + " --out " + out.string());
  INFO(s2.output);
  CHECK(s2.output.find("finished by another build of ryudo (build not recorded") != std::string::npos);
}
