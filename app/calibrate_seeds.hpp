#pragma once
// The packing seeds of `ryudo calibrate --case`'s α stage (#20 item 3) in parallel processes and with a per-seed result
// cache: each seed's stress-controlled cyclic test at α is one `ryudo calibrate-seed` child process run through the
// process pool that `ryudo sweep run` uses (app/process_pool.hpp: one runner, not two), `jobs` at a time, and its result
// is kept in <cache>/<key>.json, where the key hashes everything the result depends on: this build of ryudo (the hash of
// its executable's bytes), the layer's [materials] table as read (io::LayerMaterial::toml), the calibration's set keys, α,
// the CSR, the frequency, the cycle cap, the element width, the threads and the seed. A rerun, a larger --alpha-seeds or a
// resumed calibration reads the seeds it already ran; anything else (a rebuilt ryudo, another κ) runs them again.
#include <cstdint>
#include <filesystem>
#include <string>

#include "coupling/simple_shear.hpp"
#include "verification/element/case_element.hpp"

namespace ryudo::io {
struct LayerMaterial;
struct ElementMaterial;
}  // namespace ryudo::io

namespace ryudo::app {

// What one seed's cyclic test depends on besides α and the seed.
struct AlphaSeedTask {
  std::string case_file, name;                   // the case and its layer ([materials.NAME])
  double width = 24.0;                           // the cut element's periodic width [m]
  verification::element::CalibrationSet set;     // the calibration's keys (κ, K_n, μ_r, tan φ_max, β, ...), without alpha
  double csr = 0, frequency = 2.0;               // the stress-controlled test
  int max_cycles = 40, threads = 1;
  // how the cut element is consolidated to σ_v (coupling::SimpleShearSpec::cut_consolidation: "drained", calibrate --case's
  // default, or "undrained")
  std::string cut_consolidation = "drained";
  // the layer law's tangential form (materials.*.shear_update) in place of the case's; empty: the case's (and then not in the
  // result key, so the keys of before this field stay valid)
  std::string shear_update;
  // how the column's discs are placed before they settle (coupling::SimpleShearSpec::pack_placement: "random", the
  // default, or "stratified", the cases' stages.pack.placement); "random" is not in the result key, so the keys of before
  // this field stay valid
  std::string pack_placement = "random";
  // where each seed's settled column is kept (coupling::build_specimen_prepared: everything before the cut, which no α or
  // β changes, read back for every α tried; empty: none). Not in the result key: a read-back is the fresh specimen.
  std::string column_cache;
};

// The cut element's cyclic case for `t` at α (verification::element::case_cyclic_element), seed 1.
coupling::SimpleShearCase alpha_seed_case(const AlphaSeedTask& t, const io::LayerMaterial& lm, const io::ElementMaterial& em,
                                          double alpha);

// The cache key of seed `seed` at α (hex).
std::string alpha_seed_key(const AlphaSeedTask& t, const io::LayerMaterial& lm, double alpha, std::uint64_t seed);

// What the seeds of an α stage cost, summed over its calls of run_alpha_seeds.
struct AlphaSeedCost {
  int ran = 0, cached = 0;
  double cached_cpu_s = 0;  // the CPU seconds the cached seeds took when they ran (their KEY.json)
};

// Seeds first … first + K − 1 at α: from the cache where there, the others run in `jobs` child processes (`ryudo
// calibrate-seed`, their output in <cache>/<key>.log) and cached; the results in seed order with their statistics
// (coupling::seed_stats: a seed not liquefied within the cap enters at the cap). Prints one line per α (how many seeds were
// cached, how many ran). A child that fails throws ryudo::Error naming its log; SIGINT/SIGTERM/SIGHUP stop the children
// and end the process (128 + signal): the seeds finished so far stay cached.
coupling::CyclicSeedsResult run_alpha_seeds(const AlphaSeedTask& t, const io::LayerMaterial& lm, double alpha, std::uint64_t first,
                                            int K, int jobs, const std::filesystem::path& cache, AlphaSeedCost* cost = nullptr);

}  // namespace ryudo::app
