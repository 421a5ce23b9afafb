// calibrate --case's α stage runs its seeds through the process pool (app/calibrate_seeds.hpp, app/process_pool.hpp) with
// a per-seed result cache: a second run reads every seed from the cache and prints the same α stage; a larger
// --alpha-seeds runs only the new seeds; -j 2 gives what -j 1 gives; a seed's cached result equals the same seed run in
// this process (coupling::run_cyclic_seeds, the loop calibrate used before); a calibration stopped by SIGTERM keeps the seeds
// it finished and its rerun ends as an uninterrupted one; another layer (kn changed) runs again.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "io/sweep.hpp"
#include "tests/sweep/calib_alpha_tiny_ground.hpp"
#include "tests/test_util.hpp"
#include "verification/element/case_element.hpp"

namespace fs = std::filesystem;
using namespace ryudo;

namespace {

const std::string kCase = test::source("tests/sweep/calib_alpha_tiny.toml").string();
constexpr double kTanPhi = 0.25;

// A ground file with the tiny layer's G and strength entry (what --stage alpha starts from).
void write_ground(const fs::path& p, const std::string& case_file) { test::write_tiny_ground(p, case_file, 0.0, kTanPhi); }

std::string alpha_cmd(const std::string& case_file, const fs::path& dir, int seeds, int jobs) {
  return "calibrate --case " + case_file + " --name Tiny_sand --stage alpha --element-width 6 --alpha-seeds " + std::to_string(seeds) +
         " --max-runs 1 --dem-max-cycles 6 -j " + std::to_string(jobs) + " --write-ground " + (dir / "ground.toml").string() +
         " --seed-cache " + (dir / "cache").string() + " --out " + (dir / "out").string();
}

// The α stage's lines that carry results: the run line (α, the log-normal estimate, se, σ̂, censored, the figures beside it,
// status), its N_L per seed (no wall time in either) and the table.
std::string results(const std::string& out) {
  std::string r;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) {
    if (l.find("   1 ") == 0 || l.find("N_L per seed") != std::string::npos || l.find("log-normal estimate (") != std::string::npos ||
        l.find("standard error") != std::string::npos || l.find("lower bound (censored") != std::string::npos ||
        l.find("median") != std::string::npos)
      r += l + "\n";
  }
  return r;
}

int cached_count(const std::string& out, int* ran) {
  std::smatch m;
  REQUIRE(std::regex_search(out, m, std::regex("seeds 1–[0-9]+: ([0-9]+) from the cache, ([0-9]+) run in child processes")));
  if (ran) *ran = std::stoi(m[2]);
  return std::stoi(m[1]);
}

}  // namespace

