// Pack and settle of a case, timed apart, with a trace of the settle: every check interval the
// unbalanced-force ratio (the settle criterion: mean |unbalanced| / mean |contact force| over the
// whole model), its numerator and denominator, the kinetic energy, and the ratio's numerator in
// vertical strips of equal width (is the slowest part local or everywhere?). #19 item 6: the demo
// box widened x1/x4/x16 needs 10,000 / 30,000 / 77,800 settle steps.
//   bench_dem_settle_scaling [--case FILE] [--set k=v ...] [--strips N] [--trace] [--velocities] [--threads T]
//     --velocities  also the mean vx, vy of each strip (mm/s) at each check
//     --pack-only   stop after the packing
//     --debug       log at debug level (the packing's rescale and relief checks)
// The settle loop is dem::settle's (step(check_interval), then the ratio), with the stage's
// buoyancy, gravity and damping (coupling/stages.cpp settle_stage); the reads are reads only.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <map>
#include <string>
#include <vector>

#include "bench/bench_args.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"
#include "io/case.hpp"

using namespace ryudo;

namespace {
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

int main(int argc, char** argv) {
  std::string case_path = "cases/demo/case.toml";
  std::vector<std::string> sets;
  int strips = 4, threads = 1;
  bool trace = false, velocities = false, pack_only = false;
  bench::Args args(argc, argv);
  while (args.next()) {
    if (args.is("--case")) case_path = args.value();
    else if (args.is("--set")) sets.push_back(args.value());
    else if (args.is("--strips")) strips = std::stoi(args.value());
    else if (args.is("--threads")) threads = std::stoi(args.value());
    else if (args.is("--trace")) trace = true;
    else if (args.is("--velocities")) trace = velocities = true;
    else if (args.is("--pack-only")) pack_only = true;
    else if (args.is("--debug")) log::set_level(log::Level::debug);
    else return args.unknown();
  }
  try {
    const io::CaseFile cs = io::CaseFile::load(case_path, sets);
    const coupling::Plan plan = coupling::make_plan(cs);
    coupling::Built b = coupling::build_model(plan, threads);
    dem::Model& m = b.model;
    m.set_quiet(true);
    Stopwatch sw;
    double c0 = cpu_now();
    const coupling::PackReport pr = coupling::pack_stage(b, plan);
    const double pack_wall = sw.seconds(), pack_cpu = cpu_now() - c0;
    // (the packing steps its own model: ~4,200 steps whatever the size, dem/pack.cpp; not counted here)
    std::printf("pack: %zu discs, %.2f s wall, %.2f s CPU, porosity %.4f\n", m.size(), pack_wall, pack_cpu, pr.porosity);
    if (pack_only) return 0;

    // settle_stage's setup, then dem::settle's loop with a trace
    std::map<int, double> rho_t;
    for (size_t k = 0; k < plan.materials.size(); ++k) rho_t[static_cast<int>(k)] = plan.materials[k].density_bulk;
    dem::apply_buoyancy(m, [&](double x) { return plan.water_at(x); }, rho_t, 9810.0 / plan.gravity);
    m.set_gravity({0.0, -plan.gravity});
    dem::SettleParams sp;
    sp.tolerance = cs.num("stages.settle.tolerance");
    sp.t_max = cs.num("stages.settle.t_max_s");
    sp.local_damping = cs.num("stages.settle.local_damping");
    const double a0 = m.local_damping();
    m.set_local_damping(sp.local_damping);
    const double x_lo = plan.geometry.lo.x, x_hi = plan.geometry.hi.x, wstrip = (x_hi - x_lo) / strips;
    sw.reset();
    c0 = cpu_now();
    const long s1 = m.steps_done();
    const double t0 = m.time();
    double ratio = 0;
    if (trace) {
      std::printf("settle trace: t_s steps ratio mean_unbal_N mean_contact_N KE_J");
      for (int k = 0; k < strips; ++k) std::printf(" strip%d", k);
      std::printf("  (strip k: mean |unbalanced| of its free discs / the model's mean |contact force|)\n");
    }
    for (;;) {
      m.step(sp.check_interval);
      ratio = m.unbalanced_ratio();
      const double t = m.time() - t0;
      if (trace) {
        double su = 0;
        std::size_t nu = 0;
        std::vector<double> ss(strips, 0.0);
        std::vector<std::size_t> sn(strips, 0);
        std::vector<double> svx(strips, 0.0), svy(strips, 0.0);
        for (std::size_t s = 0; s < m.size(); ++s) {
          if (m.flags()[s] & dem::kFixed) continue;
          const double u = std::hypot(m.unbalanced_fx()[s], m.unbalanced_fy()[s]);
          su += u;
          ++nu;
          const int k = std::clamp(static_cast<int>((m.x()[s] - x_lo) / wstrip), 0, strips - 1);
          ss[k] += u;
          svx[k] += m.vx()[s];
          svy[k] += m.vy()[s];
          ++sn[k];
        }
        const double mu = nu ? su / nu : 0.0, mc = ratio > 0 ? mu / ratio : 0.0;
        std::printf("settle trace: %.4f %ld %.4e %.4e %.4e %.4e", t, m.steps_done() - s1, ratio, mu, mc,
                    m.kinetic_energy());
        for (int k = 0; k < strips; ++k) std::printf(" %.3e", sn[k] && mc > 0 ? ss[k] / sn[k] / mc : 0.0);
        std::printf("\n");
        if (velocities) {
          std::printf("strip vx_mm_s:");
          for (int k = 0; k < strips; ++k) std::printf(" %+.3f", sn[k] ? 1e3 * svx[k] / sn[k] : 0.0);
          std::printf("\nstrip vy_mm_s:");
          for (int k = 0; k < strips; ++k) std::printf(" %+.3f", sn[k] ? 1e3 * svy[k] / sn[k] : 0.0);
          std::printf("\n");
        }
      }
      if (ratio <= sp.tolerance && t >= sp.min_time) break;
      if (t >= sp.t_max) {
        std::printf("settle: not settled after %.3f s (ratio %.3e)\n", t, ratio);
        break;
      }
    }
    m.set_local_damping(a0);
    const double settle_wall = sw.seconds(), settle_cpu = cpu_now() - c0;
    const long settle_steps = m.steps_done() - s1;
    m.store_fb0();
    // the stage's checks: K0 in the middle third below the top 4 R_max, porosity as packed
    const double w = x_hi - x_lo;
    const auto bands = dem::stress_profile(m, 4 * 2 * b.r_max, x_lo + w / 3, x_hi - w / 3);
    double sxx = 0, syy = 0;
    for (size_t k = 0; k + 1 < bands.size(); ++k) {
      sxx += bands[k].sxx;
      syy += bands[k].syy;
    }
    std::printf("settle: %ld steps (%.4f s model time), %.2f s wall, %.2f s CPU; ratio %.3e; K0 %.4f\n", settle_steps,
                m.time() - t0, settle_wall, settle_cpu, ratio, syy != 0 ? sxx / syy : NAN);
    // sigma'v against the weight above each band's middle (buoyant weight of the discs of the same x-window whose
    // centres lie above it, per metre of window): the geostatic check, independent of the porosity
    const double wx_lo = x_lo + w / 3, wx_hi = x_hi - w / 3;
    double ratio_sum = 0;
    int ratio_n = 0;
    for (size_t k = 0; k < bands.size(); ++k) {
      const auto& bd = bands[k];
      double weight = 0;
      for (std::size_t s = 0; s < m.size(); ++s) {
        if (m.x()[s] < wx_lo || m.x()[s] >= wx_hi || m.y()[s] <= bd.y_mid) continue;
        const double r = m.radius()[s];
        weight += m.disc(m.id(s)).density * M_PI * r * r * plan.gravity * m.gravity_scale()[s];
      }
      const double geo = weight / (wx_hi - wx_lo);
      std::printf("band y %.3f-%.3f: sigma_yy %.1f Pa, sigma_xx %.1f Pa, K0 %.3f, discs %zu, geostatic %.1f Pa, "
                  "sigma_yy/geostatic %.4f\n", bd.y_lo, bd.y_hi, bd.syy, bd.sxx, bd.k0, bd.discs, geo, geo > 0 ? bd.syy / geo : NAN);
      if (k + 1 < bands.size() && geo > 0) ratio_sum += bd.syy / geo, ++ratio_n;
    }
    std::printf("checks: porosity %.4f, K0 %.4f, sigma_yy/geostatic %.4f (bands below the top)\n", pr.porosity,
                syy != 0 ? sxx / syy : NAN, ratio_n ? ratio_sum / ratio_n : NAN);
    std::printf("total: pack + settle %.2f s CPU = %.4g CPU-us per disc; settle %.3g CPU-us per disc-step\n",
                pack_cpu + settle_cpu, 1e6 * (pack_cpu + settle_cpu) / m.size(),
                1e6 * settle_cpu / (double(settle_steps) * m.size()));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_settle_scaling: %s\n", e.what());
    return 1;
  }
  return 0;
}
