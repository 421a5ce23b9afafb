// The DEM core: storage, neighbour list with skin and Morton renumbering, contact groups per law,
// the kick-drift-kick step (serial scatter, or parallel gather in one OpenMP region per step()).
//
// The pair kernels are written branch-free so that the compiler vectorises them; GCC does so only
// with -fno-math-errno (std::sqrt otherwise keeps an errno branch), which scripts/bench passes.
#include "dem/model.hpp"
#include "dem/model_impl.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <exception>
#include <type_traits>
#include <limits>
#include <map>
#include <optional>
#include <tuple>
#include <utility>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"

#ifdef _OPENMP
#include <omp.h>
#endif

namespace ryudo::dem {

// ---------------------------------------------------------------------------------------------
Model::Model() : impl_(std::make_unique<Impl>()) {}
Model::~Model() = default;
Model::Model(const Model& o)
    : impl_(std::make_unique<Impl>(*o.impl_)), x_(o.x_), y_(o.y_), vx_(o.vx_), vy_(o.vy_), w_(o.w_), r_(o.r_),
      m_(o.m_), invm_(o.invm_), invI_(o.invI_), fx_(o.fx_), fy_(o.fy_), tq_(o.tq_), ux_(o.ux_), uy_(o.uy_),
      gscale_(o.gscale_), x0_(o.x0_), y0_(o.y0_), uq_(o.uq_), mat_(o.mat_), region_(o.region_), id_(o.id_),
      follow_(o.follow_), flags_(o.flags_), slot_of_id_(o.slot_of_id_), walls_(o.walls_), wall_v_(o.wall_v_),
      wall_disp_(o.wall_disp_), gravity_(o.gravity_), alpha_(o.alpha_), skin_(o.skin_), dt_(o.dt_),
      user_dt_(o.user_dt_), fs_(o.fs_), overlap_limit_(o.overlap_limit_), time_(o.time_),
      boundary_work_(o.boundary_work_), steps_(o.steps_), rebuilds_(o.rebuilds_), threads_(o.threads_),
      parallel_min_discs_(o.parallel_min_discs_), quiet_(o.quiet_),
      pre_force_(o.pre_force_), post_step_(o.post_step_), times_(o.times_) {}
Model& Model::operator=(const Model& o) {
  if (this != &o) {
    Model tmp(o);
    *this = std::move(tmp);
  }
  return *this;
}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;

// ---- building ---------------------------------------------------------------------------------
int Model::add_disc(const Disc& d) {
  if (!(d.r > 0) || !std::isfinite(d.r))
    throw InputError("", "disc", fmt::format("radius {} m", d.r), "a radius > 0 m");
  if (!(d.density > 0) || !std::isfinite(d.density))
    throw InputError("", "disc", fmt::format("density {} kg/m^3", d.density), "a density > 0 kg/m^3");
  if (!std::isfinite(d.x) || !std::isfinite(d.y))
    throw InputError("", "disc", fmt::format("position ({}, {})", d.x, d.y), "finite coordinates (m)");
  if (d.material < 0 || d.material > 4095)
    throw InputError("", "disc", fmt::format("material {}", d.material), "a material id in [0, 4095]");
  const int id = static_cast<int>(slot_of_id_.size());
  const double m = d.density * M_PI * d.r * d.r;
  x_.push_back(d.x); y_.push_back(d.y); vx_.push_back(d.vx); vy_.push_back(d.vy); w_.push_back(d.omega);
  r_.push_back(d.r); m_.push_back(m); invm_.push_back(1.0 / m); invI_.push_back(2.0 / (m * d.r * d.r));
  fx_.push_back(0); fy_.push_back(0); tq_.push_back(0); ux_.push_back(0); uy_.push_back(0);
  gscale_.push_back(d.gravity_scale); x0_.push_back(d.x); y0_.push_back(d.y); uq_.push_back(0);
  mat_.push_back(d.material); region_.push_back(d.region); id_.push_back(id); follow_.push_back(-1);
  flags_.push_back(d.flags);
  slot_of_id_.push_back(x_.size() - 1);
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false; impl_->laws_dirty = true;
  return id;
}

int Model::add_wall(const Wall& w) {
  if (!std::isfinite(w.a.x) || !std::isfinite(w.a.y) || !std::isfinite(w.b.x) || !std::isfinite(w.b.y) ||
      norm(w.b - w.a) <= 0)
    throw InputError("", "wall", fmt::format("segment ({}, {})-({}, {})", w.a.x, w.a.y, w.b.x, w.b.y),
                     "two distinct finite end points (m)");
  if (w.group < 0 || w.group > 1023)
    throw InputError("", "wall", fmt::format("group {}", w.group), "a wall group id in [0, 1023]");
  if (w.material < 0 || w.material > 4095)
    throw InputError("", "wall", fmt::format("material {}", w.material), "a material id in [0, 4095]");
  walls_.push_back(w);
  if (static_cast<int>(wall_v_.size()) <= w.group) {
    wall_v_.resize(w.group + 1, Vec2{});
    wall_disp_.resize(w.group + 1, Vec2{});
    impl_->wall_disp_since.resize(w.group + 1, Vec2{});
  }
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->laws_dirty = true;
  return static_cast<int>(walls_.size()) - 1;
}

void Model::set_law(int a, int b, const LawParams& p) {
  validate(p, fmt::format("law[{},{}]", a, b));
  if (a < 0 || b < 0) throw InputError("", "law", fmt::format("material pair ({}, {})", a, b), "ids >= 0");
  impl_->laws[{std::min(a, b), std::max(a, b)}] = p;
  impl_->laws_dirty = true; impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_default_law(const LawParams& p) {
  validate(p, "law[default]");
  impl_->default_law = p;
  impl_->laws_dirty = true; impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_rolling_friction(int a, int b, double mu_r) {
  if (a < 0 || b < 0) throw InputError("", "rolling_friction", fmt::format("material pair ({}, {})", a, b), "ids >= 0");
  if (!(mu_r >= 0) || !std::isfinite(mu_r))
    throw InputError("", fmt::format("rolling_friction[{},{}]", a, b), fmt::format("mu_r = {}", mu_r),
                     "a rolling friction coefficient >= 0");
  impl_->rolling[{std::min(a, b), std::max(a, b)}] = mu_r;
  impl_->laws_dirty = true; impl_->list_dirty = true; impl_->forces_valid = false;
}
void Model::set_default_rolling_friction(double mu_r) {
  if (!(mu_r >= 0) || !std::isfinite(mu_r))
    throw InputError("", "rolling_friction[default]", fmt::format("mu_r = {}", mu_r), "a rolling friction coefficient >= 0");
  impl_->default_rolling = mu_r;
  impl_->laws_dirty = true; impl_->list_dirty = true; impl_->forces_valid = false;
}
void Model::set_gravity_scale(int id, double s) {
  gscale_[slot_of_id_.at(id)] = s;
  impl_->forces_valid = false;
}
void Model::set_local_damping(double a) {
  if (!(a >= 0 && a < 1)) throw InputError("", "local_damping", fmt::format("{}", a), "a value in [0, 1)");
  alpha_ = a;
  impl_->forces_valid = false;
}
void Model::set_skin(double s) {
  if (!(s > 0)) throw InputError("", "skin", fmt::format("{} m", s), "a skin > 0 m");
  skin_ = s;
  impl_->list_dirty = true;
}
void Model::set_threads(int n) {
  if (n < 1) throw InputError("", "threads", fmt::format("{}", n), "at least 1");
  threads_ = n;
  impl_->list_dirty = true;
}
void Model::set_dt_factor(double fs) {
  if (!(fs > 0 && fs <= 1)) throw InputError("", "dt_factor", fmt::format("{}", fs), "a factor in (0, 1]");
  fs_ = fs;
  user_dt_ = 0;
  impl_->dt_ready = false;
}
void Model::set_dt(double dt) {
  if (!(dt > 0) || !std::isfinite(dt)) throw InputError("", "dt", fmt::format("{} s", dt), "a time step > 0 s");
  user_dt_ = dt;
  impl_->dt_ready = false;
}
void Model::set_overlap_limit(double f) {
  if (!(f > 0)) throw InputError("", "overlap_limit", fmt::format("{}", f), "a fraction > 0");
  overlap_limit_ = f;
}
void Model::set_disc_radius(int id, double r, bool keep_density) {
  const std::size_t s = slot_of_id_.at(id);
  if (!(r > 0)) throw InputError("", fmt::format("disc {}", id), fmt::format("radius {} m", r), "> 0 m");
  const double rho = m_[s] / (M_PI * r_[s] * r_[s]);
  r_[s] = r;
  if (keep_density) m_[s] = rho * M_PI * r * r;
  invm_[s] = 1.0 / m_[s];
  invI_[s] = 2.0 / (m_[s] * r * r);
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_disc_density(int id, double rho) {
  const std::size_t s = slot_of_id_.at(id);
  if (!(rho > 0)) throw InputError("", fmt::format("disc {}", id), fmt::format("density {}", rho), "> 0 kg/m^3");
  m_[s] = rho * M_PI * r_[s] * r_[s];
  invm_[s] = 1.0 / m_[s];
  invI_[s] = 2.0 / (m_[s] * r_[s] * r_[s]);
  impl_->list_dirty = true;  // per-contact effective masses
  impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_disc_flags(int id, std::uint8_t f) {
  flags_[slot_of_id_.at(id)] = f;
  impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_disc_material(int id, int material) {
  if (material < 0 || material > 4095)
    throw InputError("", fmt::format("disc {}", id), fmt::format("material {}", material), "a material id in [0, 4095]");
  mat_[slot_of_id_.at(id)] = material;
  impl_->laws_dirty = true; impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_energy_tracking(bool on) { impl_->energy_on = on; }
void Model::set_disc_velocity(int id, Vec2 v, double omega) {
  const std::size_t s = slot_of_id_.at(id);
  vx_[s] = v.x; vy_[s] = v.y; w_[s] = omega;
  impl_->forces_valid = false; impl_->pack_dirty = true;
}
void Model::set_disc_position(int id, Vec2 p) {
  const std::size_t s = slot_of_id_.at(id);
  x_[s] = p.x; y_[s] = p.y;
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->pack_dirty = true;
}
void Model::set_disc_follow_group(int id, int group) {
  const std::size_t s = slot_of_id_.at(id);
  flags_[s] |= kFixed | kNoRotation;
  follow_[s] = group;
  if (group >= 0 && group >= static_cast<int>(wall_v_.size())) {
    wall_v_.resize(group + 1, Vec2{});
    wall_disp_.resize(group + 1, Vec2{});
    impl_->wall_disp_since.resize(group + 1, Vec2{});
  }
  impl_->forces_valid = false; impl_->dt_ready = false;
}
void Model::set_disc_spin(int id, double omega) {
  const std::size_t s = slot_of_id_.at(id);
  flags_[s] |= kSpin;
  w_[s] = omega;  // the next kick_drift keeps it and writes the pack
}
int Model::fix_lowest_layer(int group, double thickness) {
  double ymin = kInf;
  for (const auto& w : walls_)
    if (w.group == group) ymin = std::min({ymin, w.a.y, w.b.y});
  if (!std::isfinite(ymin))
    throw InputError("", "fix_lowest_layer", fmt::format("wall group {} has no walls", group), "an existing group");
  int n = 0;
  for (std::size_t s = 0; s < x_.size(); ++s)
    if (y_[s] - r_[s] <= ymin + thickness) {
      set_disc_follow_group(id_[s], group);
      ++n;
    }
  return n;
}
void Model::remove_discs(const std::vector<int>& ids) {
  std::vector<char> kill(x_.size(), 0);
  for (int id : ids) kill[slot_of_id_.at(id)] = 1;
  std::size_t k = 0;
  auto keep = [&](auto& v) {
    std::size_t o = 0;
    for (std::size_t s = 0; s < v.size(); ++s)
      if (!kill[s]) v[o++] = v[s];
    v.resize(o);
  };
  keep(x_); keep(y_); keep(vx_); keep(vy_); keep(w_); keep(r_); keep(m_); keep(invm_); keep(invI_); keep(fx_);
  keep(fy_); keep(tq_); keep(ux_); keep(uy_); keep(gscale_); keep(x0_); keep(y0_); keep(mat_); keep(region_);
  keep(follow_); keep(flags_); keep(uq_);
  for (int id : ids) slot_of_id_[id] = std::numeric_limits<std::size_t>::max();
  keep(id_);
  for (std::size_t s = 0; s < id_.size(); ++s) slot_of_id_[id_[s]] = s;
  (void)k;
  impl_->for_groups([](auto& g) { g.clear_lists(); g.saved.clear(); g.wsaved.clear(); });
  {  // bonds of removed discs go (the others keep their order and state)
    Bonds& B = impl_->bonds;
    const auto gone = [&](int id) { return slot_of_id_[id] == std::numeric_limits<std::size_t>::max(); };
    std::size_t o = 0;
    for (std::size_t k = 0; k < B.size(); ++k) {
      if (gone(B.id_i[k]) || gone(B.id_j[k])) continue;
      auto mv = [&](auto& v) { v[o] = v[k]; };
      mv(B.id_i); mv(B.id_j); mv(B.kn); mv(B.ks); mv(B.km); mv(B.area); mv(B.inertia); mv(B.rb); mv(B.tensile);
      mv(B.shear); mv(B.fn); mv(B.fs); mv(B.mom); mv(B.e_break); mv(B.broken);
      ++o;
    }
    auto cut = [&](auto& v) { v.resize(o); };
    cut(B.id_i); cut(B.id_j); cut(B.kn); cut(B.ks); cut(B.km); cut(B.area); cut(B.inertia); cut(B.rb); cut(B.tensile);
    cut(B.shear); cut(B.fn); cut(B.fs); cut(B.mom); cut(B.e_break); cut(B.broken);
    B.keys.clear();
    for (std::size_t k = 0; k < o; ++k) B.keys.push_back(key_of(B.id_i[k], B.id_j[k]));
    std::sort(B.keys.begin(), B.keys.end());
  }
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
}

int Model::bond_pairs(const std::function<bool(int, int)>& which, const BondParams& p, double gap_m) {
  auto bad = [](const char* key, double v, const char* expected) {
    throw InputError("", std::string("bond.") + key, fmt::format("{} = {}", key, v), expected);
  };
  if (!(p.kn_per_area > 0) || !std::isfinite(p.kn_per_area)) bad("kn_per_area", p.kn_per_area, "a stiffness per area > 0 Pa/m");
  if (!(p.ks_per_area >= 0) || !std::isfinite(p.ks_per_area)) bad("ks_per_area", p.ks_per_area, "a stiffness per area >= 0 Pa/m");
  if (!(p.tensile_Pa > 0)) bad("tensile_Pa", p.tensile_Pa, "a tensile strength > 0 Pa (infinity: unbreakable)");
  if (!(p.shear_Pa > 0)) bad("shear_Pa", p.shear_Pa, "a shear strength > 0 Pa (infinity: unbreakable)");
  if (!(p.radius_factor > 0) || !std::isfinite(p.radius_factor)) bad("radius_factor", p.radius_factor, "a factor > 0");
  if (!(p.moment_factor >= 0) || !std::isfinite(p.moment_factor)) bad("moment_factor", p.moment_factor, "a factor >= 0 (0: pinned, no bond moment)");
  if (!(gap_m >= 0) || !std::isfinite(gap_m)) bad("gap_m", gap_m, "a gap >= 0 m");
  Bonds& B = impl_->bonds;
  const std::size_t n = x_.size();
  if (n < 2) return 0;
  // candidate pairs from a cell grid of size 2 R_max + gap, by stable id
  double rmax = 0, xmin = kInf, ymin = kInf;
  for (std::size_t s = 0; s < n; ++s) { rmax = std::max(rmax, r_[s]); xmin = std::min(xmin, x_[s]); ymin = std::min(ymin, y_[s]); }
  const double h = 2 * rmax + gap_m;
  std::map<std::pair<long, long>, std::vector<int>> cells;  // set-up only
  for (std::size_t s = 0; s < n; ++s)
    cells[{static_cast<long>((x_[s] - xmin) / h), static_cast<long>((y_[s] - ymin) / h)}].push_back(static_cast<int>(s));
  std::vector<std::pair<int, int>> found;
  for (const auto& [c, list] : cells)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        auto it = cells.find({c.first + dx, c.second + dy});
        if (it == cells.end()) continue;
        for (int a : list)
          for (int b : it->second) {
            const int ia = id_[a], ib = id_[b];
            if (ia >= ib) continue;
            const double d = std::hypot(x_[a] - x_[b], y_[a] - y_[b]);
            if (d - r_[a] - r_[b] > gap_m) continue;
            found.push_back({ia, ib});
          }
      }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  int added = 0;
  for (const auto& [ia, ib] : found) {
    const std::uint64_t key = key_of(ia, ib);
    if (std::binary_search(B.keys.begin(), B.keys.end(), key)) continue;
    if (!which(ia, ib)) continue;
    const std::size_t a = slot_of_id_[ia], b = slot_of_id_[ib];
    const double rb = p.radius_factor * std::min(r_[a], r_[b]);
    const double area = 2.0 * rb, inertia = 8.0 * rb * rb * rb / 12.0;
    B.id_i.push_back(ia); B.id_j.push_back(ib);
    B.si.push_back(static_cast<int>(a)); B.sj.push_back(static_cast<int>(b));
    B.kn.push_back(p.kn_per_area * area); B.ks.push_back(p.ks_per_area * area); B.km.push_back(p.moment_factor * p.kn_per_area * inertia);
    B.area.push_back(area); B.inertia.push_back(inertia); B.rb.push_back(rb);
    B.tensile.push_back(p.tensile_Pa); B.shear.push_back(p.shear_Pa);
    B.fn.push_back(0); B.fs.push_back(0); B.mom.push_back(0); B.e_break.push_back(0); B.broken.push_back(0);
    ++added;
  }
  B.keys.clear();
  for (std::size_t k = 0; k < B.size(); ++k) B.keys.push_back(key_of(B.id_i[k], B.id_j[k]));
  std::sort(B.keys.begin(), B.keys.end());
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
  return added;
}

std::size_t Model::bond_count(bool intact_only) const {
  const Bonds& B = impl_->bonds;
  if (!intact_only) return B.size();
  std::size_t k = 0;
  for (auto b : B.broken) k += !b;
  return k;
}
std::size_t Model::bonds_broken() const { return bond_count(false) - bond_count(true); }

std::vector<BondRecord> Model::bonds() const {
  const Bonds& B = impl_->bonds;
  std::vector<BondRecord> out(B.size());
  for (std::size_t k = 0; k < B.size(); ++k) {
    BondRecord& r = out[k];
    r.id_i = B.id_i[k]; r.id_j = B.id_j[k]; r.intact = !B.broken[k];
    r.fn = B.fn[k]; r.fs = B.fs[k]; r.moment = B.mom[k];
    r.sigma = -B.fn[k] / B.area[k] + std::fabs(B.mom[k]) * B.rb[k] / B.inertia[k];
    r.tau = std::fabs(B.fs[k]) / B.area[k];
    r.area = B.area[k]; r.rb = B.rb[k];
  }
  return out;
}

void Model::set_wall_group_velocity(int group, Vec2 v) {
  if (group < 0) throw InputError("", "wall group", fmt::format("{}", group), "a group id >= 0");
  if (group >= static_cast<int>(wall_v_.size())) {
    wall_v_.resize(group + 1, Vec2{});
    wall_disp_.resize(group + 1, Vec2{});
    impl_->wall_disp_since.resize(group + 1, Vec2{});
  }
  wall_v_[group] = v;
}
Vec2 Model::wall_group_velocity(int group) const {
  return group >= 0 && group < static_cast<int>(wall_v_.size()) ? wall_v_[group] : Vec2{};
}
Vec2 Model::wall_group_displacement(int group) const {
  return group >= 0 && group < static_cast<int>(wall_disp_.size()) ? wall_disp_[group] : Vec2{};
}

Disc Model::disc(int id) const {
  const std::size_t s = slot_of_id_.at(id);
  Disc d;
  d.x = x_[s]; d.y = y_[s]; d.r = r_[s]; d.density = m_[s] / (M_PI * r_[s] * r_[s]);
  d.material = mat_[s]; d.region = region_[s]; d.flags = flags_[s]; d.vx = vx_[s]; d.vy = vy_[s];
  d.omega = w_[s]; d.gravity_scale = gscale_[s];
  return d;
}

// ---- time step ----------------------------------------------------------------------------------
double Model::critical_dt() const {
  double mmin = kInf;
  for (std::size_t s = 0; s < m_.size(); ++s)
    if (!(flags_[s] & kFixed)) mmin = std::min(mmin, m_[s]);
  double kmax = 0;
  for (const auto& [k, p] : impl_->laws) kmax = std::max(kmax, k_max(p));
  if (impl_->default_law) kmax = std::max(kmax, k_max(*impl_->default_law));
  // bonds act in parallel with the contact law: add the stiffest intact bond, its moment spring as
  // the translational stiffness with the same frequency on the lightest disc it joins (2 k_m / R^2)
  const Bonds& B = impl_->bonds;
  double kb = 0;
  for (std::size_t k = 0; k < B.size(); ++k) {
    if (B.broken[k]) continue;
    const double r = std::min(r_[slot_of_id_[B.id_i[k]]], r_[slot_of_id_[B.id_j[k]]]);
    kb = std::max({kb, B.kn[k], B.ks[k], 2.0 * B.km[k] / (r * r)});
  }
  kmax += kb;
  // effective-stress contacts after store_fb0(): the Iwan shear's first-branch stiffness
  // dF^s/du^s = S r G0 / d_c (S = A_c = F^n/sigma_ini or F_b0/sigma_ini, 1 m for the paper's clay
  // area; G0 = contact_G_factor x G; r = 1 - u/sigma_ini <= 1, <= 2 with negative_u); every branch's
  // tangent stays at or below it (Masing: T' <= G0). Taken per touching contact from its forces
  // now, with the larger of F^n and F_b0, so either contact_area rule is covered.
  kmax = std::max(kmax, es_stiffness_max());
  if (!(kmax > 0) || !std::isfinite(mmin)) return kInf;
  return std::sqrt(mmin / kmax);
}

double Model::es_stiffness_max() const {
  if (!impl_->shaking) return 0.0;
  double k = 0;
  impl_->for_es_groups([&](const auto& g) {
    auto one = [&](const auto& P, const auto& st, double fn, double dc) {
      const auto& pp = P.es.pore;
      const double G0 = std::decay_t<decltype(g)>::LawT::Shear::skeleton(P.es).G0;
      const double fb = std::max(fn, st.mode != 0 ? st.es.pore.Fb0 : 0.0);
      const double S = pp.law == contact::PoreLaw::clay && pp.clay_area == contact::ClayArea::paper
                           ? 1.0 : fb / pp.sigma_ini;
      const double rmax = pp.law == contact::PoreLaw::sand && pp.negative_u ? 2.0 : 1.0;
      if (fn > 0 && dc > 0) k = std::max(k, rmax * S * G0 / dc);
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      one(g.params[g.coef[p].law], g.st[p], g.fn[p], std::hypot(x_[i] - x_[j], y_[i] - y_[j]));
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) one(g.params[g.wcoef[p].law], g.wst[p], g.wfn[p], 2.0 * r_[g.wi[p]]);
  });
  return k;
}

double Model::dt() {
  if (impl_->dt_ready) return dt_;
  const double crit = critical_dt();
  const double dt_was = dt_;
  if (user_dt_ > 0) {
    if (user_dt_ > crit)
      throw InputError("", "dt", fmt::format("dt = {:.6g} s is above dt_crit = sqrt(m_min/k_max) = {:.6g} s{}", user_dt_, crit,
                                             es_stiffness_max() > 0
                                                 ? fmt::format(" (k_max includes the effective-stress contacts' Iwan shear "
                                                               "stiffness, max {:.4g} N/m)", es_stiffness_max())
                                                 : std::string()),
                       fmt::format("dt <= {:.6g} s (auto: {} x dt_crit)", crit, fs_));
    dt_ = user_dt_;
  } else {
    if (!std::isfinite(crit))
      throw InputError("", "dt", "no free disc or no contact law to derive dt_crit from", "discs and a law");
    dt_ = fs_ * crit;
  }
  impl_->dt_ready = true;
  const double kes = es_stiffness_max();
  if (!quiet_ && (dt_ != dt_was || kes > 0)) {
    if (kes > 0)
      log::info("dem: dt = {:.4g} s, dt/dt_crit = {:.3f} (dt_crit = sqrt(m_min/k_max) = {:.4g} s; Iwan shear "
                "stiffness max {:.4g} N/m)", dt_, dt_ / crit, crit, kes);
    else
      log::info("dem: dt = {:.4g} s, dt/dt_crit = {:.3f} (dt_crit = sqrt(m_min/k_max) = {:.4g} s)", dt_, dt_ / crit, crit);
  }
  return dt_;
}

// ---- internals ----------------------------------------------------------------------------------
namespace {

struct Kin {
  double nx, ny, delta, vn, vtx, vty;
  bool touch;
};

inline Kin pair_kin(const DiscPack& a, const DiscPack& b) {
  Kin k;
  const double dx = a.x - b.x, dy = a.y - b.y;
  const double rsq = dx * dx + dy * dy;
  const double radsum = a.r + b.r;
  k.touch = rsq < radsum * radsum;
  const double rr = std::sqrt(rsq);
  const double rinv = 1.0 / rr;
  k.nx = dx * rinv;
  k.ny = dy * rinv;
  k.delta = radsum - rr;
  const double dvx = a.vx - b.vx, dvy = a.vy - b.vy;
  k.vn = dvx * k.nx + dvy * k.ny;
  const double W = a.r * a.w + b.r * b.w;
  k.vtx = (dvx - k.vn * k.nx) + k.ny * W;
  k.vty = (dvy - k.vn * k.ny) - k.nx * W;
  return k;
}

inline bool wall_geom(const Wall& wl, double cx, double cy, double& dx, double& dy, double& dist) {
  const double ex = wl.b.x - wl.a.x, ey = wl.b.y - wl.a.y;
  double t = ((cx - wl.a.x) * ex + (cy - wl.a.y) * ey) / (ex * ex + ey * ey);
  t = t < 0 ? 0 : (t > 1 ? 1 : t);
  dx = cx - (wl.a.x + t * ex);
  dy = cy - (wl.a.y + t * ey);
  dist = std::sqrt(dx * dx + dy * dy);
  return true;
}

}  // namespace

namespace detail {

// Rolling spring with a plastic cap: M_r <- M_r - k_r (w_i - w_j) dt, |M_r| <= cap * max(F_n, 0).
inline double rolling_moment(double mr0, double kr, double cap, double fn, double dw, double dt) {
  const double c = cap * (fn > 0.0 ? fn : 0.0);
  double mr = mr0 - kr * dw * dt;
  mr = mr > c ? c : mr;
  mr = mr < -c ? -c : mr;
  return mr;
}

// Effective-stress groups: the same pass, one contact at a time (the Iwan step is not vectorised).
template <class Law, bool Commit>
inline double pair_pass_es(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b, int e,
                           double* __restrict ofx, double* __restrict ofy, double* __restrict oti,
                           double* __restrict otj, double* e3) {
  double ov = -kInf, er = 0;
  const auto* params = g.params.data();
  for (int p = b; p < e; ++p) {
    const int i = g.pi[p], j = g.pj[p];
    const DiscPack& di = P[i];
    const DiscPack& dj = P[j];
    const int o = p - b;
    auto& S = g.st[p];
    const double dx = di.x - dj.x, dy = di.y - dj.y, rs = di.r + dj.r;
    if (dx * dx + dy * dy >= rs * rs) {  // lost (or not yet formed): history deleted
      if constexpr (Commit) if (S.active()) S = typename Law::State{};
      if constexpr (Commit) if (g.rolling) g.mr[p] = 0.0;
      ofx[o] = 0; ofy[o] = 0; oti[o] = 0; otj[o] = 0; g.fn[p] = 0; g.ft[p] = 0;
      continue;
    }
    const Kin k = pair_kin(di, dj);
    const auto& C = g.coef[p];
    double fn, ftx, fty;
    Law::eval(params[C.law], C, S, Commit, k.nx, k.ny, k.delta, k.vtx, k.vty, dt, rs - k.delta, fn, ftx, fty);
    ofx[o] = fn * k.nx + ftx;
    ofy[o] = fn * k.ny + fty;
    const double tor = k.nx * fty - k.ny * ftx;
    oti[o] = di.r * tor;
    otj[o] = dj.r * tor;
    if (g.rolling) {
      const double mr = rolling_moment(g.mr[p], g.rkr[p], g.rcap[p], fn, di.w - dj.w, dt);
      if (e3 && g.rkr[p] > 0) er += std::fabs(mr) * std::fabs(g.mr[p] - g.rkr[p] * (di.w - dj.w) * dt - mr) / g.rkr[p];
      if constexpr (Commit) g.mr[p] = mr;
      oti[o] -= mr;
      otj[o] += mr;
    }
    g.fn[p] = fn;
    g.ft[p] = fty * k.nx - ftx * k.ny;
    const double rmin = di.r < dj.r ? di.r : dj.r;
    ov = std::max(ov, k.delta - lim * rmin);
  }
  if (e3) { e3[0] = 0; e3[1] = 0; e3[2] = er; }
  return ov;
}

template <class Law, bool Commit>
inline double wall_pass_es(Group<Law>& g, const std::vector<Wall>& walls, const std::vector<Vec2>& wall_v,
                           const double* x, const double* y, const double* vx, const double* vy, const double* w,
                           const double* r, double dt, double lim, int b, int e, double* ofx, double* ofy,
                           double* otq, double* opow, double* e3) {
  double ov = -kInf, er = 0;
  const auto* params = g.params.data();
  for (int p = b; p < e; ++p) {
    const int i = g.wi[p];
    const Wall& wl = walls[g.ww[p]];
    double dx, dy, dist;
    wall_geom(wl, x[i], y[i], dx, dy, dist);
    const int o = p - b;
    auto& S = g.wst[p];
    if (!(dist < r[i])) {
      if constexpr (Commit) if (S.active()) S = typename Law::State{};
      if constexpr (Commit) if (g.rolling) g.wmr[p] = 0.0;
      ofx[o] = 0; ofy[o] = 0; otq[o] = 0; opow[o] = 0; g.wfn[p] = 0; g.wft[p] = 0;
      continue;
    }
    const double rinv = 1.0 / dist;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = r[i] - dist;
    const Vec2 vw = wall_v[wl.group];
    const double dvx = vx[i] - vw.x, dvy = vy[i] - vw.y;
    const double vn = dvx * nx + dvy * ny;
    const double W = r[i] * w[i];
    const double vtx = (dvx - vn * nx) + ny * W, vty = (dvy - vn * ny) - nx * W;
    const auto& C = g.wcoef[p];
    double fn, ftx, fty;
    Law::eval(params[C.law], C, S, Commit, nx, ny, delta, vtx, vty, dt, 2.0 * r[i], fn, ftx, fty);
    ofx[o] = fn * nx + ftx;
    ofy[o] = fn * ny + fty;
    otq[o] = r[i] * (nx * fty - ny * ftx);
    if (g.rolling) {
      const double mr = rolling_moment(g.wmr[p], g.wrkr[p], g.wrcap[p], fn, w[i], dt);
      if (e3 && g.wrkr[p] > 0) er += std::fabs(mr) * std::fabs(g.wmr[p] - g.wrkr[p] * w[i] * dt - mr) / g.wrkr[p];
      if constexpr (Commit) g.wmr[p] = mr;
      otq[o] -= mr;
    }
    opow[o] = ofx[o] * vw.x + ofy[o] * vw.y;
    g.wfn[p] = fn;
    g.wft[p] = fty * nx - ftx * ny;
    ov = std::max(ov, delta - lim * r[i]);
  }
  if (e3) { e3[0] = 0; e3[1] = 0; e3[2] = er; }
  return ov;
}

// The compacted pair pass of the linear and bench laws over candidates [b, e) of one block:
//  1. scalar and branch-free: the touching test (the same expression as the early exit it
//     replaces), the touching candidates' kinematic inputs, coefficients, states and rolling
//     springs copied into structure-of-arrays scratch (a slot per touching pair, in pair order);
//     candidates not touching get their history deleted and zero force;
//  2. the kinematics, the law and the forces over the touching pairs only, branch-free on
//     contiguous arrays, so the compiler vectorises it (with -fno-math-errno);
//  3. scalar: states and forces stored, the energy terms summed in pair order, and the forces
//     either scattered to the discs (Scatter) or written to the block's output slots (zero for
//     candidates not touching; the threaded gather reads them).
// Arithmetic is term for term the old one-pass kernel's, and a non-touching candidate's zero
// contribution is skipped in the scatter (x + 0 == x for every sum that starts at +0), so forces,
// states and energies are bit-identical.
template <class Law>
struct PairScratch {
  using Coef = typename Law::Coef;
  using State = typename Law::State;
  // both are plain structs of doubles (read and written field by field through double*)
  static_assert(std::is_trivially_copyable_v<Coef> && sizeof(Coef) % sizeof(double) == 0 && alignof(Coef) == alignof(double));
  static_assert(std::is_trivially_copyable_v<State> && sizeof(State) % sizeof(double) == 0 && alignof(State) == alignof(double));
  static constexpr int NC = sizeof(Coef) / sizeof(double), NS = sizeof(State) / sizeof(double);
};

template <class Law, bool Commit, bool Roll, bool En, bool Scatter>
[[gnu::flatten]] inline double pair_pass_c(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b,
                                           int e, double* __restrict ofx, double* __restrict ofy,
                                           double* __restrict oti, double* __restrict otj, double* __restrict fx,
                                           double* __restrict fy, double* __restrict tq, double* e3) {
  using Coef = typename Law::Coef;
  using State = typename Law::State;
  using Scr = PairScratch<Law>;
  constexpr int NC = Scr::NC, NS = Scr::NS;
  alignas(64) int T_idx[kBlock];
  alignas(64) double T_dx[kBlock], T_dy[kBlock], T_rs[kBlock], T_dvx[kBlock], T_dvy[kBlock], T_W[kBlock], T_ri[kBlock],
      T_rj[kBlock];
  alignas(64) double T_c[NC][kBlock], T_s0[NS][kBlock], T_s1[NS][kBlock];
  alignas(64) double T_dw[kBlock], T_mr0[kBlock], T_rk[kBlock], T_rc[kBlock], T_mr1[kBlock];
  alignas(64) double T_ofx[kBlock], T_ofy[kBlock], T_oti[kBlock], T_otj[kBlock], T_fn[kBlock], T_ft[kBlock];
  alignas(64) double T_es[kBlock], T_ed[kBlock], T_er[kBlock];
  const int* __restrict I = g.pi.data();
  const int* __restrict J = g.pj.data();
  const Coef* __restrict C = g.coef.data();
  State* __restrict S = g.st.data();
  double* __restrict FN = g.fn.data();
  double* __restrict FT = g.ft.data();
  double* __restrict MR = g.mr.data();
  const double* __restrict RK = g.rkr.data();
  const double* __restrict RC = g.rcap.data();
  // 1. touching test and compaction
  int nt = 0;
  for (int p = b; p < e; ++p) {
    const DiscPack& di = P[I[p]];
    const DiscPack& dj = P[J[p]];
    const double dx = di.x - dj.x, dy = di.y - dj.y, rs = di.r + dj.r;
    const bool touch = !(dx * dx + dy * dy >= rs * rs);
    T_idx[nt] = p;
    T_dx[nt] = dx; T_dy[nt] = dy; T_rs[nt] = rs;
    T_dvx[nt] = di.vx - dj.vx; T_dvy[nt] = di.vy - dj.vy;
    T_W[nt] = di.r * di.w + dj.r * dj.w;
    T_ri[nt] = di.r; T_rj[nt] = dj.r;
    const double* cv = reinterpret_cast<const double*>(&C[p]);
    const double* sv = reinterpret_cast<const double*>(&S[p]);
#pragma GCC unroll 16
    for (int f = 0; f < NC; ++f) T_c[f][nt] = cv[f];
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) T_s0[f][nt] = sv[f];
    if constexpr (Roll) { T_dw[nt] = di.w - dj.w; T_mr0[nt] = MR[p]; T_rk[nt] = RK[p]; T_rc[nt] = RC[p]; }
    nt += touch;
    if constexpr (Commit) S[p] = State{};
    if constexpr (Commit && Roll) MR[p] = 0.0;
    FN[p] = 0; FT[p] = 0;
  }
  // 2. the touching pairs
  alignas(64) double exc[kBlock];
  for (int k = 0; k < nt; ++k) {
    const double dx = T_dx[k], dy = T_dy[k];
    const double rsq = dx * dx + dy * dy;
    const double radsum = T_rs[k];
    const double rr = std::sqrt(rsq);
    const double rinv = 1.0 / rr;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = radsum - rr;
    const double dvx = T_dvx[k], dvy = T_dvy[k];
    const double vn = dvx * nx + dvy * ny;
    const double W = T_W[k];
    const double vtx = (dvx - vn * nx) + ny * W;
    const double vty = (dvy - vn * ny) - nx * W;
    Coef c;
    State s;
    double* cv = reinterpret_cast<double*>(&c);
    double* sv = reinterpret_cast<double*>(&s);
#pragma GCC unroll 16
    for (int f = 0; f < NC; ++f) cv[f] = T_c[f][k];
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) sv[f] = T_s0[f][k];
    double fn, ftx, fty;
    Law::eval(c, s, nx, ny, delta, vn, vtx, vty, dt, fn, ftx, fty);
    if constexpr (En && std::is_same_v<Law, LinearLaw>) {
      // slider: k_t s_new . (s_trial - s_new); dashpots: -(f_n - k_n delta) v_n dt, c_t |v_t|^2 dt while sticking
      double qx = T_s0[0][k] + vtx * dt, qy = T_s0[1][k] + vty * dt;
      const double rq = qx * nx + qy * ny;
      qx -= rq * nx;
      qy -= rq * ny;
      const double dsx = qx - s.sx, dsy = qy - s.sy;
      const bool stick = dsx == 0.0 && dsy == 0.0;
      T_es[k] = c.kt * (s.sx * dsx + s.sy * dsy);
      T_ed[k] = -(fn - c.kn * delta) * vn * dt + (stick ? c.ct * (vtx * vtx + vty * vty) * dt : 0.0);
    }
#pragma GCC unroll 16
    for (int f = 0; f < NS; ++f) T_s1[f][k] = sv[f];
    double ti = T_ri[k] * (nx * fty - ny * ftx);
    double tj = T_rj[k] * (nx * fty - ny * ftx);
    T_ofx[k] = fn * nx + ftx;
    T_ofy[k] = fn * ny + fty;
    if constexpr (Roll) {
      const double mr = rolling_moment(T_mr0[k], T_rk[k], T_rc[k], fn, T_dw[k], dt);
      if constexpr (En) {
        const double tr = T_mr0[k] - T_rk[k] * T_dw[k] * dt;
        T_er[k] = T_rk[k] > 0.0 ? std::fabs(mr) * std::fabs(tr - mr) / (T_rk[k] > 0.0 ? T_rk[k] : 1.0) : 0.0;
      }
      T_mr1[k] = mr;
      ti -= mr;  // the scatter subtracts oti from tq[i]: +M_r on i
      tj += mr;  // and otj from tq[j]: -M_r on j
    }
    T_oti[k] = ti;
    T_otj[k] = tj;
    T_fn[k] = fn;
    T_ft[k] = fty * nx - ftx * ny;
    const double rmin = T_ri[k] < T_rj[k] ? T_ri[k] : T_rj[k];
    exc[k] = delta - lim * rmin;
  }
  double ov = -kInf;
  for (int k = 0; k < nt; ++k) ov = ov > exc[k] ? ov : exc[k];
  // 3. store, sum, scatter
  if constexpr (!Scatter) {
    for (int o = 0; o < e - b; ++o) { ofx[o] = 0; ofy[o] = 0; oti[o] = 0; otj[o] = 0; }
  }
  double es = 0, ed = 0, er = 0;
  for (int k = 0; k < nt; ++k) {
    const int p = T_idx[k];
    if constexpr (Commit) {
      double* sv = reinterpret_cast<double*>(&S[p]);
#pragma GCC unroll 16
      for (int f = 0; f < NS; ++f) sv[f] = T_s1[f][k];
    }
    if constexpr (Commit && Roll) MR[p] = T_mr1[k];
    FN[p] = T_fn[k];
    FT[p] = T_ft[k];
    if constexpr (En) {
      if constexpr (std::is_same_v<Law, LinearLaw>) { es += T_es[k]; ed += T_ed[k]; }
      if constexpr (Roll) er += T_er[k];
    }
    if constexpr (Scatter) {
      const int i = I[p], j = J[p];
      fx[i] += T_ofx[k]; fy[i] += T_ofy[k]; tq[i] -= T_oti[k];
      fx[j] -= T_ofx[k]; fy[j] -= T_ofy[k]; tq[j] -= T_otj[k];
    } else {
      const int o = p - b;
      ofx[o] = T_ofx[k]; ofy[o] = T_ofy[k]; oti[o] = T_oti[k]; otj[o] = T_otj[k];
    }
  }
  if constexpr (En) { e3[0] = es; e3[1] = ed; e3[2] = er; }
  return ov;
}

// e3: nullptr, or three sums for this block (slider, dashpot, rolling dissipation, J/m) when the
// energy is tracked. Forces into the block's output slots (ofx...), or, with fx != nullptr
// (linear and bench laws only), scattered to the discs' totals.
template <class Law, bool Commit>
inline double pair_pass(Group<Law>& g, const DiscPack* __restrict P, double dt, double lim, int b, int e,
                        double* __restrict ofx, double* __restrict ofy, double* __restrict oti, double* __restrict otj,
                        double* e3 = nullptr, double* fx = nullptr, double* fy = nullptr, double* tq = nullptr) {
  if constexpr (is_effective_stress<Law>::value) {
    return pair_pass_es<Law, Commit>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, e3);
  } else {
#define RYUDO_PASS(R, E, SC) pair_pass_c<Law, Commit, R, E, SC>(g, P, dt, lim, b, e, ofx, ofy, oti, otj, fx, fy, tq, e3)
    if (fx) {
      if (e3) return g.rolling ? RYUDO_PASS(true, true, true) : RYUDO_PASS(false, true, true);
      return g.rolling ? RYUDO_PASS(true, false, true) : RYUDO_PASS(false, false, true);
    }
    if (e3) return g.rolling ? RYUDO_PASS(true, true, false) : RYUDO_PASS(false, true, false);
    return g.rolling ? RYUDO_PASS(true, false, false) : RYUDO_PASS(false, false, false);
#undef RYUDO_PASS
  }
}

template <class Law, bool Commit>
inline double wall_pass(Group<Law>& g, const std::vector<Wall>& walls, const std::vector<Vec2>& wall_v,
                        const double* x, const double* y, const double* vx, const double* vy, const double* w,
                        const double* r, const double* m, double dt, double lim, int b, int e, double* ofx,
                        double* ofy, double* otq, double* opow, double* e3 = nullptr) {
  if constexpr (is_effective_stress<Law>::value) {
    (void)m;
    return wall_pass_es<Law, Commit>(g, walls, wall_v, x, y, vx, vy, w, r, dt, lim, b, e, ofx, ofy, otq, opow, e3);
  } else {
  double ov = -kInf, es = 0, ed = 0, er = 0;
  for (int p = b; p < e; ++p) {
    const int i = g.wi[p];
    const Wall& wl = walls[g.ww[p]];
    double dx, dy, dist;
    wall_geom(wl, x[i], y[i], dx, dy, dist);
    const bool touch = dist < r[i];
    const double rinv = 1.0 / dist;
    const double nx = dx * rinv, ny = dy * rinv;
    const double delta = r[i] - dist;
    const Vec2 vw = wall_v[wl.group];
    const double dvx = vx[i] - vw.x, dvy = vy[i] - vw.y;
    const double vn = dvx * nx + dvy * ny;
    const double W = r[i] * w[i];
    const double vtx = (dvx - vn * nx) + ny * W, vty = (dvy - vn * ny) - nx * W;
    typename Law::State s = g.wst[p];
    double fn = 0, ftx = 0, fty = 0;
    if (touch) Law::eval(g.wcoef[p], s, nx, ny, delta, vn, vtx, vty, dt, fn, ftx, fty);
    if constexpr (std::is_same_v<Law, LinearLaw>)
      if (e3 && touch) {
        const auto& c = g.wcoef[p];
        double qx = g.wst[p].sx + vtx * dt, qy = g.wst[p].sy + vty * dt;
        const double rq = qx * nx + qy * ny;
        qx -= rq * nx;
        qy -= rq * ny;
        const double dsx = qx - s.sx, dsy = qy - s.sy;
        es += c.kt * (s.sx * dsx + s.sy * dsy);
        ed += -(fn - c.kn * delta) * vn * dt + (dsx == 0.0 && dsy == 0.0 ? c.ct * (vtx * vtx + vty * vty) * dt : 0.0);
      }
    if constexpr (Commit) g.wst[p] = s.masked(touch);
    const int o = p - b;
    ofx[o] = fn * nx + ftx;
    ofy[o] = fn * ny + fty;
    otq[o] = r[i] * (nx * fty - ny * ftx);
    if (g.rolling) {
      const double mr = touch ? rolling_moment(g.wmr[p], g.wrkr[p], g.wrcap[p], fn, w[i], dt) : 0.0;
      if (e3 && touch && g.wrkr[p] > 0) er += std::fabs(mr) * std::fabs(g.wmr[p] - g.wrkr[p] * w[i] * dt - mr) / g.wrkr[p];
      if constexpr (Commit) g.wmr[p] = mr;
      otq[o] -= mr;
    }
    opow[o] = ofx[o] * vw.x + ofy[o] * vw.y;
    g.wfn[p] = fn;
    g.wft[p] = fty * nx - ftx * ny;
    if (touch) ov = std::max(ov, delta - lim * r[i]);
    (void)m;
  }
  if (e3) { e3[0] = es; e3[1] = ed; e3[2] = er; }
  return ov;
  }
}

}  // namespace detail

// Everything the step needs, as free functions over the model's arrays (friend access via Impl).
struct StepKernels {
  Model& M;
  Model::Impl& I;
  StepKernels(Model& m, Model::Impl& i) : M(m), I(i) {}

  void build_law_table() {
    auto& im = I;
    int nmat = 0;
    for (int m : M.mat_) nmat = std::max(nmat, m + 1);
    for (const auto& w : M.walls_) nmat = std::max(nmat, w.material + 1);
    for (const auto& [k, p] : im.laws) nmat = std::max(nmat, k.second + 1);
    for (const auto& [k, v] : im.rolling) nmat = std::max(nmat, k.second + 1);
    im.nmat = nmat;
    im.table.assign(static_cast<std::size_t>(nmat) * nmat, LawRef{});
    im.for_groups([](auto& g) { g.params.clear(); });
    auto add = [&](const LawParams& lp) {
      LawRef ref;
      ref.kind = static_cast<int>(lp.index());
      std::visit(
          [&](const auto& p) {
            using P = std::decay_t<decltype(p)>;
            if constexpr (std::is_same_v<P, LinearLaw::Params>) {
              ref.index = static_cast<int>(im.g_linear.params.size());
              im.g_linear.params.push_back(p);
            } else if constexpr (std::is_same_v<P, HookeBenchLaw::Params>) {
              ref.index = static_cast<int>(im.g_hooke.params.size());
              im.g_hooke.params.push_back(p);
            } else if constexpr (std::is_same_v<P, IwanClosedLaw::Params>) {
              ref.index = static_cast<int>(im.g_iwc.params.size());
              im.g_iwc.params.push_back(p);
            } else {
              ref.index = static_cast<int>(im.g_iwd.params.size());
              im.g_iwd.params.push_back(p);
            }
          },
          lp);
      return ref;
    };
    std::optional<LawRef> dflt;
    if (im.default_law) dflt = add(*im.default_law);
    im.roll_table.assign(static_cast<std::size_t>(nmat) * nmat, 0.0);
    im.kt_table.assign(static_cast<std::size_t>(nmat) * nmat, 0.0);
    auto kt_of = [](const LawParams& lp) { return std::visit([](const auto& q) { return q.kt; }, lp); };
    for (int a = 0; a < nmat; ++a)
      for (int b = a; b < nmat; ++b) {
        auto it = im.laws.find({a, b});
        LawRef ref;
        double kt = 0;
        if (it != im.laws.end()) { ref = add(it->second); kt = kt_of(it->second); }
        else if (dflt) { ref = *dflt; kt = kt_of(*im.default_law); }
        im.table[static_cast<std::size_t>(a) * nmat + b] = ref;
        im.table[static_cast<std::size_t>(b) * nmat + a] = ref;
        auto rt = im.rolling.find({a, b});
        const double mu_r = rt != im.rolling.end() ? rt->second : im.default_rolling;
        im.roll_table[static_cast<std::size_t>(a) * nmat + b] = im.roll_table[static_cast<std::size_t>(b) * nmat + a] = mu_r;
        im.kt_table[static_cast<std::size_t>(a) * nmat + b] = im.kt_table[static_cast<std::size_t>(b) * nmat + a] = kt;
      }
    im.laws_dirty = false;
  }

  LawRef law(int a, int b) const {
    LawRef ref = I.law_for(a, b);
    if (ref.kind < 0)
      throw InputError("", "contact law", fmt::format("material pair ({}, {}) has no contact law", a, b),
                       "set_law(a, b, ...) or set_default_law(...)");
    return ref;
  }

  void save_states() {
    I.for_groups([&](auto& g) {
      using L = typename std::decay_t<decltype(g)>::Params;
      (void)sizeof(L);
      g.saved.clear();
      for (std::size_t p = 0; p < g.pi.size(); ++p) {
        const double mr = g.rolling ? g.mr[p] : 0.0;
        if (!g.st[p].active() && g.fb0[p] == 0.0 && mr == 0.0) continue;
        int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
        auto st = g.st[p];
        const bool flip = a > b;
        if (flip) { std::swap(a, b); st = st.flipped(); }
        g.saved.push_back({key_of(a, b), st, g.fb0[p], flip ? -mr : mr});
      }
      std::sort(g.saved.begin(), g.saved.end(), [](const auto& u, const auto& v) { return u.key < v.key; });
      g.wsaved.clear();
      for (std::size_t p = 0; p < g.wi.size(); ++p) {
        const double mr = g.rolling ? g.wmr[p] : 0.0;
        if (!g.wst[p].active() && g.wfb0[p] == 0.0 && mr == 0.0) continue;
        g.wsaved.push_back({key_of(M.id_[g.wi[p]], g.ww[p]), g.wst[p], g.wfb0[p], mr});
      }
      std::sort(g.wsaved.begin(), g.wsaved.end(), [](const auto& u, const auto& v) { return u.key < v.key; });
    });
  }

  void reorder_and_grid(double cell) {
    const std::size_t n = M.x_.size();
    double xmin = kInf, ymin = kInf, xmax = -kInf, ymax = -kInf;
    for (std::size_t s = 0; s < n; ++s) {
      xmin = std::min(xmin, M.x_[s]); xmax = std::max(xmax, M.x_[s]);
      ymin = std::min(ymin, M.y_[s]); ymax = std::max(ymax, M.y_[s]);
    }
    if (!std::isfinite(xmin + xmax + ymin + ymax))
      throw UnstableError(fmt::format("dem: non-finite disc position at step {}, t = {:.6g} s", M.steps_, M.time_));
    // keep the grid at most ~4 cells per disc
    double h = cell;
    while (((xmax - xmin) / h + 1) * ((ymax - ymin) / h + 1) > 4.0 * n + 1024) h *= 1.5;
    const int ncx = static_cast<int>((xmax - xmin) / h) + 1, ncy = static_cast<int>((ymax - ymin) / h) + 1;
    grid_ = {xmin, ymin, h, ncx, ncy};
    auto& ord = I.order;
    ord.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      const auto cx = static_cast<std::uint32_t>((M.x_[s] - xmin) / h), cy = static_cast<std::uint32_t>((M.y_[s] - ymin) / h);
      ord[s] = {morton(cx, cy), static_cast<int>(s)};
    }
    std::stable_sort(ord.begin(), ord.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // permute every per-disc array
    std::vector<std::size_t> perm(n);
    for (std::size_t k = 0; k < n; ++k) perm[k] = static_cast<std::size_t>(ord[k].second);
    auto apply = [&](auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      tmp_bytes_.resize(n * sizeof(T));
      T* t = reinterpret_cast<T*>(tmp_bytes_.data());
      for (std::size_t k = 0; k < n; ++k) t[k] = v[perm[k]];
      std::copy(t, t + n, v.begin());
    };
    apply(M.x_); apply(M.y_); apply(M.vx_); apply(M.vy_); apply(M.w_); apply(M.r_); apply(M.m_); apply(M.invm_);
    apply(M.invI_); apply(M.fx_); apply(M.fy_); apply(M.tq_); apply(M.ux_); apply(M.uy_); apply(M.gscale_);
    apply(M.mat_); apply(M.region_); apply(M.id_); apply(M.follow_); apply(M.flags_); apply(M.uq_);
    for (std::size_t s = 0; s < n; ++s) M.slot_of_id_[M.id_[s]] = s;
    I.cell_begin.assign(static_cast<std::size_t>(ncx) * ncy, 0);
    I.cell_end.assign(static_cast<std::size_t>(ncx) * ncy, 0);
    for (std::size_t s = 0; s < n; ++s) {
      const int c = cell_of(M.x_[s], M.y_[s]);
      if (s == 0 || cell_of(M.x_[s - 1], M.y_[s - 1]) != c) I.cell_begin[c] = static_cast<int>(s);
      I.cell_end[c] = static_cast<int>(s) + 1;
    }
  }

  struct Grid { double x0, y0, h; int nx, ny; } grid_{};
  std::vector<unsigned char> tmp_bytes_;
  int cell_of(double x, double y) const {
    int cx = static_cast<int>((x - grid_.x0) / grid_.h), cy = static_cast<int>((y - grid_.y0) / grid_.h);
    cx = std::clamp(cx, 0, grid_.nx - 1);
    cy = std::clamp(cy, 0, grid_.ny - 1);
    return cy * grid_.nx + cx;
  }

  template <class G>
  void push_pair(G& g, int i, int j, const LawRef& ref) {
    const double meff = M.m_[i] * M.m_[j] / (M.m_[i] + M.m_[j]);
    g.pi.push_back(i);
    g.pj.push_back(j);
    g.coef.push_back(std::decay_t<decltype(g.coef[0])>{});
    using Law = typename G::LawT;
    g.coef.back() = Law::coef(g.params[ref.index], meff);
    if constexpr (is_effective_stress<Law>::value) {
      auto& c = g.coef.back();
      c.law = ref.index;
      c.shaking = I.shaking;
      c.ru_mean = I.shaking ? 0.5 * (I.disc_ru[M.id_[i]] + I.disc_ru[M.id_[j]]) : 0.0;
    }
    int a = M.id_[i], b = M.id_[j];
    bool flip = a > b;
    if (flip) std::swap(a, b);
    const auto* sv = find_saved(g.saved, key_of(a, b));
    typename Law::State st{};
    double fb0 = 0, mr = 0;
    if (sv) { st = flip ? sv->st.flipped() : sv->st; fb0 = sv->fb0; mr = flip ? -sv->mr : sv->mr; }
    g.st.push_back(st);
    g.fn.push_back(0); g.ft.push_back(0); g.fb0.push_back(fb0);
    const double mu_r = I.mu_r_for(M.mat_[i], M.mat_[j]);
    const double rbar = M.r_[i] * M.r_[j] / (M.r_[i] + M.r_[j]);
    g.rkr.push_back(mu_r > 0 ? I.kt_for(M.mat_[i], M.mat_[j]) * rbar * rbar : 0.0);
    g.rcap.push_back(mu_r * rbar);
    g.mr.push_back(mu_r > 0 ? mr : 0.0);
    g.rolling = g.rolling || mu_r > 0;
  }
  template <class G>
  void push_wall(G& g, int i, int wk, const LawRef& ref) {
    using Law = typename G::LawT;
    g.wi.push_back(i);
    g.ww.push_back(wk);
    g.wcoef.push_back(Law::coef(g.params[ref.index], M.m_[i]));
    if constexpr (is_effective_stress<Law>::value) {
      auto& c = g.wcoef.back();
      c.law = ref.index;
      c.shaking = I.shaking;
      c.ru_mean = I.shaking ? I.disc_ru[M.id_[i]] : 0.0;
    }
    const auto* sv = find_saved(g.wsaved, key_of(M.id_[i], wk));
    g.wst.push_back(sv ? sv->st : typename Law::State{});
    g.wfn.push_back(0); g.wft.push_back(0); g.wfb0.push_back(sv ? sv->fb0 : 0.0);
    const double mu_r = I.mu_r_for(M.mat_[i], M.walls_[wk].material);
    const double rbar = M.r_[i];
    g.wrkr.push_back(mu_r > 0 ? I.kt_for(M.mat_[i], M.walls_[wk].material) * rbar * rbar : 0.0);
    g.wrcap.push_back(mu_r * rbar);
    g.wmr.push_back(mu_r > 0 && sv ? sv->mr : 0.0);
    g.rolling = g.rolling || mu_r > 0;
  }

  void rebuild() {
    Stopwatch sw;
    if (I.laws_dirty) build_law_table();
    const std::size_t n = M.x_.size();
    double rmax = 0, rmin = kInf;
    for (double r : M.r_) { rmax = std::max(rmax, r); rmin = std::min(rmin, r); }
    if (M.skin_ <= 0) M.skin_ = n ? 0.3 * rmin : 0.1;
    const double skin = M.skin_;
    if (I.shaking) per_disc_ratio(I.disc_ru);
    save_states();
    I.for_groups([](auto& g) { g.clear_lists(); g.rolling = false; });
    if (n) reorder_and_grid(2 * rmax + skin);
    // disc-disc candidates: half list, j > i, within R_i + R_j + skin
    for (std::size_t s = 0; s < n; ++s) {
      const int i = static_cast<int>(s);
      const double xi = M.x_[s], yi = M.y_[s], ri = M.r_[s];
      int cx = static_cast<int>((xi - grid_.x0) / grid_.h), cy = static_cast<int>((yi - grid_.y0) / grid_.h);
      cx = std::clamp(cx, 0, grid_.nx - 1); cy = std::clamp(cy, 0, grid_.ny - 1);
      for (int ny = std::max(0, cy - 1); ny <= std::min(grid_.ny - 1, cy + 1); ++ny)
        for (int nx = std::max(0, cx - 1); nx <= std::min(grid_.nx - 1, cx + 1); ++nx) {
          const int c = ny * grid_.nx + nx;
          for (int j = std::max(I.cell_begin[c], i + 1); j < I.cell_end[c]; ++j) {
            const double dx = xi - M.x_[j], dy = yi - M.y_[j], cut = ri + M.r_[j] + skin;
            if (dx * dx + dy * dy >= cut * cut) continue;
            if ((M.flags_[s] & kFixed) && (M.flags_[j] & kFixed)) continue;
            const LawRef ref = law(M.mat_[s], M.mat_[j]);
            if (ref.kind == 0) push_pair(I.g_linear, i, j, ref);
            else if (ref.kind == 1) push_pair(I.g_hooke, i, j, ref);
            else if (ref.kind == 2) push_pair(I.g_iwc, i, j, ref);
            else push_pair(I.g_iwd, i, j, ref);
          }
        }
    }
    // disc-wall candidates
    for (std::size_t wk = 0; wk < M.walls_.size(); ++wk) {
      const Wall& wl = M.walls_[wk];
      const double bx0 = std::min(wl.a.x, wl.b.x) - rmax - skin, bx1 = std::max(wl.a.x, wl.b.x) + rmax + skin;
      const double by0 = std::min(wl.a.y, wl.b.y) - rmax - skin, by1 = std::max(wl.a.y, wl.b.y) + rmax + skin;
      for (std::size_t s = 0; s < n; ++s) {
        if (M.x_[s] < bx0 || M.x_[s] > bx1 || M.y_[s] < by0 || M.y_[s] > by1) continue;
        if (M.flags_[s] & kFixed) continue;
        double dx, dy, dist;
        wall_geom(wl, M.x_[s], M.y_[s], dx, dy, dist);
        if (dist >= M.r_[s] + skin) continue;
        const LawRef ref = law(M.mat_[s], wl.material);
        if (ref.kind == 0) push_wall(I.g_linear, static_cast<int>(s), static_cast<int>(wk), ref);
        else if (ref.kind == 1) push_wall(I.g_hooke, static_cast<int>(s), static_cast<int>(wk), ref);
        else if (ref.kind == 2) push_wall(I.g_iwc, static_cast<int>(s), static_cast<int>(wk), ref);
        else push_wall(I.g_iwd, static_cast<int>(s), static_cast<int>(wk), ref);
      }
    }
    // wall contacts in disc order (deterministic, local)
    I.for_groups([&](auto& g) { sort_walls(g); });
    for (std::size_t s = 0; s < n; ++s) { M.x0_[s] = M.x_[s]; M.y0_[s] = M.y_[s]; }
    for (auto& d : I.wall_disp_since) d = Vec2{};
    {
      Bonds& B = I.bonds;
      for (std::size_t k = 0; k < B.size(); ++k) {
        B.si[k] = static_cast<int>(M.slot_of_id_[B.id_i[k]]);
        B.sj[k] = static_cast<int>(M.slot_of_id_[B.id_j[k]]);
      }
    }
    size_arrays();
    refresh_pack();
    if (M.threads_ > 1) build_csr();
    else clear_csr();  // a gather of an earlier list (another thread count) must not outlive it
    I.list_dirty = false;
    ++M.rebuilds_;
    M.times_.rebuild += sw.seconds();
  }

  template <class G>
  void sort_walls(G& g) {
    const std::size_t k = g.wi.size();
    std::vector<std::size_t> idx(k);
    for (std::size_t a = 0; a < k; ++a) idx[a] = a;
    std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return g.wi[a] < g.wi[b]; });
    auto perm = [&](auto& v) {
      auto c = v;
      for (std::size_t a = 0; a < k; ++a) v[a] = c[idx[a]];
    };
    perm(g.wi); perm(g.ww); perm(g.wcoef); perm(g.wst); perm(g.wfn); perm(g.wft); perm(g.wfb0);
    perm(g.wrkr); perm(g.wrcap); perm(g.wmr);
  }

  void refresh_pack() {
    const std::size_t n = M.x_.size();
    I.pack.resize(n);
    for (std::size_t s = 0; s < n; ++s)
      I.pack[s] = {M.x_[s], M.y_[s], M.vx_[s], M.vy_[s], M.w_[s], M.r_[s], 0.0, 0.0};
    I.pack_dirty = false;
  }

  std::size_t total_pairs() const {
    return I.g_linear.pi.size() + I.g_hooke.pi.size() + I.g_iwc.pi.size() + I.g_iwd.pi.size();
  }
  std::size_t total_walls() const {
    return I.g_linear.wi.size() + I.g_hooke.wi.size() + I.g_iwc.wi.size() + I.g_iwd.wi.size();
  }

  // Per stable id: F_b0-weighted mean u/sigma_ini over the disc's effective-stress contacts
  // (theory.md §2.5), 0 for discs without such contacts.
  void per_disc_ratio(std::vector<double>& out) const {
    const std::size_t nid = M.slot_of_id_.size();
    std::vector<double> num(nid, 0.0), den(nid, 0.0);
    I.for_es_groups([&](const auto& g) {
      for (std::size_t p = 0; p < g.pi.size(); ++p) {
        const auto& st = g.st[p];
        if (st.mode == 0) continue;
        const double w = st.es.pore.Fb0, v = st.es.pore.ratio() * w;
        const int a = M.id_[g.pi[p]], b = M.id_[g.pj[p]];
        num[a] += v; den[a] += w; num[b] += v; den[b] += w;
      }
      for (std::size_t p = 0; p < g.wi.size(); ++p) {
        const auto& st = g.wst[p];
        if (st.mode == 0) continue;
        const double w = st.es.pore.Fb0;
        const int a = M.id_[g.wi[p]];
        num[a] += st.es.pore.ratio() * w; den[a] += w;
      }
    });
    out.assign(nid, 0.0);
    for (std::size_t k = 0; k < nid; ++k) out[k] = den[k] > 0 ? num[k] / den[k] : 0.0;
  }

  void size_arrays() {
    const std::size_t np = total_pairs(), nw = total_walls();
    I.pfx.resize(np); I.pfy.resize(np); I.pti.resize(np); I.ptj.resize(np);
    I.wfx.resize(nw); I.wfy.resize(nw); I.wtq.resize(nw); I.wpow.resize(nw);
    const std::size_t nb = I.bonds.size();
    I.bonds.ofx.resize(nb); I.bonds.ofy.resize(nb); I.bonds.oti.resize(nb); I.bonds.otj.resize(nb);
  }

  void clear_csr() {
    I.csr_begin.clear(); I.csr.clear(); I.wcsr_begin.clear(); I.wcsr.clear();
    I.bonds.csr_begin.clear(); I.bonds.csr.clear();
  }

  void build_csr() {
    const std::size_t n = M.x_.size();
    I.csr_begin.assign(n + 1, 0);
    I.wcsr_begin.assign(n + 1, 0);
    auto count = [&](const auto& g) {
      for (std::size_t p = 0; p < g.pi.size(); ++p) { ++I.csr_begin[g.pi[p] + 1]; ++I.csr_begin[g.pj[p] + 1]; }
      for (std::size_t p = 0; p < g.wi.size(); ++p) ++I.wcsr_begin[g.wi[p] + 1];
    };
    count(I.g_linear); count(I.g_hooke); count(I.g_iwc); count(I.g_iwd);
    for (std::size_t s = 0; s < n; ++s) { I.csr_begin[s + 1] += I.csr_begin[s]; I.wcsr_begin[s + 1] += I.wcsr_begin[s]; }
    I.csr.resize(I.csr_begin[n]);
    I.wcsr.resize(I.wcsr_begin[n]);
    std::vector<int> fill(I.csr_begin.begin(), I.csr_begin.end() - 1), wfill(I.wcsr_begin.begin(), I.wcsr_begin.end() - 1);
    int off = 0, woff = 0;
    auto put = [&](const auto& g) {
      for (std::size_t p = 0; p < g.pi.size(); ++p) {
        const int gp = off + static_cast<int>(p);
        I.csr[fill[g.pi[p]]++] = gp << 1;
        I.csr[fill[g.pj[p]]++] = (gp << 1) | 1;
      }
      for (std::size_t p = 0; p < g.wi.size(); ++p) I.wcsr[wfill[g.wi[p]]++] = woff + static_cast<int>(p);
      off += static_cast<int>(g.pi.size());
      woff += static_cast<int>(g.wi.size());
    };
    put(I.g_linear); put(I.g_hooke); put(I.g_iwc); put(I.g_iwd);
    Bonds& B = I.bonds;
    B.csr_begin.assign(n + 1, 0);
    for (std::size_t k = 0; k < B.size(); ++k) { ++B.csr_begin[B.si[k] + 1]; ++B.csr_begin[B.sj[k] + 1]; }
    for (std::size_t s = 0; s < n; ++s) B.csr_begin[s + 1] += B.csr_begin[s];
    B.csr.resize(B.csr_begin[n]);
    std::vector<int> bfill(B.csr_begin.begin(), B.csr_begin.end() - 1);
    for (std::size_t k = 0; k < B.size(); ++k) {
      B.csr[bfill[B.si[k]]++] = static_cast<int>(k) << 1;
      B.csr[bfill[B.sj[k]]++] = (static_cast<int>(k) << 1) | 1;
    }
  }
};

}  // namespace ryudo::dem

