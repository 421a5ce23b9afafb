// Bad sweep files are refused before any run (exit 2), naming the file, the key with its line, and what
// was expected; nothing is written.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <string>

#include "tests/test_util.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {

const std::string kTiny = test::source("tests/coupling/tiny.toml").string();

struct Bad {
  const char* what;
  std::string text;
  std::vector<std::string> expect;  // substrings of the message
};

std::string head(const std::string& extra_sweep = "") {
  return "schema = 1\n[sweep]\nname = \"bad\"\ncases = [\"" + kTiny + "\"]\n" + extra_sweep;
}

}  // namespace

TEST_CASE("bad sweep files exit 2 naming the file, the key and what was expected", "[sweep]") {
  const fs::path dir = "test_out/sweep_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string box = test::source("tests/report/box/case.toml").string();
  const std::vector<Bad> cases = {
      {"unknown key in [sweep]", head("seeds = [1, 2]\nnmae = \"x\"\n"), {"sweep.nmae (line 6)", "unknown key", "expected one of: name, cases"}},
      {"unknown table", head() + "[axis.amp]\nkey = \"motion.amplitude_m_per_s2\"\nvalues = [1.0]\n",
       {"axis (line 5)", "unknown key", "expected one of: schema, sweep, axes"}},
      {"unknown key in an axis", head() + "[axes.amp]\nkey = \"motion.amplitude_m_per_s2\"\nvalue = [1.0]\n",
       {"axes.amp.value (line 7)", "unknown key", "values"}},
      {"empty axis", head() + "[axes.amp]\nkey = \"motion.amplitude_m_per_s2\"\nvalues = []\n",
       {"axes.amp.values (line 7)", "empty axis", "expected at least one value"}},
      {"empty variants", head() + "[axes.input]\nvariants = []\n", {"axes.input.variants (line 6)", "empty axis", "expected at least one variant"}},
      {"a seed axis with repeats", head("seeds = [1, 2, 1]\n"), {"sweep.seeds (line 5)", "seed 1 appears twice", "expected distinct seeds"}},
      {"an empty seed axis", head("seeds = []\n"), {"sweep.seeds (line 5)", "empty array", "expected at least one packing seed"}},
      {"a settle key on a branched axis",
       head("seeds = [1, 2]\n") + "[axes.fr]\nkey = \"materials.sand.friction_deg\"\nvalues = [25.0, 30.0]\nbranch = true\n",
       {"axes.fr.key (line 7)", "'materials.sand.friction_deg' decides the settled state", "expected on an axis with branch = true only keys `ryudo run --from` may change"}},
      {"a settle key in a branched variant",
       head() + "[axes.v]\nbranch = true\nvariants = [{ label = \"a\", set = [\"motion.amplitude_m_per_s2=1\"] },\n"
                "  { label = \"b\", set = [\"geometry.width_m=4\"] }]\n",
       {"axes.v.variants[1].set", "'geometry.width_m' decides the settled state", "ryudo run --from"}},
      {"another case on a branched axis",
       head() + "[axes.v]\nbranch = true\nvariants = [{ label = \"a\", set = [\"motion.amplitude_m_per_s2=1\"] },\n"
                "  { label = \"b\", case = \"" + box + "\" }]\n",
       {"axes.v.branch", "which decides the settled state", "expected rows along an axis with branch = true"}},
      {"a value the case refuses", head() + "[axes.amp]\nkey = \"motion.amplitude_m_per_s2\"\nvalues = [1.0, \"strong\"]\n",
       {"axes.amp", "row 1", "motion.amplitude_m_per_s2", "expected"}},
      {"a key the case does not have", head() + "[axes.amp]\nkey = \"motion.amplitude\"\nvalues = [1.0]\n",
       {"axes.amp", "motion.amplitude", "unknown key"}},
      {"run.seed set by hand", head("set = [\"run.seed=4\"]\n"), {"sweep.set (line 5)", "run.seed", "sweep.seeds"}},
      {"a missing case file", "schema = 1\n[sweep]\nname = \"bad\"\ncases = [\"no/such/case.toml\"]\n",
       {"sweep.cases (line 4)", "does not exist", "expected an existing case file"}},
      {"no schema", "[sweep]\nname = \"bad\"\ncases = [\"" + kTiny + "\"]\n", {"schema", "missing required key", "schema = 1"}},
      {"a bad name", "schema = 1\n[sweep]\nname = \"a b\"\ncases = [\"" + kTiny + "\"]\n", {"sweep.name (line 3)", "expected letters"}},
      {"two labels the same", head() + "[axes.amp]\nkey = \"motion.amplitude_m_per_s2\"\nvalues = [1.0, 2.0]\nlabels = [\"x\", \"x\"]\n",
       {"axes.amp.labels (line 8)", "appears twice", "distinct labels"}},
      {"not TOML", "schema = 1\n[sweep\n", {"line 2", "valid TOML"}},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path f = dir / ("bad" + std::to_string(k++) + ".toml");
    std::ofstream(f) << c.text;
    // every file through `plan`; the first three through the other subcommands too (the same reader)
    for (const char* sub : {"plan", "run", "status", "slurm"}) {
      if (k > 3 && std::string(sub) != "plan") continue;
      auto r = test::run_ryudo(std::string("sweep ") + sub + " " + f.string() + " --out " + (dir / "out").string());
      INFO(c.what << " (" << sub << "):\n" << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find(f.string()) != std::string::npos);
      for (const auto& e : c.expect) CHECK(r.output.find(e) != std::string::npos);
    }
    // nothing written
    CHECK(!fs::exists(dir / "out"));
  }
  // the Slurm scripts take the output folder on #SBATCH lines: whitespace there is refused before anything is written
  {
    const fs::path f = dir / "ok.toml";
    std::ofstream(f) << head();
    auto r = test::run_ryudo("sweep slurm " + f.string() + " --out \"" + (dir / "with space").string() + "\"");
    INFO(r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("--out: the output folder") != std::string::npos);
    CHECK(!fs::exists(dir / "with space"));
  }
  // a row whose case make_plan refuses (walls the discs cannot resolve): plan, run and slurm exit 2 naming the sweep file
  // and the row, then the case file and the key, before anything is written (plan wrote its manifest first before)
  {
    const fs::path f = dir / "bad_row.toml";
    std::ofstream(f) << "schema = 1\n[sweep]\nname = \"badrow\"\ncases = [\"" + test::source("tests/sweep/improve_tiny.toml").string() +
                            "\"]\n[axes.layout]\nbranch = true\nvariants = [{ label = \"whole\", set = [] },\n"
                            "  { label = \"thin\", set = [\"modifiers.dmm.area_ratio=0.5\", 'modifiers.dmm.pattern=\"walls\"', "
                            "\"modifiers.dmm.wall_width_m=0.05\"] }]\n";
    for (const char* sub : {"plan", "run", "slurm"}) {
      auto r = test::run_ryudo(std::string("sweep ") + sub + " " + f.string() + " --out " + (dir / "out_row").string());
      INFO(sub << ":\n" << r.output);
      CHECK(r.rc == 2);
      CHECK(r.output.find(f.string() + ": row 1 (improve_tiny-thin)") != std::string::npos);
      CHECK(r.output.find("improve_tiny.toml: modifiers.dmm.wall_width_m") != std::string::npos);
      CHECK(r.output.find("narrower than two disc diameters") != std::string::npos);
      CHECK(!fs::exists(dir / "out_row"));
    }
  }
  std::printf("bad sweep files: %d refused with exit 2 by plan (3 of them by run, status, slurm too)\n", k);
}
