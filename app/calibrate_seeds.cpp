// The α stage's packing seeds in child processes with a per-seed result cache (app/calibrate_seeds.hpp), and the child
// itself: `ryudo calibrate-seed` (not listed in --help; `ryudo calibrate --case` starts it), one seed's cyclic test of the
// cut element, its result written to --out as a flat JSON object (the numbers that decide the statistics as round-trip
// text).
#include "app/calibrate_seeds.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <vector>

#include "app/commands.hpp"
#include "app/process_pool.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/json.hpp"
#include "io/specimen.hpp"
#include "io/sweep.hpp"

namespace ryudo::app {
namespace fs = std::filesystem;
using coupling::exact_number;

namespace {
constexpr const char* kKeyVersion = "ryudo calibrate --case α-stage seed, cache version 1";

std::string key_text(const AlphaSeedTask& t, const io::LayerMaterial& lm, double alpha, std::uint64_t seed) {
  std::string s = fmt::format("{}\nbuild {}\nmaterial {}\n[table]\n{}\n[/table]\n", kKeyVersion, build_id(), t.name, lm.toml);
  for (const auto& [k, v] : t.set) s += fmt::format("set {} = {}\n", k, exact_number(v));
  s += fmt::format("alpha {}\ncsr {}\nfrequency_Hz {}\nmax_cycles {}\nelement_width_m {}\nthreads {}\nseed {}\n", exact_number(alpha),
                   exact_number(t.csr), exact_number(t.frequency), t.max_cycles, exact_number(t.width), t.threads, seed);
  s += fmt::format("cut_consolidation {}\n", t.cut_consolidation);
  if (!t.shear_update.empty()) s += fmt::format("shear_update {}\n", t.shear_update);
  if (t.pack_placement != "random") s += fmt::format("pack_placement {}\n", t.pack_placement);
  return s;
}

std::string str_of(const std::map<std::string, io::FlatValue>& j, const std::string& k) {
  const auto it = j.find(k);
  if (it == j.end()) return "";
  if (const auto* s = std::get_if<std::string>(&it->second)) return *s;
  return "";
}
double num_of(const std::map<std::string, io::FlatValue>& j, const std::string& k) {
  const auto it = j.find(k);
  if (it != j.end())
    if (const auto* d = std::get_if<double>(&it->second)) return *d;
  return NAN;
}

// The result file of one seed.
std::string result_json(const std::string& key, std::uint64_t seed, double alpha, const coupling::CyclicResult& cy, std::size_t discs,
                        double cpu_s) {
  io::JsonObject j;
  j.set("key", key);
  j.set("build", build_id());
  j.set("seed", static_cast<long long>(seed));
  j.set("alpha", exact_number(alpha));
  j.set("csr", exact_number(cy.csr));
  j.set("frequency_Hz", exact_number(cy.frequency));
  j.set("liquefied", cy.liquefied);
  j.set("N_L", exact_number(cy.N_L));
  j.set("criterion", cy.criterion);
  j.set("half_cycles", static_cast<long long>(cy.half_cycles));
  j.set("max_double_amplitude", exact_number(cy.max_double_amplitude));
  j.set("sim_s", exact_number(cy.sim_s));
  j.set("wall_s", exact_number(cy.wall_s));
  j.set("steps", static_cast<long long>(cy.steps));
  j.set("discs", static_cast<long long>(discs));
  j.set("cpu_s", cpu_s);
  return j.dump();
}

// A cached result for `key`, read back (false: none, or not this key's).
bool read_result(const fs::path& p, const std::string& key, coupling::CyclicResult& cy, std::size_t& discs, double* cpu_s = nullptr) {
  if (!fs::exists(p)) return false;
  std::map<std::string, io::FlatValue> j;
  try {
    j = io::read_flat_json(p);
  } catch (const InputError&) {
    return false;
  }
  if (str_of(j, "key") != key || str_of(j, "build") != build_id()) return false;
  const auto it = j.find("liquefied");
  if (it == j.end() || !std::holds_alternative<bool>(it->second)) return false;
  cy = coupling::CyclicResult{};
  cy.liquefied = std::get<bool>(it->second);
  cy.csr = std::stod(str_of(j, "csr"));
  cy.frequency = std::stod(str_of(j, "frequency_Hz"));
  cy.N_L = std::stod(str_of(j, "N_L"));
  cy.criterion = str_of(j, "criterion");
  cy.half_cycles = static_cast<int>(num_of(j, "half_cycles"));
  cy.max_double_amplitude = std::stod(str_of(j, "max_double_amplitude"));
  cy.sim_s = std::stod(str_of(j, "sim_s"));
  cy.wall_s = std::stod(str_of(j, "wall_s"));
  cy.steps = static_cast<long>(num_of(j, "steps"));
  discs = static_cast<std::size_t>(num_of(j, "discs"));
  if (cpu_s) *cpu_s = num_of(j, "cpu_s");
  return true;
}

std::vector<std::string> child_argv(const AlphaSeedTask& t, double alpha, std::uint64_t seed, const std::string& key, const fs::path& out) {
  std::vector<std::string> a{self_exe_path().string(), "calibrate-seed", "--case", t.case_file, "--name", t.name,
                             "--element-width", exact_number(t.width), "--csr", exact_number(t.csr), "--frequency",
                             exact_number(t.frequency), "--max-cycles", std::to_string(t.max_cycles), "--threads",
                             std::to_string(t.threads), "--alpha", exact_number(alpha), "--seed", std::to_string(seed), "--key", key,
                             "--out", out.string(), "--cut-consolidation", t.cut_consolidation};
  for (const auto& [k, v] : t.set) a.insert(a.end(), {"--set", k + "=" + exact_number(v)});
  if (!t.column_cache.empty()) a.insert(a.end(), {"--column-cache", t.column_cache});
  if (!t.shear_update.empty()) a.insert(a.end(), {"--shear-update", t.shear_update});
  if (t.pack_placement != "random") a.insert(a.end(), {"--pack-placement", t.pack_placement});
  return a;
}
}  // namespace

coupling::SimpleShearCase alpha_seed_case(const AlphaSeedTask& t, const io::LayerMaterial& lm, const io::ElementMaterial& em,
                                          double alpha) {
  const std::string src = t.case_file + " [materials." + t.name + "] (calibrate --case, α stage)";
  io::LayerMaterial lf = lm;
  if (!t.shear_update.empty()) lf.shear_update = t.shear_update;
  coupling::SimpleShearCase c = verification::element::case_cyclic_element(lf, em, src, t.width, t.set, alpha, t.frequency, t.max_cycles);
  c.spec.threads = t.threads;
  c.spec.seed = 1;
  c.spec.cut_consolidation = t.cut_consolidation;
  c.spec.pack_placement = t.pack_placement;
  return c;
}

std::string alpha_seed_key(const AlphaSeedTask& t, const io::LayerMaterial& lm, double alpha, std::uint64_t seed) {
  return io::text_hash(key_text(t, lm, alpha, seed));
}

coupling::CyclicSeedsResult run_alpha_seeds(const AlphaSeedTask& t, const io::LayerMaterial& lm, double alpha, std::uint64_t first,
                                            int K, int jobs, const fs::path& cache, AlphaSeedCost* cost) {
  if (K < 1) throw InputError(t.case_file, "--alpha-seeds", fmt::format("{}", K), "≥ 1 packing seeds");
  const auto t0 = std::chrono::steady_clock::now();
  fs::create_directories(cache);
  std::vector<std::string> keys(K);
  std::vector<coupling::CyclicResult> runs(K);
  std::vector<std::size_t> discs(K, 0);
  std::vector<int> todo;
  double cached_cpu = 0;
  for (int i = 0; i < K; ++i) {
    keys[i] = alpha_seed_key(t, lm, alpha, first + static_cast<std::uint64_t>(i));
    double c = 0;
    if (!read_result(cache / (keys[i] + ".json"), keys[i], runs[i], discs[i], &c)) todo.push_back(i);
    else if (std::isfinite(c)) cached_cpu += c;
  }
  const int cached = K - static_cast<int>(todo.size());
  if (cost) cost->cached += cached, cost->ran += static_cast<int>(todo.size()), cost->cached_cpu_s += cached_cpu;
  catch_stop_signals();
  ProcessPool pool(jobs);
  std::size_t next = 0;
  while (next < todo.size() || !pool.empty()) {
    if (const int s = caught_signal()) {
      pool.stop_all(s);
      fmt::print("calibrate: signal {}: the α stage's seed processes stopped; {} (the finished seeds are cached: a rerun reads them)\n",
                 s, cache.string());
      std::fflush(stdout);
      std::exit(128 + s);
    }
    while (next < todo.size() && pool.can_start()) {
      const int i = todo[next++];
      const fs::path log = cache / (keys[i] + ".log");
      const auto argv = child_argv(t, alpha, first + static_cast<std::uint64_t>(i), keys[i], cache / (keys[i] + ".json"));
      pool.start(i, argv, log, log);
    }
    const auto ended = pool.reap();
    for (const auto& f : ended) {
      const fs::path log = cache / (keys[f.tag] + ".log");
      if (f.rc != 0 || !read_result(cache / (keys[f.tag] + ".json"), keys[f.tag], runs[f.tag], discs[f.tag])) {
        pool.stop_all(SIGTERM);
        default_stop_signals();
        throw Error(f.rc == 2 ? ExitCode::bad_input : ExitCode::check_failed,
                    fmt::format("calibrate: the α stage's seed {} at α = {} failed ({}); see {}", first + static_cast<std::uint64_t>(f.tag),
                                exact_number(alpha), f.sig ? fmt::format("signal {}", f.sig) : fmt::format("exit {}", f.rc), log.string()));
      }
    }
    if (ended.empty() && !pool.empty()) ProcessPool::nap();
  }
  if (const int s = caught_signal()) {  // after the last seed ended: stop here too (every seed of this α is cached)
    fmt::print("calibrate: signal {}: stopped after the α stage's seeds at α = {} (cached in {})\n", s, exact_number(alpha), cache.string());
    std::fflush(stdout);
    std::exit(128 + s);
  }
  default_stop_signals();
  coupling::CyclicSeedsResult out;
  std::vector<double> N;
  std::vector<bool> liq;
  for (int i = 0; i < K; ++i) {
    out.seeds.push_back(first + static_cast<std::uint64_t>(i));
    out.discs.push_back(discs[i]);
    N.push_back(runs[i].N_L);
    liq.push_back(runs[i].liquefied);
    out.runs.push_back(std::move(runs[i]));
  }
  out.stats = coupling::seed_stats(N, liq, t.max_cycles);
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("  α {}: seeds {}–{}: {} from the cache, {} run in child processes ({} at a time; {})\n", exact_number(alpha), first,
             first + static_cast<std::uint64_t>(K) - 1, cached, todo.size(), pool.jobs(), cache.string());
  std::fflush(stdout);
  return out;
}

namespace {
struct SeedOpts {
  std::string case_file, name, alpha, key, out, column_cache, cut_consolidation = "drained", shear_update, pack_placement = "random";
  std::vector<std::string> set;
  double width = 24.0, csr = 0, frequency = 2.0;
  int max_cycles = 40, threads = 1;
  long long seed = 1;
} so;

// ryudo calibrate-seed: one seed of the α stage (the child `run_alpha_seeds` starts).
int calibrate_seed() {
  AlphaSeedTask t;
  t.case_file = so.case_file;
  t.name = so.name;
  t.width = so.width;
  t.csr = so.csr;
  t.frequency = so.frequency;
  t.max_cycles = so.max_cycles;
  t.threads = so.threads;
  t.cut_consolidation = so.cut_consolidation;
  t.shear_update = so.shear_update;
  t.pack_placement = so.pack_placement;
  for (const auto& kv : so.set) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) throw InputError("", "--set", "'" + kv + "'", "key=value");
    t.set.emplace_back(kv.substr(0, eq), std::stod(kv.substr(eq + 1)));
  }
  const double alpha = std::stod(so.alpha);
  const io::ElementMaterial em = io::read_element_material(t.case_file, t.name);
  const io::LayerMaterial lm = io::read_layer_material(t.case_file, t.name, "box", "iwan_dry");
  const auto seed = static_cast<std::uint64_t>(so.seed);
  const std::string key = alpha_seed_key(t, lm, alpha, seed);
  if (key != so.key)
    throw InputError(t.case_file, "materials." + t.name,
                     fmt::format("the cache key of seed {} is {} here, {} in the calibration that started this process", seed, key, so.key),
                     "the same layer, build and settings (the case or ryudo changed while the calibration ran)");
  const auto t_cpu = std::clock();
  coupling::SimpleShearCase c = alpha_seed_case(t, lm, em, alpha);
  c.spec.seed = seed;
  bool reused = false;
  coupling::Specimen S = so.column_cache.empty() ? coupling::build_specimen(c.spec)
                                                 : coupling::build_specimen_prepared(c.spec, so.column_cache, build_id(), &reused);
  const auto t_cyc = std::clock();
  coupling::CyclicResult cy = coupling::run_cyclic(S, t.csr, t.frequency, t.max_cycles);
  fmt::print("calibrate-seed: {} at α = {}, CSR {}, seed {}: {} discs, N_L {} ({}), {:.2f} s simulated, wall {:.1f} s; CPU: pack {:.2f} s, "
             "settle {:.2f} s{}, cut and consolidation {:.2f} s, cyclic test {:.2f} s\n", t.name,
             exact_number(alpha), exact_number(t.csr), seed, S.discs, cy.liquefied ? fmt::format("{:g}", cy.N_L) : fmt::format("> {}", t.max_cycles),
             cy.liquefied ? cy.criterion : "none", cy.sim_s, cy.wall_s, reused ? 0.0 : S.cpu_pack_s, reused ? 0.0 : S.cpu_settle_s,
             reused ? fmt::format(" (column read back; it took {:.2f} + {:.2f} s when prepared)", S.cpu_pack_s, S.cpu_settle_s) : "",
             S.cpu_cut_consolidate_s, static_cast<double>(std::clock() - t_cyc) / CLOCKS_PER_SEC);
  write_file_atomic(so.out, result_json(key, seed, alpha, cy, S.discs, static_cast<double>(std::clock() - t_cpu) / CLOCKS_PER_SEC));
  return 0;
}