namespace ryudo::dem {

namespace {

template <class Law>
inline void scatter_block(Group<Law>& g, int b, int e, const double* bfx, const double* bfy, const double* bti,
                          const double* btj, double* fx, double* fy, double* tq) {
  for (int p = b; p < e; ++p) {
    const int o = p - b, i = g.pi[p], j = g.pj[p];
    fx[i] += bfx[o]; fy[i] += bfy[o]; tq[i] -= bti[o];
    fx[j] -= bfx[o]; fy[j] -= bfy[o]; tq[j] -= btj[o];
  }
}

inline double sgn(double v) { return (v > 0) - (v < 0); }

}  // namespace

struct StepRunner : StepKernels {
  StepRunner(Model& m, Model::Impl& i) : StepKernels(m, i) {}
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

  // Bonds [lo, hi): forces from the committed state plus this step's increments (half-step
  // velocities), into the bonds' output slots; with Commit the state is stored and a bond whose
  // stress reaches a strength breaks (for good; no force from the step it breaks in).
  template <bool Commit>
  void bond_pass(std::size_t lo, std::size_t hi) {
    Bonds& B = I.bonds;
    const DiscPack* __restrict P = I.pack.data();
    for (std::size_t k = lo; k < hi; ++k) {
      if (B.broken[k]) { B.ofx[k] = 0; B.ofy[k] = 0; B.oti[k] = 0; B.otj[k] = 0; continue; }
      const DiscPack& a = P[B.si[k]];
      const DiscPack& b = P[B.sj[k]];
      const double dx = a.x - b.x, dy = a.y - b.y, d = std::sqrt(dx * dx + dy * dy);
      const double nx = dx / d, ny = dy / d, tx = -ny, ty = nx;
      const double gap_half = 0.5 * (a.r + b.r - d);  // arms to the bond's centre: a_i + a_j = d
      const double ai = a.r - gap_half, aj = b.r - gap_half;
      const double dvx = a.vx - b.vx, dvy = a.vy - b.vy;
      const double vn = dvx * nx + dvy * ny;
      const double vt = dvx * tx + dvy * ty - (ai * a.w + aj * b.w);
      const double fn = B.fn[k] - B.kn[k] * vn * dt;
      const double fs = B.fs[k] - B.ks[k] * vt * dt;
      const double mo = B.mom[k] - B.km[k] * (a.w - b.w) * dt;
      if constexpr (Commit) {
        const double sigma = -fn / B.area[k] + std::fabs(mo) * B.rb[k] / B.inertia[k];
        const double tau = std::fabs(fs) / B.area[k];
        if (sigma >= B.tensile[k] || tau >= B.shear[k]) {
          B.broken[k] = 1;
          B.e_break[k] = 0.5 * fn * fn / B.kn[k] + (B.ks[k] > 0 ? 0.5 * fs * fs / B.ks[k] : 0.0) +
                         (B.km[k] > 0 ? 0.5 * mo * mo / B.km[k] : 0.0);
          B.fn[k] = 0; B.fs[k] = 0; B.mom[k] = 0;
          B.ofx[k] = 0; B.ofy[k] = 0; B.oti[k] = 0; B.otj[k] = 0;
          continue;
        }
        B.fn[k] = fn; B.fs[k] = fs; B.mom[k] = mo;
      }
      B.ofx[k] = fn * nx + fs * tx;
      B.ofy[k] = fn * ny + fs * ty;
      B.oti[k] = -ai * fs + mo;  // torque added to i: (-a_i n) x (fs t) + M
      B.otj[k] = -aj * fs - mo;  // to j: (a_j n) x (-fs t) - M
    }
  }

