// The ground-calibration file a case names by ground.file (io/ground.cpp, docs/case-format.md): read
// key by key with the file, key and line in every error; refused before any work when bad; applied to
// the materials (a calibrated run is the run of the case with those values written into it); a run
// says in run.log, `ryudo info`, summary.json and report.md which materials are calibrated for the
// radius they run at; resume and branch use the calibration the run started with. The calibration
// files here are fabricated: they test the plumbing, not the ground.
#include <catch2/catch.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/ground.hpp"
#include "io/sha256.hpp"
#include "tests/reliability/resume_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

const std::string kTiny = test::source("tests/coupling/tiny.toml").string();

// A calibration of tiny.toml's material (sand, linear, R̄ = 0.05 m) with `set` as its [calibration.set]
std::string ground_text(const std::string& set, double radius = 0.05, const std::string& material = "sand",
                        const std::string& law = "linear", const std::string& extra = "") {
  return "format = 1\ncase = \"tests/coupling/tiny.toml\"\n\n[[calibration]]\nmaterial = \"" + material + "\"\nlaw = \"" + law +
         "\"\nradius_m = " + std::to_string(radius) + "\npack_placement = \"stratified\"" +  // tiny.toml's stages.pack.placement (the default)
         "\nseeds = [1, 2, 3]\ncommit = \"420921c\"\ndate = \"2026-12-23T21:30:00Z\"\n" + extra + "\n[calibration.set]\n" + set +
         "\n[calibration.target]\nG_Pa = 2.0e7\ntau_max_Pa = 3.0e4\n\n[calibration.achieved]\nG_Pa = 1.9e7\nG_se_Pa = 1.0e6\n"
         "tau_max_Pa = 2.9e4\ntau_max_se_Pa = 1.0e3\n";
}

