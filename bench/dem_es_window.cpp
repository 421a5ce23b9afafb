// The effective-stress rate of a real case: a window of its shake stage (#19: the damaged Yodo-gawa
// section, past its first seconds), timed after the benchmark has packed and settled the case itself
// (a checkpoint of another build is never used). The stages are the run's own (coupling/stages:
// build_model, pack_stage, settle_stage, shake_setup, the base motion as the pipeline applies it).
//   bench_dem_es_window [--case FILE] [--skip S] [--steps N] [--threads T] [--save FILE] [--load FILE]
//     --case FILE the case (default cases/yodogawa_damaged/case.toml, from the checkout root)
//     --skip S   untimed shaking before the window (default 2 s)
//     --save F   after the skip, write the model's state to F and exit
//     --load F   start the window from such a state, so repeated timings need one settle (a state of
//                another DEM state format is refused by Model::read_state; scripts/bench writes and
//                reads it with the same binary in one run)
//     --thread-cpu  with --threads > 1: each thread's phases in its own CPU seconds (a system call
//                per phase and thread), not wall seconds
//     --no-split with --threads > 1: every disc gathered after the passes (Model::set_parallel_split)
//     --spin-us US with --threads > 1: poll US µs at a barrier before sleeping (Model::set_barrier_spin)
//     --memory   print what the model's arrays hold by part (Model::memory_use) and the peak RSS so far, after the
//                skip (before --save writes the state) and at the end of the window (ryudo_es_memory lines)
//     --set K=V  override a case key (repeatable, as `ryudo run --set`), e.g. materials.No2_sand.shear_update=slip_area;
//                the same overrides with --save and --load (the loaded state was built with them)
// Prints the rate (particle-steps per second of the window, wall and per CPU-second), the contacts,
// the per-phase times and u/sigma_ini at the end of the window (a physics check: the same for
// every repeat of the same binary).
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "bench/bench_args.hpp"
#include "core/memory.hpp"
#include "core/timer.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "dem/state_hash.hpp"
#include "io/case.hpp"

using namespace ryudo;

namespace {
void print_memory(const dem::Model& m, const char* where) {
  const dem::Model::MemoryUse u = m.memory_use();
  const double MiB = 1048576.0, n = static_cast<double>(m.size());
  std::printf("ryudo_es_memory: %s: %zu discs, %zu candidates, %zu carried states; held %.1f MiB = discs %.1f + lists %.1f "
              "+ states %.1f + carried %.1f + search %.1f + bonds %.1f + other %.1f + turning-point overflow %.1f (%zu blocks, %zu "
              "held); %.0f B per disc; peak RSS %.1f MiB\n",
              where, m.size(), u.candidates, u.carried_count, u.total() / MiB, u.discs / MiB, u.lists / MiB,
              u.states / MiB, u.carried / MiB, u.search / MiB, u.bonds / MiB, u.other / MiB, u.overflow / MiB,
              u.overflow_blocks, u.overflow_held, u.total() / n, peak_rss_bytes() / MiB);
  const dem::EffectiveStressSummary es = m.effective_stress_summary();
  std::printf("ryudo_es_stacks: %s: %zu effective-stress contacts; turning points a stack: mean %.2f, max %d, > 4 in %zu, "
              "> 8 in %zu; pairs dropped %lu\n",
              where, es.contacts, es.mean_turning_points, es.max_turning_points, es.turning_points_over_4,
              es.turning_points_over_8, es.drops);
  std::fflush(stdout);
}
}  // namespace