TEST_CASE("calibrate --case's α-stage seeds: cached per seed, reused by a rerun and a larger --alpha-seeds, -j 2 = -j 1", "[sweep][calibrate]") {
  const fs::path dir = fs::temp_directory_path() / "ryudo_calibrate_seeds_test";
  fs::remove_all(dir);
  fs::create_directories(dir / "a");
  fs::create_directories(dir / "b");
  write_ground(dir / "a" / "ground.toml", kCase);
  write_ground(dir / "b" / "ground.toml", kCase);

  // first run: both seeds run (-j 1)
  const auto r1 = test::run_ryudo(alpha_cmd(kCase, dir / "a", 2, 1));
  INFO(r1.output);
  REQUIRE((r1.rc == 0 || r1.rc == 1));  // one α tried: it may well miss N_L = 20 (exit 1); the seeds are what is tested
  int ran = -1;
  CHECK(cached_count(r1.output, &ran) == 0);
  CHECK(ran == 2);
  const std::string res1 = results(r1.output);
  REQUIRE(res1.find("N_L per seed 1–2: [") != std::string::npos);

  // the stage's output read back (calibrate --from-log): the same run line, seeds and Weibull line, nothing run
  {
    const auto step_lines = [](const std::string& out) {
      std::string r;
      std::istringstream in(out);
      for (std::string l; std::getline(in, l);)
        if (l.find("   1 ") == 0 || l.find("N_L per seed") != std::string::npos || l.find("Weibull (censored, information)") != std::string::npos)
          r += l + "\n";
      return r;
    };
    std::ofstream(dir / "a" / "stage.log") << r1.output;
    const auto rl = test::run_ryudo("calibrate --from-log " + (dir / "a" / "stage.log").string());
    INFO(rl.output);
    CHECK(rl.rc == 0);
    REQUIRE(step_lines(r1.output).find("Weibull (censored, information)") != std::string::npos);
    CHECK(step_lines(rl.output) == step_lines(r1.output));
  }

  // the same command again: every seed from the cache, the same α stage
  write_ground(dir / "a" / "ground.toml", kCase);
  const auto r2 = test::run_ryudo(alpha_cmd(kCase, dir / "a", 2, 1));
  INFO(r2.output);
  CHECK(r2.rc == r1.rc);
  CHECK(cached_count(r2.output, &ran) == 2);
  CHECK(ran == 0);
  CHECK(results(r2.output) == res1);

  // an entry that carries the layer's own β (0.6, as an α stage writes it beside α): the same seeds, read back; another β runs them
  test::write_tiny_ground(dir / "a" / "ground.toml", kCase, 0.0, kTanPhi, {{"beta", 0.6, 0}});
  const auto rb = test::run_ryudo(alpha_cmd(kCase, dir / "a", 2, 1));
  INFO(rb.output);
  CHECK(cached_count(rb.output, &ran) == 2);
  CHECK(results(rb.output) == res1);
  test::write_tiny_ground(dir / "a" / "ground.toml", kCase, 0.0, kTanPhi, {{"beta", 0.5, 0}});
  const auto rb5 = test::run_ryudo(alpha_cmd(kCase, dir / "a", 2, 1));
  INFO(rb5.output);
  CHECK(cached_count(rb5.output, &ran) == 0);
  CHECK(ran == 2);

  // a larger --alpha-seeds: seeds 1 and 2 from the cache, seed 3 runs
  write_ground(dir / "a" / "ground.toml", kCase);
  const auto r3 = test::run_ryudo(alpha_cmd(kCase, dir / "a", 3, 1));
  INFO(r3.output);
  CHECK(cached_count(r3.output, &ran) == 2);
  CHECK(ran == 1);

  // -j 2 in an empty cache: the same three seeds, the same α stage as -j 1 (r3)
  const auto r4 = test::run_ryudo(alpha_cmd(kCase, dir / "b", 3, 2));
  INFO(r4.output);
  CHECK(cached_count(r4.output, &ran) == 0);
  CHECK(ran == 3);
  CHECK(results(r4.output) == results(r3.output));
  CHECK(r4.rc == r3.rc);

  // each cached seed equals the same seed run in this process (run_cyclic_seeds: the α loop before the pool)
  const auto lm = io::read_layer_material(kCase, "Tiny_sand", "box", "iwan_dry");
  const auto em = io::read_element_material(kCase, "Tiny_sand");
  CHECK(r3.output.find("starting at α = 0.6;") != std::string::npos);
  // the entry's set as the α stage applies it (no alpha in it: the stage starts at the layer's α, one α with --max-runs 1)
  auto c = verification::element::case_cyclic_element(lm, em, "t", 6.0,
                                                       {{"contact_G_factor", 1.0}, {"rolling_friction", 0.0}, {"tan_phi_max", kTanPhi}},
                                                       em.alpha.value(), 2.0, 6);
  c.spec.seed = 1;
  const auto in_process = coupling::run_cyclic_seeds(c.spec, 3, em.R_L20.value(), 2.0, 6);
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "b" / "cache"))
    if (e.path().extension() == ".json") {
      ++files;
      const auto j = io::read_flat_json(e.path());
      const long seed = static_cast<long>(std::get<double>(j.at("seed")));
      REQUIRE(seed >= 1);
      REQUIRE(seed <= 3);
      const auto& x = in_process.runs[static_cast<size_t>(seed - 1)];
      CHECK(std::get<bool>(j.at("liquefied")) == x.liquefied);
      CHECK(std::stod(std::get<std::string>(j.at("N_L"))) == x.N_L);
      CHECK(static_cast<int>(std::get<double>(j.at("half_cycles"))) == x.half_cycles);
      CHECK(std::get<std::string>(j.at("criterion")) == x.criterion);
    }
  CHECK(files == 3);

  // stopped by SIGTERM once its first seed is cached (-j 1, a fresh cache): exit 128 + 15, the seeds stay; the rerun reads
  // them and ends as the uninterrupted run (r3)
  fs::create_directories(dir / "c");
  write_ground(dir / "c" / "ground.toml", kCase);
  const pid_t pid = test::start_ryudo(alpha_cmd(kCase, dir / "c", 3, 1), dir / "c.log");
  bool seen = false;
  for (int k = 0; k < 30000 && !seen; ++k) {
    if (fs::is_directory(dir / "c" / "cache"))
      for (const auto& e : fs::directory_iterator(dir / "c" / "cache")) seen = seen || e.path().extension() == ".json";
    siginfo_t info{};
    if (!seen && waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == pid) break;
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  REQUIRE(seen);
  kill(pid, SIGTERM);
  const int rc_stopped = test::wait_ryudo(pid);
  INFO(test::slurp(dir / "c.log"));
  CHECK(rc_stopped == 128 + SIGTERM);
  const auto r6 = test::run_ryudo(alpha_cmd(kCase, dir / "c", 3, 1));
  INFO(r6.output);
  CHECK(cached_count(r6.output, &ran) >= 1);
  CHECK(ran <= 2);
  CHECK(results(r6.output) == results(r3.output));

  // another layer (K_n changed in a copy of the case): nothing from the cache
  std::string t = test::slurp(kCase);
  t = std::regex_replace(t, std::regex("kn_N_per_m = 593.0e6"), "kn_N_per_m = 600.0e6");
  const fs::path other = dir / "other.toml";
  std::ofstream(other) << t;
  write_ground(dir / "a" / "ground.toml", other.string());
  const auto r5 = test::run_ryudo(alpha_cmd(other.string(), dir / "a", 1, 1));
  INFO(r5.output);
  CHECK(cached_count(r5.output, &ran) == 0);
  CHECK(ran == 1);
  fs::remove_all(dir);
}
