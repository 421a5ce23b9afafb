// ryudo verify chang: Chang's equation (GSL) against the printed values of theory.md §4.6, the
// finite-length solution against the long-pile formulas (βL ≥ 10), the beam FE against the
// same-length, same-tip analytic solution, the FE against the long-pile formulas (L = 20 m), a
// mesh-convergence study, and k_h from the JRA formula. Table 5 pile: EI = 2.06e11 × 1.49e-4 N·m²,
// H = 1e5 N, k_h = 3e7 N/m³. B is printed in every case name: B = 0.30 m (pile discs 2R, the
// per-pile reading) and B = 1 m (the per-metre wall reading) as a second case.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <sstream>

#include "beam/section.hpp"
#include "core/atomic_file.hpp"
#include "verification/paths.hpp"
#include "verification/chang/chang.hpp"
#include "verification/chang/chang_fe.hpp"
#include "verification/chang/reference.hpp"
#include "verification/report.hpp"

namespace ryudo::verification::chang {
namespace {

constexpr double kH = 1.0e5, kKh = 3.0e7;
constexpr double kLe = 0.125;  // FE element length for the Table 5 pile with B = 0.30 m, m
constexpr double kTolY = 1e-5, kTolM = 1e-3, kTolLong = 1e-4;

Pile table5(double B, Head head, double h) {
  Pile p;
  p.EI = beam::kTable5_EI;
  p.kh = kKh;
  p.B = B;
  p.H = kH;
  p.h = h;
  p.head = head;
  return p;
}

// Element length: 0.125 m for B = 0.30 m; for a larger B (larger β) the same β·l, so the
// discretisation error is the same fraction of the solution.
double le_max(double B) {
  const double b0 = table5(0.30, Head::Free, 0).beta(), b = table5(B, Head::Free, 0).beta();
  return b <= b0 ? kLe : kLe * b0 / b;
}

std::string bname(double B) { return fmt::format("B={:.2f}m", B); }
std::string tag(Head hd, double h) { return fmt::format("{}-head h={:g}m", to_string(hd), h); }

void ut(Report& r, const std::string& c, const std::string& q, double measured, const char* text) {
  const Printed p = printed(text);
  r.check(c, q, measured, p.value, p.rel_tol);
}


// Depth profile of FE and analytic values (for tools/fig_chang.py).
void write_profile(const std::string& name, const FeResult& fe, const FinitePile& an) {
  std::ostringstream o;
  o << "depth_m,w_fe_m,w_chang_m,theta_fe_rad,theta_chang_rad,M_fe_Nm,M_chang_Nm,M_end_fe_Nm,V_fe_N,V_chang_N\n";
  for (size_t i = 0; i < fe.x.size(); ++i) {
    const double x = fe.x[i];
    o << fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", x,
                     fe.profile.w[i], an.y(x), fe.profile.theta[i], an.theta(x), fe.profile.M[i],
                     an.M(x), fe.profile.M_end[i], fe.profile.V[i], an.Q(x));
  }
  write_file_atomic(out_root() / "verification" / "chang" / (name + ".csv"), o.str());
}

// Max over nodes of |FE − exact| divided by max over nodes of |exact| (theory.md §5.2).
struct Norms {
  double head_y, y, M;
};
Norms norms(const FeResult& fe, const FinitePile& an) {
  double ey = 0, my = 0, em = 0, mm = 0;
  for (size_t i = 0; i < fe.x.size(); ++i) {
    const double y = an.y(fe.x[i]), m = an.M(fe.x[i]);
    ey = std::max(ey, std::fabs(fe.profile.w[i] - y));
    my = std::max(my, std::fabs(y));
    em = std::max(em, std::fabs(fe.profile.M[i] - m));
    mm = std::max(mm, std::fabs(m));
  }
  return {std::fabs(fe.y_head() / an.y_head() - 1), ey / my, em / mm};
}

void analytic_rows(Report& r) {
  const double B = 0.30;
  const std::string c = "chang/analytic " + bname(B);
  {
    const LongPile lp(table5(B, Head::Free, 0));
    ut(r, c, "beta [1/m]", lp.b, "0.5203341");
    ut(r, c + " free h=0", "y(0) [m]", lp.y(0), "1.156298e-2");
    const auto e = lp.first_extremum();
    ut(r, c + " free h=0", "M_max [N m]", e.M, "6.195961e4");
    ut(r, c + " free h=0", "x(M_max) [m]", e.x, "1.509411");
    // the closed form against the finite solution's Brent root on a 40 m pile (βL = 20.8)
    const FinitePile fp(table5(B, Head::Free, 0), 40, Tip::Free);
    const auto f = fp.first_extremum();
    r.check(c + " free h=0", "M_max Brent (L=40m) vs closed form", f.M, e.M, 1e-9);
    r.check(c + " free h=0", "x(M_max) Brent (L=40m) vs closed form", f.x, e.x, 1e-9);
  }
  {
    const LongPile lp(table5(B, Head::Free, 1));
    const std::string cc = c + " free h=1";
    ut(r, cc, "y(0) [m]", lp.y(0), "1.757959e-2");
    ut(r, cc, "y_head [m]", lp.y_head(), "3.094349e-2");
    const auto e = lp.first_extremum();
    ut(r, cc, "M_max [N m]", e.M, "1.384557e5");
    ut(r, cc, "x(M_max) [m]", e.x, "0.875677");
  }
  {
    const LongPile lp(table5(B, Head::Fixed, 0));
    const std::string cc = c + " fixed h=0";
    ut(r, cc, "y(0) [m]", lp.y(0), "5.781490e-3");
    ut(r, cc, "M_head [N m]", lp.M_head(), "-9.609211e4");
    const auto e = lp.first_extremum();
    ut(r, cc, "M_m [N m]", e.M, "1.997559e4");
    ut(r, cc, "x(M_m) [m]", e.x, "3.018823");
  }
  {
    const LongPile lp(table5(B, Head::Fixed, 1));
    const std::string cc = c + " fixed h=1";
    ut(r, cc, "y(0) [m]", lp.y(0), "8.789796e-3");
    ut(r, cc, "y_head [m]", lp.y_head(), "1.062662e-2");
    ut(r, cc, "M_head [N m]", lp.M_head(), "-1.460921e5");
    ut(r, cc, "M(0) [N m]", lp.M(0), "-4.609211e4");
    const auto e = lp.first_extremum();
    ut(r, cc, "M_m [N m]", e.M, "3.638279e4");
    ut(r, cc, "x(M_m) [m]", e.x, "2.096757");
  }
  struct F { double L; const char *y0, *M, *x; };
  for (const F& f : {F{10, "1.156535e-2", "6.194126e4", "1.508809"}, F{6, "1.160978e-2", "6.148777e4", "1.491104"},
                     F{3, "1.562012e-2", "4.287310e4", "0.977192"}}) {
    const FinitePile fp(table5(B, Head::Free, 0), f.L, Tip::Free);
    const std::string cc = fmt::format("{} finite L={:g}m free-tip free h=0", c, f.L);
    ut(r, cc, "y(0) [m]", fp.y(0), f.y0);
    const auto e = fp.first_extremum();
    ut(r, cc, "M_max [N m]", e.M, f.M);
    ut(r, cc, "x(M_max) [m]", e.x, f.x);
  }
}

// Finite-length solutions reduce to the long-pile ones for βL ≥ 10.
void finite_vs_long_rows(Report& r, double B) {
  for (double L : {20.0, 40.0})
    for (Head hd : {Head::Free, Head::Fixed})
      for (double h : {0.0, 1.0})
        for (Tip tip : {Tip::Free, Tip::Pinned, Tip::Fixed}) {
          const Pile p = table5(B, hd, h);
          const LongPile lp(p);
          const FinitePile fp(p, L, tip);
          const std::string c = fmt::format("chang/finite-vs-long {} L={:g}m bL={:.1f} {}-tip {}", bname(B), L,
                                            lp.b * L, to_string(tip), tag(hd, h));
          r.check(c, "y_head", fp.y_head(), lp.y_head(), kTolLong);
          r.check(c, hd == Head::Free ? "M_max" : "M_m", fp.first_extremum().M, lp.first_extremum().M, kTolLong);
          if (hd == Head::Fixed) r.check(c, "M_head", fp.M_head(), lp.M_head(), kTolLong);
        }
}

// FE (element length ≤ 0.125 m) against the same-length, same-tip analytic solution.
void fe_rows(Report& r, double B, bool write_profiles) {
  for (double L : {10.0, 20.0})
    for (Head hd : {Head::Free, Head::Fixed})
      for (double h : {0.0, 1.0})
        for (Tip tip : {Tip::Free, Tip::Pinned, Tip::Fixed}) {
          const Pile p = table5(B, hd, h);
          const FinitePile an(p, L, tip);
          const FeResult fe = solve_fe(p, L, tip, le_max(B));
          const std::string c = fmt::format("chang/fe {} L={:g}m n={} {}-tip {}", bname(B), L, fe.elements,
                                            to_string(tip), tag(hd, h));
          r.check(c, "y_head", fe.y_head(), an.y_head(), kTolY);
          const bool fixed = hd == Head::Fixed;
          const auto ea = an.first_extremum();
          const std::string mq = fixed ? "M_m" : "M_max";
          r.check(c, mq + " EI w'' (nodal, parabola)", fe.nodal_max(fixed).M, ea.M, kTolM);
          r.check(c, mq + " end forces (nodal, parabola)", fe.nodal_max(fixed, true).M, ea.M, kTolM);
          r.check_abs(c, "x(" + mq + ") end forces [m]", fe.nodal_max(fixed, true).x, ea.x, 0.01);
          if (fixed) {
            r.check(c, "M_head EI w''", fe.profile.M.front(), an.M_head(), kTolM);
            r.check(c, "M_head end forces", fe.profile.M_end.front(), an.M_head(), kTolM);
          }
          if (write_profiles && L == 10 && h == 0 && tip == Tip::Free)
            write_profile(fmt::format("profile_{}_L10_{}_h0", bname(B), to_string(hd)), fe, an);
        }
  // Shorter piles (free tip, free head) as in theory.md §4.6.
  for (double L : {3.0, 6.0}) {
    const Pile p = table5(B, Head::Free, 0);
    const FinitePile an(p, L, Tip::Free);
    const FeResult fe = solve_fe(p, L, Tip::Free, le_max(B));
    const std::string c = fmt::format("chang/fe {} L={:g}m n={} free-tip {}", bname(B), L, fe.elements, tag(Head::Free, 0));
    r.check(c, "y_head", fe.y_head(), an.y_head(), kTolY);
    // On a short, nearly rigid pile the curvature moment carries the bias k_s·w·l²/12 of the
    // linear-in-element EI w'' (1.9e-3 at L = 3 m): reported; the equilibrium moment is checked.
    r.info(c, "M_max EI w'' (nodal, parabola)", fe.nodal_max().M, an.first_extremum().M);
    r.check(c, "M_max end forces (nodal, parabola)", fe.nodal_max(false, true).M, an.first_extremum().M, kTolM);
  }
}

// FE on L = 20 m (βL ≥ 10) against the long-pile formulas.
void fe_long_rows(Report& r, double B) {
  const double L = 20;
  for (Head hd : {Head::Free, Head::Fixed})
    for (double h : {0.0, 1.0}) {
      const Pile p = table5(B, hd, h);
      const LongPile lp(p);
      const FeResult fe = solve_fe(p, L, Tip::Free, le_max(B));
      const std::string c = fmt::format("chang/fe-vs-long {} L={:g}m n={} {}", bname(B), L, fe.elements, tag(hd, h));
      const bool fixed = hd == Head::Fixed;
      r.check(c, "y_head", fe.y_head(), lp.y_head(), kTolY);
      if (h > 0) {
        // the ground node
        size_t g = 0;
        while (fe.x[g] < -1e-12) ++g;
        r.check(c, "y(0)", fe.profile.w[g], lp.y(0), kTolY);
      }
      const std::string mq = fixed ? "M_m" : "M_max";
      r.check(c, mq + " EI w'' (nodal, parabola)", fe.nodal_max(fixed).M, lp.first_extremum().M, kTolM);
      r.check(c, mq + " end forces (nodal, parabola)", fe.nodal_max(fixed, true).M, lp.first_extremum().M, kTolM);
      if (fixed) r.check(c, "M_head EI w''", fe.profile.M.front(), lp.M_head(), kTolM);
    }
}

// Mesh convergence on L = 10 m, free head, free tip, h = 0.
void convergence_rows(Report& r, double B) {
  const double L = 10;
  const Pile p = table5(B, Head::Free, 0);
  const FinitePile an(p, L, Tip::Free);
  // coarsest mesh: β·l ≤ 0.52 (10 elements for B = 0.30 m, 20 for B = 1 m), then halvings
  const int n0 = 10 * static_cast<int>(std::ceil(p.beta() * L / (10 * 0.5204)));
  const int ns[] = {n0, 2 * n0, 4 * n0, 8 * n0, 16 * n0};
  std::vector<Norms> e, el;
  for (int n : ns) {
    e.push_back(norms(solve_fe_n(p, L, Tip::Free, n), an));
    el.push_back(norms(solve_fe_n(p, L, Tip::Free, n, beam::MatrixKind::Lumped), an));
    const std::string c = fmt::format("chang/convergence {} L=10m n={}", bname(B), n);
    r.info(c, "rel err head deflection (consistent springs)", e.back().head_y);
    r.info(c, "max-node err deflection / max|y|", e.back().y);
    r.info(c, "max-node err moment EI w'' / max|M|", e.back().M);
    r.info(c, "rel err head deflection (lumped springs)", el.back().head_y);
  }
  for (size_t i = 0; i + 1 < e.size(); ++i) {
    const std::string c = fmt::format("chang/convergence {} L=10m n={}->{}", bname(B), ns[i], ns[i + 1]);
    const double py = std::log2(e[i].y / e[i + 1].y), pm = std::log2(e[i].M / e[i + 1].M);
    const double pl = std::log2(el[i].head_y / el[i + 1].head_y);
    if (i + 2 < e.size()) {
      r.check(c, "order deflection (max-node norm)", py, 4.0, 0.1);
      r.check(c, "order moment (max-node norm)", pm, 2.0, 0.1);
      r.check(c, "order head deflection, lumped springs", pl, 2.0, 0.1);
    } else {
      // on the finest mesh the deflection error (≈ 5e-9) nears the round-off of the solve
      r.info(c, "order deflection (max-node norm)", py, 4.0);
      r.info(c, "order moment (max-node norm)", pm, 2.0);
      r.info(c, "order head deflection, lumped springs", pl, 2.0);
    }
  }
}

void jra_rows(Report& r) {
  const double EI = beam::kTable5_EI, E0 = 100e6;
  struct J { double alpha, B, D; const char *kh, *beta, *BH, *y0, *M, *x; };
  const J cases[] = {
      {1, 0.30, 0.30, "1.982880e8", "0.8343073", "0.5996497", "2.805035e-3", "3.864247e4", "0.9413775"},
      {2, 0.30, 0.30, "4.260568e8", "1.0101104", nullptr, "1.580557e-3", "3.191700e4", "0.7775370"},
      {1, 1.00, 1.00, "1.364658e8", "1.0267804", nullptr, "1.504817e-3", "3.139882e4", "0.7649135"},
      {1, 1.00, 0.30, "2.2459e8", "1.16297", nullptr, nullptr, nullptr, nullptr},
  };
  for (const J& j : cases) {
    const JraResult k = jra_kh(E0, j.alpha, EI, j.B, j.D);
    const std::string c = fmt::format("chang/jra {} alpha={:g} D(B_H)={:.2f}m", bname(j.B), j.alpha, j.D);
    ut(r, c, "k_h [N/m3]", k.kh, j.kh);
    ut(r, c, "beta [1/m]", k.beta, j.beta);
    if (j.BH) ut(r, c, "B_H [m]", k.BH, j.BH);
    r.info(c, "fixed-point iterations", k.iterations);
    if (j.y0) {
      Pile p = table5(j.B, Head::Free, 0);
      p.kh = k.kh;
      const LongPile lp(p);
      ut(r, c, "y(0) [m]", lp.y(0), j.y0);
      const auto e = lp.first_extremum();
      ut(r, c, "M_max [N m]", e.M, j.M);
      ut(r, c, "x(M_max) [m]", e.x, j.x);
    }
  }
}

// The per-metre wall reading B = 1 m: analytic values reported, FE against analytic checked.
void wall_rows(Report& r) {
  const double B = 1.0;
  const LongPile lp(table5(B, Head::Free, 0));
  const std::string c = "chang/analytic " + bname(B) + " free h=0";
  // β against its definition recomputed independently
  r.check(c, "beta [1/m] vs (k_h B/4EI)^(1/4)", lp.b, std::sqrt(std::sqrt(kKh * B / (4 * beam::kTable5_EI))), 1e-14);
  r.info(c, "y(0) long [m]", lp.y(0));
  r.info(c, "M_max long [N m]", lp.first_extremum().M);
  r.info(c, "x(M_max) long [m]", lp.first_extremum().x);
}

VerifyRegistrar reg("chang", "Chang's equation (GSL) vs beam FE, Table 5 pile, B = 0.30 m and B = 1 m",
                    [](Report& r) {
                      analytic_rows(r);
                      jra_rows(r);
                      r.info("chang/reading " + bname(0.30), "B [m]: pile diameter 2R of the pile discs (per pile)", 0.30);
                      r.info("chang/reading " + bname(1.0), "B [m]: per-metre wall (second case)", 1.0);
                      for (double B : {0.30, 1.0}) {
                        if (B == 1.0) wall_rows(r);
                        finite_vs_long_rows(r, B);
                        fe_rows(r, B, true);
                        fe_long_rows(r, B);
                        convergence_rows(r, B);
                      }
                    });

}  // namespace
}  // namespace ryudo::verification::chang