int main(int argc, char** argv) {
  std::string case_path = "cases/yodogawa_damaged/case.toml";  // relative to the checkout (scripts/bench passes it)
  std::string save, load;
  std::vector<std::string> sets;
  double skip = 2.0;
  long steps = 2000;
  int threads = 1;
  bool thread_cpu = false, split = true, memory = false;
  double spin_us = 0;
  bench::Args args(argc, argv);
  while (args.next()) {
    if (args.is("--case")) case_path = args.value();
    else if (args.is("--skip")) skip = std::stod(args.value());
    else if (args.is("--steps")) steps = std::stol(args.value());
    else if (args.is("--threads")) threads = std::stoi(args.value());
    else if (args.is("--save")) save = args.value();
    else if (args.is("--load")) load = args.value();
    else if (args.is("--thread-cpu")) thread_cpu = true;
    else if (args.is("--no-split")) split = false;
    else if (args.is("--memory")) memory = true;
    else if (args.is("--spin-us")) spin_us = std::stod(args.value());
    else if (args.is("--set")) sets.push_back(args.value());
    else return args.unknown();
  }
  try {
    const io::CaseFile cs = io::CaseFile::load(case_path, sets);
    const coupling::Plan plan = coupling::make_plan(cs);
    coupling::Built b = coupling::build_model(plan, threads);
    dem::Model& m = b.model;
    m.set_quiet(true);
    double t0 = 0;
    if (load.empty()) {
      Stopwatch sw;
      coupling::pack_stage(b, plan);
      coupling::settle_stage(b, plan);
      coupling::shake_setup(b, plan);
      t0 = m.time();
      std::fprintf(stderr, "es_window: packed and settled %zu discs in %.1f s\n", m.size(), sw.seconds());
    } else {
      std::ifstream in(load, std::ios::binary);
      if (!in) { std::fprintf(stderr, "%s: cannot open\n", load.c_str()); return 2; }
      std::stringstream ss;
      ss << in.rdbuf();
      const std::string bytes = ss.str();
      if (bytes.size() < sizeof(double)) { std::fprintf(stderr, "%s: too short\n", load.c_str()); return 2; }
      std::memcpy(&t0, bytes.data(), sizeof t0);
      m.read_state(bytes.substr(sizeof t0), load);
      skip = 0;
    }
    m.set_threads(threads);
    m.set_thread_cpu_times(thread_cpu);
    m.set_parallel_split(split);
    m.set_barrier_spin(1e-6 * spin_us);
    const coupling::BaseMotion motion = coupling::make_motion(plan, plan.shake_duration, m.dt());
    m.set_pre_force_hook([&](dem::Model& mm) {
      const double t = mm.time() - t0;
      for (int gr : b.moving_groups) mm.set_wall_group_velocity(gr, {motion.vel_at(t), 0.0});
    });
    if (skip > 0) m.run_until(t0 + skip);
    if (memory) print_memory(m, load.empty() ? "after the skip" : "loaded");
    if (!save.empty()) {
      std::ofstream out(save, std::ios::binary);
      out.write(reinterpret_cast<const char*>(&t0), sizeof t0);
      const std::string st = m.write_state();
      out.write(st.data(), static_cast<std::streamsize>(st.size()));
      std::fprintf(stderr, "es_window: state at t = %.4f s (shake time %.4f s) written to %s\n", m.time(), m.time() - t0,
                   save.c_str());
      return out ? 0 : 1;
    }
    const dem::StepTimes before = m.step_times();  // work_by_thread and wait_by_thread: empty when loaded
    const double tw = m.time() - t0;
    Stopwatch sw;
    const std::clock_t c0 = std::clock();
    m.step(steps);
    const double wall = sw.seconds();
    const double cpu = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
    const dem::StepTimes T = m.step_times();
    const dem::Model::ParallelSplit sp = m.parallel_split();
    const double n = static_cast<double>(m.size());
    const auto es = m.effective_stress_summary();
    std::printf("ryudo_es: %.3f s for %ld steps of %.0f discs = %.2f M particle-steps/s (shake window t = %.3f-%.3f s, %d thread(s))\n",
                wall, steps, n, n * steps / wall / 1e6, tw, m.time() - t0, threads);
    std::printf("ryudo_es_cpu: %.3f s CPU time = %.2f M particle-steps per CPU-second\n", cpu, n * steps / cpu / 1e6);
    std::printf("ryudo_es_physics: contacts %zu, u/sigma_ini mean %.9f max %.9f, state %016llx (end of the window)\n",
                m.contact_count(true), es.mean_ratio, es.max_ratio, static_cast<unsigned long long>(dem::state_hash(m)));
    std::printf("ryudo_es_phases: pairs %.3f s, walls %.3f s, rebuild %.3f s, integrate %.3f s\n", T.pairs - before.pairs,
                T.walls - before.walls, T.rebuild - before.rebuild, T.integrate - before.integrate);
    if (threads > 1)
      std::printf("ryudo_es_split: %s; at the end %d threads, %zu interior and %zu boundary discs\n",
                  split ? "on" : "off (--no-split)", sp.threads, sp.interior, sp.boundary);
    if (memory) print_memory(m, "end of the window");
    for (std::size_t t = 0; t < T.work_by_thread.size(); ++t) {
      const dem::StepTimes::ThreadWork& w = T.work_by_thread[t];
      const dem::StepTimes::ThreadWork w0 = t < before.work_by_thread.size() ? before.work_by_thread[t] : dem::StepTimes::ThreadWork{};
      const double wait = T.wait_by_thread[t] - (t < before.wait_by_thread.size() ? before.wait_by_thread[t] : 0.0);
      std::printf("ryudo_es_thread: %zu: kick-drift %.3f s, passes %.3f s, gather %.3f s, finalize %.3f s, rebuild %.3f s (%s); waited %.3f s (wall)\n", t,
                  w.kick_drift - w0.kick_drift, w.passes - w0.passes, w.gather - w0.gather, w.finalize - w0.finalize, w.rebuild - w0.rebuild,
                  thread_cpu ? "its CPU seconds" : "wall", wait);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_dem_es_window: %s\n", e.what());
    return 1;
  }
  return 0;
}
