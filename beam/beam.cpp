#include "beam/beam.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/Dense>
#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/error.hpp"

namespace ryudo::beam {

namespace {

using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat4 = Eigen::Matrix<double, 4, 4>;

// Hermite cubic shape functions on ξ ∈ [0, 1] for (w1, θ1, w2, θ2) and their s-derivatives.
Eigen::Vector4d hermite(double xi, double l) {
  const double x2 = xi * xi, x3 = x2 * xi;
  return {1 - 3 * x2 + 2 * x3, l * (xi - 2 * x2 + x3), 3 * x2 - 2 * x3, l * (-x2 + x3)};
}
Eigen::Vector4d hermite_d1(double xi, double l) {
  const double x2 = xi * xi;
  return {(-6 * xi + 6 * x2) / l, 1 - 4 * xi + 3 * x2, (6 * xi - 6 * x2) / l, -2 * xi + 3 * x2};
}
Eigen::Vector4d hermite_d2(double xi, double l) {
  return {(-6 + 12 * xi) / (l * l), (-4 + 6 * xi) / l, (6 - 12 * xi) / (l * l), (-2 + 6 * xi) / l};
}

// Local index of the bending DOFs (w1, θ1, w2, θ2) and axial DOFs (u1, u2) in (u1,w1,θ1,u2,w2,θ2).
constexpr int kBend[4] = {1, 2, 4, 5};
constexpr int kAx[2] = {0, 3};

// 4-point Gauss–Legendre on [0, 1]: exact to degree 7 (Hermite × Hermite × linear spring = 7).
constexpr double kGx[4] = {0.06943184420297371, 0.33000947820757187, 0.6699905217924281,
                           0.9305681557970262};
constexpr double kGw[4] = {0.17392742256872692, 0.3260725774312731, 0.3260725774312731,
                           0.17392742256872692};

// Consistent matrix ∫₀ˡ k(s) N Nᵀ ds for a linear k (bending shape functions).
Mat4 consistent_bending(double l, double ka, double kb) {
  Mat4 m = Mat4::Zero();
  for (int g = 0; g < 4; ++g) {
    const double k = ka * (1 - kGx[g]) + kb * kGx[g];
    const Eigen::Vector4d n = hermite(kGx[g], l);
    m += (kGw[g] * l * k) * n * n.transpose();
  }
  return m;
}

struct Factor {
  std::vector<int> free_of;   // full DOF → reduced index, −1 where fixed
  std::vector<int> full_of;   // reduced index → full DOF
  SpMat reduced;
  Eigen::CholmodDecomposition<SpMat, Eigen::Lower> chol;

