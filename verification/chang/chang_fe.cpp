#include "verification/chang/chang_fe.hpp"

#include <cmath>

namespace ryudo::verification::chang {

FeResult solve_fe_n(const Pile& p, double L, Tip tip, int n_below, beam::MatrixKind springs) {
  using namespace ryudo::beam;
  const double le = L / n_below;
  const int n_above = p.h > 0 ? static_cast<int>(std::ceil(p.h / le - 1e-9)) : 0;
  std::vector<Vec2> nodes;
  for (int i = 0; i < n_above; ++i) nodes.push_back({0.0, p.h - p.h * i / n_above});  // y = −x
  for (int i = 0; i <= n_below; ++i) nodes.push_back({0.0, -L * i / n_below});
  // Only the bending result matters; EA is that of a steel section of the same EI scale.
  Beam b(nodes, ElementProps{p.EI * 1e2, p.EI, 0.0});
  b.set_spring_kind(springs);
  const double ks = p.kh * p.B;
  const double h = p.h;
  b.set_lateral_springs([ks, h](double s) { return s > h ? ks : 0.0; });
  const size_t head = 0, tipn = nodes.size() - 1;
  b.set_load(head, Dof::X, p.H);
  // A moment M_head = EI y'' at the head corresponds to the nodal moment −M_head there.
  b.set_load(head, Dof::R, -p.M_head);
  if (p.head == Head::Fixed) b.fix(head, Dof::R);
  b.fix(tipn, Dof::Y);
  if (tip == Tip::Pinned || tip == Tip::Fixed) b.fix(tipn, Dof::X);
  if (tip == Tip::Fixed) b.fix(tipn, Dof::R);
  const Vec u = solve_static(b);
  FeResult r;
  r.profile = recover(b, u);
  r.elements = static_cast<int>(b.num_elements());
  for (double s : r.profile.s) r.x.push_back(s - p.h);
  return r;
}

FeResult solve_fe(const Pile& p, double L, Tip tip, double le_max, beam::MatrixKind springs) {
  const int n = static_cast<int>(std::ceil(L / le_max - 1e-9));
  return solve_fe_n(p, L, tip, n, springs);
}

Extremum FeResult::nodal_max(bool first_underground, bool use_end_forces) const {
  const auto& M = use_end_forces ? profile.M_end : profile.M;
  const size_t n = M.size();
  size_t k = 0;
  if (first_underground) {
    // first interior node below ground where M has a local extremum
    size_t g = 0;
    while (g < n && x[g] < -1e-12) ++g;
    k = n;
    for (size_t i = std::max<size_t>(g, 1) + 0; i + 1 < n; ++i) {
      if (i == g) continue;
      const double d0 = M[i] - M[i - 1], d1 = M[i + 1] - M[i];
      if ((d0 > 0 && d1 <= 0) || (d0 < 0 && d1 >= 0)) { k = i; break; }
    }
    if (k == n) return {};
  } else {
    for (size_t i = 1; i < n; ++i)
      if (M[i] > M[k]) k = i;
  }
  Extremum e{x[k], M[k], true};
  if (k > 0 && k + 1 < n) {
    // vertex of the parabola through (x_{k−1}, M_{k−1}), (x_k, M_k), (x_{k+1}, M_{k+1})
    const double x0 = x[k - 1], x1 = x[k], x2 = x[k + 1];
    const double m0 = M[k - 1], m1 = M[k], m2 = M[k + 1];
    const double d01 = (m1 - m0) / (x1 - x0), d12 = (m2 - m1) / (x2 - x1);
    const double a = (d12 - d01) / (x2 - x0);
    if (a != 0) {
      const double b = d01 - a * (x0 + x1);
      const double xv = -b / (2 * a);
      if (xv > x0 && xv < x2) {
        e.x = xv;
        e.M = m1 + d01 * (xv - x1) + a * (xv - x0) * (xv - x1);
      }
    }
  }
  return e;
}

}  // namespace ryudo::verification::chang
