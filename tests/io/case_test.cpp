#include <catch2/catch.hpp>

#include <fstream>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/case.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("every malformed case file exits 2 with a message naming the file and the key") {
  const auto dir = test::source("tests/bad_inputs/cases");
  std::ifstream in(dir / "EXPECT");
  std::string line;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    const auto tab = line.find('\t');
    REQUIRE(tab != std::string::npos);
    const std::string file = line.substr(0, tab), expect = line.substr(tab + 1);
    const auto r = test::run_ryudo("info \"" + (dir / file).string() + "\"");
    INFO(file << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find(file) != std::string::npos);
    CHECK(r.output.find(expect) != std::string::npos);
    CHECK(r.output.find("terminate") == std::string::npos);
    ++n;
  }
  CHECK(n >= 25);
}

TEST_CASE("the demo case and a two-layer gmsh case are valid") {
  auto r = test::run_ryudo("info " + test::source("cases/demo/case.toml").string());
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK(r.output.find("dt/dt_crit = 0.200") != std::string::npos);
  r = test::run_ryudo("info " + test::source("tests/io/two_layer_ok.toml").string());
  INFO(r.output);
  CHECK(r.rc == 0);
  CHECK(r.output.find("2 region(s)") != std::string::npos);
}

TEST_CASE("an error in a --set value cites the --set argument, not line 1 of the case") {
  const auto demo = test::source("cases/demo/case.toml").string();
  for (const std::string set : {"run.dt_s=0", "run.name=../x", "outputs.vtu_interval_s=1e-9", "materials.sand.friction_deg=95",
                                "geometry.water_table=[[0.0,1.0],[nan,1.0]]"}) {
    const auto r = test::run_ryudo("info " + demo + " --set " + set);
    INFO(set << "\n" << r.output);
    CHECK(r.rc == 2);
    CHECK(r.output.find("(--set " + set + ")") != std::string::npos);
    CHECK(r.output.find("(line 1)") == std::string::npos);
  }
}

TEST_CASE("--set overrides are validated and echoed in the resolved case") {
  const auto demo = test::source("cases/demo/case.toml");
  auto c = io::CaseFile::load(demo, {"motion.amplitude_m_per_s2=3.5", "run.name=other"});
  CHECK(c.num("motion.amplitude_m_per_s2") == 3.5);
  CHECK(c.name() == "other");
  const std::string res = c.resolved_toml();
  CHECK(res.find("# override: --set motion.amplitude_m_per_s2=3.5") != std::string::npos);
  CHECK(res.find("amplitude_m_per_s2 = 3.5") != std::string::npos);
  CHECK(res.find("dt_safety = 0.2") != std::string::npos);  // a default filled in
  CHECK_THROWS_AS(io::CaseFile::load(demo, {"motion.amplitude=3"}), InputError);
  CHECK_THROWS_AS(io::CaseFile::load(demo, {"run.seed=-4"}), InputError);
  CHECK_THROWS_AS(io::CaseFile::load(demo, {"novalue"}), InputError);
  // the resolved case is itself a valid case with the same values
  auto c2 = io::CaseFile::parse(res, "resolved.toml");
  CHECK(c2.num("motion.amplitude_m_per_s2") == 3.5);
  CHECK(c2.num("stages.settle.local_damping") == c.num("stages.settle.local_damping"));
}

static std::string sample_value(const io::KeySpec& k) {
  switch (k.type) {
    case io::KeyType::String: return k.choices.empty() ? "\"x\"" : "\"" + k.choices.front() + "\"";
    case io::KeyType::Int: return std::to_string(static_cast<long long>(k.min > -1e299 ? k.min : 0));
    case io::KeyType::Float: {
      double lo = std::max(k.min, k.plaus_min), hi = std::min(k.max, k.plaus_max);
      if (hi > 1e299) hi = lo + 1;
      std::ostringstream s;
      s.precision(17);
      s << (lo + hi) / 2;
      std::string v = s.str();
      return v.find_first_of(".e") == std::string::npos ? v + ".0" : v;
    }
    case io::KeyType::Bool: return "true";
    case io::KeyType::FloatArray: return "[0.9, 1.1]";
    case io::KeyType::PointArray: return "[[0.0, 1.0], [1.0, 1.0]]";
    case io::KeyType::StringArray: return "[\"a\"]";
    case io::KeyType::Table: return "{}";
  }
  return "";
}

