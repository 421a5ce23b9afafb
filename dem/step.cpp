// The step: kick-drift-kick with local damping, the neighbour-list rebuild check, the contact,
// wall and bond passes, the serial scatter or the parallel gather (one OpenMP region per step()).
//
// The pair kernels (kernels.hpp) are written branch-free so that the compiler vectorises them; GCC
// does so only with -fno-math-errno (std::sqrt otherwise keeps an errno branch).
#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"
#include <array>
#include <exception>

#include "dem/bonds.hpp"
#include "dem/kernels.hpp"
#include "dem/step_kernels.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif
#include <time.h>

namespace ryudo::dem {

namespace {

inline double sgn(double v) { return (v > 0) - (v < 0); }

// the calling thread's CPU seconds (StepTimes::work_by_thread under Model::set_thread_cpu_times)
inline double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// The parallel step's barrier: sense-reversing on an atomic phase; a thread that must wait uses
// C++20 atomic wait (a short spin, then the futex), so on a machine whose cores are taken by other
// processes the waiting thread sleeps instead of spinning away the time slice the late thread needs
// (libgomp's own barrier spins unless OMP_WAIT_POLICY=passive, which it reads at start-up only).
// The arrive is a release and the departure an acquire: what a thread wrote before the barrier is
// visible to every thread after it, as with `omp barrier`. No arithmetic depends on it.
// wait(f): the last thread to arrive runs f() before it releases the others (a barrier, a section on
// one thread and a second barrier, in one synchronisation): the arrivals' writes are visible to f
// (acq_rel on the count) and f's writes to every thread after it (the release of the phase).
// f must not throw. Returns true on the thread that ran f.
// With spin_s > 0 (Model::set_barrier_spin) a waiting thread first polls the phase for up to spin_s
// seconds (a pause instruction between polls, the clock read every 64 polls), then waits as above.
struct StepBarrier {
  StepBarrier(int n, double spin_s) : n_(n), spin_s_(spin_s) {}
  void wait() { wait([] {}); }
  template <class F>
  bool wait(F&& f) {
    const unsigned ph = phase_.load(std::memory_order_acquire);
    if (count_.fetch_add(1, std::memory_order_acq_rel) == n_ - 1) {
      f();
      count_.store(0, std::memory_order_relaxed);
      phase_.store(ph + 1, std::memory_order_release);
      phase_.notify_all();
      return true;
    }
    if (spin_s_ > 0) {
      const auto t_end = std::chrono::steady_clock::now() + std::chrono::duration<double>(spin_s_);
      for (unsigned k = 1; phase_.load(std::memory_order_acquire) == ph; ++k) {
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if ((k & 63u) == 0 && std::chrono::steady_clock::now() > t_end) break;
      }
    }
    phase_.wait(ph, std::memory_order_acquire);
    return false;
  }
  const int n_;
  const double spin_s_;
  std::atomic<int> count_{0};
  std::atomic<unsigned> phase_{0};
};

}  // namespace

struct StepRunner : StepKernels {
  // the pooled states' overflow blocks of the serial step (and of thread 0 until the parallel region sets each thread's)
  StepRunner(Model& m, Model::Impl& i) : StepKernels(m, i), arena_scope_(i.ovf.ready(1)) {}
  ArenaScope arena_scope_;
  double dt = 0, dtf = 0;
  double overlap_excess = -kInf;
  bool positions_finite = true;

  // first half kick + drift over [lo, hi); returns max squared displacement since rebuild
  double kick_drift(std::size_t lo, std::size_t hi, bool& finite) {
    double md = 0, acc = 0;
    double* __restrict x = M.x_.data(); double* __restrict y = M.y_.data();
    double* __restrict vx = M.vx_.data(); double* __restrict vy = M.vy_.data(); double* __restrict w = M.w_.data();
    const double* __restrict fx = M.fx_.data(); const double* __restrict fy = M.fy_.data(); const double* __restrict tq = M.tq_.data();
    const double* __restrict im = M.invm_.data(); const double* __restrict iI = M.invI_.data();
    const double* __restrict x0 = M.x0_.data(); const double* __restrict y0 = M.y0_.data();
    const std::uint8_t* __restrict fl = M.flags_.data();
    for (std::size_t s = lo; s < hi; ++s) {
      if (fl[s] & kFixed) {
        const int g = M.follow_[s];
        const Vec2 v = g >= 0 ? M.wall_v_[g] : Vec2{};
        vx[s] = v.x; vy[s] = v.y; w[s] = (fl[s] & kSpin) ? w[s] : 0.0;
      } else {
        const double a = dtf * im[s];
        vx[s] += a * fx[s];
        vy[s] += a * fy[s];
        w[s] = (fl[s] & kNoRotation) ? 0.0 : w[s] + dtf * iI[s] * tq[s];
      }
      x[s] += dt * vx[s];
      y[s] += dt * vy[s];
      DiscPack& pk = I.pack[s];
      pk.x = x[s]; pk.y = y[s]; pk.vx = vx[s]; pk.vy = vy[s]; pk.w = w[s];
      const double dx = x[s] - x0[s], dy = y[s] - y0[s];
      const double d2 = dx * dx + dy * dy;
      md = md > d2 ? md : d2;
      acc += d2 + w[s];
    }
    finite = std::isfinite(acc);
    return md;
  }

