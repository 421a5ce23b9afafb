#pragma once
// Euler–Bernoulli beam on a polyline of nodes: 2-node elements with an axial bar and Hermite cubic
// bending, consistent or lumped (HRZ) mass, Winkler springs per unit length (lateral and axial,
// linear along each element), supports and prescribed displacements, nodal loads. Static solve
// and implicit Newmark (average acceleration) with CHOLMOD; recovery of w, θ, N, M, V.
//
// Degrees of freedom: three per node in the global frame, (ux, uy, φ), φ counter-clockwise.
// Element frame: tangent t from the element's first node to its second, normal n = t rotated
// +90°. Lateral deflection w = d·n, axial displacement u = d·t, rotation θ = dw/ds = φ, with s the
// arc length from node 0. Stress resultants (sign conventions, see docs/beam.md):
//   N  axial force, tension positive;
//   M  = EI w''(s) (for a vertical pile with nodes from head to tip, t = (0,−1), n = (+1,0):
//        w is the +x deflection and M is Chang's M = EI y'' with x = depth);
//   V  = dM/ds.
// The beam reads no files: geometry, section and springs come in as data.
#include <Eigen/Sparse>

#include <array>
#include <functional>
#include <utility>
#include <vector>

#include "core/vec2.hpp"

namespace ryudo::beam {

enum class Dof : int { X = 0, Y = 1, R = 2 };
enum class MatrixKind { Consistent, Lumped };

// Per element (per metre of wall in the 2-D model, or per pile).
struct ElementProps {
  double EA = 0;    // N
  double EI = 0;    // N·m²
  double rhoA = 0;  // kg/m
};

using SpMat = Eigen::SparseMatrix<double>;
using Vec = Eigen::VectorXd;

class Beam {
 public:
  Beam(std::vector<Vec2> nodes, ElementProps props);

  size_t num_nodes() const { return nodes_.size(); }
  size_t num_elements() const { return nodes_.size() - 1; }
  int num_dofs() const { return 3 * static_cast<int>(nodes_.size()); }
  static int dof(size_t node, Dof d) { return 3 * static_cast<int>(node) + static_cast<int>(d); }

  const std::vector<Vec2>& nodes() const { return nodes_; }
  double length(size_t e) const { return len_[e]; }
  double arc(size_t node) const { return arc_[node]; }  // arc length of a node from node 0
  double total_length() const { return arc_.back(); }
  Vec2 tangent(size_t e) const { return t_[e]; }
  Vec2 normal(size_t e) const { return perp(t_[e]); }
  // Element containing arc position s (clamped to the beam) and its local ξ ∈ [0, 1].
  std::pair<size_t, double> locate(double s) const;

  void set_props(size_t e, ElementProps p);
  const ElementProps& props(size_t e) const { return props_[e]; }

  // Winkler springs per unit length (N/m per m, = k_h·B), linear from the first to the second node
  // of element e; the lateral spring resists w, the axial one u.
  void set_lateral_springs(size_t e, double k_start, double k_end);
  void set_axial_springs(size_t e, double k_start, double k_end);
  // k(s) evaluated just inside each element end, so a jump at a node (the ground surface) is kept.
  void set_lateral_springs(const std::function<double(double s)>& k_of_s);
  void set_axial_springs(const std::function<double(double s)>& k_of_s);
  void set_mass_kind(MatrixKind k) { mass_kind_ = k; }
  void set_spring_kind(MatrixKind k) { spring_kind_ = k; }
  MatrixKind mass_kind() const { return mass_kind_; }
  MatrixKind spring_kind() const { return spring_kind_; }

  // Supports and prescribed displacements (value in m or rad). A prescribed value may be changed
  // between Newmark steps; which DOFs are fixed must not change once a solver is built.
  void fix(size_t node, Dof d, double value = 0.0);
  void release(size_t node, Dof d);
  void set_prescribed(size_t node, Dof d, double value);
  bool is_fixed(int dof) const { return fixed_[dof]; }
  double prescribed(int dof) const { return presc_[dof]; }

  // External nodal loads (N, N·m) in the global frame.
  void clear_loads() {
    load_.setZero();
    for (auto& f : elem_load_) f.setZero();
  }
  void set_load(size_t node, Dof d, double value) { load_[dof(node, d)] = value; }
  void add_load(size_t node, Dof d, double value) { load_[dof(node, d)] += value; }
  // A point force (global Fx, Fy) and moment at arc position s, as consistent nodal loads Nᵀ F.
  // The element keeps its share, so recovered end forces are those of the loaded element.
  void add_point_load(double s, Vec2 force, double moment = 0.0);
  // Consistent nodal loads of the point loads inside element e (element frame).
  const Eigen::Matrix<double, 6, 1>& element_loads(size_t e) const { return elem_load_[e]; }
  void set_element_loads(size_t e, const Eigen::Matrix<double, 6, 1>& f) { elem_load_[e] = f; }  // checkpoints
  const Vec& loads() const { return load_; }
  Vec& loads() { return load_; }

  SpMat stiffness() const;  // bending + axial + springs
  SpMat mass() const;

