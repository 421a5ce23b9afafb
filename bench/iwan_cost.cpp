// Cost per contact update of the shear laws: a linear spring with a Coulomb cap (the reference),
// the closed-form Iwan shear alone, the closed-form effective-stress sand law (Iwan + pore
// pressure + shear cap), and the discrete M = 50 law. Each contact follows its own sinusoidal
// strain history (random amplitude 0.2–5 γ_r and phase, ≈ 40 steps a cycle, so the turning-point
// stack is exercised), the trial state is committed every step as the DEM loop does.
//
//   bench_iwan_cost [contacts=20000] [steps=400] [repeats=5]
// Prints ns per contact update (best of the repeats) and the ratio to the linear law.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "dem/contact/pore.hpp"

using namespace ryudo::dem::contact;

namespace {
constexpr double G0 = 73.6e6, TMAX = 59.0e3, SIG = 98.0e3, PI = 3.14159265358979323846;

struct Linear {
  struct Params {
    double ks, mu;
  };
  struct State {
    double Fs;
  };
  struct Result {
    double Fs;
    State trial;
  };
  static Result step(const Params& p, const State& s, double du, double Fn) {
    double F = s.Fs + p.ks * du;
    const double cap = p.mu * std::max(Fn, 0.0);
    F = std::clamp(F, -cap, cap);
    return {F, {F}};
  }
};

double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Histories {
  std::vector<double> amp, phase;
  int n;
  double dgamma(int i, int k) const {  // strain increment of contact i at step k
    const double w = 2 * PI / 40.0;
    return amp[i] * (std::sin(w * (k + 1) + phase[i]) - std::sin(w * k + phase[i]));
  }
};

template <class F>
double best_ns(int repeats, long updates, F&& run) {
  double best = 1e300;
  for (int r = 0; r < repeats; ++r) {
    const double t0 = now();
    run();
    best = std::min(best, now() - t0);
  }
  return best / updates * 1e9;
}
}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 20000;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 400;
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 5;
  const double gr = TMAX / G0, dc = 0.6, Fb0 = SIG * 0.5;
  Histories h;
  h.n = n;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ua(0.2, 5.0), up(0, 2 * PI);
  for (int i = 0; i < n; ++i) {
    h.amp.push_back(ua(rng) * gr);
    h.phase.push_back(up(rng));
  }
  // Precomputed increments (the same memory traffic for every law).
  std::vector<double> dg(static_cast<std::size_t>(n) * steps);
  for (int k = 0; k < steps; ++k)
    for (int i = 0; i < n; ++i) dg[static_cast<std::size_t>(k) * n + i] = h.dgamma(i, k);
  std::vector<double> force(n);
  const long updates = static_cast<long>(n) * steps;
  double sink = 0;

  // Linear spring, k_s = A_c G0 / d_c (the Iwan small-strain stiffness), μ = τ_max/σ_ini.
  Linear::Params lp{0.5 * G0 / dc, TMAX / SIG};
  std::vector<Linear::State> ls(n);
  const double t_lin = best_ns(repeats, updates, [&] {
    std::fill(ls.begin(), ls.end(), Linear::State{0});
    for (int k = 0; k < steps; ++k) {
      const double* d = &dg[static_cast<std::size_t>(k) * n];
      for (int i = 0; i < n; ++i) {
        const auto r = Linear::step(lp, ls[i], d[i] * dc, Fb0);
        force[i] = r.Fs;
        ls[i] = r.trial;
      }
    }
    sink += force[n / 2];
  });

  const auto hp = Hyperbola::make(G0, TMAX);
  std::vector<IwanClosed::State> is(n);
  const double t_iwan = best_ns(repeats, updates, [&] {
    std::fill(is.begin(), is.end(), IwanClosed::State{});
    for (int k = 0; k < steps; ++k) {
      const double* d = &dg[static_cast<std::size_t>(k) * n];
      for (int i = 0; i < n; ++i) {
        const auto r = IwanClosed::step(hp, is[i], {d[i]});
        force[i] = r.T;
        IwanClosed::commit(is[i], r.trial);
      }
    }
    sink += force[n / 2];
  });

  PoreParams pp;
  pp.sigma_ini = SIG;
  pp.G0 = G0;
  pp.K = 98.133e6;
  pp.alpha = 0.14;
  pp.beta = 1.02;
  pp = PoreParams::make(pp, TMAX);
  SandClosed::Params sp{hp, pp};
  const auto s0 = SandClosed::initial(sp, Fb0, 0.0, SIG, InitialShear::virgin);
  std::vector<SandClosed::State> ss(n);
  const double t_sand = best_ns(repeats, updates, [&] {
    std::fill(ss.begin(), ss.end(), s0);
    for (int k = 0; k < steps; ++k) {
      const double* d = &dg[static_cast<std::size_t>(k) * n];
      for (int i = 0; i < n; ++i) {
        const auto r = SandClosed::step(sp, ss[i], {d[i], Fb0, dc});
        force[i] = r.Fs;
        SandClosed::commit(ss[i], r.trial);
      }
    }
    sink += force[n / 2];
  });

  SandDiscrete::Params dp{IwanDiscrete::Params::make(G0, TMAX), pp};
  const auto d0 = SandDiscrete::initial(dp, Fb0, 0.0, SIG, InitialShear::virgin);
  std::vector<SandDiscrete::State> ds(n);
  const double t_disc = best_ns(repeats, updates, [&] {
    std::fill(ds.begin(), ds.end(), d0);
    for (int k = 0; k < steps; ++k) {
      const double* d = &dg[static_cast<std::size_t>(k) * n];
      for (int i = 0; i < n; ++i) {
        const auto r = SandDiscrete::step(dp, ds[i], {d[i], Fb0, dc});
        force[i] = r.Fs;
        SandDiscrete::commit(ds[i], r.trial);
      }
    }
    sink += force[n / 2];
  });

  // The whole contact update as in the DEM hot loop: geometry, overlap, normal and relative
  // tangential velocity, linear normal force, the shear law, the force into the contact's own slot.
  // Discs on a jittered square lattice, overlapping right and upper neighbours; disc velocities
  // oscillate so that contacts reverse.
  const int side = static_cast<int>(std::sqrt(n / 2.0)) + 1;
  const int nd = side * side;
  const double R = 0.3, dt = 1e-4, kn = 2e8;
  std::vector<double> x(nd), y(nd), vx(nd), vy(nd), w(nd), va(nd), vp(nd);
  std::uniform_real_distribution<double> uj(-0.002, 0.002);
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const int i = a * side + b;
      x[i] = b * 1.99 * R + uj(rng);
      y[i] = a * 1.99 * R + uj(rng);
      va[i] = ua(rng) * gr * 2 * R / (40 * dt) * 0.25;
      vp[i] = up(rng);
    }
  std::vector<std::pair<int, int>> pairs;
  for (int a = 0; a < side; ++a)
    for (int b = 0; b < side; ++b) {
      const int i = a * side + b;
      if (b + 1 < side) pairs.push_back({i, i + 1});
      if (a + 1 < side) pairs.push_back({i, i + side});
    }
  const int nc = static_cast<int>(pairs.size());
  struct Slot {
    double fx, fy, ti, tj;
  };
  std::vector<Slot> slot(nc);
  auto set_velocities = [&](int k) {
    for (int i = 0; i < nd; ++i) {
      const double s1 = std::sin(2 * PI * k / 40.0 + vp[i]);
      vx[i] = va[i] * s1;
      vy[i] = 0.3 * va[i] * s1;
      w[i] = 0.0;
    }
  };
  auto contact_loop = [&](auto&& shear) {
    double t = 0;
    for (int k = 0; k < steps; ++k) {
      set_velocities(k);
      const double t0 = now();
      for (int c = 0; c < nc; ++c) {
        const int i = pairs[c].first, j = pairs[c].second;
        const double dx = x[j] - x[i], dy = y[j] - y[i];
        const double dist = std::sqrt(dx * dx + dy * dy);
        const double ov = 2 * R - dist;
        if (ov <= 0) {
          slot[c] = {0, 0, 0, 0};
          continue;
        }
        const double nx = dx / dist, ny = dy / dist, tx = -ny, ty = nx;
        const double vt = (vx[j] - vx[i]) * tx + (vy[j] - vy[i]) * ty - (w[i] * R + w[j] * R);
        const double du = vt * dt;
        const double Fn = kn * ov;
        const double Fs = shear(c, du, dist, Fn);
        slot[c] = {-Fn * nx + Fs * tx, -Fn * ny + Fs * ty, Fs * R, Fs * R};
      }
      t += now() - t0;
    }
    sink += slot[nc / 2].fx;
    return t / (static_cast<double>(nc) * steps) * 1e9;
  };
  double c_lin = 1e300, c_sand = 1e300, c_disc = 1e300;
  std::vector<Linear::State> cl(nc);
  std::vector<SandClosed::State> cs(nc);
  std::vector<SandDiscrete::State> cd(nc);
  for (int r = 0; r < repeats; ++r) {
    std::fill(cl.begin(), cl.end(), Linear::State{0});
    c_lin = std::min(c_lin, contact_loop([&](int c, double du, double, double Fn) {
      const auto res = Linear::step(lp, cl[c], du, Fn);
      cl[c] = res.trial;
      return res.Fs;
    }));
    std::fill(cs.begin(), cs.end(), s0);
    c_sand = std::min(c_sand, contact_loop([&](int c, double du, double dist, double Fn) {
      const auto res = SandClosed::step(sp, cs[c], {du / dist, Fn, dist});
      SandClosed::commit(cs[c], res.trial);
      return res.Fs;
    }));
    std::fill(cd.begin(), cd.end(), d0);
    c_disc = std::min(c_disc, contact_loop([&](int c, double du, double dist, double Fn) {
      const auto res = SandDiscrete::step(dp, cd[c], {du / dist, Fn, dist});
      SandDiscrete::commit(cd[c], res.trial);
      return res.Fs;
    }));
  }

  unsigned drops = 0;
  int depth = 0;
  for (const auto& s : ss) {
    drops += s.iwan.drops;
    depth = std::max(depth, static_cast<int>(s.iwan.n));
  }
  std::printf("contacts %d, steps %d, best of %d; state bytes: linear %zu, closed sand %zu, discrete sand %zu\n", n,
              steps, repeats, sizeof(Linear::State), sizeof(SandClosed::State), sizeof(SandDiscrete::State));
  std::printf("%-34s %10s %8s\n", "law", "ns/update", "ratio");
  std::printf("%-34s %10.2f %8.2f\n", "linear spring + Coulomb cap", t_lin, 1.0);
  std::printf("%-34s %10.2f %8.2f\n", "Iwan closed form (shear only)", t_iwan, t_iwan / t_lin);
  std::printf("%-34s %10.2f %8.2f\n", "sand law, closed-form Iwan", t_sand, t_sand / t_lin);
  std::printf("%-34s %10.2f %8.2f\n", "sand law, discrete M=50", t_disc, t_disc / t_lin);
  std::printf("turning-point drops %u, deepest stack %d\n", drops, depth);
  std::printf("\nwhole contact update (geometry + normal + shear + force slot), %d contacts, %d discs\n", nc, nd);
  std::printf("%-34s %10.2f %8.2f\n", "linear shear", c_lin, 1.0);
  std::printf("%-34s %10.2f %8.2f\n", "sand law, closed-form Iwan", c_sand, c_sand / c_lin);
  std::printf("%-34s %10.2f %8.2f\n", "sand law, discrete M=50", c_disc, c_disc / c_lin);
  std::printf("(checksum %.3e)\n", sink);
  return 0;
}
