#include "coupling/piles.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "beam/profile_csv.hpp"
#include "beam/section.hpp"
#include "beam/steel.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "core/log.hpp"
#include "coupling/bond_params.hpp"
#include "coupling/stages.hpp"
#include "coupling/piles_state.hpp"
#include "io/spec_modifier.hpp"
#include "io/spec_pile.hpp"

namespace ryudo::coupling {

using beam::Beam;
using beam::Dof;

namespace {

constexpr double kAbsorbedRadius = 1e-4;  // m: a soil disc absorbed into a proxy

double arc_length(const std::vector<Vec2>& p) {
  double L = 0;
  for (size_t k = 1; k < p.size(); ++k) L += norm(p[k] - p[k - 1]);
  return L;
}
Vec2 point_at(const std::vector<Vec2>& p, double s) {
  for (size_t k = 1; k < p.size(); ++k) {
    const double l = norm(p[k] - p[k - 1]);
    if (s <= l || k + 1 == p.size()) return p[k - 1] + (p[k] - p[k - 1]) * (std::clamp(s, 0.0, l) / l);
    s -= l;
  }
  return p.back();
}
// Arc position of the projection of q on the polyline and the distance to it.
std::pair<double, double> project(const std::vector<Vec2>& p, Vec2 q) {
  double best = std::numeric_limits<double>::infinity(), sbest = 0, acc = 0;
  for (size_t k = 1; k < p.size(); ++k) {
    const Vec2 d = p[k] - p[k - 1];
    const double l = norm(d);
    const double t = std::clamp(dot(q - p[k - 1], d) / (l * l), 0.0, 1.0);
    const double dist = norm(q - (p[k - 1] + d * t));
    if (dist < best) {
      best = dist;
      sbest = acc + t * l;
    }
    acc += l;
  }
  return {sbest, best};
}

struct Modifier {
  std::string name, kind, group, pile;
  double band = 0, depth = -1, factor = 1;
  double tensile = INFINITY, shear = INFINITY, bond_kn = -1, bond_ks = -1;  // bond: strengths (Pa), stiffness (N/m; < 0: the material's)
  bool include_pile = true;
  bool pile_bond_pinned = false;  // bond: soil–proxy bonds without a bond moment (pile_bond = "pinned" or "normal")
  bool pile_bond_normal = false;  // bond: soil–proxy bonds with neither moment nor shear (pile_bond = "normal")
};

// The proxies' laws: proxy–soil k = k's own law, proxy–proxy frictionless, proxy–walls the soil–wall law.
struct LawRow {
  int a, b;
  dem::LinearLaw::Params p;
};
// piles.*.interface_friction_deg: the soil–proxy friction angle in degrees, or −1 (unset: the soil's own).
// One proxy material serves every pile, so the piles of a case either all leave it out or all give the
// same value; anything else is refused (read_piles calls this before the soil is packed).
double interface_friction_deg(const io::CaseFile& cs, const std::vector<io::PileKeys>& piles) {
  double fi = -1;
  std::string first, unset;
  for (const auto& pk : piles) {
    const std::string& name = pk.name;
    const std::string key = "piles." + name + ".interface_friction_deg";
    if (!pk.interface_friction_deg) {
      if (unset.empty()) unset = name;
      continue;
    }
    const double f = *pk.interface_friction_deg;
    if (fi >= 0 && f != fi)
      cs.fail(key, fmt::format("{} deg (piles.{} has {} deg)", f, first, fi), "the same interface friction for every pile of the case");
    if (fi < 0) fi = f, first = name;
  }
  if (fi >= 0 && !unset.empty())
    cs.fail("piles." + first + ".interface_friction_deg", fmt::format("{} deg, but piles.{} leaves it out", fi, unset),
            "the same interface friction for every pile of the case (one proxy material): set it on every pile or on none");
  return fi;
}
double interface_friction_deg(const io::CaseFile& cs) { return interface_friction_deg(cs, io::read_pile_keys(cs)); }
// The friction coefficient of soil material A against the proxies (fi: interface_friction_deg's value).
double proxy_mu(double fi, const MaterialPlan& A) { return fi >= 0 ? std::tan(fi * M_PI / 180) : std::tan(A.friction_rad); }

std::vector<LawRow> proxy_laws(const Plan& plan) {
  const auto& cs = *plan.cs;
  const int nm = static_cast<int>(plan.materials.size()), pm = nm + 2;
  double kmax = 0;
  for (auto& mt : plan.materials) kmax = std::max(kmax, mt.kn);
  const double kw = plan.specs.walls.kn_or(kmax);
  const double ksw = plan.specs.walls.ks_or(kw);
  const double fw = plan.specs.walls.friction_deg * M_PI / 180;
  const double fi = interface_friction_deg(cs);
  std::vector<LawRow> v;
  for (int i = 0; i < nm; ++i) {
    const auto& A = plan.materials[i];
    v.push_back({i, pm, dem::LinearLaw::Params{A.kn, A.ks, proxy_mu(fi, A), A.damping_ratio, 0.0}});
  }
  v.push_back({pm, pm, dem::LinearLaw::Params{plan.materials[0].kn, plan.materials[0].ks, 0.0, 0.0, 0.0}});
  v.push_back({pm, nm, dem::LinearLaw::Params{kw, ksw, std::tan(fw), 0.0, 0.0}});
  v.push_back({pm, nm + 1, dem::LinearLaw::Params{kw, ksw, std::tan(fw), 0.0, 0.0}});
  return v;
}

}  // namespace

// ---- PileModel ---------------------------------------------------------------------------------

PileModel::PileModel(PileSpec spec) : spec_(std::move(spec)) {
  const double L = arc_length(spec_.axis);
  const double R = spec_.proxy_radius;
  const int n_el = spec_.elements > 0 ? spec_.elements : std::max(1, static_cast<int>(std::floor(L / (2 * R))));
  std::vector<Vec2> nodes;
  for (int k = 0; k <= n_el; ++k) nodes.push_back(point_at(spec_.axis, L * k / n_el));
  beam::ElementProps pr;
  const beam::Section& sec = spec_.section;
  pr.EI = spec_.E * sec.I;
  pr.EA = spec_.E * (sec.A > 0 ? sec.A : 2 * R);  // no A given: a solid wall of the proxy width
  pr.rhoA = spec_.density * (sec.A > 0 ? sec.A : 2 * R);
  beam_ = std::make_unique<Beam>(nodes, pr);
  rhoA0_ = pr.rhoA;
  const size_t tip = beam_->num_nodes() - 1;
  if (spec_.tip == "free") {
    // axial support only (end bearing): the lateral response is that of a free-tip pile
    const Vec2 t = beam_->tangent(beam_->num_elements() - 1);
    beam_->fix(tip, std::fabs(t.y) >= std::fabs(t.x) ? Dof::Y : Dof::X);
  } else {
    beam_->fix(tip, Dof::X);
    beam_->fix(tip, Dof::Y);
    if (spec_.tip == "fixed") beam_->fix(tip, Dof::R);
  }
  if (spec_.head_fixed) beam_->fix(0, Dof::R);
  u_ = beam::Vec::Zero(beam_->num_dofs());
  f_soil_ = f_head_ = f_prev_ = u_;
}

Vec2 PileModel::target(const Attached& a, const beam::Vec& u) const {
  // proxies sit on the axis; glued discs follow the axis point in translation only (see docs/piles.md)
  const auto ps = beam_->point_state(u, a.s);
  return a.x0 + ps.displacement;
}

std::vector<std::pair<double, Vec2>> PileModel::proxy_points() const {
  const double L = beam_->total_length();
  const int n_gap = std::max(1, static_cast<int>(std::floor(L / (2 * spec_.proxy_radius))));  // spacing L/n_gap ≥ 2R
  std::vector<std::pair<double, Vec2>> v;
  for (int k = 0; k <= n_gap; ++k) {
    const double s = L * k / n_gap;
    v.push_back({s, point_at(spec_.axis, s)});
  }
  return v;
}

int PileModel::install(dem::Model& m, int proxy_material, double rho, int first_group) {
  const double R = spec_.proxy_radius;
  int g = first_group;
  if (spec_.install == "packed") {
    // the fixed discs the soil was packed and settled around (prepare_packing)
    for (const auto& [s, p] : proxy_points()) {
      int id = -1;
      for (size_t sl = 0; sl < m.size() && id < 0; ++sl)
        if ((m.flags()[sl] & dem::kFixed) && m.material()[sl] == proxy_material && m.radius()[sl] == R &&
            norm(Vec2{m.x()[sl], m.y()[sl]} - p) < 1e-9 * (1 + R))
          id = m.id(sl);
      if (id < 0)
        throw Error(ExitCode::bad_input, fmt::format("piles.{}.install = \"packed\" but no proxy disc at ({}, {}) from the packing (a run branched from a packing without it?)", spec_.name, p.x, p.y));
      m.set_gravity_scale(id, 0.0);
      m.set_disc_velocity(id, {0, 0});
      m.set_disc_follow_group(id, g);
      m.set_wall_group_velocity(g, {0, 0});
      att_.push_back({id, g, s, {0, 0}, p, true});
      ++g;
    }
    return g;
  }
  for (const auto& [s, p] : proxy_points()) {
    dem::Disc d;
    d.x = p.x;
    d.y = p.y;
    d.r = R;
    d.density = rho;
    d.material = proxy_material;
    d.gravity_scale = 0.0;  // the proxy's force is the soil's only
    const int id = m.add_disc(d);
    m.set_disc_follow_group(id, g);
    m.set_wall_group_velocity(g, {0, 0});
    att_.push_back({id, g, s, {0, 0}, p, true});
    ++g;
  }
  // soil discs overlapping a proxy are absorbed
  std::vector<int> over;
  for (size_t sl = 0; sl < m.size(); ++sl) {
    if (m.flags()[sl] & dem::kFixed) continue;
    const Vec2 q{m.x()[sl], m.y()[sl]};
    for (const auto& a : att_)
      if (norm(q - a.x0) < R + m.radius()[sl]) {
        over.push_back(m.id(sl));
        break;
      }
  }
  for (int id : over) absorb(m, id);
  return g;
}

void PileModel::absorb(dem::Model& m, int id) {
  // into the nearest proxy: a point inside it, following it, no weight
  const size_t sl = m.slot(id);
  const Vec2 q{m.x()[sl], m.y()[sl]};
  const Attached* best = nullptr;
  double bd = 1e300;
  for (const auto& a : att_)
    if (a.proxy) {
      const Vec2 c{m.x()[m.slot(a.id)], m.y()[m.slot(a.id)]};
      if (norm(q - c) < bd) {
        bd = norm(q - c);
        best = &a;
      }
    }
  const size_t ps = m.slot(best->id);
  m.set_disc_radius(id, kAbsorbedRadius);
  m.set_disc_position(id, {m.x()[ps], m.y()[ps]});
  m.set_gravity_scale(id, 0.0);
  m.set_disc_velocity(id, {0, 0});
  m.set_disc_follow_group(id, best->group);
  absorbed_.push_back(id);
}

bool PileModel::glue(dem::Model& m, int id, int group) {
  for (const auto& a : att_)
    if (a.id == id) return false;
  const size_t sl = m.slot(id);
  const Vec2 q{m.x()[sl], m.y()[sl]};
  auto [s, dist] = project(spec_.axis, q);
  (void)dist;
  const Vec2 p = point_at(spec_.axis, s);
  m.set_disc_velocity(id, {0, 0});
  m.set_disc_follow_group(id, group);
  m.set_wall_group_velocity(group, {0, 0});
  att_.push_back({id, group, s, q - p, q, false, m.mass()[sl]});
  return true;
}

std::vector<int> PileModel::proxy_ids() const {
  std::vector<int> v;
  for (const auto& a : att_)
    if (a.proxy) v.push_back(a.id);
  return v;
}

void PileModel::start(double dt, double rhoA_min, double a_M, double a_K) {
  dt_ = dt;
  a_M_ = a_M;
  a_K_ = a_K;
  if (rhoA_min > 0) rhoA_min_ = rhoA_min;
  std::vector<double> glued(beam_->num_elements(), 0.0);
  for (const auto& a : att_)
    if (!a.proxy) glued[beam_->locate(a.s).first] += a.mass;
  for (size_t e = 0; e < beam_->num_elements(); ++e) {
    auto p = beam_->props(e);
    p.rhoA = std::max(rhoA0_, rhoA_min_) + glued[e] / beam_->length(e);  // glued discs ride on the beam
    beam_->set_props(e, p);
  }
  beam_->set_mass_kind(beam::MatrixKind::Lumped);
  beam::NewmarkOptions o;
  o.dt = dt;
  o.rayleigh_mass = a_M;
  o.rayleigh_stiffness = a_K;
  nm_ = std::make_unique<beam::Newmark>(*beam_, o);
  K_ = beam_->stiffness();
  C_ = a_M * beam_->mass() + a_K * K_;
  const beam::Vec z = beam::Vec::Zero(beam_->num_dofs());
  nm_->initialize(u_, z, f_prev_);
  en_ = {};
  strain0_ = nm_->strain_energy();
}

void PileModel::post_step(dem::Model& m, double head_load) {
  if (!nm_) throw Error(ExitCode::bad_input, "pile " + spec_.name + ": post_step before start");
  // soil forces on the attached discs → consistent nodal loads
  beam_->clear_loads();
  // A proxy passes its force and its torque about its centre (contact shear × arm, rolling and
  // bond moments), the proxy turning with the beam (below), so the torque's work on the beam
  // (M dθ) is the work the soil receives from the proxy's spin. Glued discs: force only.
  for (const auto& a : att_) {
    const size_t sl = m.slot(a.id);
    const Vec2 F{m.unbalanced_fx()[sl], m.unbalanced_fy()[sl]};
    beam_->add_point_load(a.s, F, a.proxy ? m.unbalanced_torque()[sl] : 0.0);
  }
  const beam::Vec f_soil = beam_->loads();
  beam::Vec f_head = beam::Vec::Zero(beam_->num_dofs());
  f_head[Beam::dof(0, Dof::X)] = head_load;
  beam_->add_load(0, Dof::X, head_load);
  const beam::Vec f = f_soil + f_head;
  const beam::Vec u_old = u_, v_old = nm_->v();
  nm_->step(f);
  u_ = nm_->u();
  const beam::Vec du = u_ - u_old;
  en_.head_work += 0.5 * (f_head_ + f_head).dot(du);
  en_.soil_work_on_beam += 0.5 * (f_soil_ + f_soil).dot(du);
  const beam::Vec vbar = 0.5 * (v_old + nm_->v());
  // C = a_M M + a_K K over the free DOFs (prescribed velocities are zero)
  beam::Vec vf = vbar;
  for (int i = 0; i < beam_->num_dofs(); ++i)
    if (beam_->is_fixed(i)) vf[i] = 0;
  en_.beam_damping += dt_ * vf.dot(C_ * vf);
  en_.strain = nm_->strain_energy() - strain0_;
  en_.kinetic = nm_->kinetic_energy();
  f_soil_ = f_soil;
  f_head_ = f_head;
  f_prev_ = f;
  // attached discs: velocity that brings each to the beam's position at the next drift; a proxy
  // also turns at the beam's rotation rate at its arc position, ω = (θ(u_{n+1}) − θ(u_n))/dt, so its
  // angle Σ ω dt is the beam's θ there (dem has no disc angle: only ω enters the contact kinematics)
  for (const auto& a : att_) {
    const size_t sl = m.slot(a.id);
    const Vec2 c{m.x()[sl], m.y()[sl]};
    m.set_wall_group_velocity(a.group, (target(a, u_) - c) / dt_);
    if (a.proxy) m.set_disc_spin(a.id, (beam_->point_state(u_, a.s).rotation - beam_->point_state(u_old, a.s).rotation) / dt_);
  }
}

double PileModel::equilibrium_residual() const {
  const beam::Vec r = f_prev_ - K_ * u_;
  double s = 0;
  for (int i = 0; i < beam_->num_dofs(); ++i)
    if (!beam_->is_fixed(i)) s += r[i] * r[i];
  const double F = std::fabs(f_head_[Beam::dof(0, Dof::X)]);
  return std::sqrt(s) / (F > 0 ? F : 1.0);
}

static Vec2 node_normal(const Beam& b, size_t k) {
  const size_t ne = b.num_elements();
  Vec2 n = k == 0 ? b.normal(0) : k == ne ? b.normal(ne - 1) : (b.normal(k - 1) + b.normal(k)) * 0.5;
  return n / norm(n);
}

std::vector<double> PileModel::soil_reaction() const {
  std::vector<double> p(beam_->num_nodes());
  const size_t ne = beam_->num_elements();
  for (size_t k = 0; k < p.size(); ++k) {
    const Vec2 n = node_normal(*beam_, k);
    const double fl = f_soil_[Beam::dof(k, Dof::X)] * n.x + f_soil_[Beam::dof(k, Dof::Y)] * n.y;
    const double trib = 0.5 * ((k > 0 ? beam_->length(k - 1) : 0.0) + (k < ne ? beam_->length(k) : 0.0));
    p[k] = -fl / trib;
  }
  return p;
}

std::vector<double> PileModel::soil_moment() const {
  std::vector<double> q(beam_->num_nodes());
  const size_t ne = beam_->num_elements();
  for (size_t k = 0; k < q.size(); ++k) {
    const double trib = 0.5 * ((k > 0 ? beam_->length(k - 1) : 0.0) + (k < ne ? beam_->length(k) : 0.0));
    q[k] = f_soil_[Beam::dof(k, Dof::R)] / trib;
  }
  return q;
}

PileModel::BondMoments PileModel::bond_moments(const dem::Model& m) const {
  const size_t nn = beam_->num_nodes(), ne = beam_->num_elements();
  BondMoments out{std::vector<double>(nn, 0.0), std::vector<double>(nn, 0.0)};
  std::map<int, size_t> node_of;  // proxy id -> beam node (the proxies sit on the nodes)
  for (const auto& a : att_)
    if (a.proxy) {
      const auto [e, xi] = beam_->locate(a.s);
      node_of[a.id] = std::min(nn - 1, e + (xi > 0.5 ? 1 : 0));
    }
  for (const auto& b : m.bonds()) {
    if (!b.intact) continue;
    for (int end = 0; end < 2; ++end) {
      const auto it = node_of.find(end == 0 ? b.id_i : b.id_j);
      if (it == node_of.end()) continue;
      const size_t si = m.slot(b.id_i), sj = m.slot(b.id_j);
      const double d = std::hypot(m.x()[si] - m.x()[sj], m.y()[si] - m.y()[sj]);
      const double gap_half = 0.5 * (m.radius()[si] + m.radius()[sj] - d);
      const double arm = (end == 0 ? m.radius()[si] : m.radius()[sj]) - gap_half;
      // dem's bond torques: on i −a_i f_s + M, on j −a_j f_s − M (BondRecord: f_s and M on i)
      out.rot[it->second] += end == 0 ? b.moment : -b.moment;
      out.shear[it->second] += -arm * b.fs;
    }
  }
  for (size_t k = 0; k < nn; ++k) {
    const double trib = 0.5 * ((k > 0 ? beam_->length(k - 1) : 0.0) + (k < ne ? beam_->length(k) : 0.0));
    out.rot[k] /= trib;
    out.shear[k] /= trib;
  }
  return out;
}

std::vector<double> PileModel::node_deflection() const {
  std::vector<double> w(beam_->num_nodes());
  for (size_t k = 0; k < w.size(); ++k) {
    const Vec2 n = node_normal(*beam_, k);
    w[k] = u_[Beam::dof(k, Dof::X)] * n.x + u_[Beam::dof(k, Dof::Y)] * n.y;
  }
  return w;
}

// ---- case input ---------------------------------------------------------------------------------

std::vector<PileSpec> read_piles(const Plan& plan) {
  const auto& cs = *plan.cs;
  const std::vector<io::PileKeys> keys = io::read_pile_keys(cs);
  (void)interface_friction_deg(cs, keys);  // refused here, before the soil is packed, when the piles disagree
  std::vector<PileSpec> v;
  for (const io::PileKeys& pk : keys) {
    const std::string k = "piles." + pk.name + ".";
    PileSpec p;
    p.name = pk.name;
    p.axis = pk.axis;
    if (p.axis.size() < 2) cs.fail(k + "axis", fmt::format("{} point(s)", p.axis.size()), "at least two points [[x, y], ...]");
    if (!(arc_length(p.axis) > 0)) cs.fail(k + "axis", "a polyline of zero length", "distinct points");
    p.proxy_radius = pk.proxy_radius_m;
    if (!(p.proxy_radius > 0)) cs.fail(k + "proxy_radius_m", fmt::format("{} m", p.proxy_radius), "a radius > 0 m");
    const auto& g = plan.geometry;
    for (const auto& q : p.axis)
      if (q.x < g.lo.x || q.x > g.hi.x || q.y < g.lo.y)
        cs.fail(k + "axis", fmt::format("point ({}, {}) outside the soil's extent x ∈ [{}, {}], y ≥ {}", q.x, q.y, g.lo.x, g.hi.x, g.lo.y),
                "an axis inside the ground");
    const Vec2 tip = p.axis.back();
    bool in_soil = false;
    for (const auto& mt : plan.materials)
      if (mt.region && mt.region->contains(tip)) in_soil = true;
    if (!in_soil)
      cs.fail(k + "axis", fmt::format("the tip ({}, {}) lies in no soil region", tip.x, tip.y), "a pile tip inside the soil");
    p.E = pk.E_Pa;
    p.section = pile_section(cs, pk);
    p.density = pk.density_kg_per_m3;
    p.elements = static_cast<int>(pk.elements);
    p.head_fixed = pk.head == "fixed";
    p.tip = pk.tip;
    p.head_load = pk.head_load_N_per_m;
    p.grade = pile_grade(cs, pk);
    p.trench_fill_radius = pk.trench_fill_radius;
    p.install = pk.install;
    v.push_back(p);
  }
  return v;
}

beam::Section pile_section(const io::CaseFile& cs, const io::PileKeys& pk) {
  const std::string& name = pk.name;
  const std::string k = "piles." + name + ".";
  beam::Section sec;
  if (pk.D_m) {
    if (!pk.t_m) cs.fail(k + "t_m", "missing (D_m is given)", "the pipe's wall thickness in m");
    try {
      sec = beam::per_metre(beam::pipe_section(*pk.D_m, *pk.t_m, "piles." + name), pk.spacing_m, "piles." + name);
    } catch (const InputError& e) {
      cs.fail(k + "D_m", e.what(), "a steel pipe 0 < t_m ≤ D_m/2 at spacing_m ≥ D_m");
    }
  }
  if (pk.I_m4_per_m) sec.I = *pk.I_m4_per_m;
  if (pk.A_m2_per_m) sec.A = *pk.A_m2_per_m;
  if (pk.Z_m3_per_m) sec.Z = *pk.Z_m3_per_m;
  if (!(sec.I > 0)) cs.fail(k + "I_m4_per_m", "no second moment of area", "I_m4_per_m > 0 (or D_m, t_m)");
  sec.per_metre = true;
  if (sec.label.empty())
    sec.label = fmt::format("piles.{} of {}: I = {:g} m4/m{}{}", name, cs.path().string(), sec.I,
                            sec.A > 0 ? fmt::format(", A = {:g} m2/m", sec.A) : std::string(),
                            sec.Z > 0 ? fmt::format(", Z = {:g} m3/m", sec.Z) : std::string());
  else
    sec.label = fmt::format("piles.{} of {}: {}", name, cs.path().string(), sec.label);
  return sec;
}

beam::Grade pile_grade(const io::CaseFile& cs, const io::PileKeys& pk) {
  const std::string key = "piles." + pk.name + ".grade";
  try {
    return beam::parse_grades(pk.grade, key).front();
  } catch (const InputError& e) {
    cs.fail(key, e.what(), "one steel grade");
  }
}

beam::Section check_section(const beam::Section& s) {
  beam::Section c = s;
  if (!(c.A > 0)) c.A = std::numeric_limits<double>::infinity();  // |N|/∞ = 0: bending alone
  return c;
}

void prepare_packing(dem::Model& m, const Plan& plan, dem::PackParams& pp) {
  if (plan.piles.empty()) return;
  const auto& specs = plan.piles;
  const int nm = static_cast<int>(plan.materials.size());
  bool any = false;
  for (const auto& sp : specs) {
    PileModel P(sp);
    const auto pts = P.proxy_points();
    if (sp.install != "packed") continue;
    any = true;
    // the disc density of the soil it stands in (the proxies are fixed: it enters no dt)
    const auto& mt = plan.materials[0];
    for (const auto& [s, p] : pts) {
      (void)s;
      dem::Disc d;
      d.x = p.x;
      d.y = p.y;
      d.r = sp.proxy_radius;
      d.density = mt.density_bulk / (1.0 - mt.porosity);
      d.material = nm + 2;
      d.gravity_scale = 0.0;
      d.flags = dem::kFixed | dem::kNoRotation;
      pp.fixed.push_back(d);
    }
  }
  if (any)
    for (const auto& r : proxy_laws(plan)) m.set_law(r.a, r.b, r.p);
}

// ---- the run extension ------------------------------------------------------------------------

namespace {

// How the soil meets the pile: per proxy and side (±n, n the axis normal, +x for a pile drawn
// downwards), the gap from the proxy's surface to the nearest soil disc surface on that side
// (< 0: overlap, a contact). Measured after seating; in summary.json and the log.
struct Cover {
  int proxies = 0, touching_front = 0, touching_back = 0;  // proxies with a soil contact on +n / −n
  double gap_front_mean = 0, gap_back_mean = 0, gap_front_max = 0, gap_back_max = 0;  // m, gaps ≥ 0 only count
};
Cover soil_cover(const dem::Model& m, const PileModel& P) {
  Cover c;
  const auto ids = P.proxy_ids();
  const double R = P.spec().proxy_radius;
  for (int pid : ids) {
    const size_t ps = m.slot(pid);
    const Vec2 cp{m.x()[ps], m.y()[ps]};
    auto [sa, d0] = project(P.spec().axis, cp);
    (void)d0;
    if (sa < P.ground_arc()) continue;  // above the ground surface
    const size_t e = P.beam().locate(std::min(sa, P.beam().total_length() - 1e-9)).first;
    const Vec2 n = P.beam().normal(e);
    double g[2] = {INFINITY, INFINITY};
    for (size_t s = 0; s < m.size(); ++s) {
      if (m.flags()[s] & dem::kFixed) continue;
      const Vec2 q{m.x()[s], m.y()[s]};
      const double side = dot(q - cp, n);
      const double gap = norm(q - cp) - m.radius()[s] - R;
      double& gs = g[side >= 0 ? 0 : 1];
      gs = std::min(gs, gap);
    }
    ++c.proxies;
    for (int k = 0; k < 2; ++k) {
      const bool touch = g[k] <= 0;
      (k == 0 ? c.touching_front : c.touching_back) += touch;
      const double gp = std::max(0.0, g[k]);
      (k == 0 ? c.gap_front_mean : c.gap_back_mean) += gp;
      double& mx = k == 0 ? c.gap_front_max : c.gap_back_max;
      mx = std::max(mx, gp);
    }
  }
  if (c.proxies > 0) c.gap_front_mean /= c.proxies, c.gap_back_mean /= c.proxies;
  return c;
}

// Fills the slot that absorbing the overlapping discs leaves along a pile (install) with soil
// discs, so the pile is wished in place in the ground rather than standing in a slot (without it
// 8 of 33 proxies of the single pile touch the soil after seating, mean gap 0.12 m): the largest
// disc (radius ≤ r_hi R̄) that fits without overlap between the proxies, the soil discs and the
// walls is added, then the next, until no disc of `trench_fill_radius` R̄ fits (candidate centres
// on a grid of 0.02 R̄). Smaller discs than the soil's r_lo R̄ lower the DEM step (dt ∝ r). Only centres within R_p + 3 r_hi R̄
// of the axis and whose disc lies below the ground surface (arc s − r ≥ s_ground) are tried. A new
// disc copies the material, region and gravity scale of the nearest soil disc. Returns the count.
int fill_trench(dem::Model& m, const PileModel& P, const std::vector<MaterialPlan>& mats) {
  const double Rp = P.spec().proxy_radius;
  const auto& axis = P.spec().axis;
  // the soil material of the discs nearest the axis (the most common within 2 R_p + 2 R of it)
  std::map<int, int> count;
  for (size_t s = 0; s < m.size(); ++s) {
    if (m.flags()[s] & dem::kFixed) continue;
    const int mt = m.material()[s];
    if (mt < 0 || mt >= static_cast<int>(mats.size())) continue;
    if (project(axis, {m.x()[s], m.y()[s]}).second < 2 * Rp + 2 * mats[mt].radius) count[mt]++;
  }
  if (count.empty()) return 0;
  const auto& mat = mats[std::max_element(count.begin(), count.end(), [](auto& a, auto& b) { return a.second < b.second; })->first];
  const double r_lo = P.spec().trench_fill_radius * mat.radius, r_hi = mat.r_hi * mat.radius;
  if (!(r_lo > 0)) return 0;
  const double reach = Rp + 3 * r_hi, h = 0.02 * mat.radius;
  // obstacles near the axis: soil discs and proxies (centre, radius), and the walls
  struct Obs { Vec2 c; double r; };
  std::vector<Obs> obs;
  for (size_t s = 0; s < m.size(); ++s) {
    const Vec2 q{m.x()[s], m.y()[s]};
    if (m.radius()[s] <= 2 * kAbsorbedRadius) continue;  // absorbed points inside the proxies
    if (project(axis, q).second < reach + 2 * r_hi + m.radius()[s]) obs.push_back({q, m.radius()[s]});
  }
  // candidate centres
  Vec2 lo{1e300, 1e300}, hi{-1e300, -1e300};
  for (const auto& q : axis) lo = {std::min(lo.x, q.x), std::min(lo.y, q.y)}, hi = {std::max(hi.x, q.x), std::max(hi.y, q.y)};
  std::vector<Vec2> cand;
  std::vector<double> room;
  const long nx = static_cast<long>(std::ceil((hi.x - lo.x + 2 * reach) / h)), ny = static_cast<long>(std::ceil((hi.y - lo.y + 2 * reach) / h));
  for (long i = 0; i <= nx; ++i)
    for (long j = 0; j <= ny; ++j) {
      const Vec2 q{lo.x - reach + i * h, lo.y - reach + j * h};
      auto [sa, d] = project(axis, q);
      if (d > reach || sa - r_lo < P.ground_arc()) continue;
      cand.push_back(q);
    }
  auto clearance = [&](Vec2 q, const std::vector<Obs>& ob, size_t from) {
    double r = INFINITY;
    for (size_t k = from; k < ob.size(); ++k) r = std::min(r, norm(q - ob[k].c) - ob[k].r);
    return r;
  };
  auto wall_clearance = [&](Vec2 q) {
    double r = INFINITY;
    for (size_t w = 0; w < m.wall_count(); ++w) {
      const auto& W = m.wall(static_cast<int>(w));
      const Vec2 d = W.b - W.a;
      const double t = std::clamp(dot(q - W.a, d) / dot(d, d), 0.0, 1.0);
      r = std::min(r, norm(q - (W.a + d * t)));
    }
    return r;
  };
  room.resize(cand.size());
  for (size_t k = 0; k < cand.size(); ++k) {
    const auto [sa, d] = project(axis, cand[k]);
    (void)d;
    // the disc also stays below the ground surface: s − r ≥ s_ground
    room[k] = std::min({r_hi, clearance(cand[k], obs, 0), wall_clearance(cand[k]), sa - P.ground_arc()});
  }
  // the nearest soil disc's properties for a new disc
  auto nearest_soil = [&](Vec2 q) {
    size_t best = 0;
    double bd = INFINITY;
    for (size_t s = 0; s < m.size(); ++s) {
      if ((m.flags()[s] & dem::kFixed) || m.material()[s] >= static_cast<int>(mats.size())) continue;
      const double dd = norm(Vec2{m.x()[s], m.y()[s]} - q);
      if (dd < bd) bd = dd, best = s;
    }
    return m.disc(m.id(best));
  };
  int added = 0;
  for (;;) {
    size_t kb = cand.size();
    for (size_t k = 0; k < cand.size(); ++k)
      if (room[k] >= r_lo && (kb == cand.size() || room[k] > room[kb])) kb = k;
    if (kb == cand.size()) break;
    const Vec2 q = cand[kb];
    const double r = room[kb];
    dem::Disc d = nearest_soil(q);
    d.x = q.x;
    d.y = q.y;
    d.r = r;
    d.vx = d.vy = d.omega = 0;
    d.flags = 0;
    m.add_disc(d);
    ++added;
    obs.push_back({q, r});
    for (size_t k = 0; k < cand.size(); ++k)
      if (room[k] >= r_lo) room[k] = std::min(room[k], norm(cand[k] - q) - r);
  }
  return added;
}

class Piles final : public RunExtension {
 public:
  explicit Piles(const Plan& plan) : cs_(*plan.cs), load_(plan.specs.stages.load) {
    if (plan.specs.outputs.history_interval_s > 0) track_dt_ = plan.specs.outputs.history_interval_s;
    for (const auto& s : plan.piles) piles_.emplace_back(std::make_unique<PileModel>(s));
    for (const io::ModifierKeys& mk : io::read_modifier_keys(cs_)) {
      const std::string k = "modifiers." + mk.name + ".";
      // improve: its own extension (coupling/improve.cpp); enabled = false: nothing
      if (mk.kind == "improve" || (mk.enabled && !*mk.enabled)) continue;
      Modifier md;
      md.name = mk.name;
      md.kind = mk.kind;
      md.group = mk.group;
      md.pile = mk.pile;
      if (md.pile.empty() && md.group.empty())
        cs_.fail(k + "pile", "neither pile nor group", "the pile whose axis the band surrounds, or a gmsh physical surface");
      if (!md.pile.empty() && pile_index(md.pile) < 0)
        cs_.fail(k + "pile", "\"" + md.pile + "\": no such pile", "one of the [piles.*] tables");
      if (!md.group.empty() && !plan.geometry.region(md.group)) {
        std::string names;
        for (auto& n : plan.geometry.region_names()) names += (names.empty() ? "" : ", ") + n;
        cs_.fail(k + "group", "\"" + md.group + "\": no such region", "a physical surface of the geometry (" + names + ")");
      }
      md.band = mk.band_m;
      md.depth = mk.depth_m;
      md.factor = mk.factor;
      md.include_pile = mk.include_pile;
      if (md.kind == "bond") {
        md.tensile = mk.bond_tensile_Pa ? *mk.bond_tensile_Pa : INFINITY;
        md.shear = mk.bond_shear_Pa ? *mk.bond_shear_Pa : INFINITY;
        for (auto [key, v] : {std::pair{"bond_tensile_Pa", md.tensile}, std::pair{"bond_shear_Pa", md.shear}})
          if (!(v > 0)) cs_.fail(k + key, fmt::format("{} Pa", v), "a bond strength > 0 Pa (leave it out: unbreakable)");
        md.bond_kn = mk.bond_kn_N_per_m ? *mk.bond_kn_N_per_m : -1;
        md.bond_ks = mk.bond_ks_N_per_m ? *mk.bond_ks_N_per_m : -1;
        md.pile_bond_pinned = mk.pile_bond != "parallel";
        md.pile_bond_normal = mk.pile_bond == "normal";
        if (md.band == 0 && !md.include_pile && md.group.empty())
          cs_.fail(k + "band_m", "a bond of nothing (band 0, include_pile false)", "band_m > 0 or include_pile = true");
      }
      mods_.push_back(md);
    }
    regions_.assign(mods_.size(), nullptr);
    for (size_t i = 0; i < mods_.size(); ++i)
      if (!mods_[i].group.empty()) regions_[i] = plan.geometry.region(mods_[i].group);
  }
  const char* name() const override { return "piles"; }
  // Checkpoints (coupling/piles_state.hpp): every member the rest of the run reads (a new one goes here
  // too); mats_ is the plan's; mods_, regions_ come from the case.
  auto state_tie() {
    return std::tie(piles_, scaled_, laws_, en_, stress_, next_track_, track_dt_, t_last_, py_, prof_, proxy_mat_, bonds_made_,
                    dx0_, kw_, ksw_, rho_soil_, load_time_, equil_, soil_elastic_, soil_kinetic_, soil_gravity_, soil_damp_,
                    soil_slider_, soil_dashpot_, soil_rolling_, soil_bond_broken_, soil_damp_estimate_, started_, cover_, filled_, dx0s_);
  }
  bool save_state(const Built&, std::string& out) const override {
    out = pile_state::save(const_cast<Piles*>(this)->state_tie());
    return true;
  }
  bool load_state(Built&, const Plan& plan, const std::string& in) override {
    mats_ = plan.materials;
    pile_state::load(state_tie(), in, "checkpoint section ext.piles");
    return true;
  }