  void bond_scatter() {
    const Bonds& B = I.bonds;
    for (std::size_t k = 0; k < B.size(); ++k) {
      const int i = B.si[k], j = B.sj[k];
      M.fx_[i] += B.ofx[k]; M.fy_[i] += B.ofy[k]; M.tq_[i] += B.oti[k];
      M.fx_[j] -= B.ofx[k]; M.fy_[j] -= B.ofy[k]; M.tq_[j] += B.otj[k];
    }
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
      if constexpr (is_effective_stress<Law>::value) {
        ov = std::max(ov, detail::pair_pass<Law, Commit>(g, I.pack.data(), dt, lim, b, e, bfx, bfy, bti, btj, en ? e3 : nullptr));
        scatter_block(g, b, e, bfx, bfy, bti, btj, M.fx_.data(), M.fy_.data(), M.tq_.data());
      } else {
        ov = std::max(ov, detail::pair_pass<Law, Commit>(g, I.pack.data(), dt, lim, b, e, bfx, bfy, bti, btj,
                                                          en ? e3 : nullptr, M.fx_.data(), M.fy_.data(), M.tq_.data()));
      }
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
    Stopwatch sw;
    const std::size_t n = M.x_.size();
    std::fill(M.fx_.begin(), M.fx_.end(), 0.0);
    std::fill(M.fy_.begin(), M.fy_.end(), 0.0);
    std::fill(M.tq_.begin(), M.tq_.end(), 0.0);
    const double lim = M.overlap_limit_;
    double ov = group_pairs_serial<LinearLaw, Commit>(I.g_linear, lim);
    ov = std::max(ov, group_pairs_serial<HookeBenchLaw, Commit>(I.g_hooke, lim));
    ov = std::max(ov, group_pairs_serial<IwanClosedLaw, Commit>(I.g_iwc, lim));
    ov = std::max(ov, group_pairs_serial<IwanDiscreteLaw, Commit>(I.g_iwd, lim));
    double power = 0;
    ov = std::max(ov, group_walls_serial<LinearLaw, Commit>(I.g_linear, lim, power));
    ov = std::max(ov, group_walls_serial<HookeBenchLaw, Commit>(I.g_hooke, lim, power));
    ov = std::max(ov, group_walls_serial<IwanClosedLaw, Commit>(I.g_iwc, lim, power));
    ov = std::max(ov, group_walls_serial<IwanDiscreteLaw, Commit>(I.g_iwd, lim, power));
    if (Commit) M.boundary_work_ += power * dt;
    if (!I.bonds.id_i.empty()) {
      bond_pass<Commit>(0, I.bonds.size());
      bond_scatter();
    }
    overlap_excess = ov;
    M.times_.pairs += sw.seconds();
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
        const double d = M.r_[i] + M.r_[j] - std::hypot(M.x_[i] - M.x_[j], M.y_[i] - M.y_[j]);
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
    if (!scan(I.g_linear) && !scan(I.g_hooke) && !scan(I.g_iwc)) scan(I.g_iwd);
    throw UnstableError(fmt::format("dem: step {}, t = {:.6g} s: {} (limit {} R_min); dt = {:.4g} s, dt/dt_crit = {:.3f}",
                                    M.steps_, M.time_, what, lim, dt, dt / M.critical_dt()));
  }