  // totals -> unbalanced, local damping, second half kick (if kick) over [lo, hi)
  // Returns the local-damping work of [lo, hi) in this step when the energy is tracked (the applied
  // damping force times the full-step velocity, dt), else 0.
  double finalize(std::size_t lo, std::size_t hi, bool kick) {
    const bool en = kick && I.energy_on && M.alpha_ > 0;
    double ework = 0;
    double* __restrict fx = M.fx_.data(); double* __restrict fy = M.fy_.data(); double* __restrict tq = M.tq_.data();
    double* __restrict ux = M.ux_.data(); double* __restrict uy = M.uy_.data(); double* __restrict uq = M.uq_.data();
    double* __restrict vx = M.vx_.data(); double* __restrict vy = M.vy_.data(); double* __restrict w = M.w_.data();
    const double* __restrict m = M.m_.data(); const double* __restrict gs = M.gscale_.data();
    const double* __restrict im = M.invm_.data(); const double* __restrict iI = M.invI_.data();
    const std::uint8_t* __restrict fl = M.flags_.data();
    const double gx = M.gravity_.x, gy = M.gravity_.y, al = M.alpha_;
    for (std::size_t s = lo; s < hi; ++s) {
      const double tx = fx[s] + m[s] * gs[s] * gx, ty = fy[s] + m[s] * gs[s] * gy;
      ux[s] = tx; uy[s] = ty; uq[s] = tq[s];
      double dx = tx, dy = ty, dq = tq[s];
      if (al > 0) {
        dx -= al * std::fabs(tx) * sgn(vx[s]);
        dy -= al * std::fabs(ty) * sgn(vy[s]);
        dq -= al * std::fabs(dq) * sgn(w[s]);
      }
      fx[s] = dx; fy[s] = dy; tq[s] = dq;
      if (kick && !(fl[s] & kFixed)) {
        const double a = dtf * im[s];
        vx[s] += a * dx;
        vy[s] += a * dy;
        w[s] = (fl[s] & kNoRotation) ? 0.0 : w[s] + dtf * iI[s] * dq;
        if (en) ework -= ((dx - tx) * vx[s] + (dy - ty) * vy[s] + (dq - uq[s]) * w[s]) * dt;
      }
    }
    return ework;
  }

  void add_energy(const double* e3) {
    I.e_slider += e3[0];
    I.e_dashpot += e3[1];
    I.e_rolling += e3[2];
  }

  template <class Law, bool Commit>
  double group_pairs_serial(Group<Law>& g, double lim) {
    alignas(64) double bfx[kBlock], bfy[kBlock], bti[kBlock], btj[kBlock];
    const int np = static_cast<int>(g.pi.size());
    double ov = -kInf;
    double e3[3];
    const bool en = Commit && I.energy_on;
    for (int b = 0; b < np; b += kBlock) {
      const int e = std::min(np, b + kBlock);
      ov = std::max(ov, detail::pair_pass<Law, Commit>(g, I.pack.data(), dt, lim, b, e, bfx, bfy, bti, btj,
                                                        en ? e3 : nullptr, M.fx_.data(), M.fy_.data(), M.tq_.data()));
      if (en) add_energy(e3);
    }
    return ov;
  }

  template <class Law, bool Commit>
  double group_walls_serial(Group<Law>& g, double lim, double& power) {
    alignas(64) double bfx[kBlock], bfy[kBlock], btq[kBlock], bpw[kBlock];
    const int np = static_cast<int>(g.wi.size());
    double e3[3];
    const bool en = Commit && I.energy_on;
    double ov = -kInf;
    for (int b = 0; b < np; b += kBlock) {
      const int e = std::min(np, b + kBlock);
      ov = std::max(ov, detail::wall_pass<Law, Commit>(g, M.walls_, M.wall_v_, M.x_.data(), M.y_.data(), M.vx_.data(),
                                                       M.vy_.data(), M.w_.data(), M.r_.data(), M.m_.data(), dt, lim,
                                                       b, e, bfx, bfy, btq, bpw, en ? e3 : nullptr));
      if (en) add_energy(e3);
      for (int p = b; p < e; ++p) {
        const int o = p - b, i = g.wi[p];
        M.fx_[i] += bfx[o]; M.fy_[i] += bfy[o]; M.tq_[i] -= btq[o];
        power += bpw[o];
      }
    }
    return ov;
  }

