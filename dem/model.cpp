// The DEM core's model: construction and copies, discs and their properties, contact-law and
// rolling-friction settings, the time step. The rest of Model lives by concern: walls.cpp,
// bonds.cpp, law_table.cpp, contact_store.cpp, neighbour.cpp, step.cpp (the step itself),
// measures.cpp, model_es.cpp (the effective-stress stages), model_state.cpp (checkpoints).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"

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
      parallel_min_discs_(o.parallel_min_discs_), barrier_spin_s_(o.barrier_spin_s_), quiet_(o.quiet_),
      pre_force_(o.pre_force_), post_step_(o.post_step_), times_(o.times_) {
  impl_->rehome_overflow();  // the copied states' overflow blocks are o's: copies of their own
}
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

void Model::set_barrier_spin(double seconds) {
  if (!(seconds >= 0 && seconds <= 1)) throw InputError("", "barrier_spin", fmt::format("{} s", seconds), "0 to 1 s");
  barrier_spin_s_ = seconds;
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

Disc Model::disc(int id) const {
  const std::size_t s = slot_of_id_.at(id);
  Disc d;
  d.x = x_[s]; d.y = y_[s]; d.r = r_[s]; d.density = m_[s] / (M_PI * r_[s] * r_[s]);
  d.material = mat_[s]; d.region = region_[s]; d.flags = flags_[s]; d.vx = vx_[s]; d.vy = vy_[s];
  d.omega = w_[s]; d.gravity_scale = gscale_[s];
  return d;
}

// ---- time step ----------------------------------------------------------------------------------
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
      const double dx = g.psh.empty() ? x_[i] - x_[j] : x_[i] - x_[j] + g.psh[p];
      one(g.params[g.coef[p].law], g.st[p], g.fn[p], std::hypot(dx, y_[i] - y_[j]));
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

}  // namespace ryudo::dem