  void build(const Beam& beam, const SpMat& full, const char* what) {
    const int n = beam.num_dofs();
    free_of.assign(n, -1);
    full_of.clear();
    for (int i = 0; i < n; ++i)
      if (!beam.is_fixed(i)) {
        free_of[i] = static_cast<int>(full_of.size());
        full_of.push_back(i);
      }
    if (full_of.empty())
      throw InputError("", "beam supports", "every degree of freedom is fixed",
                       "at least one free degree of freedom");
    std::vector<Eigen::Triplet<double>> trip;
    for (int c = 0; c < full.outerSize(); ++c)
      for (SpMat::InnerIterator it(full, c); it; ++it) {
        const int r = free_of[it.row()], cc = free_of[it.col()];
        if (r >= 0 && cc >= 0) trip.emplace_back(r, cc, it.value());
      }
    reduced.resize(static_cast<int>(full_of.size()), static_cast<int>(full_of.size()));
    reduced.setFromTriplets(trip.begin(), trip.end());
    chol.compute(reduced);
    if (chol.info() != Eigen::Success) {
      throw InputError("", "beam supports", fmt::format("the {} matrix is singular or not positive "
                                                        "definite (a mechanism)", what),
                       "supports or springs that restrain every rigid-body motion (axial, lateral "
                       "and rotation)");
    }
  }
  Vec gather(const Vec& full) const {
    Vec r(full_of.size());
    for (size_t i = 0; i < full_of.size(); ++i) r[i] = full[full_of[i]];
    return r;
  }
};

}  // namespace

// ---------------------------------------------------------------------------------------------
Beam::Beam(std::vector<Vec2> nodes, ElementProps props) : nodes_(std::move(nodes)) {
  if (nodes_.size() < 2)
    throw InputError("", "beam nodes", fmt::format("{} node(s)", nodes_.size()), "at least 2 nodes");
  if (!(props.EI > 0) || !(props.EA > 0) || !(props.rhoA >= 0))
    throw InputError("", "beam section",
                     fmt::format("EA = {:g} N, EI = {:g} N·m², ρA = {:g} kg/m", props.EA, props.EI,
                                 props.rhoA),
                     "EA > 0, EI > 0, ρA ≥ 0");
  const size_t ne = nodes_.size() - 1;
  arc_.assign(nodes_.size(), 0.0);
  for (size_t e = 0; e < ne; ++e) {
    const Vec2 d = nodes_[e + 1] - nodes_[e];
    const double l = norm(d);
    if (!(l > 0))
      throw InputError("", fmt::format("beam element {}", e), "zero length (coincident nodes)",
                       "distinct consecutive nodes");
    len_.push_back(l);
    t_.push_back(d / l);
    arc_[e + 1] = arc_[e] + l;
  }
  props_.assign(ne, props);
  k_lat_.assign(ne, {0.0, 0.0});
  k_ax_.assign(ne, {0.0, 0.0});
  fixed_.assign(num_dofs(), 0);
  presc_.assign(num_dofs(), 0.0);
  load_ = Vec::Zero(num_dofs());
  elem_load_.assign(ne, Eigen::Matrix<double, 6, 1>::Zero());
}

std::pair<size_t, double> Beam::locate(double s) const {
  const size_t ne = num_elements();
  if (s <= 0) return {0, 0.0};
  if (s >= arc_.back()) return {ne - 1, 1.0};
  size_t e = static_cast<size_t>(std::upper_bound(arc_.begin(), arc_.end(), s) - arc_.begin()) - 1;
  e = std::min(e, ne - 1);
  return {e, std::clamp((s - arc_[e]) / len_[e], 0.0, 1.0)};
}

void Beam::set_props(size_t e, ElementProps p) {
  if (!(p.EI > 0) || !(p.EA > 0) || !(p.rhoA >= 0))
    throw InputError("", fmt::format("beam element {} section", e),
                     fmt::format("EA = {:g}, EI = {:g}, ρA = {:g}", p.EA, p.EI, p.rhoA),
                     "EA > 0, EI > 0, ρA ≥ 0");
  props_.at(e) = p;
}

static void check_spring(size_t e, double a, double b) {
  if (!(a >= 0) || !(b >= 0) || !std::isfinite(a) || !std::isfinite(b))
    throw InputError("", fmt::format("beam element {} springs", e), fmt::format("k = {:g}, {:g} N/m²", a, b),
                     "finite spring moduli ≥ 0");
}
void Beam::set_lateral_springs(size_t e, double a, double b) { check_spring(e, a, b); k_lat_.at(e) = {a, b}; }
void Beam::set_axial_springs(size_t e, double a, double b) { check_spring(e, a, b); k_ax_.at(e) = {a, b}; }
void Beam::set_lateral_springs(const std::function<double(double)>& k) {
  for (size_t e = 0; e < num_elements(); ++e) {
    const double eps = 1e-9 * len_[e];
    set_lateral_springs(e, k(arc_[e] + eps), k(arc_[e + 1] - eps));
  }
}
void Beam::set_axial_springs(const std::function<double(double)>& k) {
  for (size_t e = 0; e < num_elements(); ++e) {
    const double eps = 1e-9 * len_[e];
    set_axial_springs(e, k(arc_[e] + eps), k(arc_[e + 1] - eps));
  }
}

void Beam::fix(size_t node, Dof d, double value) {
  const int i = dof(node, d);
  fixed_.at(i) = 1;
  presc_[i] = value;
}
void Beam::release(size_t node, Dof d) {
  const int i = dof(node, d);
  fixed_.at(i) = 0;
  presc_[i] = 0;
}
void Beam::set_prescribed(size_t node, Dof d, double value) {
  const int i = dof(node, d);
  if (!fixed_.at(i))
    throw InputError("", fmt::format("beam node {} dof {}", node, static_cast<int>(d)),
                     "a prescribed value for a free degree of freedom", "fix() it first");
  presc_[i] = value;
}

Mat6 Beam::rotation(size_t e) const {
  const Vec2 t = t_[e], n = perp(t);
  Mat6 r = Mat6::Zero();
  for (int b = 0; b < 2; ++b) {
    const int o = 3 * b;
    r(o, o) = t.x;
    r(o, o + 1) = t.y;
    r(o + 1, o) = n.x;
    r(o + 1, o + 1) = n.y;
    r(o + 2, o + 2) = 1;
  }
  return r;
}

Mat6 Beam::local_stiffness(size_t e) const {
  const double l = len_[e], EI = props_[e].EI, EA = props_[e].EA;
  Mat4 kb;
  kb << 12, 6 * l, -12, 6 * l, 6 * l, 4 * l * l, -6 * l, 2 * l * l, -12, -6 * l, 12, -6 * l, 6 * l,
      2 * l * l, -6 * l, 4 * l * l;
  kb *= EI / (l * l * l);
  const double ka = k_lat_[e][0], kbend = k_lat_[e][1];
  if (ka > 0 || kbend > 0) {
    if (spring_kind_ == MatrixKind::Consistent) {
      kb += consistent_bending(l, ka, kbend);
    } else {
      kb(0, 0) += l * (2 * ka + kbend) / 6;
      kb(2, 2) += l * (ka + 2 * kbend) / 6;
    }
  }
  Eigen::Matrix2d kx;
  kx << 1, -1, -1, 1;
  kx *= EA / l;
  const double xa = k_ax_[e][0], xb = k_ax_[e][1];
  if (xa > 0 || xb > 0) {
    if (spring_kind_ == MatrixKind::Consistent) {
      // ∫ k L Lᵀ with linear L and linear k
      kx(0, 0) += l * (3 * xa + xb) / 12;
      kx(0, 1) += l * (xa + xb) / 12;
      kx(1, 0) += l * (xa + xb) / 12;
      kx(1, 1) += l * (xa + 3 * xb) / 12;
    } else {
      kx(0, 0) += l * (2 * xa + xb) / 6;
      kx(1, 1) += l * (xa + 2 * xb) / 6;
    }
  }
  Mat6 k = Mat6::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) k(kBend[i], kBend[j]) = kb(i, j);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) k(kAx[i], kAx[j]) = kx(i, j);
  return k;
}