  void prepare() {
    dt = M.dt();
    dtf = 0.5 * dt;
    if (I.laws_dirty || I.list_dirty) rebuild();
    refresh_pack();
    if (!I.forces_valid) {
      forces_serial<false>(false);
      I.forces_valid = true;
    }
  }

  void serial_step() {
    Stopwatch sw;
    bool finite = true;
    const double md = kick_drift(0, M.x_.size(), finite);
    if (!finite) throw_nonfinite();
    move_walls();
    M.time_ += dt;
    M.times_.integrate += sw.seconds();
    if (M.pre_force_) { M.pre_force_(M); if (I.pack_dirty) refresh_pack(); }
    if (I.laws_dirty || I.list_dirty || std::sqrt(md) + wall_move_since() > 0.5 * M.skin_) rebuild();
    forces_serial<true>(true);
    ++M.steps_;
    if (overlap_excess > 0) throw_overlap();
    if (M.post_step_) M.post_step_(M);
  }

#ifdef _OPENMP
  void parallel_steps(long nsteps) {
    const int nt = M.threads_;
    std::vector<double> tmax(static_cast<std::size_t>(nt) * 8, 0.0), tov(static_cast<std::size_t>(nt) * 8, -kInf);
    std::vector<char> tfin(static_cast<std::size_t>(nt) * 64, 1);
    std::exception_ptr err;
    bool stop = false;
    const std::size_t n = M.x_.size();
    const int nchunks = static_cast<int>((n + kBlock - 1) / kBlock);
#pragma omp parallel num_threads(nt)
    {
      const int tid = omp_get_thread_num();
      for (long step = 0; step < nsteps; ++step) {
        double md = 0;
        bool fin = true;
#pragma omp for schedule(static) nowait
        for (int c = 0; c < nchunks; ++c) {
          bool f = true;
          md = std::max(md, kick_drift(static_cast<std::size_t>(c) * kBlock, std::min(n, static_cast<std::size_t>(c + 1) * kBlock), f));
          fin = fin && f;
        }
        tmax[tid * 8] = md;
        tfin[tid * 64] = fin;
#pragma omp barrier
#pragma omp single
        {
          try {
            double m = 0;
            bool f = true;
            for (int t = 0; t < nt; ++t) { m = std::max(m, tmax[t * 8]); f = f && tfin[t * 64]; }
            if (!f) throw_nonfinite();
            move_walls();
            M.time_ += dt;
            if (M.pre_force_) { M.pre_force_(M); if (I.pack_dirty) refresh_pack(); }
            if (I.laws_dirty || I.list_dirty || std::sqrt(m) + wall_move_since() > 0.5 * M.skin_) rebuild();
            if (I.energy_on) {
              std::size_t nbk = 0, nwk = 0;
              I.for_groups([&](const auto& g) {
                nbk += (g.pi.size() + kBlock - 1) / kBlock;
                nwk += (g.wi.size() + kBlock - 1) / kBlock;
              });
              I.eblk.resize(3 * nbk);
              I.wblk.resize(3 * nwk);
              I.dchunk.assign(static_cast<std::size_t>(nchunks), 0.0);
            }
          } catch (...) {
            err = std::current_exception();
            stop = true;
          }
        }
        if (stop) break;
        // pair blocks over all groups, one block index space (fixed blocks: any thread split
        // computes the same blocks)
        const int np0 = static_cast<int>(I.g_linear.pi.size()), np1 = static_cast<int>(I.g_hooke.pi.size());
        const int np2 = static_cast<int>(I.g_iwc.pi.size()), np3 = static_cast<int>(I.g_iwd.pi.size());
        const int pb0 = (np0 + kBlock - 1) / kBlock, pb1 = pb0 + (np1 + kBlock - 1) / kBlock;
        const int pb2 = pb1 + (np2 + kBlock - 1) / kBlock, pb3 = pb2 + (np3 + kBlock - 1) / kBlock;
        double ov = -kInf;
        const double lim = M.overlap_limit_;
        int gkb = 0;
        auto pairs = [&](auto& g, int kb, int off) {
          using Law = typename std::decay_t<decltype(g)>::LawT;
          const int npg = static_cast<int>(g.pi.size());
          const int b = kb * kBlock, e = std::min(npg, b + kBlock), o = off + b;
          ov = std::max(ov, detail::pair_pass<Law, true>(g, I.pack.data(), dt, lim, b, e, I.pfx.data() + o,
                                                         I.pfy.data() + o, I.pti.data() + o, I.ptj.data() + o,
                                                         I.energy_on ? I.eblk.data() + 3 * gkb : nullptr));
        };
        // pairs, walls and bonds write disjoint outputs: no barrier between them (nowait), one
        // after the bonds before the gather reads them all
#pragma omp for schedule(static) nowait
        for (int kb = 0; kb < pb3; ++kb) {
          gkb = kb;
          if (kb < pb0) pairs(I.g_linear, kb, 0);
          else if (kb < pb1) pairs(I.g_hooke, kb - pb0, np0);
          else if (kb < pb2) pairs(I.g_iwc, kb - pb1, np0 + np1);
          else pairs(I.g_iwd, kb - pb2, np0 + np1 + np2);
        }
        const int nw0 = static_cast<int>(I.g_linear.wi.size()), nw1 = static_cast<int>(I.g_hooke.wi.size());
        const int nw2 = static_cast<int>(I.g_iwc.wi.size()), nw3 = static_cast<int>(I.g_iwd.wi.size());
        const int wb0 = (nw0 + kBlock - 1) / kBlock, wb1 = wb0 + (nw1 + kBlock - 1) / kBlock;
        const int wb2 = wb1 + (nw2 + kBlock - 1) / kBlock, wb3 = wb2 + (nw3 + kBlock - 1) / kBlock;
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
#pragma omp for schedule(static) nowait
        for (int kb = 0; kb < wb3; ++kb) {
          gkb = kb;
          if (kb < wb0) walls(I.g_linear, kb, 0);
          else if (kb < wb1) walls(I.g_hooke, kb - wb0, nw0);
          else if (kb < wb2) walls(I.g_iwc, kb - wb1, nw0 + nw1);
          else walls(I.g_iwd, kb - wb2, nw0 + nw1 + nw2);
        }
        const int nbond = static_cast<int>(I.bonds.size());
        const int bb = (nbond + kBlock - 1) / kBlock;
#pragma omp for schedule(static)
        for (int kb = 0; kb < bb; ++kb)
          bond_pass<true>(static_cast<std::size_t>(kb) * kBlock, std::min<std::size_t>(nbond, static_cast<std::size_t>(kb + 1) * kBlock));
        tov[tid * 8] = ov;
        // gather in the serial scatter's order, then damping and the second half kick
#pragma omp for schedule(static)
        for (int c = 0; c < nchunks; ++c) {
          const std::size_t lo = static_cast<std::size_t>(c) * kBlock, hi = std::min(n, lo + kBlock);
          for (std::size_t s = lo; s < hi; ++s) {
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
          }
          const double ew = finalize(lo, hi, true);
          if (I.energy_on) I.dchunk[c] = ew;
        }
#pragma omp single
        {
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
            ++M.steps_;
            if (o > 0) throw_overlap();
            if (M.post_step_) M.post_step_(M);
          } catch (...) {
            err = std::current_exception();
            stop = true;
          }
        }
        if (stop) break;
      }
    }
    if (err) std::rethrow_exception(err);
  }
#endif
};