  int pile_index(const std::string& n) const {
    for (size_t i = 0; i < piles_.size(); ++i)
      if (piles_[i]->spec().name == n) return static_cast<int>(i);
    return -1;
  }

  void install(Built& b, const Plan& plan) override {
    dem::Model& m = b.model;
    const int nm = static_cast<int>(plan.materials.size());
    proxy_mat_ = nm + 2;
    // laws: proxy–soil = the soil's own law; proxy–walls = the soil–wall law
    double kmax = 0;
    for (auto& mt : plan.materials) kmax = std::max(kmax, mt.kn);
    kw_ = plan.specs.walls.kn_or(kmax);
    ksw_ = plan.specs.walls.ks_or(kw_);
    const double fw = plan.specs.walls.friction_deg * M_PI / 180;
    mats_ = plan.materials;
    for (const auto& r : proxy_laws(plan)) law(m, r.a, r.b, r.p);
    // proxy density: the soil's disc density (the proxies are fixed; it enters no dt)
    double rho = 0;
    for (size_t s = 0; s < m.size(); ++s) rho = std::max(rho, m.mass()[s] / (M_PI * m.radius()[s] * m.radius()[s]));
    rho_soil_ = rho;
    install_piles(m, rho);
    // region modifiers
    int next_mat = proxy_mat_ + 1;
    for (size_t i = 0; i < mods_.size(); ++i) apply_modifier(m, plan, i, next_mat, fw);
  }

