#include "verification/chang/chang.hpp"

#include <fmt/format.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_roots.h>

#include <cmath>
#include <complex>
#include <functional>

#include "core/error.hpp"

namespace ryudo::verification::chang {

const char* to_string(Head h) { return h == Head::Free ? "free" : "fixed"; }
const char* to_string(Tip t) { return t == Tip::Free ? "free" : t == Tip::Pinned ? "pinned" : "fixed"; }

static void validate(const Pile& p) {
  if (!(p.EI > 0) || !(p.kh > 0) || !(p.B > 0) || !(p.h >= 0))
    throw InputError("", "Chang pile", fmt::format("EI = {:g}, k_h = {:g}, B = {:g}, h = {:g}", p.EI, p.kh, p.B, p.h),
                     "EI > 0, k_h > 0, B > 0, h ≥ 0");
}

double Pile::beta() const { return std::pow(kh * B / (4 * EI), 0.25); }

// Brent on f over [a, b] (f(a)·f(b) < 0).
static double brent(const std::function<double(double)>& f, double a, double b) {
  gsl_function F;
  F.function = [](double x, void* p) { return (*static_cast<const std::function<double(double)>*>(p))(x); };
  F.params = const_cast<std::function<double(double)>*>(&f);
  gsl_root_fsolver* s = gsl_root_fsolver_alloc(gsl_root_fsolver_brent);
  gsl_root_fsolver_set(s, &F, a, b);
  double r = 0.5 * (a + b);
  for (int it = 0; it < 200; ++it) {
    gsl_root_fsolver_iterate(s);
    r = gsl_root_fsolver_root(s);
    const double lo = gsl_root_fsolver_x_lower(s), hi = gsl_root_fsolver_x_upper(s);
    if (gsl_root_test_interval(lo, hi, 0, 1e-15) == GSL_SUCCESS) break;
  }
  gsl_root_fsolver_free(s);
  return r;
}

// ---------------------------------------------------------------------------------------------
LongPile::LongPile(const Pile& pile) : p(pile), b(pile.beta()) {
  validate(p);
  if (p.M_head != 0)
    throw InputError("", "Chang long pile", "a head moment", "M_head = 0 (use FinitePile)");
}

double LongPile::y(double x) const {
  const double bh = b * p.h, e = std::exp(-b * x), c = std::cos(b * x), s = std::sin(b * x);
  if (p.head == Head::Free) return p.H * e * ((1 + bh) * c - bh * s) / (2 * p.EI * b * b * b);
  return p.H * e * ((1 + bh) * c + (1 - bh) * s) / (4 * p.EI * b * b * b);
}
double LongPile::theta(double x) const {
  const double bh = b * p.h, e = std::exp(-b * x), c = std::cos(b * x), s = std::sin(b * x);
  // derivatives of the expressions in y()
  if (p.head == Head::Free) return p.H * e * (-(1 + 2 * bh) * c - s) / (2 * p.EI * b * b);
  return p.H * e * (-2 * bh * c - 2 * s) / (4 * p.EI * b * b);
}
double LongPile::M(double x) const {
  const double bh = b * p.h, e = std::exp(-b * x), c = std::cos(b * x), s = std::sin(b * x);
  if (p.head == Head::Free) return p.H / b * e * (bh * c + (1 + bh) * s);
  return p.H / (2 * b) * e * ((bh - 1) * c + (bh + 1) * s);
}
double LongPile::Q(double x) const {
  const double bh = b * p.h, e = std::exp(-b * x), c = std::cos(b * x), s = std::sin(b * x);
  if (p.head == Head::Free) return p.H * e * (c - (1 + 2 * bh) * s);
  return p.H * e * (c - bh * s);
}
double LongPile::y_head() const {
  const double bh = b * p.h, b3 = b * b * b;
  if (p.head == Head::Free) return p.H * (std::pow(1 + bh, 3) + 0.5) / (3 * p.EI * b3);
  return p.H * (std::pow(1 + bh, 3) + 2) / (12 * p.EI * b3);
}
double LongPile::M_head() const { return p.head == Head::Free ? 0.0 : -p.H * (1 + b * p.h) / (2 * b); }
Extremum LongPile::first_extremum() const {
  const double bh = b * p.h;
  Extremum e;
  e.found = true;
  if (p.head == Head::Free) {
    e.x = std::atan(1 / (1 + 2 * bh)) / b;
    e.M = p.H / (2 * b) * std::sqrt((1 + 2 * bh) * (1 + 2 * bh) + 1) * std::exp(-b * e.x);
  } else {
    e.x = (bh > 0 ? std::atan(1 / bh) : M_PI / 2) / b;
    e.M = p.H / (2 * b) * std::sqrt(1 + bh * bh) * std::exp(-b * e.x);
  }
  return e;
}

// ---------------------------------------------------------------------------------------------
// Basis below ground: φ1 = e^{−βx} cos βx, φ2 = e^{−βx} sin βx, φ3 = e^{β(x−L)} cos βx,
// φ4 = e^{β(x−L)} sin βx; d-th derivative through λ^d with λ = β(∓1 + i).
static void basis(double x, double L, double b, int d, double out[4]) {
  const std::complex<double> l1(-b, b), l2(b, b);
  const std::complex<double> e1 = std::exp(-b * x) * std::complex<double>(std::cos(b * x), std::sin(b * x));
  const std::complex<double> e2 = std::exp(b * (x - L)) * std::complex<double>(std::cos(b * x), std::sin(b * x));
  const std::complex<double> t1 = std::pow(l1, d) * e1, t2 = std::pow(l2, d) * e2;
  out[0] = t1.real();
  out[1] = t1.imag();
  out[2] = t2.real();
  out[3] = t2.imag();
}
// Cubic above ground: d-th derivative of x^k.
static void cubic(double x, int d, double out[4]) {
  for (int k = 0; k < 4; ++k) {
    if (k < d) { out[k] = 0; continue; }
    double c = 1;
    for (int j = 0; j < d; ++j) c *= (k - j);
    out[k] = c * std::pow(x, k - d);
  }
}

FinitePile::FinitePile(const Pile& p, double L, Tip tip) : p_(p), L_(L), b_(p.beta()), tip_(tip) {
  validate(p);
  if (!(L > 0)) throw InputError("", "Chang pile", fmt::format("L = {:g} m", L), "L > 0");
  const bool above = p.h > 0;
  const int n = above ? 8 : 4;
  gsl_matrix* A = gsl_matrix_calloc(n, n);
  gsl_vector* rhs = gsl_vector_calloc(n);
  gsl_vector* sol = gsl_vector_alloc(n);
  int row = 0;
  double f[4];
  auto put_below = [&](double x, int d, double scale) {
    basis(x, L_, b_, d, f);
    for (int k = 0; k < 4; ++k) gsl_matrix_set(A, row, k, scale * f[k]);
  };
  auto put_above = [&](double x, int d, double scale) {
    cubic(x, d, f);
    for (int k = 0; k < 4; ++k) gsl_matrix_set(A, row, 4 + k, scale * f[k]);
  };
  // Each condition is scaled by β^{−d} so all rows are O(1).
  auto sc = [&](int d) { return std::pow(b_, -d); };
  // Tip conditions at x = L.
  int tipd[2];
  if (tip == Tip::Free) { tipd[0] = 2; tipd[1] = 3; }
  else if (tip == Tip::Pinned) { tipd[0] = 0; tipd[1] = 2; }
  else { tipd[0] = 0; tipd[1] = 1; }
  for (int d : tipd) { put_below(L_, d, sc(d)); ++row; }
  const double xh = -p.h;
  if (above) {
    for (int d = 0; d < 4; ++d) {  // continuity at the ground
      put_below(0, d, sc(d));
      put_above(0, d, -sc(d));
      ++row;
    }
    put_above(xh, 3, sc(3));  // EI y''' = H at the head
    gsl_vector_set(rhs, row, sc(3) * p.H / p.EI);
    ++row;
    if (p.head == Head::Free) {
      put_above(xh, 2, sc(2));
      gsl_vector_set(rhs, row, sc(2) * p.M_head / p.EI);
    } else {
      put_above(xh, 1, sc(1));
    }
    ++row;
  } else {
    put_below(0, 3, sc(3));
    gsl_vector_set(rhs, row, sc(3) * p.H / p.EI);
    ++row;
    if (p.head == Head::Free) {
      put_below(0, 2, sc(2));
      gsl_vector_set(rhs, row, sc(2) * p.M_head / p.EI);
    } else {
      put_below(0, 1, sc(1));
    }
    ++row;
  }
  gsl_permutation* perm = gsl_permutation_alloc(n);
  int signum = 0;
  gsl_linalg_LU_decomp(A, perm, &signum);
  const double det = gsl_linalg_LU_det(A, signum);
  if (!std::isfinite(det) || det == 0)
    throw InputError("", "Chang finite pile", "a singular boundary-value system",
                     "a pile with springs (k_h B > 0) and a statically admissible tip");
  gsl_linalg_LU_solve(A, perm, rhs, sol);
  for (int k = 0; k < 4; ++k) c_[k] = gsl_vector_get(sol, k);
  if (above)
    for (int k = 0; k < 4; ++k) a_[k] = gsl_vector_get(sol, 4 + k);
  gsl_permutation_free(perm);
  gsl_vector_free(sol);
  gsl_vector_free(rhs);
  gsl_matrix_free(A);
}

double FinitePile::deriv(double x, int d) const {
  double f[4];
  if (x < 0 && p_.h > 0) {
    cubic(x, d, f);
    return a_[0] * f[0] + a_[1] * f[1] + a_[2] * f[2] + a_[3] * f[3];
  }
  basis(x, L_, b_, d, f);
  return c_[0] * f[0] + c_[1] * f[1] + c_[2] * f[2] + c_[3] * f[3];
}

std::vector<Extremum> FinitePile::extrema(int grid) const {
  std::vector<Extremum> out;
  const std::function<double(double)> q = [this](double x) { return deriv(x, 3); };
  double x0 = 0, q0 = q(0);
  for (int i = 1; i <= grid; ++i) {
    const double x1 = L_ * i / grid, q1 = q(x1);
    // The free tip has Q(L) = 0 exactly: not an interior extremum.
    if (q0 != 0 && q1 != 0 && (q0 < 0) != (q1 < 0) && !(i == grid && tip_ == Tip::Free)) {
      const double r = brent(q, x0, x1);
      out.push_back({r, M(r), true});
    }
    x0 = x1;
    q0 = q1;
  }
  return out;
}

Extremum FinitePile::first_extremum() const {
  auto e = extrema();
  return e.empty() ? Extremum{} : e.front();
}

Extremum FinitePile::max_abs_moment() const {
  Extremum best{-p_.h, M(-p_.h), true};
  auto consider = [&](double x, double m) {
    if (std::fabs(m) > std::fabs(best.M)) best = {x, m, true};
  };
  consider(0, M(0));
  consider(L_, M(L_));
  for (auto& e : extrema()) consider(e.x, e.M);
  return best;
}

// ---------------------------------------------------------------------------------------------
JraResult jra_kh(double E0, double alpha, double EI, double B, double D) {
  if (!(E0 > 0) || !(alpha > 0) || !(EI > 0) || !(B > 0) || !(D > 0))
    throw InputError("", "JRA k_h", fmt::format("E0 = {:g}, α = {:g}, EI = {:g}, B = {:g}, D = {:g}", E0, alpha, EI, B, D),
                     "all > 0");
  const double kh0 = alpha * E0 / 0.3;
  JraResult r;
  r.kh = kh0;
  for (r.iterations = 1; r.iterations <= 500; ++r.iterations) {
    r.beta = std::pow(r.kh * B / (4 * EI), 0.25);
    r.BH = std::sqrt(D / r.beta);
    const double k_new = kh0 * std::pow(r.BH / 0.3, -0.75);
    const double change = std::fabs(k_new - r.kh) / k_new;
    r.kh = k_new;
    if (change < 1e-15) break;
  }
  r.beta = std::pow(r.kh * B / (4 * EI), 0.25);
  r.BH = std::sqrt(D / r.beta);
  return r;
}

}  // namespace ryudo::verification::chang