void Model::step(long n) {
  StepRunner R(*this, *impl_);
  R.prepare();
#ifdef _OPENMP
  if (n > 0 && threads_used() > 1) {
    if (impl_->csr_begin.size() != x_.size() + 1) R.build_csr();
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

void Model::store_fb0() {
  update_forces();
  impl_->for_groups([](auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) g.fb0[p] = g.fn[p];
    for (std::size_t p = 0; p < g.wi.size(); ++p) g.wfb0[p] = g.wfn[p];
  });
  // effective-stress contacts: initial(...) from F_b0 = F^n and the static shear (the force on
  // disc i is -F^s t, so F^s_0 = -ft); every contact of these groups leaves the static stage
  impl_->for_es_groups([](auto& g) {
    using Law = typename std::decay_t<decltype(g)>::LawT;
    auto init = [&](auto& st, auto& c, double fn, double ft) {
      c.shaking = 1;
      const auto& P = g.params[c.law];
      if (fn > 0) {
        st.es = Law::Shear::initial(P.es, fn, -ft, P.es.pore.sigma_ini);
        st.mode = 1;
      } else {
        st = typename Law::State{};
      }
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) init(g.st[p], g.coef[p], g.fn[p], g.ft[p]);
    for (std::size_t p = 0; p < g.wi.size(); ++p) init(g.wst[p], g.wcoef[p], g.wfn[p], g.wft[p]);
  });
  impl_->shaking = true;
  impl_->disc_ru.assign(slot_of_id_.size(), 0.0);
  impl_->forces_valid = false;
  impl_->dt_ready = false;  // the Iwan shear stiffness now enters dt_crit
}

std::vector<double> Model::u_ratio_by_id() const {
  std::vector<double> out;
  StepKernels K(const_cast<Model&>(*this), *impl_);
  K.per_disc_ratio(out);
  return out;
}

EffectiveStressSummary Model::effective_stress_summary() const {
  EffectiveStressSummary s;
  const std::vector<double> ru = u_ratio_by_id();
  std::vector<char> has(slot_of_id_.size(), 0);
  impl_->for_es_groups([&](const auto& g) {
    auto one = [&](const auto& st, int a, int b) {
      if (st.mode == 0) return;
      ++s.contacts;
      s.drops += st.es.iwan.drops;
      s.max_contact_ratio = std::max(s.max_contact_ratio, st.es.pore.ratio());
      has[a] = 1;
      if (b >= 0) has[b] = 1;
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) one(g.st[p], id_[g.pi[p]], id_[g.pj[p]]);
    for (std::size_t p = 0; p < g.wi.size(); ++p) one(g.wst[p], id_[g.wi[p]], -1);
  });
  double sum = 0;
  for (std::size_t k = 0; k < ru.size(); ++k)
    if (has[k]) {
      ++s.discs;
      sum += ru[k];
      s.max_ratio = std::max(s.max_ratio, ru[k]);
    }
  s.mean_ratio = s.discs ? sum / s.discs : 0.0;
  return s;
}

void Model::clear_contact_state() {
  impl_->for_groups([](auto& g) {
    for (auto& s : g.st) s = {};
    for (auto& s : g.wst) s = {};
    std::fill(g.mr.begin(), g.mr.end(), 0.0);
    std::fill(g.wmr.begin(), g.wmr.end(), 0.0);
    std::fill(g.fb0.begin(), g.fb0.end(), 0.0);
    std::fill(g.wfb0.begin(), g.wfb0.end(), 0.0);
    g.saved.clear();
    g.wsaved.clear();
  });
  impl_->for_es_groups([](auto& g) {
    for (auto& c : g.coef) c.shaking = 0;
    for (auto& c : g.wcoef) c.shaking = 0;
  });
  impl_->shaking = false;
  impl_->forces_valid = false;
  impl_->dt_ready = false;
}

std::vector<ContactRecord> Model::contacts() const {
  std::vector<ContactRecord> out;
  const_cast<Model*>(this)->update_forces();
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      const double dx = x_[i] - x_[j], dy = y_[i] - y_[j], d = std::sqrt(dx * dx + dy * dy);
      if (!(d < r_[i] + r_[j])) continue;
      ContactRecord c;
      c.id_i = id_[i]; c.id_j = id_[j];
      c.nx = dx / d; c.ny = dy / d;
      c.overlap = r_[i] + r_[j] - d;
      const double arm = r_[i] - 0.5 * c.overlap;
      c.cx = x_[i] - arm * c.nx; c.cy = y_[i] - arm * c.ny;
      c.fn = g.fn[p]; c.ft = g.ft[p]; c.fb0 = g.fb0[p];
      c.mr = g.rolling ? g.mr[p] : 0.0;
      out.push_back(c);
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const int i = g.wi[p];
      double dx, dy, dist;
      wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
      if (!(dist < r_[i])) continue;
      ContactRecord c;
      c.id_i = id_[i]; c.id_j = -1 - g.ww[p];
      c.nx = dx / dist; c.ny = dy / dist;
      c.overlap = r_[i] - dist;
      c.cx = x_[i] - dist * c.nx; c.cy = y_[i] - dist * c.ny;
      c.fn = g.wfn[p]; c.ft = g.wft[p]; c.fb0 = g.wfb0[p];
      c.mr = g.rolling ? g.wmr[p] : 0.0;
      out.push_back(c);
    }
  });
  return out;
}