  // serial force evaluation; kick: second half kick; Commit: commit contact states
  template <bool Commit>
  void forces_serial(bool kick) {
    const std::size_t n = M.x_.size();
    std::fill(M.fx_.begin(), M.fx_.end(), 0.0);
    std::fill(M.fy_.begin(), M.fy_.end(), 0.0);
    std::fill(M.tq_.begin(), M.tq_.end(), 0.0);
    const double lim = M.overlap_limit_;
    double ov = -kInf;
    StepTimes& T = M.times_;
    I.for_groups_indexed([&](int k, auto& g) {
      if (g.pi.empty()) return;
      Stopwatch sw;
      ov = std::max(ov, group_pairs_serial<typename std::decay_t<decltype(g)>::LawT, Commit>(g, lim));
      const double s = sw.seconds();
      T.pairs_by_law[k] += s;
      T.pairs += s;
    });
    double power = 0;
    Stopwatch sw;
    I.for_groups([&](auto& g) {
      ov = std::max(ov, group_walls_serial<typename std::decay_t<decltype(g)>::LawT, Commit>(g, lim, power));
    });
    if (Commit) M.boundary_work_ += power * dt;
    T.walls += sw.seconds();
    if (!I.bonds.id_i.empty()) {
      sw.reset();
      bond_pass<Commit>(I.bonds, I.pack.data(), dt, 0, I.bonds.size(), I.per_L);
      bond_scatter(I.bonds, M.fx_.data(), M.fy_.data(), M.tq_.data());
      T.bonds += sw.seconds();
    }
    overlap_excess = ov;
    Stopwatch s2;
    if (Commit && kick && I.energy_on && M.alpha_ > 0) {  // chunks of kBlock discs, as the parallel step sums them
      for (std::size_t lo = 0; lo < n; lo += kBlock) I.e_damp += finalize(lo, std::min(n, lo + kBlock), kick);
    } else {
      finalize(0, n, kick);
    }
    M.times_.integrate += s2.seconds();
  }

  void move_walls() {
    for (auto& wl : M.walls_) {
      const Vec2 v = M.wall_v_[wl.group];
      wl.a += dt * v;
      wl.b += dt * v;
    }
    for (std::size_t g = 0; g < M.wall_v_.size(); ++g) {
      M.wall_disp_[g] += dt * M.wall_v_[g];
      I.wall_disp_since[g] += dt * M.wall_v_[g];
    }
  }

  double wall_move_since() const {
    double m = 0;
    for (const auto& d : I.wall_disp_since) m = std::max(m, norm(d));
    return m;
  }

  [[noreturn]] void throw_nonfinite() {
    for (std::size_t s = 0; s < M.x_.size(); ++s)
      if (!std::isfinite(M.x_[s]) || !std::isfinite(M.y_[s]) || !std::isfinite(M.vx_[s]) || !std::isfinite(M.w_[s]))
        throw UnstableError(fmt::format("dem: step {}, t = {:.6g} s: disc {} has a non-finite position or velocity "
                                        "(x = {}, y = {}, vx = {}, omega = {}); dt = {:.4g} s",
                                        M.steps_, M.time_, M.id_[s], M.x_[s], M.y_[s], M.vx_[s], M.w_[s], dt));
    throw UnstableError(fmt::format("dem: step {}, t = {:.6g} s: non-finite state", M.steps_, M.time_));
  }

  [[noreturn]] void throw_overlap() {
    const double lim = M.overlap_limit_;
    std::string what = "a contact";
    auto scan = [&](const auto& g) {
      for (std::size_t p = 0; p < g.pi.size(); ++p) {
        const int i = g.pi[p], j = g.pj[p];
        double ddx = M.x_[i] - M.x_[j];
        if (!g.psh.empty()) ddx += g.psh[p];
        const double d = M.r_[i] + M.r_[j] - std::hypot(ddx, M.y_[i] - M.y_[j]);
        if (d > lim * std::min(M.r_[i], M.r_[j])) {
          what = fmt::format("discs {} and {} at ({:.4g}, {:.4g}) overlap by {:.4g} m = {:.3f} R_min", M.id_[i],
                             M.id_[j], M.x_[i], M.y_[i], d, d / std::min(M.r_[i], M.r_[j]));
          return true;
        }
      }
      for (std::size_t p = 0; p < g.wi.size(); ++p) {
        const int i = g.wi[p];
        double dx, dy, dist;
        wall_geom(M.walls_[g.ww[p]], M.x_[i], M.y_[i], dx, dy, dist);
        if (M.r_[i] - dist > lim * M.r_[i]) {
          what = fmt::format("disc {} at ({:.4g}, {:.4g}) overlaps wall {} by {:.4g} m = {:.3f} R", M.id_[i], M.x_[i],
                             M.y_[i], g.ww[p], M.r_[i] - dist, (M.r_[i] - dist) / M.r_[i]);
          return true;
        }
      }
      return false;
    };
    bool found = false;
    I.for_groups([&](const auto& g) { found = found || scan(g); });
    throw UnstableError(fmt::format("dem: step {}, t = {:.6g} s: {} (limit {} R_min); dt = {:.4g} s, dt/dt_crit = {:.3f}",
                                    M.steps_, M.time_, what, lim, dt, dt / M.critical_dt()));
  }

