// coupling::build_specimen_prepared (#20 item 3, the α stage's cost): the cut element's settled column is written once per
// packing seed and read back for every α tried. Read back at another α and β it must be the specimen build_specimen gives at
// that α and β: the cyclic test on it is compared sample for sample, exactly (τ, γ, σ_v, U/σ_ini of every sample, N_L, the
// step count). The test can fail: a read-back that kept the writer's law (α and β of the file) runs the writer's pore law,
// and the writer's own cyclic test is checked to differ from the fresh one at the other α. Also: a file is reused only for
// its key (another seed or another contact key prepares a new one), a damaged file is prepared again, and the servo
// preparation is refused. The element: tests/sweep/calib_alpha_tiny.toml's layer (No.2's numbers), 6 m wide, μ_r 0.2. Then
// the same through `calibrate --case --stage alpha` (two α, seeds 1–2): with the column cache the second α reads each
// seed's column back and prints the α stage --no-column-cache prints.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

#include <unistd.h>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "tests/sweep/calib_alpha_tiny_ground.hpp"
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"

using namespace ryudo;
namespace fs = std::filesystem;

namespace {
int column_files(const fs::path& dir) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".column") ++n;
  return n;
}

// Every sample of two cyclic tests, exactly.
void check_same(const coupling::CyclicResult& a, const coupling::CyclicResult& b) {
  CHECK(a.steps == b.steps);
  CHECK(a.half_cycles == b.half_cycles);
  CHECK(a.liquefied == b.liquefied);
  CHECK(a.N_L == b.N_L);
  REQUIRE(a.samples.size() == b.samples.size());
  REQUIRE(!a.samples.empty());
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.samples.size(); ++i) {
    const auto &x = a.samples[i], &y = b.samples[i];
    if (x.tau != y.tau || x.gamma != y.gamma || x.sigma_v != y.sigma_v || x.ru != y.ru || x.t != y.t) ++differ;
  }
  CHECK(differ == 0);
}
}  // namespace

TEST_CASE("a prepared column read back at another alpha and beta is the fresh specimen at them, bit for bit", "[calibrate]") {
  const std::string cs = test::source("tests/sweep/calib_alpha_tiny.toml").string();
  const auto lm = io::read_layer_material(cs, "Tiny_sand", "box", "iwan_dry");
  const auto em = io::read_element_material(cs, "Tiny_sand");
  // rolling resistance on, so that the rolling springs' state goes through the file too
  const verification::element::CalibrationSet set = {{"contact_G_factor", 1.0}, {"rolling_friction", 0.2}, {"tan_phi_max", 0.25}};
  const double csr = *em.R_L20, f = 2.0;
  const int cycles = 2;
  auto spec_at = [&](double alpha, double beta, std::uint64_t seed) {
    coupling::SimpleShearCase c =
        verification::element::case_cyclic_element(lm, em, "prepared_column_test", 6.0, set, alpha, f, cycles);
    c.spec.material.beta = beta;
    c.spec.seed = seed;
    return c.spec;
  };
  const fs::path dir = "test_out/prepared_column";
  fs::remove_all(dir);
  const auto a = spec_at(0.25, 0.6, 1), b = spec_at(0.9, 1.3, 1);
  CHECK(coupling::prepared_column_key(a, "t") == coupling::prepared_column_key(b, "t"));  // α and β are not in the key
  bool reused = true;
  coupling::Specimen Sa = coupling::build_specimen_prepared(a, dir, "t", &reused);
  CHECK_FALSE(reused);
  REQUIRE(column_files(dir) == 1);
  coupling::Specimen Sb = coupling::build_specimen_prepared(b, dir, "t", &reused);
  CHECK(reused);
  CHECK(column_files(dir) == 1);
  coupling::Specimen Fb = coupling::build_specimen(b);
  CHECK(Sb.discs == Fb.discs);
  CHECK(Sb.porosity == Fb.porosity);
  CHECK(Sb.sigma_v0 == Fb.sigma_v0);
  CHECK(Sb.consolidation_s == Fb.consolidation_s);
  CHECK(Sb.model.x() == Fb.model.x());
  CHECK(Sb.model.y() == Fb.model.y());
  const auto rb = coupling::run_cyclic(Sb, csr, f, cycles, 20);
  const auto fb = coupling::run_cyclic(Fb, csr, f, cycles, 20);
  check_same(rb, fb);
  // the writer's α and β give another record: a read-back that kept them would fail the comparison above
  const auto ra = coupling::run_cyclic(Sa, csr, f, cycles, 20);
  REQUIRE(ra.samples.size() > 10);
  bool ru_differs = false;
  for (std::size_t i = 0; i < std::min(ra.samples.size(), fb.samples.size()); ++i) ru_differs = ru_differs || ra.samples[i].ru != fb.samples[i].ru;
  CHECK(ru_differs);
  // another seed and another contact key: new files
  (void)coupling::build_specimen_prepared(spec_at(0.25, 0.6, 2), dir, "t", &reused);
  CHECK_FALSE(reused);
  CHECK(column_files(dir) == 2);
  auto c = a;
  c.material.contact_G_factor = *a.material.contact_G_factor * 1.01;
  CHECK(coupling::prepared_column_key(c, "t") != coupling::prepared_column_key(a, "t"));
  CHECK(coupling::prepared_column_key(a, "t2") != coupling::prepared_column_key(a, "t"));
  // a damaged file is prepared again (and replaced)
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.path().extension() != ".column") continue;
    std::fstream io(e.path(), std::ios::in | std::ios::out | std::ios::binary);
    io.seekg(200);
    const char c = static_cast<char>(io.get());
    io.seekp(200);
    io.put(static_cast<char>(~c));
  }
  coupling::Specimen Sd = coupling::build_specimen_prepared(b, dir, "t", &reused);
  CHECK_FALSE(reused);
  check_same(coupling::run_cyclic(Sd, csr, f, cycles, 20), fb);
  (void)coupling::build_specimen_prepared(b, dir, "t", &reused);
  CHECK(reused);
  // the servo preparation consolidates under the sand law: refused
  auto s = b;
  s.preparation = "servo";
  s.periodic = false;
  CHECK_THROWS_AS(coupling::build_specimen_prepared(s, dir, "t"), InputError);
}