  // Each pile's proxies placed along its axis through the settled soil, the trench filled, the ground
  // crossing found, then all seated.
  void install_piles(dem::Model& m, double rho) {
    const auto& cs = cs_;
    int group = 16;
    double rmax = 0;
    for (size_t s = 0; s < m.size(); ++s) rmax = std::max(rmax, m.radius()[s]);
    for (size_t p = 0; p < piles_.size(); ++p) {
      auto& P = *piles_[p];
      const std::string k = "piles." + P.spec().name + ".axis";
      // soil along the axis: the ground surface where the axis enters it
      double s_ground = -1;
      int near = 0;
      for (size_t s = 0; s < m.size(); ++s) {
        if (m.flags()[s] & dem::kFixed) continue;
        auto [sa, d] = project(P.spec().axis, {m.x()[s], m.y()[s]});
        if (d < P.spec().proxy_radius + m.radius()[s]) {
          ++near;
          if (s_ground < 0 || sa < s_ground) s_ground = sa;
        }
      }
      if (near == 0)
        cs.fail(k, "no soil disc along the pile axis", "an axis through the settled soil");
      group = P.install(m, proxy_mat_, rho, group);
      // the ground crossing: the highest soil point along the axis (centre + r of discs near it)
      double top = -1e300;
      const Vec2 head = P.spec().axis.front();
      for (size_t s = 0; s < m.size(); ++s) {
        if (m.flags()[s] & dem::kFixed) continue;
        auto [sa, d] = project(P.spec().axis, {m.x()[s], m.y()[s]});
        if (d < P.spec().proxy_radius + 2 * m.radius()[s]) top = std::max(top, m.y()[s] + m.radius()[s]);
        (void)sa;
      }
      P.set_ground_arc(std::max(0.0, head.y - top));
      const int filled = P.spec().install == "packed" ? 0 : fill_trench(m, P, mats_);  // packed: no slot to fill
      filled_ += filled;
      log::info("pile {}: {} proxies (R = {} m), {} beam elements, {} soil disc(s) absorbed, {} added in the trench, ground {:.3f} m "
                "below the head",
                P.spec().name, P.proxy_ids().size(), P.spec().proxy_radius, P.beam().num_elements(), P.absorbed_ids().size(), filled,
                P.ground_arc());
    }
    for (auto& P : piles_) {
      const auto c = soil_cover(m, *P);
      log::info("pile {}: installed ({}), before seating {} of {} proxies below ground touch the soil in front (+n), {} behind; gap "
                "to the soil mean {:.3f} / {:.3f} m, max {:.3f} / {:.3f} m (front / back)",
                P->spec().name, P->spec().install, c.touching_front, c.proxies, c.touching_back, c.gap_front_mean, c.gap_back_mean,
                c.gap_front_max, c.gap_back_max);
    }
    seat(m);
    for (auto& P : piles_) {
      cover_.push_back(soil_cover(m, *P));
      const auto& c = cover_.back();
      log::info("pile {}: after seating {} of {} proxies below ground touch the soil in front (+n), {} behind; gap to the soil "
                "mean {:.3f} / {:.3f} m, max {:.3f} / {:.3f} m (front / back)",
                P->spec().name, c.touching_front, c.proxies, c.touching_back, c.gap_front_mean, c.gap_back_mean, c.gap_front_max,
                c.gap_back_max);
    }
  }