  void prepare() {
    dt = M.dt();
    dtf = 0.5 * dt;
    I.for_es_groups([&](auto& g) { g.rolling_effective = I.rolling_effective; g.rolling_iwan = I.rolling_iwan; });
    // The packed copies: a rebuild writes them; otherwise they are refreshed only when something
    // changed the discs outside a step (pack_dirty), they do not match the discs (a state just
    // read), or forces are to be evaluated here. After a step they hold the half-step velocities,
    // and the next step's kick-drift rewrites every disc's entry before any pass reads one.
    if (I.laws_dirty || I.list_dirty) rebuild();
    else if (I.pack_dirty || I.pack.size() != M.x_.size() || !I.forces_valid) refresh_pack();
    if (!I.forces_valid) {
      forces_serial<false>(false);
      I.forces_valid = true;
    }
  }

  // The step is one list of phases; serial_step runs them in order, parallel_steps runs the same
  // list with phases 1, 3 and 4 split over the threads (fixed disc chunks and pair blocks) and
  // phases 2 and 5 on one thread between barriers:
  //  1. kick_drift   first half kick and drift of the discs (and their packed copies)
  //  2. after_drift  walls moved, time advanced, the pre-force hook, the list rebuild if needed
  //  3. the contact, wall and bond passes (this step's forces; states committed)
  //  4. scatter (serial) or gather (parallel) of the forces, finalize: damping, second half kick
  //  5. end_step     step count, the overlap check, the post-step hook
  // md2: the largest squared disc displacement since the last rebuild; finite: no NaN/inf met.
  // defer_nt > 0 (the parallel step, its own barrier): a rebuild due runs rebuild_begin here and
  // returns true; the caller's defer_nt threads run the rest of it.
  bool after_drift(double md2, bool finite, int defer_nt = 0) {
    Stopwatch sw;
    if (!finite) throw_nonfinite();
    move_walls();
    M.time_ += dt;
    M.times_.other += sw.seconds();
    if (M.pre_force_) {
      sw.reset();
      M.pre_force_(M);
      if (I.pack_dirty) refresh_pack();
      M.times_.hooks += sw.seconds();
    }
    if (I.laws_dirty || I.list_dirty || std::sqrt(md2) + wall_move_since() > 0.5 * M.skin_) {
      if (defer_nt > 0) {
        rebuild_begin(defer_nt);
        return true;
      }
      rebuild();
    }
    return false;
  }
  void end_step(double overlap) {
    ++M.steps_;
    ++M.times_.steps;
    if (overlap > 0) throw_overlap();
    if (M.post_step_) {
      Stopwatch sw;
      M.post_step_(M);
      M.times_.hooks += sw.seconds();
    }
  }

