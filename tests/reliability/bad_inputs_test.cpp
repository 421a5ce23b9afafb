// Hostile inputs kept as regression tests: every input a fuzz run found crashing
// (tests/bad_inputs/fuzz/<target>/, copied there by scripts/fuzz) goes through the same entry point
// as its fuzz target and must come out as ryudo::InputError or a clean parse; the hand-made bad
// checkpoints (tests/bad_inputs/checkpoints/, EXPECT) are refused by `ryudo resume` with exit 2
// and the expected message.
#include <catch2/catch.hpp>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "coupling/extension.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "io/checkpoint.hpp"
#include "io/geometry.hpp"
#include "io/motion.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {

// The piles extension of the reduced pile case (tests/fuzz/fuzz_checkpoint.cpp reads into it).
void load_piles(const std::string& bytes) {
  struct PileCase {
    io::CaseFile cs = io::CaseFile::load(test::source("tests/reliability/pile_resume.toml"));
    coupling::Plan plan = coupling::make_plan(cs);
    std::vector<std::unique_ptr<coupling::RunExtension>> ext = coupling::make_extensions(plan);
    coupling::Built b;
  };
  static PileCase* pc = new PileCase;
  pc->ext.at(0)->load_state(pc->b, pc->plan, bytes);
}

// The fuzz targets' bodies (tests/fuzz/fuzz_*.cpp), returning "" or the InputError message.
std::string feed(const std::string& target, const std::string& in) {
  try {
    if (target == "case") {
      auto cs = io::CaseFile::parse(in, "/nonexistent/fuzz/case.toml");
      (void)cs.resolved_toml();
    } else if (target == "geometry") {
      (void)io::build_geometry(io::parse_geo(in, "fuzz.geo"), "fuzz.geo");
    } else if (target == "motion") {
      if (in.empty()) return "";
      static const char* kFormats[] = {"auto", "at2", "eqsig", "deepsoil", "csv"};
      (void)io::parse_motion(in.substr(1), "fuzz.dat", kFormats[static_cast<unsigned char>(in[0]) % 5]);
    } else if (target == "checkpoint") {
      if (in.empty()) return "";
      const std::string b = in.substr(1);
      if (in[0] & 1) {
        auto cp = io::parse_checkpoint(b, "fuzz.bin", dem::Model::state_signature());
        if (cp.sections.count("model")) dem::Model().read_state(cp.sections.at("model"), "fuzz.bin");
        if (cp.sections.count("ext.piles")) load_piles(cp.sections.at("ext.piles"));
      } else if (in[0] & 2) {
        load_piles(b);
      } else {
        dem::Model m;
        m.read_state(b, "fuzz.bin");
      }
    }
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("inputs found by fuzzing are refused cleanly (InputError), never crash", "[reliability][fuzz]") {
  int n = 0, m = 0;
  for (const char* t : {"case", "motion", "checkpoint", "geometry"}) {
    // the crashing inputs, then the minimised corpus kept in the repository (scripts/fuzz writes both)
    for (const std::string dir : {"tests/bad_inputs/fuzz/", "tests/fuzz/corpus/"}) {
      const fs::path d = test::source(dir + t);
      if (!fs::exists(d)) continue;
      for (auto& e : fs::directory_iterator(d)) {
        if (!e.is_regular_file() || e.path().filename().string()[0] == '.') continue;
        INFO(e.path().string());
        CHECK_NOTHROW(feed(t, read_file(e.path())));
        ++(dir == "tests/fuzz/corpus/" ? m : n);
      }
    }
  }
  std::printf("fuzz regression inputs replayed: %d, corpus inputs replayed: %d\n", n, m);
  // the entry points themselves refuse simple garbage with InputError
  CHECK(!feed("checkpoint", std::string("\x00garbage", 8)).empty());
  CHECK(!feed("checkpoint", std::string("\x01garbage", 8)).empty());
  CHECK(!feed("checkpoint", std::string("\x02garbage", 8)).empty());
  CHECK(!feed("motion", std::string("\x01not a motion", 13)).empty());
  CHECK(!feed("case", "schema = [").empty());
}

TEST_CASE("hand-made bad checkpoints: ryudo resume exits 2 with a message naming the problem", "[reliability][fuzz]") {
  std::ifstream ex(test::source("tests/bad_inputs/checkpoints/EXPECT"));
  std::string line;
  int tried = 0, ok = 0;
  while (std::getline(ex, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string file, rest;
    ls >> file;
    std::getline(ls, rest);
    rest.erase(0, rest.find_first_not_of(' '));
    const auto path = test::source("tests/bad_inputs/checkpoints/" + file).string();
    auto r = test::run_ryudo("resume " + path);
    INFO(file << ": " << r.output);
    ++tried;
    CHECK(r.rc == 2);
    CHECK(r.output.find(rest) != std::string::npos);
    CHECK(r.output.find(file) != std::string::npos);
    ok += r.rc == 2 && r.output.find(rest) != std::string::npos;
  }
  std::printf("bad checkpoints: %d tried, %d refused with the expected message\n", tried, ok);
  CHECK(tried >= 7);
  CHECK(ok == tried);
}

TEST_CASE("the piles state of a real checkpoint reads back; cut or altered, it is refused (InputError), never crashes",
          "[reliability][fuzz]") {
  // any real pile state will do: a short, loosely settled run (it also runs under the sanitizers)
  auto run = test::run_ryudo("run " + test::source("tests/reliability/pile_resume.toml").string() +
                             " --out test_out/piles_state --set stages.settle.tolerance=1e-2 --set stages.load.tolerance=1e-2"
                             " --set stages.shake.duration_s=0.05");
  INFO(run.output);
  REQUIRE(run.rc == 0);
  const auto cp = io::read_checkpoint("test_out/piles_state/pile_resume/checkpoint_shake.bin");
  REQUIRE(cp.sections.count("ext.piles"));
  const std::string whole = "\x02" + cp.sections.at("ext.piles");  // first byte 0x02: the piles state (fuzz_checkpoint)
  CHECK(feed("checkpoint", whole).empty());
  int refused = 0, tried = 0;
  for (size_t cut : {size_t{1}, size_t{9}, whole.size() / 3, whole.size() / 2, whole.size() - 1}) {
    ++tried;
    refused += !feed("checkpoint", whole.substr(0, cut)).empty();
  }
  std::string longer = whole + "x";
  ++tried;
  refused += feed("checkpoint", longer).find("trailing bytes") != std::string::npos;
  std::printf("piles state: %d cut or lengthened copies tried, %d refused\n", tried, refused);
  CHECK(refused == tried);
}

TEST_CASE("a case whose estimated memory exceeds the machine's is refused up front by info and run, with the estimate",
          "[reliability][memory]") {
  const auto huge = test::source("tests/bad_inputs/cases/huge_count.toml").string();
  for (const std::string cmd : {"info " + huge, "run " + huge + " --out test_out/huge_memory"}) {
    auto r = test::run_ryudo(cmd);
    INFO(cmd << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("the case needs about") != std::string::npos);
    CHECK(r.output.find("GiB, more than 80 % of this machine's") != std::string::npos);
  }
  CHECK(!fs::exists("test_out/huge_memory/demo"));  // refused before anything is written
}

TEST_CASE("a .geo that would run a command or write a file is refused by info, schema --check and run; nothing runs",
          "[reliability][geometry]") {
  const auto dir = test::source("tests/bad_inputs/cases");
  fs::remove("owned_by_geo.txt");
  for (const std::string c : {"geo_systemcall", "geo_printf", "geo_include", "geo_option"}) {
    const std::string cs = (dir / (c + ".toml")).string();
    for (const std::string cmd : {"info " + cs, "schema --check " + cs, "run " + cs + " --out test_out/geo_hostile_run"}) {
      auto r = test::run_ryudo(cmd);
      INFO(cmd << "\n" << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find("is not in the geometry subset ryudo reads") != std::string::npos);
      CHECK(!fs::exists("owned_by_geo.txt"));
    }
  }
  CHECK(!fs::exists("test_out/geo_hostile_run"));
}

TEST_CASE("checks before any work: a bad case run with `ryudo run` exits 2 and writes nothing", "[reliability][bad_inputs]") {
  const auto dir = test::source("tests/bad_inputs/cases");
  int n = 0;
  for (const std::string c : {"run_name_escape", "run_name_dot", "crest_outside", "dt_zero", "dt_tiny", "vtu_interval_tiny",
                              "iwan_missing_G", "same_group", "settle_t_max_zero", "modifier_unknown_pile", "pile_I_zero",
                              "unit_slip_G_kPa", "motion_window_tiny", "geo_zero_area", "regions_overlap", "floating_layer"}) {
    const fs::path out = fs::absolute("test_out/before_work") / c;
    fs::remove_all(out);
    auto r = test::run_ryudo("run " + (dir / (c + ".toml")).string() + " --out " + out.string());
    INFO(c << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find(c + ".toml") != std::string::npos);
    CHECK(!fs::exists(out));  // nothing written: no run folder, no checkpoint, no snapshot
    CHECK(!fs::exists(fs::absolute("test_out/x")));
    ++n;
  }
  std::printf("bad cases run: %d, each exit 2 before any output\n", n);
}

TEST_CASE("a case file that is a FIFO, a device or a folder without case.toml is refused without hanging",
          "[reliability][bad_inputs]") {
  const fs::path dir = fs::absolute("test_out/case_files");
  fs::remove_all(dir);
  fs::create_directories(dir / "empty_folder");
  const fs::path fifo = dir / "case.toml";
  REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
  for (const auto& [f, expect] : std::vector<std::pair<std::string, std::string>>{
           {fifo.string(), "is not a regular file (a FIFO)"},
           {"/dev/zero", "is not a regular file (a device)"},
           {(dir / "empty_folder").string(), "is a folder without case.toml"}}) {
    for (const std::string cmd : {"info ", "schema --check ", "run "}) {
      auto r = test::run_ryudo(cmd + f + (cmd == "run " ? " --out " + (dir / "out").string() : std::string()));
      INFO(cmd << f << "\n" << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find(f + ": " + expect) != std::string::npos);
    }
  }
  CHECK(!fs::exists(dir / "out"));
  // the same for a checkpoint given to resume (reading a FIFO or /dev/zero never ended)
  const fs::path cfifo = dir / "checkpoint_shake.bin";
  REQUIRE(::mkfifo(cfifo.c_str(), 0600) == 0);
  for (const auto& [f, expect] : std::vector<std::pair<std::string, std::string>>{
           {cfifo.string(), "is not a regular file (a FIFO)"},
           {"/dev/zero", "is not a regular file (a device)"},
           {(dir / "empty_folder").string(), "is a folder"}}) {
    auto r = test::run_ryudo("resume " + f);
    INFO("resume " << f << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find(f + ": " + expect) != std::string::npos);
  }
}

TEST_CASE("motion.polarity = 0 is refused up front for a sine as for a record (a sine ran with zero amplitude)",
          "[reliability][motion]") {
  const auto tiny = test::source("tests/coupling/tiny.toml").string();
  for (const std::string cmd : {"info " + tiny, "run " + tiny + " --out test_out/polarity0"}) {
    auto r = test::run_ryudo(cmd + " --set motion.polarity=0");
    INFO(cmd << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("motion.polarity (--set motion.polarity=0): found 0; expected +1 or -1") != std::string::npos);
  }
  CHECK(!fs::exists("test_out/polarity0"));  // refused before anything is written
}

TEST_CASE("refused by info and by run before its folder exists: periodic_x on a gmsh case, a bond strength of 0",
          "[reliability]") {
  // both were found only while the model was built (periodic_x: after resolved.toml, run.log and vtu/ were written;
  // the strength: at the end of settling)
  const auto gmsh = test::source("tests/slip/dike_case.toml").string();
  const auto demo = test::source("cases/demo/case.toml").string();
  const std::vector<std::pair<std::string, std::string>> bad = {
      {gmsh + " --set geometry.periodic_x=true", "geometry.periodic_x (--set geometry.periodic_x=true): true; expected false for a gmsh geometry"},
      {demo + " --set materials.sand.law=bonded --set materials.sand.bond_tensile_Pa=0",
       "materials.sand.bond_tensile_Pa (--set materials.sand.bond_tensile_Pa=0): 0; expected a tensile strength > 0 Pa"},
      {demo + " --set materials.sand.law=bonded --set materials.sand.bond_shear_Pa=0",
       "materials.sand.bond_shear_Pa (--set materials.sand.bond_shear_Pa=0): 0; expected a shear strength > 0 Pa"}};
  for (const auto& [args, msg] : bad)
    for (const std::string cmd : {"info " + args, "run " + args + " --out test_out/refused_early"}) {
      auto r = test::run_ryudo(cmd);
      INFO(cmd << "\n" << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find(msg) != std::string::npos);
    }
  CHECK(!fs::exists("test_out/refused_early"));
}
