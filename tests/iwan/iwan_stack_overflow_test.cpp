// The closed-form Iwan's turning-point stack on overflow (dem/contact/iwan.hpp: 32 points, the innermost pair
// dropped) does not create energy (docs/effective-stress.md §10.2.1). A contact cycling in small nested loops
// overflows the stack; what the drop changes is which branch a later, wider excursion returns on (a stiffer one,
// then a jump back onto the remembered branch at the next stored turning point). Checked against the same Masing
// rules with an unbounded stack, over strain histories nested up to 120 reversals deep: the dissipated energy never
// decreases, the stored energy E_e = W − W_d stays ≥ 0, the work over every period of a periodic history is ≥ 0, and
// every stress jump is upward on an ascending branch or downward on a descending one (it opposes the motion, so it
// takes energy out of the discs).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "dem/contact/iwan.hpp"

using ryudo::dem::contact::Hyperbola;
using ryudo::dem::contact::IwanClosed;

namespace {

// Masing's rules as IwanClosed writes them (closure at the mirror point for the first reversal, else at the previous
// reversal, popped on reaching it), with a stack that never overflows.
struct Unbounded {
  struct Point {
    double gamma, T;
  };
  std::vector<Point> stack;
  double gamma = 0, T = 0, W = 0, Wd = 0, F_branch = 0, D_branch = 0;
  int dir = 0;
  void along(const Hyperbola& p, const Point* top, double g2) {
    if (!top) {
      const auto e = p.eval(g2);
      W += e.F - F_branch;
      Wd += e.D - D_branch;
      T = e.f;
      F_branch = e.F;
      D_branch = e.D;
    } else {
      const auto e = p.eval(0.5 * (g2 - top->gamma));
      W += top->T * (g2 - gamma) + 4.0 * (e.F - F_branch);
      Wd += 2.0 * (e.D - D_branch);
      T = top->T + 2.0 * e.f;
      F_branch = e.F;
      D_branch = e.D;
    }
    gamma = g2;
  }
  void step(const Hyperbola& p, double dg) {
    if (dg == 0.0) return;
    const int d = dg > 0 ? 1 : -1;
    if (dir != 0 && d != dir) {
      stack.push_back({gamma, T});
      F_branch = D_branch = 0.0;
    }
    dir = d;
    const double target = gamma + dg;
    for (;;) {
      const int n = static_cast<int>(stack.size());
      if (n > 0) {
        const double gc = n == 1 ? -stack[0].gamma : stack[n - 2].gamma;
        if (d * (target - gc) >= 0.0 && d * (gc - gamma) >= 0.0) {
          along(p, &stack[n - 1], gc);
          stack.resize(n == 1 ? 0 : n - 2);
          const Point* top = stack.empty() ? nullptr : &stack.back();
          const auto e = p.eval(top ? 0.5 * (gamma - top->gamma) : gamma);
          F_branch = e.F;
          D_branch = e.D;
          T = top ? top->T + 2.0 * e.f : e.f;
          continue;
        }
      }
      along(p, stack.empty() ? nullptr : &stack.back(), target);
      break;
    }
  }
};

// A strain history through the reversal points, in steps of at most h.
template <class F>
void through(const std::vector<double>& points, double g0, double h, F&& each) {
  double g = g0;
  for (double q : points) {
    const int n = std::max(1, static_cast<int>(std::ceil(std::fabs(q - g) / h)));
    for (int k = 0; k < n; ++k) each((q - g) / n);
    g = q;
  }
}

}  // namespace

TEST_CASE("Iwan stack overflow: nested loops past the stack's depth create no energy", "[iwan][stack]") {
  const Hyperbola p = Hyperbola::make(1.0e8, 1.0e5);  // γ_r = 1e-3
  const double gr = p.gamma_r;
  std::mt19937_64 rng(20);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  unsigned long drops = 0;
  long periods = 0, jumps = 0, jumps_against = 0;
  double least_period = 1e300, least_gain = 1e300, least_Ee = 1e300, worst_Wd_fall = 0, largest_T_gap = 0;
  for (int history = 0; history < 300; ++history) {
    // a period of K reversals, mostly (97 %) inside the last half-cycle (nesting deeper than the stack), else beyond
    // it (wiping loops out), amplitude A from 1e-3 to 1 γ_r; the period ends where it began
    const double A = gr * std::pow(10.0, -3.0 + 3.0 * U(rng));
    const int K = 40 + static_cast<int>(80 * U(rng));
    std::vector<double> points;
    double g = 0, lo = -A, hi = A;
    int d = 1;
    for (int k = 0; k < K; ++k) {
      const double span = d > 0 ? hi - g : g - lo;
      const double frac = 0.7 + 0.3 * U(rng);
      const double next = std::clamp(g + d * std::max(1e-6 * A, frac * span * (U(rng) < 0.97 ? 0.97 : 1.5)), -A, A);
      points.push_back(next);
      (d > 0 ? hi : lo) = next;
      g = next;
      d = -d;
    }
    points.push_back(0.0);
    IwanClosed::State s;
    Unbounded r;
    const double scale = p.c * (A / gr) * (A / gr);  // energy scale of a loop of amplitude A [J/m³]
    for (int rep = 0; rep < 40; ++rep) {
      const double W0 = s.W, W0_ref = r.W;
      through(points, 0.0, A * 2e-3, [&](double dg) {
        const double T0 = s.T, Wd0 = s.Wd;
        s = IwanClosed::advanced(p, s, {dg});
        r.step(p, dg);
        worst_Wd_fall = std::min(worst_Wd_fall, (s.Wd - Wd0) / scale);
        least_Ee = std::min(least_Ee, (s.W - s.Wd) / scale);
        largest_T_gap = std::max(largest_T_gap, std::fabs(s.T - r.T) / p.tau_max);
        // a jump: the stress moved by more than the steepest tangent G0 |Δγ| allows
        const double excess = std::fabs(s.T - T0) - p.G0 * std::fabs(dg);
        if (excess > 1e-9 * p.tau_max) {
          ++jumps;
          if ((s.T - T0) * dg < 0) ++jumps_against;  // a jump that would push the motion on
        }
      });
      if (rep >= 2) {  // the steady periods
        least_period = std::min(least_period, (s.W - W0) / scale);
        least_gain = std::min(least_gain, ((s.W - W0) - (r.W - W0_ref)) / scale);  // reported: how far from the unbounded
        ++periods;
      }
    }
    drops += s.drops;
  }
  std::printf("300 periodic histories, 40-120 reversals a period, 40 periods each: %lu pairs dropped, %ld stress jumps (%ld "
              "against the motion); largest |T - T_unbounded| %.3g tau_max; work per period / loop scale: least %.4g, least "
              "excess over the unbounded stack %.4g; least E_e %.3g, largest fall of W_d %.3g (over %ld periods)\n",
              drops, jumps, jumps_against, largest_T_gap, least_period, least_gain, least_Ee, worst_Wd_fall, periods);
  CHECK(drops > 1000);           // the histories do overflow the stack
  CHECK(largest_T_gap > 0.0);    // and the drop does change the stress
  CHECK(worst_Wd_fall >= 0.0);   // W_d never decreases
  CHECK(least_Ee >= -1e-12);     // E_e = W − W_d ≥ 0
  CHECK(least_period >= -1e-12); // no period returns more work than it took
  CHECK(jumps_against == 0);     // no jump pushes the motion on
}