  void serial_step() {
    Stopwatch sw;
    bool finite = true;
    const double md = kick_drift(0, M.x_.size(), finite);
    M.times_.integrate += sw.seconds();
    after_drift(md, finite);
    forces_serial<true>(true);
    end_step(overlap_excess);
  }

#ifdef _OPENMP
  // Runs nsteps steps in one parallel region. With per_step (run_until's callback): after each
  // step, on one thread between the step's last barrier and the next step, the callback, then what
  // the next step(1) would do first (prepare(): dt, a rebuild or forces made stale by the callback),
  // exactly as the serial loop `step(1); per_step(); step(1) ...` does, without a parallel region
  // (fork and join) per step. It stops after a step when the callback returns false (*cb_false set),
  // time() reaches t_stop, or the callback changed what the region was set up for (the disc count,
  // the threads used). Returns the steps taken.
  long parallel_steps(long nsteps, const std::function<bool(Model&)>* per_step = nullptr, double t_stop = 0,
                      bool* cb_false = nullptr) {
    long done = 0;
    const int nt = M.threads_;
    std::vector<double> tmax(static_cast<std::size_t>(nt) * 8, 0.0), tov(static_cast<std::size_t>(nt) * 8, -kInf);
    std::vector<char> tfin(static_cast<std::size_t>(nt) * 64, 1);
    std::exception_ptr err;
    bool stop = false;
    const std::size_t n = M.x_.size();
    const int nchunks = static_cast<int>((n + kBlock - 1) / kBlock);
    // per-thread seconds waited at the step's barriers; thread 0 times its share of each phase
    std::vector<double> twait(static_cast<std::size_t>(nt) * 8, 0.0);
    // per thread: its own seconds of kick-drift, passes, gather, finalize (StepTimes::work_by_thread)
    std::vector<double> twork(static_cast<std::size_t>(nt) * 8, 0.0);
    StepTimes& T = M.times_;
    const bool cpu_clock = T.thread_cpu;
    StepBarrier bar(nt, M.barrier_spin_s_);
    bool rebuild_due = false;  // set on one thread before a barrier, read by all after it
    auto size_energy = [&] {   // the energy's per-block partial sums, for the current lists
      if (!I.energy_on) return;
      std::size_t nbk = 0, nwk = 0;
      I.for_groups([&](const auto& g) {
        nbk += (g.pi.size() + kBlock - 1) / kBlock;
        nwk += (g.wi.size() + kBlock - 1) / kBlock;
      });
      I.eblk.resize(3 * nbk);
      I.wblk.resize(3 * nwk);
      I.dchunk.assign(static_cast<std::size_t>(nchunks), 0.0);
    };
    I.ovf.ready(nt);  // a new thread's free list reserved as well
#pragma omp parallel num_threads(nt)
    {
      const int tid = omp_get_thread_num();
      const ArenaScope arena_scope(I.ovf.arena(tid));  // this thread's overflow blocks
      const bool own_barrier = omp_get_num_threads() == nt;  // the same for every thread of the team
      auto timed_barrier = [&] {
        const double t0 = omp_get_wtime();
        if (own_barrier) {
          bar.wait();
        } else {
#pragma omp barrier
        }
        twait[tid * 8] += omp_get_wtime() - t0;
      };
      // a barrier after which one thread runs f while the others wait, then all go on: one
      // synchronisation with the step's own barrier (the last thread to arrive runs f), else
      // barrier, single, barrier. The time f runs is not counted as that thread's wait.
      auto barrier_then = [&](auto&& f) {
        const double t0 = omp_get_wtime();
        double tf = 0;
        auto timed_f = [&] {
          const double a = omp_get_wtime();
          f();
          tf = omp_get_wtime() - a;
        };
        if (own_barrier) {
          bar.wait(timed_f);
        } else {
#pragma omp barrier
#pragma omp single
          timed_f();
        }
        twait[tid * 8] += omp_get_wtime() - t0 - tf;
      };
      double tp = 0;  // thread 0: start of the phase being timed
      auto phase = [&](double& acc) {
        if (tid != 0) return;
        const double t = omp_get_wtime();
        acc += t - tp;
        tp = t;
      };
      double tw = 0;  // this thread: start of its share of the phase being timed
      auto clock_now = [&] { return cpu_clock ? thread_cpu_seconds() : omp_get_wtime(); };
      auto work = [&](int k) {
        const double t = clock_now();
        twork[tid * 8 + k] += t - tw;
        tw = t;
      };
      // the rebuild's phases: this thread's share (timed as its rebuild work), and a one-thread section
      // after a barrier (likewise, on the thread that runs it; an error stops the region)
      auto share = [&](auto&& f) {
        tw = clock_now();
        f();
        work(4);
      };
      auto section = [&](auto&& f) {
        barrier_then([&] {
          const double c0 = clock_now();
          try {
            f();
          } catch (...) {
            err = std::current_exception();
            stop = true;
          }
          twork[tid * 8 + 4] += clock_now() - c0;
        });
      };
      for (long step = 0; step < nsteps; ++step) {
        double md = 0;
        bool fin = true;
        if (tid == 0) tp = omp_get_wtime();
        tw = clock_now();
#pragma omp for schedule(static) nowait
        for (int c = 0; c < nchunks; ++c) {
          bool f = true;
          const std::size_t lo = static_cast<std::size_t>(c) * kBlock, hi = std::min(n, lo + kBlock);
          md = std::max(md, kick_drift(lo, hi, f));
          fin = fin && f;
          // the totals start at +0 (as forces_serial's fill): interior discs get their contributions
          // added in the passes, the others are assigned by the gather
          std::fill(M.fx_.begin() + lo, M.fx_.begin() + hi, 0.0);
          std::fill(M.fy_.begin() + lo, M.fy_.begin() + hi, 0.0);
          std::fill(M.tq_.begin() + lo, M.tq_.begin() + hi, 0.0);
        }
        tmax[tid * 8] = md;
        tfin[tid * 64] = fin;
        phase(T.integrate);
        work(0);
        barrier_then([&] {
          try {
            double m = 0;
            bool f = true;
            for (int t = 0; t < nt; ++t) { m = std::max(m, tmax[t * 8]); f = f && tfin[t * 64]; }
            const double c0 = clock_now();
            rebuild_due = after_drift(m, f, own_barrier ? nt : 0);
            if (rebuild_due) twork[tid * 8 + 4] += clock_now() - c0;  // its rebuild_begin (and the drift's section)
            else size_energy();
          } catch (...) {
            err = std::current_exception();
            stop = true;
          }
        });
        if (stop) break;
        if (rebuild_due) {  // the rebuild's scan, copies, search and fill over the threads
          share([&] { save_scan(tid, nt); });
          section([&] { save_sort(nt); });
          if (stop) break;
          share([&] { save_copy(tid, nt); });
          section([&] { rebuild_grid(); });
          if (stop) break;
          share([&] { rebuild_search(tid, nt); });
          section([&] { rebuild_place(nt); });
          if (stop) break;
          share([&] { rebuild_fill(tid, nt); });
          section([&] {
            rebuild_due = false;
            rebuild_end();
            size_energy();
          });
          if (stop) break;
        }
        if (tid == 0) tp = omp_get_wtime();
        tw = clock_now();
        // pair blocks over all groups, one block index space (fixed blocks: any thread split
        // computes the same blocks)
        // per group k: blocks [pb[k], pb[k+1]) of the common index space, pairs from poff[k] on
        std::array<int, kLawKinds + 1> pb{}, poff{}, wb{}, woff{};
        I.for_groups_indexed([&](int k, const auto& g) {
          const int np = static_cast<int>(g.pi.size()), nw = static_cast<int>(g.wi.size());
          pb[k + 1] = pb[k] + (np + kBlock - 1) / kBlock;
          poff[k + 1] = poff[k] + np;
          wb[k + 1] = wb[k] + (nw + kBlock - 1) / kBlock;
          woff[k + 1] = woff[k] + nw;
        });
        double ov = -kInf;
        const double lim = M.overlap_limit_;
        int gkb = 0;
        // own: the split's interior discs, whose totals the pass adds to as well (else slots only)
        auto pairs = [&](auto& g, int kb, int off, const std::uint8_t* own) {
          using Law = typename std::decay_t<decltype(g)>::LawT;
          const int npg = static_cast<int>(g.pi.size());
          const int b = kb * kBlock, e = std::min(npg, b + kBlock), o = off + b;
          ov = std::max(ov, detail::pair_pass<Law, true>(g, I.pack.data(), dt, lim, b, e, I.pfx.data() + o,
                                                         I.pfy.data() + o, I.pti.data() + o, I.ptj.data() + o,
                                                         I.energy_on ? I.eblk.data() + 3 * gkb : nullptr,
                                                         own ? M.fx_.data() : nullptr, own ? M.fy_.data() : nullptr,
                                                         own ? M.tq_.data() : nullptr, own));
        };
        // pairs, walls and bonds write disjoint outputs: no barrier between them (nowait), one
        // after the bonds before the gather reads them all
        // thread 0 also times its share by law group (its blocks run in group order: a clock read
        // where the group changes)
        int cg = -1;
        double tg = 0;
        auto group_time = [&](int k) {
          if (tid != 0 || k == cg) return;
          const double t = omp_get_wtime();
          if (cg >= 0) T.pairs_by_law[cg] += t - tg;
          tg = t;
          cg = k;
        };
        // the split (Impl::split_nt): each thread its own blocks, whose contributions to its interior
        // discs it adds as it goes (in pair order); else any static split and a gather of every disc
        const bool owned = own_barrier && I.split_on && I.split_nt == nt && I.split_n == n;
        const int sw1 = nt + 1;
        double* __restrict tfx = M.fx_.data();
        double* __restrict tfy = M.fy_.data();
        double* __restrict ttq = M.tq_.data();
        const std::uint8_t* __restrict own = I.interior.data();
        if (owned) {
          I.for_groups_indexed([&](int k, auto& g) {
            const int* ps = &I.pair_split[static_cast<std::size_t>(k) * sw1];
            for (int kb = ps[tid]; kb < ps[tid + 1]; ++kb) {
              gkb = pb[k] + kb;
              group_time(k);
              pairs(g, kb, poff[k], own);
            }
          });
        } else {
#pragma omp for schedule(static) nowait
          for (int kb = 0; kb < pb[kLawKinds]; ++kb) {
            gkb = kb;
            I.for_groups_indexed([&](int k, auto& g) {
              if (kb >= pb[k] && kb < pb[k + 1]) {
                group_time(k);
                pairs(g, kb - pb[k], poff[k], nullptr);
              }
            });
          }
        }
        group_time(kLawKinds);
        phase(T.pairs);
        auto walls = [&](auto& g, int kb, int off) {
          using Law = typename std::decay_t<decltype(g)>::LawT;
          const int nwg = static_cast<int>(g.wi.size());
          const int b = kb * kBlock, e = std::min(nwg, b + kBlock), o = off + b;
          ov = std::max(ov, detail::wall_pass<Law, true>(g, M.walls_, M.wall_v_, M.x_.data(), M.y_.data(),
                                                         M.vx_.data(), M.vy_.data(), M.w_.data(), M.r_.data(),
                                                         M.m_.data(), dt, lim, b, e, I.wfx.data() + o,
                                                         I.wfy.data() + o, I.wtq.data() + o, I.wpow.data() + o,
                                                         I.energy_on ? I.wblk.data() + 3 * gkb : nullptr));
        };
        if (owned) {
          I.for_groups_indexed([&](int k, auto& g) {
            const int* ws = &I.wall_split[static_cast<std::size_t>(k) * sw1];
            const int nwg = static_cast<int>(g.wi.size());
            for (int kb = ws[tid]; kb < ws[tid + 1]; ++kb) {
              gkb = wb[k] + kb;
              walls(g, kb, woff[k]);
              const int b = kb * kBlock, e = std::min(nwg, b + kBlock), o = woff[k] + b;
              for (int p = b; p < e; ++p) {
                const int i = g.wi[p], q = o + p - b;
                if (own[i]) { tfx[i] += I.wfx[q]; tfy[i] += I.wfy[q]; ttq[i] -= I.wtq[q]; }
              }
            }
          });
        } else {
#pragma omp for schedule(static) nowait
          for (int kb = 0; kb < wb[kLawKinds]; ++kb) {
            gkb = kb;
            I.for_groups_indexed([&](int k, auto& g) {
              if (kb >= wb[k] && kb < wb[k + 1]) walls(g, kb - wb[k], woff[k]);
            });
          }
        }
        phase(T.walls);
        const int nbond = static_cast<int>(I.bonds.size());
        const int bb = (nbond + kBlock - 1) / kBlock;
#pragma omp for schedule(static) nowait
        for (int kb = 0; kb < bb; ++kb)
          bond_pass<true>(I.bonds, I.pack.data(), dt, static_cast<std::size_t>(kb) * kBlock,
                          std::min<std::size_t>(nbond, static_cast<std::size_t>(kb + 1) * kBlock), I.per_L);
        tov[tid * 8] = ov;
        phase(T.bonds);
        work(1);
        timed_barrier();
        if (tid == 0) tp = omp_get_wtime();
        tw = clock_now();
        // gather in the serial scatter's order (owned: the boundary discs only), then damping and the
        // second half kick (each thread finalizes the discs it gathered)
        auto gather = [&](std::size_t s) {
          double fx = 0, fy = 0, tq = 0;
          for (int k = I.csr_begin[s]; k < I.csr_begin[s + 1]; ++k) {
            const int e = I.csr[k], gp = e >> 1;
            if (e & 1) { fx -= I.pfx[gp]; fy -= I.pfy[gp]; tq -= I.ptj[gp]; }
            else { fx += I.pfx[gp]; fy += I.pfy[gp]; tq -= I.pti[gp]; }
          }
          for (int k = I.wcsr_begin[s]; k < I.wcsr_begin[s + 1]; ++k) {
            const int e = I.wcsr[k];
            fx += I.wfx[e]; fy += I.wfy[e]; tq -= I.wtq[e];
          }
          if (nbond)
            for (int k = I.bonds.csr_begin[s]; k < I.bonds.csr_begin[s + 1]; ++k) {
              const int e = I.bonds.csr[k], b = e >> 1;
              if (e & 1) { fx -= I.bonds.ofx[b]; fy -= I.bonds.ofy[b]; tq += I.bonds.otj[b]; }
              else { fx += I.bonds.ofx[b]; fy += I.bonds.ofy[b]; tq += I.bonds.oti[b]; }
            }
          M.fx_[s] = fx; M.fy_[s] = fy; M.tq_[s] = tq;
        };
        auto finalize_chunk = [&](int c) {
          const std::size_t lo = static_cast<std::size_t>(c) * kBlock, hi = std::min(n, lo + kBlock);
          const double ew = finalize(lo, hi, true);
          if (I.energy_on) I.dchunk[c] = ew;
        };
        if (owned) {
          for (int k = I.boundary_begin[tid]; k < I.boundary_begin[tid + 1]; ++k) gather(static_cast<std::size_t>(I.boundary[k]));
          work(2);
          for (int c = I.chunk_split[tid]; c < I.chunk_split[tid + 1]; ++c) finalize_chunk(c);
        } else {  // two loops with the same static schedule: each thread finalizes the chunks it gathered
#pragma omp for schedule(static) nowait
          for (int c = 0; c < nchunks; ++c) {
            const std::size_t lo = static_cast<std::size_t>(c) * kBlock, hi = std::min(n, lo + kBlock);
            for (std::size_t s = lo; s < hi; ++s) gather(s);
          }
          work(2);
#pragma omp for schedule(static) nowait
          for (int c = 0; c < nchunks; ++c) finalize_chunk(c);
        }
        work(3);
        phase(T.integrate);
        barrier_then([&] {
          try {
            double power = 0;
            for (double p : I.wpow) power += p;
            M.boundary_work_ += power * dt;
            if (I.energy_on) {  // in the serial step's order: pair blocks, wall blocks, disc chunks
              for (std::size_t k = 0; k < I.eblk.size(); k += 3) add_energy(&I.eblk[k]);
              for (std::size_t k = 0; k < I.wblk.size(); k += 3) add_energy(&I.wblk[k]);
              if (M.alpha_ > 0) for (double d : I.dchunk) I.e_damp += d;
            }
            double o = -kInf;
            for (int t = 0; t < nt; ++t) o = std::max(o, tov[t * 8]);
            end_step(o);
            ++done;
            if (per_step) {
              if (!(*per_step)(M)) {
                *cb_false = true;
                stop = true;
              } else if (!(M.time_ < t_stop) || M.x_.size() != n || M.threads_used() != nt) {
                stop = true;
              } else {
                prepare();
                if (I.csr_begin.size() != n + 1) build_csr();
                else if (I.split_nt != nt || I.split_n != n) build_split(nt);
              }
            }
          } catch (...) {
            err = std::current_exception();
            stop = true;
          }
        });
        if (stop) break;
      }
    }
    if (T.wait_by_thread.size() < static_cast<std::size_t>(nt)) T.wait_by_thread.resize(nt, 0.0);
    for (int t = 0; t < nt; ++t) T.wait_by_thread[t] += twait[t * 8];
    if (T.work_by_thread.size() < static_cast<std::size_t>(nt)) T.work_by_thread.resize(nt);
    for (int t = 0; t < nt; ++t) {
      StepTimes::ThreadWork& w = T.work_by_thread[t];
      const double* a = &twork[t * 8];
      w.kick_drift += a[0]; w.passes += a[1]; w.gather += a[2]; w.finalize += a[3]; w.rebuild += a[4];
    }
    if (err) std::rethrow_exception(err);
    return done;
  }
#endif
};

void Model::step(long n) {
  StepRunner R(*this, *impl_);
  R.prepare();
#ifdef _OPENMP
  if (n > 0 && threads_used() > 1) {
    if (impl_->csr_begin.size() != x_.size() + 1) R.build_csr();
    if (impl_->split_nt != threads_used() || impl_->split_n != x_.size()) R.build_split(threads_used());
    R.parallel_steps(n);
    return;
  }
#endif
  for (long k = 0; k < n; ++k) R.serial_step();
}

long Model::run_until(double t_end, const std::function<bool(Model&)>& per_step) {
  long k = 0;
  const double h = dt();
  if (!per_step) {
    const double remaining = t_end - time_;
    if (remaining <= 0.5 * h) return 0;
    const long n = static_cast<long>(std::floor(remaining / h + 0.5));
    step(n);
    return n;
  }
  while (time_ < t_end - 0.5 * h) {
#ifdef _OPENMP
    if (threads_used() > 1) {  // the same sequence as below, in one parallel region
      StepRunner R(*this, *impl_);
      R.prepare();
      if (impl_->csr_begin.size() != x_.size() + 1) R.build_csr();
      if (impl_->split_nt != threads_used() || impl_->split_n != x_.size()) R.build_split(threads_used());
      bool cb_false = false;
      k += R.parallel_steps(std::numeric_limits<long>::max(), &per_step, t_end - 0.5 * h, &cb_false);
      if (cb_false) break;
      continue;
    }
#endif
    step(1);
    ++k;
    if (!per_step(*this)) break;
  }
  return k;
}

void Model::update_forces() {
  StepRunner R(*this, *impl_);
  R.prepare();
}

}  // namespace ryudo::dem