  // Element matrices in the element frame, DOF order (u1, w1, θ1, u2, w2, θ2).
  Eigen::Matrix<double, 6, 6> local_stiffness(size_t e) const;
  Eigen::Matrix<double, 6, 6> local_mass(size_t e) const;
  // Global → local rotation for element e (6×6 block diagonal).
  Eigen::Matrix<double, 6, 6> rotation(size_t e) const;
  Eigen::Matrix<double, 6, 1> local_displacements(size_t e, const Vec& u) const;

  // Hermite interpolation of a global displacement vector at arc position s: global displacement
  // of the axis point and rotation φ.
  struct PointState {
    Vec2 displacement;
    double rotation;
  };
  PointState point_state(const Vec& u, double s) const;

 private:
  std::vector<Vec2> nodes_, t_;
  std::vector<double> len_, arc_;
  std::vector<ElementProps> props_;
  std::vector<std::array<double, 2>> k_lat_, k_ax_;
  std::vector<char> fixed_;
  std::vector<double> presc_;
  Vec load_;
  std::vector<Eigen::Matrix<double, 6, 1>> elem_load_;
  MatrixKind mass_kind_ = MatrixKind::Consistent;
  MatrixKind spring_kind_ = MatrixKind::Consistent;
};

// Stress resultants and kinematics along the beam, one entry per node (local frame of the
// adjacent elements; at interior nodes the average of the two element ends, at the first and last
// node the single element end).
struct Profile {
  std::vector<double> s;      // arc length from node 0, m
  std::vector<double> u;      // axial displacement, m
  std::vector<double> w;      // lateral deflection, m
  std::vector<double> theta;  // rotation dw/ds, rad
  std::vector<double> N;      // axial force (tension +), from element end forces, N
  std::vector<double> M;      // moment EI·w'' from the element curvature, N·m
  std::vector<double> M_end;  // moment from element end forces (static equilibrium), N·m
  std::vector<double> V;      // shear dM/ds from element end forces, N
};
Profile recover(const Beam& beam, const Vec& u);

// Element end resultants from end forces (K_e + springs)·d_e − (the element's point loads) in the
// element frame: {N1, V1, M1, N2, V2, M2}. Static equilibrium of the element: in a Newmark run
// the element's inertia is not subtracted (use M, from the curvature, there).
std::array<double, 6> element_end_resultants(const Beam& beam, size_t e, const Vec& u);

// K_ff u_f = f_f − K_fp u_p, factored once (CHOLMOD); solve() may be called with new loads and
// prescribed values. Throws InputError if the stiffness is singular (a mechanism).
class StaticSolver {
 public:
  explicit StaticSolver(const Beam& beam);
  ~StaticSolver();
  StaticSolver(const StaticSolver&) = delete;
  StaticSolver& operator=(const StaticSolver&) = delete;
  Vec solve(const Vec& f) const;  // full displacement vector
  Vec solve() const { return solve(beam_.loads()); }

 private:
  struct Impl;
  const Beam& beam_;
  Impl* impl_;
};
Vec solve_static(const Beam& beam);

// Implicit Newmark (γ = 1/2, β = 1/4: average acceleration, unconditionally stable, no numerical
// damping), Rayleigh damping C = a_M·M + a_K·K. The effective matrix K + M/(βΔt²) + γC/(βΔt)
// is assembled and factored once; each step is one back-substitution.
struct NewmarkOptions {
  double dt = 0;
  double gamma = 0.5, beta = 0.25;
  double rayleigh_mass = 0;       // a_M, 1/s
  double rayleigh_stiffness = 0;  // a_K, s
};

class Newmark {
 public:
  Newmark(const Beam& beam, NewmarkOptions opt);
  ~Newmark();
  Newmark(const Newmark&) = delete;
  Newmark& operator=(const Newmark&) = delete;

  // State at the current time (full global vectors; prescribed entries included).
  void set_state(const Vec& u, const Vec& v, const Vec& a);
  // Sets u, v and solves M a = f − C v − K u for the free DOFs (prescribed accelerations 0).
  void initialize(const Vec& u, const Vec& v, const Vec& f);
  // Advances one step with the external load f at t + Δt (prescribed values read from the beam).
  void step(const Vec& f_next);
  void step() { step(beam_.loads()); }

  double time() const { return t_; }
  double dt() const { return opt_.dt; }
  const Vec& u() const { return u_; }
  const Vec& v() const { return v_; }
  const Vec& a() const { return a_; }
  double kinetic_energy() const;
  double strain_energy() const;  // bending + axial + springs

 private:
  struct Impl;
  const Beam& beam_;
  NewmarkOptions opt_;
  Impl* impl_;
  Vec u_, v_, a_;
  double t_ = 0;
};

// Lowest n natural circular frequencies (rad/s) of the free DOFs: K φ = ω² M φ (dense,
// generalised symmetric eigenproblem; for checks on small models).
std::vector<double> natural_frequencies(const Beam& beam, int n);

// Uniform straight beam helper: n_el equal elements from p0 to p1.
std::vector<Vec2> straight_nodes(Vec2 p0, Vec2 p1, int n_el);

}  // namespace ryudo::beam