Mat6 Beam::local_mass(size_t e) const {
  const double l = len_[e], m = props_[e].rhoA * l;
  Mat6 out = Mat6::Zero();
  if (mass_kind_ == MatrixKind::Consistent) {
    Mat4 mb;
    mb << 156, 22 * l, 54, -13 * l, 22 * l, 4 * l * l, 13 * l, -3 * l * l, 54, 13 * l, 156, -22 * l,
        -13 * l, -3 * l * l, -22 * l, 4 * l * l;
    mb *= m / 420;
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) out(kBend[i], kBend[j]) = mb(i, j);
    out(0, 0) = out(3, 3) = m / 3;
    out(0, 3) = out(3, 0) = m / 6;
  } else {  // HRZ: diagonal of the consistent matrix scaled to the element mass
    out(0, 0) = out(3, 3) = m / 2;
    out(1, 1) = out(4, 4) = m / 2;
    out(2, 2) = out(5, 5) = m * l * l / 78;
  }
  return out;
}

static SpMat assemble(const Beam& b, Mat6 (Beam::*local)(size_t) const) {
  std::vector<Eigen::Triplet<double>> trip;
  trip.reserve(36 * b.num_elements());
  for (size_t e = 0; e < b.num_elements(); ++e) {
    const Mat6 r = b.rotation(e);
    const Mat6 g = r.transpose() * (b.*local)(e) * r;
    const int d0 = Beam::dof(e, Dof::X);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j)
        if (g(i, j) != 0) trip.emplace_back(d0 + i, d0 + j, g(i, j));
  }
  SpMat m(b.num_dofs(), b.num_dofs());
  m.setFromTriplets(trip.begin(), trip.end());
  return m;
}
SpMat Beam::stiffness() const { return assemble(*this, &Beam::local_stiffness); }
SpMat Beam::mass() const { return assemble(*this, &Beam::local_mass); }

Eigen::Matrix<double, 6, 1> Beam::local_displacements(size_t e, const Vec& u) const {
  return rotation(e) * u.segment<6>(dof(e, Dof::X));
}

Beam::PointState Beam::point_state(const Vec& u, double s) const {
  const auto [e, xi] = locate(s);
  const auto d = local_displacements(e, u);
  const double l = len_[e];
  const Eigen::Vector4d wb(d[1], d[2], d[4], d[5]);
  const double w = hermite(xi, l).dot(wb), th = hermite_d1(xi, l).dot(wb);
  const double ua = (1 - xi) * d[0] + xi * d[3];
  return {t_[e] * ua + normal(e) * w, th};
}

