// ryudo params LAYERS.toml [--out FILE]: the paper's Figure 6 steps 2–5 (G, K, K_n, τ_f) from a
// layer table, written as a TOML snippet of [materials.<name>] tables (theory.md §3.3).
#include <fmt/format.h>

#include <cmath>

#include "app/commands.hpp"
#include "core/atomic_file.hpp"
#include "core/log.hpp"
#include "verification/params/layer_params.hpp"

namespace {
struct Opts {
  std::string file, out;
};
Opts opts;

ryudo::app::CommandRegistrar reg("params", [](CLI::App& root) {
  auto* sub = root.add_subcommand("params", "G, K, K_n and τ_max from a layer table (Figure 6), as a TOML snippet");
  sub->add_option("layers", opts.file, "layer table (TOML, [[layer]] tables; see verification/params/table8_layers.toml)")
      ->required();
  sub->add_option("--out", opts.out, "write the snippet to this file (default: <out root>/params/<stem>.toml)");
  return []() -> int {
    using namespace ryudo::verification::params;
    const auto layers = read_layers(opts.file);
    const std::string snippet = snippet_toml(layers, opts.file);
    const std::filesystem::path out =
        opts.out.empty() ? std::filesystem::path(ryudo::app::default_out_dir()) / "params" /
                               (std::filesystem::path(opts.file).stem().string() + ".toml")
                         : std::filesystem::path(opts.out);
    ryudo::write_file_atomic(out, snippet);
    fmt::print("{:<14} {:>8} {:>9} {:>12} {:>12} {:>12} {:>11}  {}\n", "layer", "N", "V_s_m/s", "G_Pa", "K_Pa",
               "kn_N_per_m", "tau_max_Pa", "law");
    for (const auto& L : layers) {
      const Derived d = derive(L);
      fmt::print("{:<14} {:>8.3g} {:>9.2f} {:>12.5e} {:>12.5e} {:>12.5e} {:>11.4e}  {}\n", L.name, L.N, d.Vs, d.G, d.K,
                 d.Kn, d.tau_f, d.law);
    }
    ryudo::log::info("params: {} layer(s) -> {}", layers.size(), out.string());
    return 0;
  };
});
}  // namespace