std::size_t Model::contact_count(bool include_walls) const {
  std::size_t n = 0;
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      const double dx = x_[i] - x_[j], dy = y_[i] - y_[j], rs = r_[i] + r_[j];
      n += dx * dx + dy * dy < rs * rs;
    }
    if (include_walls)
      for (std::size_t p = 0; p < g.wi.size(); ++p) {
        const int i = g.wi[p];
        double dx, dy, dist;
        wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
        n += dist < r_[i];
      }
  });
  return n;
}

double Model::translational_kinetic_energy() const {
  double e = 0;
  for (std::size_t s = 0; s < x_.size(); ++s) e += 0.5 * m_[s] * (vx_[s] * vx_[s] + vy_[s] * vy_[s]);
  return e;
}

double Model::kinetic_energy() const {
  double e = translational_kinetic_energy();
  for (std::size_t s = 0; s < x_.size(); ++s) e += 0.5 * (1.0 / invI_[s]) * w_[s] * w_[s];
  return e;
}

EnergyTerms Model::energy() const {
  EnergyTerms e;
  e.slider = impl_->e_slider;
  e.dashpot = impl_->e_dashpot;
  e.rolling = impl_->e_rolling;
  e.local_damping = impl_->e_damp;
  e.kinetic = kinetic_energy();
  const Bonds& B = impl_->bonds;
  for (std::size_t k = 0; k < B.size(); ++k) {
    if (B.broken[k]) { e.bond_broken += B.e_break[k]; continue; }
    e.bond_strain += 0.5 * B.fn[k] * B.fn[k] / B.kn[k] + (B.ks[k] > 0 ? 0.5 * B.fs[k] * B.fs[k] / B.ks[k] : 0.0) +
                     (B.km[k] > 0 ? 0.5 * B.mom[k] * B.mom[k] / B.km[k] : 0.0);
  }
  impl_->for_groups([&](const auto& g) {
    using Law = typename std::decay_t<decltype(g)>::LawT;
    auto spring = [&](const auto& c, const auto& st, double delta) {
      double v = delta > 0 ? 0.5 * c.kn * delta * delta : 0.0;
      if constexpr (!is_effective_stress<Law>::value) v += 0.5 * c.kt * (st.sx * st.sx + st.sy * st.sy);
      return v;
    };
    for (std::size_t p = 0; p < g.pi.size(); ++p) {
      const int i = g.pi[p], j = g.pj[p];
      const double d = r_[i] + r_[j] - std::hypot(x_[i] - x_[j], y_[i] - y_[j]);
      if (d <= 0) continue;
      e.contact_strain += spring(g.coef[p], g.st[p], d);
      if (g.rolling && g.rkr[p] > 0) e.contact_strain += 0.5 * g.mr[p] * g.mr[p] / g.rkr[p];
    }
    for (std::size_t p = 0; p < g.wi.size(); ++p) {
      const int i = g.wi[p];
      double dx, dy, dist;
      wall_geom(walls_[g.ww[p]], x_[i], y_[i], dx, dy, dist);
      if (!(dist < r_[i])) continue;
      e.contact_strain += spring(g.wcoef[p], g.wst[p], r_[i] - dist);
      if (g.rolling && g.wrkr[p] > 0) e.contact_strain += 0.5 * g.wmr[p] * g.wmr[p] / g.wrkr[p];
    }
  });
  return e;
}

double Model::unbalanced_ratio() const {
  double su = 0, sc = 0;
  std::size_t nu = 0, nc = 0;
  for (std::size_t s = 0; s < x_.size(); ++s)
    if (!(flags_[s] & kFixed)) { su += std::hypot(ux_[s], uy_[s]); ++nu; }
  impl_->for_groups([&](const auto& g) {
    for (std::size_t p = 0; p < g.pi.size(); ++p)
      if (g.fn[p] != 0.0 || g.ft[p] != 0.0) { sc += std::hypot(g.fn[p], g.ft[p]); ++nc; }
    for (std::size_t p = 0; p < g.wi.size(); ++p)
      if (g.wfn[p] != 0.0 || g.wft[p] != 0.0) { sc += std::hypot(g.wfn[p], g.wft[p]); ++nc; }
  });
  if (nu == 0) return 0;
  if (nc == 0 || sc == 0) return kInf;
  return (su / nu) / (sc / nc);
}

}  // namespace ryudo::dem