TEST_CASE("every key of the schema is accepted with a valid value, and a misspelt one is refused") {
  const std::string base = R"(schema = 1
[geometry]
kind = "box"
width_m = 10.0
height_m = 2.0
[materials.m]
group = "box"
unit_weight_N_per_m3 = 19000.0
radius_m = 0.2
kn_N_per_m = 2e8
)";
  int accepted = 0, cross = 0;
  for (const auto& k : io::case_schema()) {
    std::string path = k.path;
    for (size_t p; (p = path.find('*')) != std::string::npos;) path.replace(p, 1, "m");
    const auto dot = path.rfind('.');
    const std::string table = dot == std::string::npos ? "" : path.substr(0, dot);
    const std::string leaf = path.substr(dot == std::string::npos ? 0 : dot + 1);
    if (path == "schema" || path == "geometry.kind") continue;
    // strip the key from the base if it is there, then set it in its own table section
    std::string text = base;
    std::string body = "[" + table + "]\n" + leaf + " = " + sample_value(k) + "\n";
    // required siblings of a user-named table (piles.NAME, modifiers.NAME)
    if (table.rfind("piles.", 0) == 0 || table.rfind("modifiers.", 0) == 0)
      for (const auto& o : io::case_schema()) {
        std::string op = o.path;
        for (size_t q; (q = op.find('*')) != std::string::npos;) op.replace(q, 1, "m");
        if (o.required && op != path && op.rfind(table + ".", 0) == 0)
          body += op.substr(table.size() + 1) + " = " + sample_value(o) + "\n";
      }
    if (table == "geometry" || table == "materials.m") {
      const std::string hdr = "[" + table + "]\n";
      const auto at = text.find(hdr) + hdr.size();
      // remove an existing line of this key
      const auto kpos = text.find("\n" + leaf + " = ", at - 1);
      if (kpos != std::string::npos) text.erase(kpos + 1, text.find('\n', kpos + 1) - kpos);
      text.insert(at, leaf + " = " + sample_value(k) + "\n");
    } else {
      text += body;
    }
    INFO(k.path << "\n" << text);
    io::CaseFile c = io::CaseFile::parse(base, "schema_probe.toml");
    try {
      c = io::CaseFile::parse(text, "schema_probe.toml");
      ++accepted;
    } catch (const InputError& e) {
      // keys whose sample value is valid but that need another file (geometry.file, motion.file) are
      // refused for the missing file, not the key
      const std::string msg = e.what();
      const bool needs_file = msg.find("does not exist") != std::string::npos ||
                              msg.find("missing (geometry.kind") != std::string::npos;
      // keys whose sample value is valid alone but not with the probe's other keys (io/case_checks.cpp:
      // a ratio to another key of the material, the keys a law needs, a modifier's pile) are refused
      // naming that other key
      const bool cross_key = msg.find(" is implausible against materials.m.") != std::string::npos ||
                             msg.find(", which needs it") != std::string::npos ||
                             msg.find("no pile named 'x' in the case") != std::string::npos ||
                             msg.find("no physical surface named 'x' in the geometry") != std::string::npos ||
                             msg.find("ground.required (line 12): true, but the case names no ground.file") != std::string::npos;
      if (cross_key) ++cross;
      if (!needs_file && !cross_key) FAIL(msg);
    }
    // a misspelt key in the same place is refused
    std::string bad = text;
    bad.replace(bad.find(leaf + " = "), leaf.size(), leaf + "_x");
    CHECK_THROWS_AS(io::CaseFile::parse(bad, "schema_probe.toml"), InputError);
  }
  std::printf("schema probe: %d keys accepted alone, %d refused by a check against another key\n", accepted, cross);
  CHECK(accepted > 60);
  CHECK(cross <= 6);
}

TEST_CASE("docs/case-format.md holds the schema table the code accepts") {
  const std::string doc = read_file(test::source("docs/case-format.md"));
  const std::string begin = "<!-- schema:begin -->\n", end = "<!-- schema:end -->";
  const auto a = doc.find(begin), b = doc.find(end);
  REQUIRE(a != std::string::npos);
  REQUIRE(b != std::string::npos);
  const std::string table = doc.substr(a + begin.size(), b - a - begin.size());
  INFO("regenerate with: build/ryudo schema > table, and paste it between the markers");
  CHECK(table == io::schema_markdown());
}