void Beam::add_point_load(double s, Vec2 force, double moment) {
  const auto [e, xi] = locate(s);
  const double l = len_[e];
  const double fa = dot(force, t_[e]), fl = dot(force, normal(e));
  Eigen::Matrix<double, 6, 1> f = Eigen::Matrix<double, 6, 1>::Zero();
  f[0] = (1 - xi) * fa;
  f[3] = xi * fa;
  const Eigen::Vector4d nb = hermite(xi, l) * fl + hermite_d1(xi, l) * moment;
  for (int i = 0; i < 4; ++i) f[kBend[i]] += nb[i];
  elem_load_[e] += f;
  load_.segment<6>(dof(e, Dof::X)) += rotation(e).transpose() * f;
}

// ---------------------------------------------------------------------------------------------
std::array<double, 6> element_end_resultants(const Beam& beam, size_t e, const Vec& u) {
  const auto d = beam.local_displacements(e, u);
  const Eigen::Matrix<double, 6, 1> f = beam.local_stiffness(e) * d - beam.element_loads(e);
  return {-f[0], f[1], -f[2], f[3], -f[4], f[5]};
}

Profile recover(const Beam& beam, const Vec& u) {
  const size_t nn = beam.num_nodes(), ne = beam.num_elements();
  Profile p;
  p.s.resize(nn);
  for (auto* v : {&p.u, &p.w, &p.theta, &p.N, &p.M, &p.M_end, &p.V}) v->assign(nn, 0.0);
  std::vector<int> count(nn, 0);
  for (size_t e = 0; e < ne; ++e) {
    const auto d = beam.local_displacements(e, u);
    const double l = beam.length(e), EI = beam.props(e).EI;
    const Eigen::Vector4d wb(d[1], d[2], d[4], d[5]);
    const auto r = element_end_resultants(beam, e, u);
    for (int end = 0; end < 2; ++end) {
      const size_t n = e + end;
      p.u[n] += d[3 * end];
      p.w[n] += d[3 * end + 1];
      p.theta[n] += d[3 * end + 2];
      p.N[n] += r[3 * end];
      p.V[n] += r[3 * end + 1];
      p.M_end[n] += r[3 * end + 2];
      p.M[n] += EI * hermite_d2(end, l).dot(wb);
      ++count[n];
    }
  }
  for (size_t n = 0; n < nn; ++n) {
    p.s[n] = beam.arc(n);
    for (auto* v : {&p.u, &p.w, &p.theta, &p.N, &p.M, &p.M_end, &p.V}) (*v)[n] /= count[n];
  }
  return p;
}

// ---------------------------------------------------------------------------------------------
struct StaticSolver::Impl {
  SpMat K;
  Factor f;
};

StaticSolver::StaticSolver(const Beam& beam) : beam_(beam), impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  impl_->K = beam.stiffness();
  impl_->f.build(beam, impl_->K, "stiffness");
  guard.release();
}
StaticSolver::~StaticSolver() { delete impl_; }

Vec StaticSolver::solve(const Vec& f) const {
  const int n = beam_.num_dofs();
  Vec up = Vec::Zero(n);
  for (int i = 0; i < n; ++i)
    if (beam_.is_fixed(i)) up[i] = beam_.prescribed(i);
  const Vec rhs_full = f - impl_->K * up;
  const Vec x = impl_->f.chol.solve(impl_->f.gather(rhs_full));
  Vec u = up;
  for (size_t i = 0; i < impl_->f.full_of.size(); ++i) u[impl_->f.full_of[i]] = x[i];
  return u;
}

Vec solve_static(const Beam& beam) { return StaticSolver(beam).solve(); }

// ---------------------------------------------------------------------------------------------
struct Newmark::Impl {
  SpMat K, M, C, Keff;
  Factor f;
  double a0, a1, a2, a3, a4, a5;
  bool damped = false;
};