  // Region modifier i: the soil discs it selects (a band along its pile or a region) bonded, or given
  // scaled stiffnesses.
  void apply_modifier(dem::Model& m, const Plan& plan, size_t i, int& next_mat, double fw) {
    const auto& cs = cs_;
    const auto& md = mods_[i];
    const int pi = md.pile.empty() ? 0 : pile_index(md.pile);
    auto& P = *piles_[pi];
    auto selected = [&](size_t s) {
      if (m.flags()[s] & dem::kFixed) return false;
      const Vec2 q{m.x()[s], m.y()[s]};
      if (regions_[i]) return regions_[i]->contains(q);
      auto [sa, d] = project(P.spec().axis, q);
      const double depth = md.depth >= 0 ? md.depth : P.beam().total_length();
      return sa <= depth + 1e-12 && d <= md.band;
    };
    std::vector<int> ids;
    for (size_t s = 0; s < m.size(); ++s)
      if (selected(s)) ids.push_back(m.id(s));
    if (md.kind == "bond" && md.include_pile) {
      for (size_t s = 0; s < m.size(); ++s) {
        if (m.flags()[s] & dem::kFixed) continue;
        const Vec2 q{m.x()[s], m.y()[s]};
        for (int pid : P.proxy_ids()) {
          const size_t ps = m.slot(pid);
          if (norm(q - Vec2{m.x()[ps], m.y()[ps]}) < m.radius()[ps] + m.radius()[s] + 0.05 * m.radius()[s]) {
            ids.push_back(m.id(s));
            break;
          }
        }
      }
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    }
    if (ids.empty())
      cs.fail("modifiers." + md.name, "a region with no soil disc in it", "a band or region that holds discs");
    if (md.kind == "bond") bond_modifier(m, plan, md, P, ids);
    else scale_modifier(m, plan, md, P, ids, next_mat++, fw);
  }