CommandRegistrar reg("calibrate-seed", [](CLI::App& root) {
  auto* sub = root.add_subcommand("calibrate-seed", "one packing seed of calibrate --case's α stage (started by ryudo calibrate)");
  sub->group("");  // not listed: calibrate's child
  sub->add_option("--case", so.case_file)->required();
  sub->add_option("--name", so.name)->required();
  sub->add_option("--element-width", so.width)->required();
  sub->add_option("--csr", so.csr)->required();
  sub->add_option("--frequency", so.frequency)->required();
  sub->add_option("--max-cycles", so.max_cycles)->required();
  sub->add_option("--threads", so.threads)->check(CLI::PositiveNumber);
  sub->add_option("--alpha", so.alpha)->required();
  sub->add_option("--seed", so.seed)->required();
  sub->add_option("--set", so.set);
  sub->add_option("--key", so.key)->required();
  sub->add_option("--out", so.out)->required();
  sub->add_option("--column-cache", so.column_cache);
  sub->add_option("--cut-consolidation", so.cut_consolidation)->check(CLI::IsMember({"undrained", "drained"}));
  sub->add_option("--shear-update", so.shear_update)->check(CLI::IsMember({"total", "incremental", "potential", "slip_area"}));
  sub->add_option("--pack-placement", so.pack_placement)->check(CLI::IsMember({"random", "stratified"}));
  return []() -> int { return calibrate_seed(); };
});
}  // namespace

}  // namespace ryudo::app