Newmark::Newmark(const Beam& beam, NewmarkOptions opt) : beam_(beam), opt_(opt), impl_(new Impl) {
  std::unique_ptr<Impl> guard(impl_);
  if (!(opt.dt > 0) || !(opt.beta > 0) || !(opt.gamma >= 0.5))
    throw InputError("", "Newmark", fmt::format("dt = {:g} s, β = {:g}, γ = {:g}", opt.dt, opt.beta, opt.gamma),
                     "dt > 0, β > 0, γ ≥ 1/2");
  auto& I = *impl_;
  const double dt = opt.dt, b = opt.beta, g = opt.gamma;
  I.a0 = 1 / (b * dt * dt);
  I.a1 = g / (b * dt);
  I.a2 = 1 / (b * dt);
  I.a3 = 1 / (2 * b) - 1;
  I.a4 = g / b - 1;
  I.a5 = dt / 2 * (g / b - 2);
  I.K = beam.stiffness();
  I.M = beam.mass();
  I.C = opt.rayleigh_mass * I.M + opt.rayleigh_stiffness * I.K;
  I.damped = opt.rayleigh_mass != 0 || opt.rayleigh_stiffness != 0;
  I.Keff = I.K + I.a0 * I.M + I.a1 * I.C;
  I.f.build(beam, I.Keff, "Newmark effective");
  const int n = beam.num_dofs();
  u_ = Vec::Zero(n);
  v_ = Vec::Zero(n);
  a_ = Vec::Zero(n);
  for (int i = 0; i < n; ++i)
    if (beam.is_fixed(i)) u_[i] = beam.prescribed(i);
  guard.release();
}
Newmark::~Newmark() { delete impl_; }

void Newmark::set_state(const Vec& u, const Vec& v, const Vec& a) {
  u_ = u;
  v_ = v;
  a_ = a;
}

void Newmark::initialize(const Vec& u, const Vec& v, const Vec& f) {
  u_ = u;
  v_ = v;
  a_ = Vec::Zero(u.size());
  Factor fm;
  fm.build(beam_, impl_->M, "mass");
  const Vec r = f - impl_->K * u - impl_->C * v;
  const Vec x = fm.chol.solve(fm.gather(r));
  for (size_t i = 0; i < fm.full_of.size(); ++i) a_[fm.full_of[i]] = x[i];
}

void Newmark::step(const Vec& f) {
  const auto& I = *impl_;
  const int n = beam_.num_dofs();
  Vec u_new = Vec::Zero(n);
  for (int i = 0; i < n; ++i)
    if (beam_.is_fixed(i)) u_new[i] = beam_.prescribed(i);
  Vec rhs = f + I.M * (I.a0 * u_ + I.a2 * v_ + I.a3 * a_) - I.Keff * u_new;
  if (I.damped) rhs += I.C * (I.a1 * u_ + I.a4 * v_ + I.a5 * a_);
  const Vec x = I.f.chol.solve(I.f.gather(rhs));
  for (size_t i = 0; i < I.f.full_of.size(); ++i) u_new[I.f.full_of[i]] = x[i];
  const Vec a_new = I.a0 * (u_new - u_) - I.a2 * v_ - I.a3 * a_;
  v_ += opt_.dt * ((1 - opt_.gamma) * a_ + opt_.gamma * a_new);
  a_ = a_new;
  u_ = u_new;
  t_ += opt_.dt;
}

double Newmark::kinetic_energy() const { return 0.5 * v_.dot(impl_->M * v_); }
double Newmark::strain_energy() const { return 0.5 * u_.dot(impl_->K * u_); }

// ---------------------------------------------------------------------------------------------
std::vector<double> natural_frequencies(const Beam& beam, int n) {
  const SpMat K = beam.stiffness(), M = beam.mass();
  std::vector<int> fr;
  for (int i = 0; i < beam.num_dofs(); ++i)
    if (!beam.is_fixed(i)) fr.push_back(i);
  const int m = static_cast<int>(fr.size());
  const Eigen::MatrixXd Kd = Eigen::MatrixXd(K), Md = Eigen::MatrixXd(M);
  Eigen::MatrixXd Kr(m, m), Mr(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      Kr(i, j) = Kd(fr[i], fr[j]);
      Mr(i, j) = Md(fr[i], fr[j]);
    }
  Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(Kr, Mr, Eigen::EigenvaluesOnly);
  if (es.info() != Eigen::Success)
    throw InputError("", "beam eigenproblem", "the mass matrix of the free DOFs is not positive definite",
                     "ρA > 0 and a consistent or HRZ mass");
  std::vector<double> w;
  for (int i = 0; i < std::min(n, m); ++i) w.push_back(std::sqrt(std::max(0.0, es.eigenvalues()[i])));
  return w;
}

std::vector<Vec2> straight_nodes(Vec2 p0, Vec2 p1, int n_el) {
  if (n_el < 1) throw InputError("", "beam mesh", fmt::format("{} elements", n_el), "at least 1");
  std::vector<Vec2> v;
  for (int i = 0; i <= n_el; ++i) v.push_back(p0 + (p1 - p0) * (static_cast<double>(i) / n_el));
  return v;
}

}  // namespace ryudo::beam