  void bond_modifier(dem::Model& m, const Plan& plan, const Modifier& md, PileModel& P, const std::vector<int>& ids) {
    // bonds (dem::Model::bond_pairs) between the selected soil discs, and with the pile's proxies when
    // include_pile; stiffness per bond area so that a bond is as stiff as the host material's contact
    int max_id = 0;
    for (size_t s = 0; s < m.size(); ++s) max_id = std::max(max_id, m.id(s));
    std::vector<char> in(max_id + 1, 0), proxy(max_id + 1, 0);
    for (int id : ids) in[id] = 1;
    if (md.include_pile)
      for (int pid : P.proxy_ids()) in[pid] = proxy[pid] = 1;
    std::map<int, int> count;
    for (int id : ids) count[m.disc(id).material]++;
    const auto& host = plan.materials[std::max_element(count.begin(), count.end(), [](auto& a, auto& b) { return a.second < b.second; })->first];
    const dem::BondParams bp = bond_params(md.bond_kn, md.bond_ks, host.kn, host.radius, md.tensile, md.shear);
    int n = 0, n_pile = 0;
    if (md.pile_bond_pinned && md.include_pile) {
      // soil–soil bonds as parallel bonds; soil–proxy bonds pinned (normal and shear force at the pile
      // face, no moment from the relative rotation: docs/piles.md "Pinned pile bonds")
      n = m.bond_pairs([&](int a, int b) { return in[a] && in[b] && !proxy[a] && !proxy[b]; }, bp, kBondGap * host.radius);
      dem::BondParams bq = bp;
      bq.moment_factor = 0.0;
      if (md.pile_bond_normal) bq.ks_per_area = 0.0;  // a smooth tie: normal force only
      n_pile = m.bond_pairs([&](int a, int b) { return in[a] && in[b] && proxy[a] != proxy[b]; }, bq, kBondGap * host.radius);
      n += n_pile;
    } else {
      n = m.bond_pairs([&](int a, int b) { return in[a] && in[b] && !(proxy[a] && proxy[b]); }, bp, kBondGap * host.radius);
    }
    log::info("modifier {}: {} bond(s) among {} disc(s){} (k̄_n {:.4g} Pa/m, tensile {:.4g} Pa, shear {:.4g} Pa){}", md.name, n,
              ids.size(), md.include_pile ? fmt::format(" and the {} proxies of pile {}", P.proxy_ids().size(), P.spec().name) : "",
              bp.kn_per_area, bp.tensile_Pa, bp.shear_Pa,
              md.pile_bond_pinned && md.include_pile
                  ? fmt::format("; {} soil–proxy bond(s) {}", n_pile, md.pile_bond_normal ? "normal only (no shear, no moment)" : "pinned (no bond moment)")
                  : "");
    bonds_made_ += n;
  }