namespace {
// The α stage's run lines (α, the log-normal estimate and the figures beside it, status), their N_L per seed and its table.
std::string stage_results(const std::string& out) {
  std::string r;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) {
    if (l.rfind("   1 ", 0) == 0 || l.rfind("   2 ", 0) == 0 || l.find("N_L per seed") != std::string::npos ||
        l.find("log-normal estimate (") != std::string::npos || l.find("lower bound (censored") != std::string::npos)
      r += l + "\n";
  }
  return r;
}
int grep_logs(const fs::path& dir, const std::string& what) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".log" && test::slurp(e.path()).find(what) != std::string::npos) ++n;
  return n;
}
}  // namespace

TEST_CASE("calibrate --case's alpha stage with the column cache prints what it prints without", "[calibrate]") {
  const std::string cs = test::source("tests/sweep/calib_alpha_tiny.toml").string();
  // per process: two builds running this suite at once must not share it
  const fs::path dir = fs::temp_directory_path() / ("ryudo_prepared_column_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::string res[2];
  for (int k = 0; k < 2; ++k) {
    const fs::path d = dir / (k == 0 ? "cached" : "plain");
    fs::create_directories(d);
    test::write_tiny_ground(d / "ground.toml", cs, 0.2, 0.25);
    const auto r = test::run_ryudo("calibrate --case " + cs + " --name Tiny_sand --stage alpha --element-width 6 --alpha-seeds 2 --max-runs 2 "
                                   "--dem-max-cycles 6 -j 1 --write-ground " + (d / "ground.toml").string() + " --seed-cache " +
                                   (d / "cache").string() + " --out " + (d / "out").string() + (k == 1 ? " --no-column-cache" : ""));
    INFO(r.output);
    REQUIRE((r.rc == 0 || r.rc == 1));
    res[k] = stage_results(r.output);
    REQUIRE(res[k].find("   2 ") != std::string::npos);  // a second α was tried
    if (k == 0) {
      CHECK(column_files(d / "cache" / "columns") == 2);  // one column per seed
      CHECK(grep_logs(d / "cache", "column read back") == 2);  // the second α read both back
    } else {
      CHECK_FALSE(fs::exists(d / "cache" / "columns"));
      CHECK(grep_logs(d / "cache", "column read back") == 0);
    }
  }
  CHECK(res[0] == res[1]);
  fs::remove_all(dir);
}