fs::path folder(const std::string& name) {
  const fs::path d = fs::absolute("test_out") / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// tiny.toml with `extra` appended, as <dir>/case.toml
fs::path tiny_case(const fs::path& dir, const std::string& extra) {
  write_file_atomic(dir / "case.toml", read_file(kTiny) + "\n" + extra);
  return dir / "case.toml";
}

std::string sha256sum(const fs::path& f) {  // coreutils' figure, not io::sha256_hex
  FILE* p = popen(("sha256sum \"" + f.string() + "\"").c_str(), "r");
  if (!p) return "";
  char buf[65] = {};
  const size_t n = fread(buf, 1, 64, p);
  pclose(p);
  return std::string(buf, n);
}

// the line (1-based) of the first line of `text` that starts with `start`
int line_of(const std::string& text, const std::string& start) {
  int line = 1;
  for (size_t p = 0; p < text.size(); p = text.find('\n', p) + 1, ++line) {
    if (text.compare(p, start.size(), start) == 0) return line;
    if (text.find('\n', p) == std::string::npos) break;
  }
  return 0;
}

void expect_refused(const std::string& msg_what, const std::string& text, const std::vector<std::string>& needles) {
  INFO(msg_what);
  try {
    io::parse_ground(text, "g.toml");
    FAIL("accepted: " << text);
  } catch (const InputError& e) {
    const std::string m = e.what();
    INFO(m);
    CHECK(m.find("g.toml") != std::string::npos);
    for (const auto& n : needles) CHECK(m.find(n) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("SHA-256 of the FIPS 180-4 examples", "[ground]") {
  CHECK(io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  CHECK(io::sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq") ==
        "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  CHECK(io::sha256_hex(std::string(1000000, 'a')) == "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  // lengths around the padding boundary (55, 56, 64 bytes) against coreutils
  const fs::path d = folder("ground_sha");
  for (int n : {55, 56, 63, 64, 65, 119, 120}) {
    const std::string s(static_cast<size_t>(n), 'x');
    write_file_atomic(d / "f", s);
    INFO(n);
    CHECK(io::sha256_hex(s) == sha256sum(d / "f"));
  }
}

TEST_CASE("a ground file is read key by key: typed entries, and every bad key refused with the file, key and line", "[ground]") {
  const std::string ok = ground_text("kn_N_per_m = 6.0e7\nfriction_deg = 25.0\n", 0.05, "sand", "linear",
                                     "cpu_s = 12.5\nsigma_v_Pa = 9000.0\n");
  const io::GroundFile g = io::parse_ground(ok, "g.toml");
  REQUIRE(g.entries.size() == 1);
  const auto& e = g.entries[0];
  CHECK(e.material == "sand");
  CHECK(e.law == "linear");
  CHECK(e.radius == 0.05);
  CHECK(e.seeds == std::vector<long long>{1, 2, 3});
  CHECK(e.commit == "420921c");
  CHECK(*e.cpu_s == 12.5);
  CHECK(*e.sigma_v == 9000.0);
  REQUIRE(e.set.size() == 2);
  CHECK(e.set[0].key == "kn_N_per_m");
  CHECK(e.set[0].value == 6.0e7);
  CHECK(e.set[1].key == "friction_deg");
  CHECK(e.set[1].line > 0);
  CHECK(e.target_G == 2.0e7);
  CHECK(e.G_se == 1.0e6);
  CHECK(!e.target_N_L);
  CHECK(g.sha256 == io::sha256_hex(ok));

  auto repl = [](std::string s, const std::string& from, const std::string& to) {
    const auto p = s.find(from);
    REQUIRE(p != std::string::npos);
    return s.replace(p, from.size(), to);
  };
  auto replace = [&](const std::string& from, const std::string& to) { return repl(ok, from, to); };
  expect_refused("missing key", replace("commit = \"420921c\"\n", ""), {"calibration[0].commit", "missing"});
  expect_refused("radius 0", replace("radius_m = 0.050000", "radius_m = 0.0"), {"calibration[0].radius_m", "line " + std::to_string(line_of(ok, "radius_m"))});
  expect_refused("radius as text", replace("radius_m = 0.050000", "radius_m = \"0.05\""), {"calibration[0].radius_m", "not a number"});
  expect_refused("radius in cm", replace("radius_m = 0.050000", "radius_m = 5000.0"), {"calibration[0].radius_m", "out of range"});
  expect_refused("implausible kn", replace("kn_N_per_m = 6.0e7", "kn_N_per_m = 60.0"), {"calibration[0].set.kn_N_per_m", "MN/m"});
  expect_refused("a key a calibration may not set", replace("friction_deg = 25.0", "G_Pa = 2.0e7"),
                 {"calibration[0].set.G_Pa", "unknown key", "contact_G_factor"});
  expect_refused("unknown top-level key", "colour = 1\n" + ok, {"colour", "unknown key"});
  expect_refused("format 2", replace("format = 1", "format = 2"), {"format", "found 2"});
  expect_refused("no format", replace("format = 1\n", ""), {"format", "missing"});
  expect_refused("no entry", "format = 1\n", {"calibration", "no [[calibration]]"});
  expect_refused("N_L without R_L20", replace("tau_max_Pa = 3.0e4\n", "tau_max_Pa = 3.0e4\nN_L = 20\n"),
                 {"calibration[0].target.R_L20", "together"});
  expect_refused("achieved N_L missing", replace("tau_max_Pa = 3.0e4\n", "tau_max_Pa = 3.0e4\nN_L = 20\nR_L20 = 0.21\n"),
                 {"calibration[0].achieved.N_L", "missing"});
  {  // the log-normal estimate's keys (session 16): the estimator named, its cap and σ̂ beside it, and only with it
    const std::string liq = replace("tau_max_Pa = 3.0e4\n", "tau_max_Pa = 3.0e4\nN_L = 20\nR_L20 = 0.21\n") +
                            "N_L = 19.5\nN_L_se = 1.5\nN_L_censored = 0\n";
    const std::string est = "N_L_estimate = \"lognormal_mle\"\nN_L_cap = 150\nN_L_sigma_ln = 0.9\n";
    const io::GroundFile gl = io::parse_ground(liq + est + "N_L_ppcc = 0.98\n", "g.toml");
    CHECK(*gl.entries[0].N_L_estimate == "lognormal_mle");
    CHECK(*gl.entries[0].N_L_cap == 150);
    CHECK(*gl.entries[0].N_L_ppcc == 0.98);
    CHECK(!gl.entries[0].N_L_median);
    expect_refused("another estimator", liq + repl(est, "lognormal_mle", "weibull"), {"calibration[0].achieved.N_L_estimate", "weibull"});
    expect_refused("no cap", liq + repl(est, "N_L_cap = 150\n", ""), {"calibration[0].achieved.N_L_cap", "missing"});
    expect_refused("no sigma", liq + repl(est, "N_L_sigma_ln = 0.9\n", ""), {"calibration[0].achieved.N_L_sigma_ln", "missing"});
    expect_refused("ppcc 2", liq + est + "N_L_ppcc = 2.0\n", {"calibration[0].achieved.N_L_ppcc", "[−1, 1]"});
    expect_refused("cap without the estimator", liq + "N_L_cap = 150\n", {"calibration[0].achieved.N_L_cap", "without N_L_estimate"});
    expect_refused("estimator without censored", repl(liq, "N_L_censored = 0\n", "") + est, {"calibration[0].achieved.N_L_censored", "missing"});
    // the Weibull sensitivity's figures (session 17): with the estimator only, a mean > 0 and a correlation
    const io::GroundFile gw = io::parse_ground(liq + est + "N_L_weibull_mean = 21.5\nN_L_weibull_ppcc = 0.95\n", "g.toml");
    CHECK(*gw.entries[0].N_L_weibull_mean == 21.5);
    CHECK(*gw.entries[0].N_L_weibull_ppcc == 0.95);
    CHECK(!gl.entries[0].N_L_weibull_mean);
    expect_refused("weibull mean 0", liq + est + "N_L_weibull_mean = 0.0\n", {"calibration[0].achieved.N_L_weibull_mean", "> 0"});
    expect_refused("weibull ppcc 1.5", liq + est + "N_L_weibull_ppcc = 1.5\n", {"calibration[0].achieved.N_L_weibull_ppcc", "[−1, 1]"});
    expect_refused("weibull without the estimator", liq + "N_L_weibull_mean = 21.5\n",
                   {"calibration[0].achieved.N_L_weibull_mean", "without N_L_estimate"});
  }
  expect_refused("empty set", replace("kn_N_per_m = 6.0e7\nfriction_deg = 25.0\n", ""), {"calibration[0].set", "empty"});
  expect_refused("date", replace("2026-12-23T21:30:00Z", "23/12/2026"), {"calibration[0].date", "YYYY-MM-DD"});
  expect_refused("seeds twice", replace("[1, 2, 3]", "[1, 2, 2]"), {"calibration[0].seeds", "twice"});
  expect_refused("law", replace("law = \"linear\"", "law = \"plastic\""), {"calibration[0].law", "plastic"});
  expect_refused("condition on a settable key", ok + "\n[calibration.conditions]\nalpha = 1.0\n",
                 {"calibration[0].conditions.alpha", "not a condition"});
  // a key the entry's law does not read (review finding 7)
  expect_refused("alpha for the linear law", replace("friction_deg = 25.0", "alpha = 1.2"),
                 {"calibration[0].set.alpha (line", "not read by law \"linear\"", "kn_N_per_m, ks_N_per_m, friction_deg, rolling_friction"});
  expect_refused("contact_G_factor for the linear law", replace("friction_deg = 25.0", "contact_G_factor = 12.0"),
                 {"calibration[0].set.contact_G_factor", "not read by law \"linear\""});
  expect_refused("beta for iwan_clay", repl(replace("law = \"linear\"", "law = \"iwan_clay\""), "friction_deg = 25.0", "beta = 0.5"),
                 {"calibration[0].set.beta", "not read by law \"iwan_clay\"", "contact_G_factor, tan_phi_max"});
  for (const char* law : {"iwan_sand", "iwan_clay", "iwan_dry"})
    CHECK_NOTHROW(io::parse_ground(repl(replace("law = \"linear\"", std::string("law = \"") + law + "\""), "friction_deg = 25.0",
                                           "contact_G_factor = 12.0\ntan_phi_max = 0.6"), "g.toml"));
  CHECK_NOTHROW(io::parse_ground(repl(replace("law = \"linear\"", "law = \"iwan_sand\""), "friction_deg = 25.0",
                                         "alpha = 1.2\nbeta = 0.5\ngamma_tv = 1e-5"), "g.toml"));
  expect_refused("invalid TOML", replace("seeds = [1, 2, 3]", "seeds = [1, 2,"), {"line"});
}

TEST_CASE("a bad ground file is refused before any work: a material not in the case, another law, a wrong radius, unreadable",
          "[ground]") {
  const fs::path d = folder("ground_refused");
  const fs::path out = d / "out";
  auto refused = [&](const std::string& ground, const std::string& case_extra, const std::vector<std::string>& needles) {
    if (!ground.empty()) write_file_atomic(d / "ground.toml", ground);
    const fs::path c = tiny_case(d, case_extra);
    for (const char* cmd : {"info", "run", "schema --check"}) {
      const std::string args = std::string(cmd) == "run" ? " --out " + out.string() + " --threads 1" : "";
      const auto r = test::run_ryudo(std::string(cmd) + " " + c.string() + args);
      INFO(cmd << ": " << r.output);
      CHECK(r.rc == 2);
      for (const auto& n : needles) CHECK(r.output.find(n) != std::string::npos);
      CHECK(!fs::exists(out));  // nothing written
    }
  };
  const std::string set = "kn_N_per_m = 6.0e7\n";
  refused(ground_text(set, 0.05, "clay"), "[ground]\nfile = \"ground.toml\"\n",
          {"ground.toml", "calibration[0].material (line 5)", "\"clay\" is not a material of the case", "one of: sand"});
  refused(ground_text(set, 0.05, "sand", "iwan_dry"), "[ground]\nfile = \"ground.toml\"\n",
          {"ground.toml", "calibration[0].material", "law \"iwan_dry\"", "\"linear\""});
  refused(ground_text(set, 0.06), "[ground]\nfile = \"ground.toml\"\nrequired = true\n",
          {"case.toml", "materials.sand.radius_m (line " + std::to_string(line_of(read_file(kTiny), "radius_m")) + ")", "no calibration at R̄ = 0.05 m", "R̄ = 0.06 m", "ground.toml",
           "ground.required = false"});
  refused(ground_text(set) + "\n[[calibration]]\nmaterial = \"sand\"\n", "[ground]\nfile = \"ground.toml\"\n",
          {"ground.toml", "calibration[1].law", "missing"});
  fs::create_directories(d / "ground_folder");
  refused("", "[ground]\nfile = \"ground_folder\"\n", {"case.toml", "ground.file", "is a folder"});
  refused("", "[ground]\nfile = \"no_such.toml\"\n", {"case.toml", "ground.file", "does not exist"});
  refused("", "[ground]\nfile = \"ground.toml\"\nflie = 1\n", {"ground.flie", "did you mean 'file'"});
  refused("", "[ground]\nrequired = true\n", {"case.toml", "ground.required (line", "names no ground.file"});
  refused("", "[ground]\nfile = \"\"\nrequired = true\n", {"case.toml", "ground.required (line", "names no ground.file"});
}

TEST_CASE("a calibrated run is the run of the case with the calibration's values written into it; run.log, info, "
          "summary.json and report.md say what ground it stands on",
          "[ground]") {
  const fs::path d = folder("ground_run");
  // the calibration replaces kn (5e7 in the case) and friction (30° in the case)
  write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\nfriction_deg = 25.0\n"));
  const fs::path c = tiny_case(d, "[ground]\nfile = \"ground.toml\"\n");
  fs::create_directories(d / "edited");
  std::string edited = read_file(kTiny);
  for (auto [from, to] : {std::pair<std::string, std::string>{"kn_N_per_m = 5.0e7", "kn_N_per_m = 6.0e7"},
                          {"friction_deg = 30.0", "friction_deg = 25.0"}}) {
    const auto p = edited.find(from);
    REQUIRE(p != std::string::npos);
    edited.replace(p, from.size(), to);
  }
  write_file_atomic(d / "edited" / "case.toml", edited);

  const auto info = test::run_ryudo("info " + c.string());
  INFO(info.output);
  REQUIRE(info.rc == 0);
  CHECK(info.output.find("1 of 1 material(s) calibrated") != std::string::npos);
  CHECK(info.output.find("sand at R̄ = 0.05 m: calibrated (calibration[0], commit 420921c") != std::string::npos);
  CHECK(info.output.find("materials.sand.kn_N_per_m = 50000000 (line " + std::to_string(line_of(read_file(kTiny), "kn_N_per_m")) +
                         ") replaced by the calibration's 60000000") != std::string::npos);

  const auto a = test::run_ryudo("run " + c.string() + " --out " + (d / "cal").string() + " --threads 1");
  INFO(a.output);
  REQUIRE(a.rc == 0);
  const auto b = test::run_ryudo("run " + (d / "edited" / "case.toml").string() + " --out " + (d / "ed").string() + " --threads 1");
  INFO(b.output);
  REQUIRE(b.rc == 0);
  const fs::path ra = d / "cal" / "tiny", rb = d / "ed" / "tiny";
  CHECK(read_file(ra / "history.csv") == read_file(rb / "history.csv"));
  for (auto& e : fs::directory_iterator(rb / "vtu")) CHECK(read_file(e.path()) == read_file(ra / "vtu" / e.path().filename()));

  auto sa = test::summary(ra / "summary.json"), sb = test::summary(rb / "summary.json");
  CHECK(sa["ground_calibrated.sand"] == "true");
  CHECK(sb["ground_calibrated.sand"] == "false");
  CHECK(sb["ground_file"] == "null");
  CHECK(sa["ground_file_sha256"] == "\"" + sha256sum(d / "ground.toml") + "\"");
  CHECK(sa["ground_file"].find("ground.toml") != std::string::npos);
  CHECK(sa["crest_settlement_m"] == sb["crest_settlement_m"]);
  const std::string resolved = read_file(ra / "resolved.toml");
  CHECK(resolved.find("# ground: ") != std::string::npos);
  CHECK(resolved.find("#   materials.sand.kn_N_per_m = 60000000 (calibration[0].set.kn_N_per_m)") != std::string::npos);
  CHECK(read_file(rb / "resolved.toml").find("# ground:") == std::string::npos);
  const std::string log = read_file(ra / "run.log");
  CHECK(log.find("every material runs on its calibration") != std::string::npos);
  CHECK(read_file(rb / "run.log").find("every material is uncalibrated (sand)") != std::string::npos);

  // report.md says it in its first lines
  const auto rep = test::run_ryudo("report " + ra.string());
  INFO(rep.output);
  REQUIRE(rep.rc == 0);
  const std::string md = read_file(ra / "report.md");
  const std::string head = md.substr(0, md.find("## "));
  CHECK(head.find("**Ground:**") != std::string::npos);
  CHECK(head.find(sha256sum(d / "ground.toml")) != std::string::npos);
  CHECK(head.find("1 of 1 material(s) calibrated") != std::string::npos);

  SECTION("resume uses the calibration it started with, with the file gone; a branch refuses a changed file") {
    fs::remove(d / "ground.toml");
    const auto r = test::run_ryudo("resume " + (ra / "checkpoint_settle.bin").string() + " --threads 1");
    INFO(r.output);
    REQUIRE(r.rc == 0);
    CHECK(read_file(ra / "history.csv") == read_file(rb / "history.csv"));
    auto sr = test::summary(ra / "summary.json");
    CHECK(sr["ground_calibrated.sand"] == "true");
    CHECK(sr["ground_file_sha256"] == sa["ground_file_sha256"]);
    write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\nfriction_deg = 26.0\n"));
    const auto br = test::run_ryudo("run " + c.string() + " --from " + (ra / "checkpoint_settle.bin").string() + " --out " +
                                    (d / "branch").string() + " --threads 1");
    INFO(br.output);
    CHECK(br.rc == 2);
    CHECK(br.output.find("ground.file (line") != std::string::npos);
    CHECK(br.output.find("differs from the one the run") != std::string::npos);
    CHECK(!fs::exists(d / "branch" / "tiny" / "summary.json"));
    // a ground file that cannot be read (here a folder) is refused naming the case's key
    fs::remove(d / "ground.toml");
    fs::create_directories(d / "ground.toml");
    const auto bf = test::run_ryudo("run " + c.string() + " --from " + (ra / "checkpoint_settle.bin").string() + " --out " +
                                    (d / "branch").string() + " --threads 1");
    INFO(bf.output);
    CHECK(bf.rc == 2);
    CHECK(bf.output.find("ground.file (line") != std::string::npos);
    CHECK(bf.output.find("is a folder") != std::string::npos);
    fs::remove_all(d / "ground.toml");
    // the same ground file as the settled run's: the branch runs, calibrated, and ends where the straight run ended
    write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\nfriction_deg = 25.0\n"));
    const auto ok = test::run_ryudo("run " + c.string() + " --from " + (ra / "checkpoint_settle.bin").string() + " --out " +
                                    (d / "branch").string() + " --threads 1");
    INFO(ok.output);
    REQUIRE(ok.rc == 0);
    CHECK(test::summary(d / "branch" / "tiny" / "summary.json")["ground_calibrated.sand"] == "true");
    CHECK(test::summary(d / "branch" / "tiny" / "summary.json")["crest_settlement_m"] == sa["crest_settlement_m"]);
  }
}

TEST_CASE("a material without a calibration for its radius, or off it by a --set or a condition, is named and runs uncalibrated",
          "[ground]") {
  const fs::path d = folder("ground_uncal");
  write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\n", 0.06));
  const fs::path c = tiny_case(d, "[ground]\nfile = \"ground.toml\"\n");
  const auto info = test::run_ryudo("info " + c.string());
  INFO(info.output);
  REQUIRE(info.rc == 0);
  CHECK(info.output.find("0 of 1 material(s) calibrated") != std::string::npos);
  CHECK(info.output.find("sand at R̄ = 0.05 m: NOT calibrated") != std::string::npos);
  CHECK(info.output.find("no calibration at R̄ = 0.05 m (the ground file calibrates it at R̄ = 0.06 m)") != std::string::npos);
  // the same case at the calibrated radius is calibrated
  const auto at = test::run_ryudo("info " + c.string() + " --set materials.sand.radius_m=0.06");
  CHECK(at.output.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  // a --set of a calibrated key wins and takes the material off its calibration
  const auto set = test::run_ryudo("info " + c.string() + " --set materials.sand.radius_m=0.06 --set materials.sand.kn_N_per_m=7e7");
  INFO(set.output);
  CHECK(set.output.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(set.output.find("--set materials.sand.kn_N_per_m=7e7 replaces the calibrated kn_N_per_m = 60000000") != std::string::npos);
  // the layer the calibration aimed at (target.G_Pa = 2e7, tau_max_Pa = 3e4) against the case's keys (review finding 8)
  const std::string at6 = " --set materials.sand.radius_m=0.06";
  const auto gd = test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.G_Pa=3.0e7");
  INFO(gd.output);
  CHECK(gd.output.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(gd.output.find("materials.sand.G_Pa = 30000000 (--set materials.sand.G_Pa=3.0e7) differs from the target.G_Pa = "
                       "20000000 the calibration aimed at (calibration[0].target.G_Pa)") != std::string::npos);
  const auto gs = test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.G_Pa=2.0e7 --set materials.sand.tau_max_Pa=3.0e4");
  INFO(gs.output);
  CHECK(gs.output.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  const auto gt = test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.tau_max_Pa=4.0e4");
  CHECK(gt.output.find("materials.sand.tau_max_Pa = 40000 (--set materials.sand.tau_max_Pa=4.0e4) differs from the "
                       "target.tau_max_Pa = 30000") != std::string::npos);
  // the radius matches within 1e-9 (relative): 0.06 (1 + 1e-12) does, 0.06 (1 + 1e-6) does not (review finding 14b)
  CHECK(test::run_ryudo("info " + c.string() + " --set materials.sand.radius_m=0.06000000000006").output.find(
            "sand at R̄ = 0.06000000000006 m: calibrated") != std::string::npos);
  CHECK(test::run_ryudo("info " + c.string() + " --set materials.sand.radius_m=0.06000006").output.find(
            "no calibration at R̄ = 0.06000006 m (the ground file calibrates it at R̄ = 0.06 m)") != std::string::npos);
  // a condition the case does not meet
  const std::string gc = ground_text("kn_N_per_m = 6.0e7\n") + "\n[calibration.conditions]\nporosity = 0.2\n";
  write_file_atomic(d / "ground.toml", gc);
  const auto cond = test::run_ryudo("info " + c.string());
  INFO(cond.output);
  CHECK(cond.output.find("NOT calibrated") != std::string::npos);
  CHECK(cond.output.find("materials.sand.porosity = 0.16 (the schema default) differs from the 0.2 the calibration holds for "
                         "(calibration[0].conditions.porosity, line " + std::to_string(line_of(gc, "porosity")) + ")") !=
        std::string::npos);
  // a run of the uncalibrated case: run.log warns, summary.json says false
  write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\n", 0.06));
  const auto r = test::run_ryudo("run " + c.string() + " --out " + (d / "out").string() + " --threads 1 --t-end 0.05");
  INFO(r.output);
  REQUIRE(r.rc == 0);
  const std::string log = read_file(d / "out" / "tiny" / "run.log");
  CHECK(log.find("ground: not calibrated for the radius it runs at: sand") != std::string::npos);
  CHECK(test::summary(d / "out" / "tiny" / "summary.json")["ground_calibrated.sand"] == "false");
}

TEST_CASE("an entry holds for the fabric it was measured on: another stages.pack.placement, or none given (random), runs "
          "uncalibrated; a placement that is not one is refused", "[ground]") {
  const fs::path d = folder("ground_fabric");
  const fs::path c = tiny_case(d, "[ground]\nfile = \"ground.toml\"\n");
  // ground_text's entry says stratified, tiny.toml's default: calibrated
  write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 6.0e7\n"));
  const auto same = test::run_ryudo("info " + c.string());
  INFO(same.output);
  CHECK(same.output.find("sand at R̄ = 0.05 m: calibrated") != std::string::npos);
  // the case packs random: the stratified entry does not hold for it
  const auto other = test::run_ryudo("info " + c.string() + " --set stages.pack.placement=random");
  INFO(other.output);
  CHECK(other.output.find("sand at R̄ = 0.05 m: NOT calibrated") != std::string::npos);
  CHECK(other.output.find("stages.pack.placement = \"random\" (--set stages.pack.placement=random) but calibration[0] was measured "
                          "on the \"stratified\" fabric (calibration[0].pack_placement)") != std::string::npos);
  // an entry without the key was measured on the random start (every entry written before the key existed)
  std::string none = ground_text("kn_N_per_m = 6.0e7\n");
  none.erase(none.find("pack_placement = \"stratified\"\n"), std::string("pack_placement = \"stratified\"\n").size());
  write_file_atomic(d / "ground.toml", none);
  const auto absent = test::run_ryudo("info " + c.string());
  INFO(absent.output);
  CHECK(absent.output.find("sand at R̄ = 0.05 m: NOT calibrated") != std::string::npos);
  CHECK(absent.output.find("measured on the \"random\" fabric (calibration[0].pack_placement, absent: random)") != std::string::npos);
  CHECK(test::run_ryudo("info " + c.string() + " --set stages.pack.placement=random").output.find("sand at R̄ = 0.05 m: calibrated") !=
        std::string::npos);
  // the key round-trips through the writer
  const io::GroundFile g = io::parse_ground(ground_text("kn_N_per_m = 6.0e7\n"), "g.toml");
  REQUIRE(g.entries.at(0).pack_placement);
  CHECK(*g.entries[0].pack_placement == "stratified");
  const io::GroundFile back = io::parse_ground(io::ground_toml(g), "back.toml");
  REQUIRE(back.entries.at(0).pack_placement);
  CHECK(*back.entries[0].pack_placement == "stratified");
  CHECK_FALSE(io::parse_ground(none, "n.toml").entries.at(0).pack_placement);
  CHECK(io::ground_toml(io::parse_ground(none, "n.toml")).find("pack_placement") == std::string::npos);
  // not a placement
  std::string bad = ground_text("kn_N_per_m = 6.0e7\n");
  bad.replace(bad.find("\"stratified\""), 12, "\"regular\"");
  expect_refused("pack_placement = \"regular\"", bad,
                 {"calibration[0].pack_placement", "line " + std::to_string(line_of(bad, "pack_placement")), "\"regular\"",
                  "\"random\" or \"stratified\""});
}

TEST_CASE("a calibration that sets the case's own values changes nothing: the same outputs as the case without ground.file",
          "[ground]") {
  const fs::path d = folder("ground_same");
  write_file_atomic(d / "ground.toml", ground_text("kn_N_per_m = 5.0e7\nfriction_deg = 30.0\n"));
  const fs::path c = tiny_case(d, "[ground]\nfile = \"ground.toml\"\n");
  const auto a = test::run_ryudo("run " + c.string() + " --out " + (d / "a").string() + " --threads 1");
  const auto b = test::run_ryudo("run " + kTiny + " --out " + (d / "b").string() + " --threads 1");
  INFO(a.output << b.output);
  REQUIRE(a.rc == 0);
  REQUIRE(b.rc == 0);
  int files = 0;
  // compare_runs compares the summary key by key: only the ground keys may differ
  auto sa = test::summary(d / "a" / "tiny" / "summary.json"), sb = test::summary(d / "b" / "tiny" / "summary.json");
  CHECK(sa["ground_calibrated.sand"] == "true");
  for (auto* m : {&sa, &sb})
    for (const char* k : {"ground_file", "ground_file_sha256", "ground_calibrated.sand", "wall_time_s", "peak_rss_bytes"}) m->erase(k);
  CHECK(sa == sb);
  const fs::path ra = d / "a" / "tiny", rb = d / "b" / "tiny";
  for (const char* f : {"history.csv", "particles.pvd"}) CHECK(read_file(ra / f) == read_file(rb / f));
  for (auto& e : fs::directory_iterator(rb / "vtu")) {
    ++files;
    CHECK(read_file(e.path()) == read_file(ra / "vtu" / e.path().filename()));
  }
  CHECK(files > 2);
  // ground.file = "" (--set ground.file=) names none: the case without ground.file, summary and all
  const auto n = test::run_ryudo("run " + c.string() + " --out " + (d / "n").string() + " --threads 1 --set ground.file=");
  INFO(n.output);
  REQUIRE(n.rc == 0);
  auto sn = test::summary(d / "n" / "tiny" / "summary.json"), sb2 = test::summary(d / "b" / "tiny" / "summary.json");
  CHECK(sn["ground_file"] == "null");
  CHECK(sn["ground_calibrated.sand"] == "false");
  for (auto* m : {&sn, &sb2})
    for (const char* k : {"wall_time_s", "peak_rss_bytes"}) m->erase(k);
  CHECK(sn == sb2);
}

TEST_CASE("the example in docs/case-format.md is a ground file the reader accepts", "[ground]") {
  const std::string doc = read_file(test::source("docs/case-format.md"));
  const auto sec = doc.find("## The ground-calibration file");
  REQUIRE(sec != std::string::npos);
  const auto a = doc.find("```toml\n", sec), b = doc.find("```\n", a + 8);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  const io::GroundFile g = io::parse_ground(doc.substr(a + 8, b - a - 8), "docs/case-format.md");
  REQUIRE(g.entries.size() == 1);
  const auto& e = g.entries[0];
  CHECK(e.material == "No2_sand");
  CHECK(e.set.size() == 4);
  CHECK(*e.target_N_L == 20);
  CHECK(*e.N_L_censored == 1);
  CHECK(e.conditions.size() == 2);
  CHECK(e.seeds.size() == 10);
}

TEST_CASE("ground_toml writes what parse_ground reads back, value for value; put_calibration replaces by (material, radius)",
          "[ground]") {
  io::GroundFile g;
  g.case_file = "cases/x/case.toml";
  io::GroundCalibration e;
  e.material = "No2_sand";
  e.law = "iwan_sand";
  e.radius = 0.3;
  e.sigma_v = 134100.0;
  e.seeds = {1, 2, 3, 10};
  e.commit = "420921c-dirty";
  e.date = "2026-12-23T22:10:00Z";
  e.cpu_s = 5400.25;
  e.set = {{"contact_G_factor", 12.0600000000000005, 0}, {"alpha", 1.0 / 3.0, 0}, {"kn_N_per_m", 6.0e7, 0}, {"gamma_tv", 1e-5, 0}};
  e.target_G = 5.88e7;
  e.target_tau = 54321.123456789;
  e.target_R_L20 = 0.21;
  e.target_N_L = 20;
  e.G_mean = 5.71e7;
  e.G_se = 1.1e6;
  e.tau_mean = 5.3e4;
  e.tau_se = 800;
  e.N_L_mean = 19.6;
  e.N_L_se = 1.4;
  e.N_L_censored = 1;
  e.N_L_estimate = "lognormal_mle";
  e.N_L_cap = 150;
  e.N_L_sigma_ln = 0.9071234567890123;
  e.N_L_liquefied_mean = 1.0 / 7.0;
  e.N_L_lower_bound = 31.25;
  e.N_L_median = 22.5;
  e.N_L_sd_ln = 0.691;
  e.N_L_ppcc = 0.987654321;
  e.N_L_weibull_mean = 20.123456789012345;
  e.N_L_weibull_ppcc = 0.9531;
  io::GroundCalibration::Condition c1;
  c1.key = "porosity";
  c1.nums = {0.16};
  io::GroundCalibration::Condition c2;
  c2.key = "radius_range";
  c2.nums = {0.833, 1.167};
  io::GroundCalibration::Condition c3;
  c3.key = "m_v";
  c3.str = "bulk";
  e.conditions = {c1, c2, c3};
  io::put_calibration(g, e);
  io::GroundCalibration clay = e;
  clay.material = "clay";
  clay.law = "iwan_clay";
  clay.set = {{"contact_G_factor", 3.25, 0}, {"tan_phi_max", 0.7, 0}, {"kn_N_per_m", 8.0e7, 0}};  // no pore-pressure keys
  clay.target_R_L20.reset();
  clay.target_N_L.reset();
  clay.N_L_mean.reset();
  clay.N_L_se.reset();
  clay.N_L_censored.reset();
  clay.N_L_estimate.reset();
  for (auto* v : {&clay.N_L_cap, &clay.N_L_sigma_ln, &clay.N_L_liquefied_mean, &clay.N_L_lower_bound, &clay.N_L_median, &clay.N_L_sd_ln,
                  &clay.N_L_ppcc, &clay.N_L_weibull_mean, &clay.N_L_weibull_ppcc})
    v->reset();
  clay.conditions.clear();
  io::put_calibration(g, clay);
  const std::string text = io::ground_toml(g);
  INFO(text);
  const io::GroundFile r = io::parse_ground(text, "written.toml");
  REQUIRE(r.entries.size() == 2);
  CHECK(r.case_file == g.case_file);
  for (size_t k = 0; k < 2; ++k) {
    const auto &a = g.entries[k], &b = r.entries[k];
    CHECK(b.where == a.where);
    CHECK(b.material == a.material);
    CHECK(b.law == a.law);
    CHECK(b.radius == a.radius);
    CHECK(b.sigma_v == a.sigma_v);
    CHECK(b.seeds == a.seeds);
    CHECK(b.commit == a.commit);
    CHECK(b.date == a.date);
    CHECK(b.cpu_s == a.cpu_s);
    REQUIRE(b.set.size() == a.set.size());
    for (size_t i = 0; i < a.set.size(); ++i) {
      CHECK(b.set[i].key == a.set[i].key);
      CHECK(b.set[i].value == a.set[i].value);  // bit for bit: 1/3 and 12.06 included
    }
    CHECK(b.target_G == a.target_G);
    CHECK(b.target_tau == a.target_tau);
    CHECK(b.target_R_L20 == a.target_R_L20);
    CHECK(b.target_N_L == a.target_N_L);
    CHECK(b.G_mean == a.G_mean);
    CHECK(b.G_se == a.G_se);
    CHECK(b.tau_mean == a.tau_mean);
    CHECK(b.tau_se == a.tau_se);
    CHECK(b.N_L_mean == a.N_L_mean);
    CHECK(b.N_L_se == a.N_L_se);
    CHECK(b.N_L_censored == a.N_L_censored);
    CHECK(b.N_L_estimate == a.N_L_estimate);
    CHECK(b.N_L_cap == a.N_L_cap);
    CHECK(b.N_L_sigma_ln == a.N_L_sigma_ln);
    CHECK(b.N_L_liquefied_mean == a.N_L_liquefied_mean);
    CHECK(b.N_L_lower_bound == a.N_L_lower_bound);
    CHECK(b.N_L_median == a.N_L_median);
    CHECK(b.N_L_sd_ln == a.N_L_sd_ln);
    CHECK(b.N_L_ppcc == a.N_L_ppcc);
    CHECK(b.N_L_weibull_mean == a.N_L_weibull_mean);
    CHECK(b.N_L_weibull_ppcc == a.N_L_weibull_ppcc);
    REQUIRE(b.conditions.size() == a.conditions.size());
    for (size_t i = 0; i < a.conditions.size(); ++i) {
      CHECK(b.conditions[i].key == a.conditions[i].key);
      CHECK(b.conditions[i].nums == a.conditions[i].nums);
      CHECK(b.conditions[i].str == a.conditions[i].str);
    }
  }
  // another run of the same (material, radius) replaces its entry; another radius is one more
  io::GroundCalibration again = e;
  again.set = {{"alpha", 0.9, 0}};
  io::put_calibration(g, again);
  REQUIRE(g.entries.size() == 2);
  CHECK(g.entries[0].set.size() == 1);
  CHECK(g.entries[0].where == "calibration[0]");
  again.radius = 0.15;
  io::put_calibration(g, again);
  REQUIRE(g.entries.size() == 3);
  CHECK(g.entries[2].where == "calibration[2]");
  CHECK(io::parse_ground(io::ground_toml(g), "w.toml").entries.size() == 3);
  // a string that needs escaping
  g.entries[0].commit = "a\"b\\c";
  CHECK(io::parse_ground(io::ground_toml(g), "w.toml").entries[0].commit == "a\"b\\c");
}

TEST_CASE("no message or doc says ryudo calibrate --case writes the ground file while calibrate has no --case", "[ground]") {
  const auto help = test::run_ryudo("calibrate --help");
  REQUIRE(help.rc == 0);
  if (help.output.find("--case") != std::string::npos) return;  // it exists: the texts may say so
  const std::string claim = "by `ryudo calibrate --case`";
  CHECK(io::schema_markdown().find("written " + claim) == std::string::npos);
  const std::string doc = read_file(test::source("docs/case-format.md"));
  CHECK(doc.find("`ryudo calibrate --case` writes it") == std::string::npos);
  // the refusals' "expected" texts
  const fs::path d = folder("ground_texts");
  const fs::path c = tiny_case(d, "[ground]\nrequired = true\n");
  const auto r = test::run_ryudo("info " + c.string());
  CHECK(r.rc == 2);
  CHECK(r.output.find("calibrate --case") == std::string::npos);
}

TEST_CASE("an entry that did not calibrate what the layer asks, or did not reach its targets, runs its material uncalibrated",
          "[ground]") {  // calib's request 00:58
  const fs::path d = folder("ground_unreached");
  const fs::path c = tiny_case(d, "[ground]\nfile = \"ground.toml\"\n");
  const std::string at6 = " --set materials.sand.radius_m=0.06";
  const std::string base = ground_text("kn_N_per_m = 6.0e7\n", 0.06);
  write_file_atomic(d / "ground.toml", base);
  REQUIRE(test::run_ryudo("info " + c.string() + at6).output.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  // the case gives R_L20, the entry has no liquefaction target: α is not calibrated
  const auto rl = test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.R_L20=0.21");
  INFO(rl.output);
  CHECK(rl.output.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(rl.output.find("materials.sand.R_L20 = 0.21 (--set materials.sand.R_L20=0.21) but calibration[0] has no liquefaction "
                       "target (calibration[0].target.R_L20, N_L)") != std::string::npos);
  // achieved G 25 % under its target (tolerance 10 %); τ_max 8.3 % under it passes
  auto with = [&](const std::string& from, const std::string& to) {
    std::string t = base;
    t.replace(t.find(from), from.size(), to);
    return t;
  };
  write_file_atomic(d / "ground.toml", with("[calibration.achieved]\nG_Pa = 1.9e7", "[calibration.achieved]\nG_Pa = 1.5e7"));
  const auto g = test::run_ryudo("info " + c.string() + at6);
  INFO(g.output);
  CHECK(g.output.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(g.output.find("calibration[0].achieved.G_Pa = 15000000 misses its target 20000000 by -25.0 % (more than 10 %)") !=
        std::string::npos);
  write_file_atomic(d / "ground.toml", with("tau_max_Pa = 2.9e4", "tau_max_Pa = 2.75e4"));
  CHECK(test::run_ryudo("info " + c.string() + at6).output.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  write_file_atomic(d / "ground.toml", with("tau_max_Pa = 2.9e4", "tau_max_Pa = 3.4e4"));
  CHECK(test::run_ryudo("info " + c.string() + at6).output.find("calibration[0].achieved.tau_max_Pa = 34000 misses its target "
                                                                "30000 by +13.3 % (more than 10 %)") != std::string::npos);
  // a liquefaction target (calib's request 06:25): N_L 19.5 of 20 passes (2 cycles), 23 does not, nor a censored seed
  const std::string liq = with("tau_max_Pa = 3.0e4\n\n[calibration.achieved]", "tau_max_Pa = 3.0e4\nR_L20 = 0.2\nN_L = 20\n\n[calibration.achieved]");
  const auto nl = [&](const std::string& mean, int censored) {
    write_file_atomic(d / "ground.toml", liq + "N_L = " + mean + "\nN_L_se = 1.5\nN_L_censored = " + std::to_string(censored) + "\n");
    return test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.R_L20=0.2").output;
  };
  const std::string ok = nl("19.5", 0), high = nl("23", 0), low = nl("17.9", 0), cens = nl("19.5", 2);
  INFO(ok << high << low << cens);
  CHECK(ok.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  CHECK(high.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(high.find("calibration[0].achieved.N_L = 23 misses its target 20 by +3.00 cycles (more than 2)") != std::string::npos);
  CHECK(low.find("calibration[0].achieved.N_L = 17.9 misses its target 20 by -2.10 cycles (more than 2)") != std::string::npos);
  CHECK(cens.find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
  CHECK(cens.find("calibration[0].achieved.N_L_censored = 2: seed(s) that did not liquefy") != std::string::npos);
  // N_L as the log-normal estimate with censored seeds (session 16's decision 1): at most 10 % of N_L's seeds censored, se ≤ 2,
  // at least 40 seeds
  const auto ln = [&](int censored, const std::string& se, int seeds) {
    std::string ns;
    for (int i = 1; i <= seeds; ++i) ns += (i > 1 ? ", " : "") + std::to_string(i);
    write_file_atomic(d / "ground.toml", liq + "N_L = 19.5\nN_L_se = " + se + "\nN_L_censored = " + std::to_string(censored) +
                                             "\nN_L_seeds = [" + ns + "]\nN_L_estimate = \"lognormal_mle\"\nN_L_cap = 150\nN_L_sigma_ln = 0.9\n"
                                             "N_L_liquefied_mean = 16.2\nN_L_lower_bound = 30.1\nN_L_median = 14\nN_L_sd_ln = 0.85\nN_L_ppcc = 0.99\n");
    return test::run_ryudo("info " + c.string() + at6 + " --set materials.sand.R_L20=0.2").output;
  };
  const std::string l_ok = ln(4, "1.5", 40), l_cens = ln(5, "1.5", 40), l_se = ln(0, "2.5", 40), l_few = ln(0, "1.5", 30);
  INFO(l_ok << l_cens << l_se << l_few);
  CHECK(l_ok.find("sand at R̄ = 0.06 m: calibrated") != std::string::npos);
  CHECK(l_cens.find("calibration[0].achieved.N_L_censored = 5 of 40 seeds (more than 10 %)") != std::string::npos);
  CHECK(l_se.find("calibration[0].achieved.N_L_se = 2.5 (more than 2 cycles)") != std::string::npos);
  CHECK(l_few.find("calibration[0]: N_L on 30 seeds (the log-normal estimate needs at least 40)") != std::string::npos);
  for (const auto* t : {&l_cens, &l_se, &l_few}) CHECK(t->find("sand at R̄ = 0.06 m: NOT calibrated") != std::string::npos);
}