  // scale_stiffness: the discs are replaced by copies of a new material `mat` with f·K_n, f·K_s
  void scale_modifier(dem::Model& m, const Plan& plan, const Modifier& md, PileModel& P, const std::vector<int>& ids, int mat,
                    double fw) {
    const auto& cs = cs_;
    const int nm = static_cast<int>(plan.materials.size());
    std::map<int, int> count;
    for (int id : ids) count[m.disc(id).material]++;
    const int src = count.begin()->first;
    const auto& A = plan.materials[src];
    const double f = md.factor;
    for (int j = 0; j < nm; ++j) {
      const auto& B = plan.materials[j];
      const double kn = 2 * f * A.kn * B.kn / (f * A.kn + B.kn), ks = 2 * f * A.ks * B.ks / (f * A.ks + B.ks);
      law(m, mat, j, dem::LinearLaw::Params{kn, ks, std::tan(std::min(A.friction_rad, B.friction_rad)),
                                               0.5 * (A.damping_ratio + B.damping_ratio), 0.0});
    }
    for (int j = proxy_mat_ + 1; j < mat; ++j)
      law(m, mat, j, dem::LinearLaw::Params{f * A.kn, f * A.ks, std::tan(A.friction_rad), A.damping_ratio, 0.0});
    law(m, mat, mat, dem::LinearLaw::Params{f * A.kn, f * A.ks, std::tan(A.friction_rad), A.damping_ratio, 0.0});
    law(m, mat, proxy_mat_, dem::LinearLaw::Params{f * A.kn, f * A.ks, proxy_mu(interface_friction_deg(cs), A), A.damping_ratio, 0.0});
    law(m, mat, nm, dem::LinearLaw::Params{kw_, ksw_, std::tan(fw), A.damping_ratio, 0.0});
    law(m, mat, nm + 1, dem::LinearLaw::Params{kw_, ksw_, std::tan(fw), A.damping_ratio, 0.0});
    for (int id : ids) {
      dem::Disc d = m.disc(id);
      d.material = mat;
      d.vx = d.vy = d.omega = 0;
      m.add_disc(d);
      P.absorb(m, id);
    }
    log::info("modifier {}: {} disc(s) near pile {} get K_n, K_s × {} (material {})", md.name, ids.size(), P.spec().name, f, mat);
    scaled_.push_back({mat, f});
  }

  void start_all(dem::Model& m) {
    if (started_) return;
    started_ = true;
    const double dt = m.dt();
    // quasi-static mass scaling: a node carries at least the mass of a soil disc of the proxy size
    for (auto& P : piles_) {
      const double R = P->spec().proxy_radius;
      const double rhoA_min = rho_soil_ * M_PI * R * R / (2 * R);
      P->start(dt, rhoA_min, kMassDamping, kStiffnessDamping * dt);
      log::info("pile {}: Newmark with the DEM step dt = {:.4g} s (1 beam step per DEM step), lumped mass ≥ {:.1f} kg/m, a_M = {} 1/s",
                P->spec().name, dt, rhoA_min, kMassDamping);
    }
  }

  static constexpr double kMassDamping = 50.0;      // a_M, 1/s
  static constexpr double kBondGap = 0.05;          // pairs within 0.05 R̄ of touching are bonded
  static constexpr double kStiffnessDamping = 2.0;  // a_K / dt: damps the modes above ~1/dt (axial, high bending)

  // The soil closes around the proxies with no load (before the modifiers pick the touching discs).
  void seat(dem::Model& m) {
    const double t_max = load_.t_max_s, tol = load_.tolerance;
    const double alpha0 = m.local_damping();
    m.set_local_damping(load_.local_damping);
    start_all(m);
    const double dt = m.dt();
    // seat: the soil closes around the proxies with no load
    double t = 0;
    long n = 0;
    const long check = std::max<long>(1, static_cast<long>(0.01 / dt));
    while (t < 0.5 * t_max) {
      m.step(1);
      for (auto& P : piles_) P->post_step(m, 0.0);
      t += dt;
      if (++n % check == 0 && t > 0.1 && m.unbalanced_ratio() < tol) break;
    }
    log::info("load stage: seated in {:.3f} s (unbalanced ratio {:.3g})", t, m.unbalanced_ratio());
    m.set_local_damping(alpha0);
    started_ = false;
  }

  void load_stage(Built& b, const Plan& plan, const std::filesystem::path& dir) override {
    dem::Model& m = b.model;
    const double ramp = load_.ramp_s, t_max = load_.t_max_s;
    const double tol = load_.tolerance;
    m.set_local_damping(load_.local_damping);
    start_all(m);
    const double dt = m.dt();
    const double alpha = m.local_damping();
    const long check = std::max<long>(1, static_cast<long>(0.01 / dt));
    long n = 0;
    for (auto& P : piles_) P->start(dt, 0, kMassDamping, kStiffnessDamping * dt);
    dx0_ = piles_[0]->head_dx();  // the load stage's displacement is measured from the seated state
    set_dx0s();
    const SoilState s0 = soil_state(m);
    m.set_energy_tracking(true);  // dem's cumulative dissipation terms (slider, dashpot, rolling, damping, bonds)
    const dem::EnergyTerms e0 = m.energy();
    double damp_work = 0;
    // ramp, then hold
    double tl = 0, next_py = 0;
    const double py_dt = std::max(ramp, dt) / 10;
    for (size_t p = 0; p < piles_.size(); ++p) py_[p].clear(), prof_[p].clear();
    // the seated state (no head load yet) as the first rows: the load's own response is the change from it
    sample(0.0, m);
    next_py = py_dt;
    bool done = false;
    n = 0;
    while (!done) {
      const double lf = ramp > 0 ? std::min(1.0, tl / ramp) : 1.0;
      m.step(1);
      tl += dt;
      for (auto& P : piles_) P->post_step(m, lf * P->spec().head_load);
      // local damping work (translational, free discs): Σ α |F_i| |v_i| dt
      {
        const auto& fl = m.flags();
        double pw = 0;
        for (size_t s = 0; s < m.size(); ++s)
          if (!(fl[s] & dem::kFixed))
            pw += std::fabs(m.unbalanced_fx()[s]) * std::fabs(m.vx()[s]) + std::fabs(m.unbalanced_fy()[s]) * std::fabs(m.vy()[s]);
        damp_work += alpha * pw * dt;
      }
      if (tl + 1e-12 >= next_py) {
        sample(tl, m);
        next_py += py_dt;
      }
      if (++n % check == 0 && tl >= ramp) {
        double beq = 0;
        for (auto& P : piles_) beq = std::max(beq, P->equilibrium_residual());
        if (n % (100 * check) == 0)
          log::info("load stage: t = {:.2f} s, unbalanced ratio {:.3g}, beam residual {:.3g}, head dx {:.5g} m", tl,
                    m.unbalanced_ratio(), beq, piles_[0]->head_dx());
        if (m.unbalanced_ratio() < tol && beq < tol) done = true;
        if (!done && tl > t_max)
          throw UnstableError(fmt::format("{}: stages.load: no equilibrium after {:.2f} s (unbalanced ratio {:.3g}, beam residual {:.3g}; tolerance {:.3g})",
                                          cs_.path().string(), tl, m.unbalanced_ratio(), beq, tol));
      }
    }
    sample(tl, m);
    load_time_ = tl;
    const SoilState s1 = soil_state(m);
    // energy balance of the coupled system
    for (size_t p = 0; p < piles_.size(); ++p) {
      const auto& P = *piles_[p];
      const auto& e = P.energy();
      EnergyRow r;
      r.head = e.head_work;
      r.strain = e.strain;
      r.kin = e.kinetic;
      r.beam_damp = e.beam_damping;
      r.into_soil = -e.soil_work_on_beam;
      en_.push_back(r);
    }
    const dem::EnergyTerms e1 = m.energy();
    soil_elastic_ = (e1.contact_strain + e1.bond_strain) - (e0.contact_strain + e0.bond_strain);
    soil_kinetic_ = e1.kinetic - e0.kinetic;
    soil_gravity_ = s1.gravity_pe - s0.gravity_pe;
    soil_damp_ = e1.local_damping - e0.local_damping;
    soil_slider_ = e1.slider - e0.slider;
    soil_dashpot_ = e1.dashpot - e0.dashpot;
    soil_rolling_ = e1.rolling - e0.rolling;
    soil_bond_broken_ = e1.bond_broken - e0.bond_broken;
    soil_damp_estimate_ = damp_work;
    equil_ = 0;
    for (auto& P : piles_) equil_ = std::max(equil_, P->equilibrium_residual());
    write_outputs(dir);
    log::info("load stage: {:.3f} s to equilibrium (unbalanced ratio {:.3g}, beam residual {:.3g})", tl, m.unbalanced_ratio(), equil_);
  }

