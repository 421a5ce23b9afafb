#pragma once
// Chang's equation (Y. L. Chang, 1937) for a laterally loaded pile on Winkler springs
// (theory.md §4): EI y'''' + k_h B y = 0 below ground, EI y'''' = 0 above ground (x ∈ [−h, 0]).
// x = depth (positive down), y = deflection in the direction of the head load H,
// M = EI y'', Q = EI y''' (Q = H at the head).
//
// Long (semi-infinite) pile: closed forms (§4.2, §4.3). Finite length L with a free, pinned or
// fixed tip: the 4×4 (h = 0) or 8×8 (h > 0) system of §4.4 solved by GSL LU in the numerically
// scaled basis; maximum moment where Q = 0 by GSL Brent. k_h from the Japan Road Association
// formula by fixed-point iteration (§4.5).
//
// B (the width in k_h·B) is always an explicit input: B = 0.30 m (pile discs 2R, per-pile
// reading) or B = 1 m (per-metre wall reading).
#include <vector>

namespace ryudo::verification::chang {

enum class Head { Free, Fixed };
enum class Tip { Free, Pinned, Fixed };
const char* to_string(Head h);
const char* to_string(Tip t);

struct Pile {
  double EI = 0;      // N·m² (per metre or per pile, consistent with B)
  double kh = 0;      // N/m³
  double B = 0;       // m
  double H = 0;       // N, head load
  double h = 0;       // m, load height above ground (head at x = −h)
  Head head = Head::Free;
  double M_head = 0;  // N·m, applied head moment (free head only), M = EI y'' at x = −h
  double beta() const;  // (k_h B / 4EI)^{1/4}, 1/m
};

struct Extremum {
  double x = 0, M = 0;
  bool found = false;
};

// Closed-form long pile (§4.2 free head, §4.3 fixed head; M_head = 0).
struct LongPile {
  explicit LongPile(const Pile& p);
  double y(double x) const;      // x ≥ 0
  double theta(double x) const;  // x ≥ 0
  double M(double x) const;      // x ≥ 0
  double Q(double x) const;      // x ≥ 0
  double y_head() const;
  double M_head() const;         // 0 (free) or −H(1+βh)/(2β) (fixed)
  // First extremum of M below ground (Q = 0): the maximum moment for a free head, the
  // underground extreme M_m for a fixed head.
  Extremum first_extremum() const;
  Pile p;
  double b;
};

class FinitePile {
 public:
  FinitePile(const Pile& p, double L, Tip tip);
  // Derivative d (0..3) of y at depth x ∈ [−h, L].
  double deriv(double x, int d) const;
  double y(double x) const { return deriv(x, 0); }
  double theta(double x) const { return deriv(x, 1); }
  double M(double x) const { return p_.EI * deriv(x, 2); }
  double Q(double x) const { return p_.EI * deriv(x, 3); }
  double y_head() const { return y(-p_.h); }
  double M_head() const { return M(-p_.h); }
  // Every x in (0, L) where Q = 0 (grid scan, refined by Brent), in order of depth.
  std::vector<Extremum> extrema(int grid = 4000) const;
  Extremum first_extremum() const;
  // Largest |M| over the roots of Q and the ends (head, ground, tip): the signed moment.
  Extremum max_abs_moment() const;
  double length() const { return L_; }
  const Pile& pile() const { return p_; }
  double beta() const { return b_; }

 private:
  Pile p_;
  double L_, b_;
  Tip tip_;
  double c_[4] = {0, 0, 0, 0};  // below ground
  double a_[4] = {0, 0, 0, 0};  // above ground cubic a0 + a1 x + a2 x² + a3 x³
};

// k_H = k_H0 (B_H/0.3)^{−3/4}, k_H0 = α E0/0.3, B_H = √(D/β), β = (k_H B/(4EI))^{1/4} (SI).
struct JraResult {
  double kh = 0, beta = 0, BH = 0;
  int iterations = 0;
};
JraResult jra_kh(double E0, double alpha, double EI, double B, double D_for_BH);

}  // namespace ryudo::verification::chang