  void post_step(Built& b, double t) override {
    start_all(b.model);
    if (std::isnan(dx0_)) dx0_ = piles_[0]->head_dx(), set_dx0s();  // no load stage: from the start of the shake
    const bool loaded = load_.enabled;
    for (auto& P : piles_) P->post_step(b.model, loaded ? P->spec().head_load : 0.0);
    t_last_ = t;
    if (t + 1e-12 >= next_track_) {
      track(load_time_ + t);
      next_track_ = t + track_dt_;
    }
  }

  void record(Built& b, double t, const std::filesystem::path& dir) override {
    sample(load_time_ + t, b.model);
    track(load_time_ + t);
    write_outputs(dir);
  }

  void finish(Built& b, const std::filesystem::path& dir, io::JsonObject& sum) override {
    track(load_time_ + t_last_);
    write_outputs(dir);
    const auto& P = *piles_[0];
    const auto prof = beam::recover(P.beam(), P.u());
    double mmax = 0, xmax = 0, nmax = 0;
    for (size_t k = 0; k < prof.s.size(); ++k) {
      if (std::fabs(prof.M[k]) > std::fabs(mmax)) mmax = prof.M[k], xmax = prof.s[k] - P.ground_arc();
      nmax = std::max(nmax, std::fabs(prof.N[k]));
    }
    // head displacement in the stage after install (load or shake); the drift while seating apart
    const double dx0 = std::isnan(dx0_) ? 0.0 : dx0_;
    sum.set("pile_top_dx_m", P.head_dx() - dx0);
    sum.set("pile_top_dx_seat_m", dx0);
    sum.set("pile_M_max_Nm_per_m", mmax);
    sum.set("pile_M_max_depth_m", xmax);
    sum.set("pile_ground_below_head_m", P.ground_arc());
    if (P.spec().section.Z > 0) {
      // the envelope of the last profile: max |N| and max |M| wherever they lie
      sum.set("pile_sigma_end_Pa", beam::combined_stress(nmax, mmax, check_section(P.spec().section)));
      // the steel check over every sampled time and depth (σ = |N|/A + |M|/Z, beam/steel)
      const auto& st = stress_[0];
      sum.set("pile_sigma_max_Pa", st.max.sigma);
      sum.set("pile_sigma_max_time_s", st.max.time);
      sum.set("pile_sigma_max_depth_m", st.max.depth);
      sum.set("pile_sigma_max_M_Nm_per_m", st.max.M);
      sum.set("pile_sigma_max_N_N_per_m", st.max.N);
      sum.set("pile_M_abs_max_Nm_per_m", st.m_abs_max);
      sum.set("pile_stress_samples", static_cast<long>(st.samples));
      for (auto g : {beam::Grade::SKY400, beam::Grade::SKY490})
        for (auto c : {beam::LoadCase::Normal, beam::LoadCase::Seismic}) {
          const auto r = beam::check(st.max, g, c);
          const std::string tag = fmt::format("{}_{}", beam::to_string(g), c == beam::LoadCase::Normal ? "normal" : "seismic");
          sum.set("utilisation." + tag, r.utilisation);
          sum.set("pile_check." + tag, r.passes ? "pass" : r.yielded ? "yield" : "fail");
        }
      sum.set("pile_grade", beam::to_string(P.spec().grade));
    }
    sum.set("pile_top_dx_max_m", stress_[0].dx_max);
    // every pile by its name (piles.<name>.*; pile_<k>_*.csv is pile k of pile_names): the keys above are pile 0's
    std::string names;
    for (size_t p = 0; p < piles_.size(); ++p) {
      const auto& Q = *piles_[p];
      const std::string k = "piles." + Q.spec().name + ".";
      names += (p ? "," : "") + Q.spec().name;
      sum.set(k + "index", static_cast<long>(p));
      sum.set(k + "top_dx_m", Q.head_dx() - dx0_of(p));
      sum.set(k + "top_dx_max_m", p < stress_.size() ? stress_[p].dx_max : 0.0);
      const auto pq = beam::recover(Q.beam(), Q.u());
      double mq = 0, xq = 0;
      for (size_t i = 0; i < pq.s.size(); ++i)
        if (std::fabs(pq.M[i]) > std::fabs(mq)) mq = pq.M[i], xq = pq.s[i] - Q.ground_arc();
      sum.set(k + "M_max_Nm_per_m", mq);
      sum.set(k + "M_max_depth_m", xq);
      sum.set(k + "ground_below_head_m", Q.ground_arc());
      if (Q.spec().section.Z > 0 && p < stress_.size()) {
        const auto& st = stress_[p];
        sum.set(k + "sigma_max_Pa", st.max.sigma);
        sum.set(k + "sigma_max_time_s", st.max.time);
        sum.set(k + "sigma_max_depth_m", st.max.depth);
        sum.set(k + "sigma_max_M_Nm_per_m", st.max.M);
        sum.set(k + "sigma_max_N_N_per_m", st.max.N);
        sum.set(k + "grade", beam::to_string(Q.spec().grade));
        auto grades = std::vector<beam::Grade>{beam::Grade::SKY400, beam::Grade::SKY490};
        const auto own = Q.spec().grade;
        if (std::find(grades.begin(), grades.end(), own) == grades.end()) grades.push_back(own);
        for (auto g : grades)
          for (auto c : {beam::LoadCase::Normal, beam::LoadCase::Seismic}) {
            const auto r = beam::check(st.max, g, c);
            const std::string tag = fmt::format("{}_{}", beam::to_string(g), beam::to_string(c));
            sum.set(k + "utilisation." + tag, r.utilisation);
            sum.set(k + "check." + tag, r.passes ? "pass" : r.yielded ? "yield" : "fail");
            if (g == own) {
              sum.set(k + "utilisation_" + beam::to_string(c), r.utilisation);
              sum.set(k + "check_" + beam::to_string(c), r.passes ? "pass" : r.yielded ? "yield" : "fail");
            }
          }
      }
    }
    sum.set("pile_names", names);
    sum.set("pile_equilibrium_residual", equil_);
    if (!en_.empty()) {
      const auto& e = en_[0];
      sum.set("pile_energy_head_work_J", e.head);
      sum.set("pile_energy_strain_J", e.strain);
      sum.set("pile_energy_beam_kinetic_J", e.kin);
      sum.set("pile_energy_beam_damping_J", e.beam_damp);
      sum.set("pile_energy_into_soil_J", e.into_soil);
      const double beam_res = e.head - e.strain - e.kin - e.beam_damp - e.into_soil;
      sum.set("pile_energy_beam_balance_rel", e.head != 0 ? beam_res / e.head : 0.0);
      sum.set("soil_energy_elastic_change_J", soil_elastic_);
      sum.set("soil_energy_kinetic_change_J", soil_kinetic_);
      sum.set("soil_energy_gravity_pe_change_J", soil_gravity_);
      sum.set("soil_energy_local_damping_J", soil_damp_);
      sum.set("soil_energy_slider_J", soil_slider_);
      sum.set("soil_energy_dashpot_J", soil_dashpot_);
      sum.set("soil_energy_rolling_J", soil_rolling_);
      sum.set("soil_energy_bond_broken_J", soil_bond_broken_);
      sum.set("soil_energy_local_damping_translational_estimate_J", soil_damp_estimate_);
      const double soil_res = soil_residual(e.into_soil);
      sum.set("soil_energy_untracked_J", soil_res);
      sum.set("pile_energy_coupled_balance_rel", e.head != 0 ? soil_res / e.head : 0.0);
    }
    sum.set("pile_load_time_s", load_time_);
    if (!cover_.empty()) {
      const auto& c = cover_[0];
      sum.set("pile_proxies_below_ground", static_cast<long>(c.proxies));
      sum.set("pile_trench_discs_added", filled_);
      sum.set("pile_proxies_touching_front", static_cast<long>(c.touching_front));
      sum.set("pile_proxies_touching_back", static_cast<long>(c.touching_back));
      sum.set("pile_soil_gap_front_mean_m", c.gap_front_mean);
      sum.set("pile_soil_gap_back_mean_m", c.gap_back_mean);
    }
    if (bonds_made_ > 0) {
      // the bond modifiers' own bonds (review finding 12: not the improve zones' too): the first bonds_made_ of the
      // model's list (the piles install before the improve extension, and bonds are appended in order)
      const auto all = b.model.bonds();
      long broken = 0;
      for (size_t k = 0; k < all.size() && k < static_cast<size_t>(bonds_made_); ++k) broken += !all[k].intact;
      sum.set("bonds", bonds_made_);
      sum.set("bonds_broken", broken);
    }
  }

 private:
  struct EnergyRow { double head = 0, strain = 0, kin = 0, beam_damp = 0, into_soil = 0; };
  struct SoilState { double elastic = 0, kinetic = 0, gravity_pe = 0; };

  // law stiffnesses of a contact (kn, ks) from the material ids
  std::pair<double, double> stiff(int a, int b) const {
    const int nm = static_cast<int>(mats_.size());
    if (a > b) std::swap(a, b);
    auto it = laws_.find({a, b});
    if (it != laws_.end()) return it->second;
    if (b >= nm) return {kw_, ksw_};
    const auto& A = mats_[a];
    const auto& B = mats_[b];
    return {2 * A.kn * B.kn / (A.kn + B.kn), 2 * A.ks * B.ks / (A.ks + B.ks)};
  }
  void law(dem::Model& m, int a, int b, const dem::LinearLaw::Params& p) {
    m.set_law(a, b, p);
    laws_[{std::min(a, b), std::max(a, b)}] = {p.kn, p.kt};
  }

  SoilState soil_state(dem::Model& m) const {
    SoilState st;
    m.update_forces();
    for (const auto& c : m.contacts()) {
      const int ma = m.material()[m.slot(c.id_i)];
      const int mb = c.id_j >= 0 ? m.material()[m.slot(c.id_j)] : static_cast<int>(mats_.size());
      auto [kn, ks] = stiff(ma, mb);
      st.elastic += 0.5 * c.fn * c.fn / kn + (ks > 0 ? 0.5 * c.ft * c.ft / ks : 0.0);
    }
    const auto g = m.gravity();
    for (size_t s = 0; s < m.size(); ++s) {
      if (m.flags()[s] & dem::kFixed) continue;
      st.kinetic += 0.5 * m.mass()[s] * (m.vx()[s] * m.vx()[s] + m.vy()[s] * m.vy()[s]);
      st.gravity_pe -= m.mass()[s] * m.gravity_scale()[s] * (g.x * m.x()[s] + g.y * m.y()[s]);
    }
    return st;
  }

  // Pile stress over depth at one time: running maximum and one row of pile_k_stress.csv.
  struct StressTrack {
    beam::StressMax max;
    double m_abs_max = 0, dx_max = 0, last_t = -1;
    size_t samples = 0;
    std::string rows;
    auto tie() { return std::tie(max, m_abs_max, dx_max, last_t, samples, rows); }  // checkpoints
  };
  void track(double t) {
    if (stress_.size() != piles_.size()) stress_.resize(piles_.size());
    for (size_t p = 0; p < piles_.size(); ++p) {
      const auto& P = *piles_[p];
      auto& st = stress_[p];
      if (t <= st.last_t) continue;
      st.last_t = t;
      st.dx_max = std::max(st.dx_max, std::fabs(P.head_dx() - dx0_of(p)));
      if (!(P.spec().section.Z > 0)) continue;
      // σ = |N|/A + |M|/Z over the nodes (beam::max_stress), depth below the ground surface
      const auto prof = beam::recover(P.beam(), P.u());
      std::vector<beam::StressSample> at(prof.s.size());
      for (size_t k = 0; k < prof.s.size(); ++k) {
        at[k] = {t, prof.s[k] - P.ground_arc(), P.spec().section.A > 0 ? prof.N[k] : 0.0, prof.M[k]};
        st.m_abs_max = std::max(st.m_abs_max, std::fabs(prof.M[k]));
      }
      beam::StressMax now = beam::max_stress(at, check_section(P.spec().section));
      now.N = at.empty() ? 0.0 : prof.N[now.index];  // the axial force itself, also where A is not given
      now.count = 0;
      ++st.samples;
      if (now.sigma > st.max.sigma) st.max = now;
      auto util = [&](beam::Grade g, beam::LoadCase c) { return beam::check(now, g, c).utilisation; };
      using beam::Grade, beam::LoadCase;
      st.rows += fmt::format("{:.6f},{:.9g},{:.6g},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{:.6g},{:.9g}\n", t, now.sigma, now.depth, now.M, now.N,
                             util(Grade::SKY400, LoadCase::Normal), util(Grade::SKY400, LoadCase::Seismic),
                             util(Grade::SKY490, LoadCase::Normal), util(Grade::SKY490, LoadCase::Seismic), P.head_dx() - dx0_of(p));
      if (const auto own = own_grade(p))  // a pile of another grade (a SY295 sheet pile): its own utilisation too
        st.rows.replace(st.rows.size() - 1, 1,
                        fmt::format(",{:.6g},{:.6g}\n", util(*own, LoadCase::Normal), util(*own, LoadCase::Seismic)));
    }
  }
  // The pile's grade when it is not one of the SKY columns every pile_k_stress.csv has.
  std::optional<beam::Grade> own_grade(size_t p) const {
    const auto g = piles_[p]->spec().grade;
    if (g == beam::Grade::SKY400 || g == beam::Grade::SKY490) return std::nullopt;
    return g;
  }

  void sample(double t, const dem::Model& m) {
    for (size_t p = 0; p < piles_.size(); ++p) {
      const auto& P = *piles_[p];
      const auto bm = P.bond_moments(m);
      const auto prof = beam::recover(P.beam(), P.u());
      beam::append_profile_csv(prof_[p], t, prof, P.ground_arc());
      const auto pr = P.soil_reaction();
      const auto mq = P.soil_moment();
      const auto w = P.node_deflection();
      for (size_t k = 0; k < pr.size(); ++k)
        py_[p] += fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", t, P.beam().arc(k) - P.ground_arc(), w[k], pr[k], mq[k],
                              bm.rot[k], bm.shear[k]);
    }
  }

  void write_outputs(const std::filesystem::path& dir) {
    for (size_t p = 0; p < piles_.size(); ++p) {
      write_file_atomic(dir / fmt::format("pile_{}.csv", p), std::string(beam::kProfileCsvHeader) + "\n" + prof_[p]);
      write_file_atomic(dir / fmt::format("pile_{}_py.csv", p),
                        "time_s,depth_m,y_m,p_N_per_m_per_m,m_soil_Nm_per_m_per_m,m_bond_rot_Nm_per_m_per_m,m_bond_shear_Nm_per_m_per_m\n" + py_[p]);
      if (p < stress_.size() && piles_[p]->spec().section.Z > 0)
        write_file_atomic(dir / fmt::format("pile_{}_stress.csv", p),
                          "time_s,sigma_max_Pa,depth_m,M_Nm_per_m,N_N_per_m,util_SKY400_normal,util_SKY400_seismic,"
                          "util_SKY490_normal,util_SKY490_seismic,head_dx_m" +
                              (own_grade(p) ? fmt::format(",util_{0}_normal,util_{0}_seismic", beam::to_string(*own_grade(p)))
                                            : std::string()) +
                              "\n" + stress_[p].rows);
      if (p < en_.size()) {
        const auto& e = en_[p];
        write_file_atomic(dir / fmt::format("pile_{}_energy.csv", p),
                          fmt::format("quantity,J_per_m\nhead_work,{:.9g}\nbeam_strain,{:.9g}\nbeam_kinetic,{:.9g}\nbeam_damping,{:.9g}\n"
                                      "into_soil,{:.9g}\nsoil_elastic_change,{:.9g}\nsoil_kinetic_change,{:.9g}\nsoil_gravity_pe_change,{:.9g}\n"
                                      "soil_local_damping,{:.9g}\nsoil_untracked,{:.9g}\n",
                                      e.head, e.strain, e.kin, e.beam_damp, e.into_soil, soil_elastic_, soil_kinetic_, soil_gravity_,
                                      soil_damp_, soil_residual(e.into_soil)));
      }
    }
  }

  const io::CaseFile& cs_;
  const io::StagesSpec::Load load_;  // stages.load (io/spec_run.hpp)
  std::vector<std::unique_ptr<PileModel>> piles_;
  std::vector<Modifier> mods_;
  std::vector<const io::Region*> regions_;
  std::vector<MaterialPlan> mats_;
  std::vector<std::pair<int, double>> scaled_;
  std::map<std::pair<int, int>, std::pair<double, double>> laws_;
  std::vector<EnergyRow> en_;
  std::vector<StressTrack> stress_;
  std::vector<Cover> cover_;  // soil contact along each pile after seating
  long filled_ = 0;           // soil discs added in the trenches at install
  double next_track_ = 0, track_dt_ = 0.01, t_last_ = 0;
  std::map<size_t, std::string> py_, prof_;
  int proxy_mat_ = 0;
  long bonds_made_ = 0;
  double dx0_ = NAN;  // head dx of pile 0 when the stage after install starts
  std::vector<double> dx0s_;  // the same for every pile (empty until then)
  void set_dx0s() {
    dx0s_.clear();
    for (auto& P : piles_) dx0s_.push_back(P->head_dx());
  }
  // head dx of pile p when the stage after install started (0 before it)
  double dx0_of(size_t p) const {
    if (p == 0) return std::isnan(dx0_) ? 0.0 : dx0_;
    return p < dx0s_.size() ? dx0s_[p] : 0.0;
  }
  double kw_ = 0, ksw_ = 0, rho_soil_ = 0, load_time_ = 0, equil_ = 0;
  double soil_elastic_ = 0, soil_kinetic_ = 0, soil_gravity_ = 0, soil_damp_ = 0;
  double soil_slider_ = 0, soil_dashpot_ = 0, soil_rolling_ = 0, soil_bond_broken_ = 0, soil_damp_estimate_ = 0;
  // work into the soil − (stored + kinetic + potential + every dissipation dem tracks)
  double soil_residual(double into_soil) const {
    return into_soil - soil_elastic_ - soil_kinetic_ - soil_gravity_ - soil_damp_ - soil_slider_ - soil_dashpot_ - soil_rolling_ -
           soil_bond_broken_;
  }
  bool started_ = false;
};

}  // namespace

std::unique_ptr<RunExtension> make_piles(const Plan& plan) {
  if (plan.piles.empty()) return nullptr;
  return std::make_unique<Piles>(plan);
}

}  // namespace ryudo::coupling
