// Checkpoint state of a pile (PileModel): what post_step, the outputs (profiles, p-y, stresses,
// energies) and the next Newmark step read. Written: the attached discs (proxies and glued soil
// discs: id, follow group, arc position, offset, installed centre, mass) and the absorbed ones;
// the beam displacements u, the soil, head and total loads of the last step (the energy
// increments and the equilibrium residual use them), the beam's nodal and element loads (the
// recovered end forces subtract the element loads), the energies and the strain energy at start,
// dt, a_M, a_K, the ground arc, the lumped-mass floor; and, once started, the Newmark velocities
// and accelerations. The Newmark integrator, K and C are rebuilt by start() from the same inputs
// (the glued masses come from the attached discs), then the saved state is put back; the model
// (proxy discs, follow groups, group velocities, laws, bonds) is the dem::Model's own state.
// Not written: the Newmark clock (nothing reads it).
#include <fmt/format.h>

#include <cmath>

#include "coupling/piles.hpp"
#include "coupling/piles_state.hpp"
#include "io/checkpoint.hpp"

namespace ryudo::coupling {

namespace {

constexpr const char* kPileTag = "pile model";

void put_vec(io::ByteWriter& w, const beam::Vec& v) {
  w.put<std::uint64_t>(static_cast<std::uint64_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) w.put(v[i]);
}
beam::Vec get_vec(io::ByteReader& r, int n, const char* what) {
  const auto m = r.get<std::uint64_t>();
  if (m != static_cast<std::uint64_t>(n))
    r.fail(fmt::format("pile vector '{}' has {} entries, the case's beam {} DOFs", what, m, n));
  if (m * sizeof(double) > r.left()) r.fail(fmt::format("pile vector '{}' exceeds the data", what));
  beam::Vec v(n);
  for (int i = 0; i < n; ++i) v[i] = r.get<double>();
  return v;
}

}  // namespace

void PileModel::write_state(io::ByteWriter& w) const {
  w.put_string(kPileTag);
  w.put_string(spec_.name);
  w.put<std::uint64_t>(beam_->num_elements());
  w.put<std::uint64_t>(att_.size());
  for (const auto& a : att_) {
    w.put<std::int32_t>(a.id);
    w.put<std::int32_t>(a.group);
    w.put(a.s);
    w.put(a.offset.x);
    w.put(a.offset.y);
    w.put(a.x0.x);
    w.put(a.x0.y);
    w.put<std::uint8_t>(a.proxy);
    w.put(a.mass);
  }
  w.put_vector(absorbed_);
  put_vec(w, u_);
  put_vec(w, f_soil_);
  put_vec(w, f_head_);
  put_vec(w, f_prev_);
  put_vec(w, beam_->loads());
  for (size_t e = 0; e < beam_->num_elements(); ++e)
    for (int i = 0; i < 6; ++i) w.put(beam_->element_loads(e)[i]);
  for (double x : {en_.head_work, en_.soil_work_on_beam, en_.beam_damping, en_.strain, en_.kinetic}) w.put(x);
  for (double x : {dt_, a_M_, a_K_, s_ground_, strain0_, rhoA0_, rhoA_min_}) w.put(x);
  w.put<std::uint8_t>(nm_ != nullptr);
  if (nm_) {
    put_vec(w, nm_->v());
    put_vec(w, nm_->a());
  }
}

void PileModel::read_state(io::ByteReader& r) {
  if (r.get_string() != kPileTag) r.fail("pile state: not where expected");
  const std::string name = r.get_string();
  if (name != spec_.name) r.fail(fmt::format("the checkpoint's pile '{}' is not the case's pile '{}'", name, spec_.name));
  const auto ne = r.get<std::uint64_t>();
  if (ne != beam_->num_elements())
    r.fail(fmt::format("pile {}: {} beam elements in the checkpoint, {} in the case", spec_.name, ne, beam_->num_elements()));
  const auto na = pile_state::count(r, 2 * sizeof(std::int32_t) + 6 * sizeof(double) + 1);
  std::vector<Attached> att;
  for (std::uint64_t k = 0; k < na; ++k) {
    Attached a;
    a.id = r.get<std::int32_t>();
    a.group = r.get<std::int32_t>();
    a.s = r.get<double>();
    a.offset.x = r.get<double>();
    a.offset.y = r.get<double>();
    a.x0.x = r.get<double>();
    a.x0.y = r.get<double>();
    a.proxy = r.get<std::uint8_t>() != 0;
    a.mass = r.get<double>();
    if (a.id < 0 || a.group < 0 || !std::isfinite(a.s) || !std::isfinite(a.mass) || !(a.mass >= 0))
      r.fail(fmt::format("pile {}: attached disc {} (group {}, arc {} m, mass {} kg/m)", spec_.name, a.id, a.group, a.s, a.mass));
    att.push_back(a);
  }
  std::vector<int> absorbed = r.get_vector<int>();
  const int n = beam_->num_dofs();
  beam::Vec u = get_vec(r, n, "u"), fs = get_vec(r, n, "f_soil"), fh = get_vec(r, n, "f_head"), fp = get_vec(r, n, "f");
  beam::Vec loads = get_vec(r, n, "loads");
  std::vector<Eigen::Matrix<double, 6, 1>> el(ne);
  for (auto& f : el)
    for (int i = 0; i < 6; ++i) f[i] = r.get<double>();
  PileEnergy en;
  for (double* x : {&en.head_work, &en.soil_work_on_beam, &en.beam_damping, &en.strain, &en.kinetic}) *x = r.get<double>();
  double dt, a_M, a_K, s_ground, strain0, rhoA0, rhoA_min;
  for (double* x : {&dt, &a_M, &a_K, &s_ground, &strain0, &rhoA0, &rhoA_min}) *x = r.get<double>();
  for (double x : {dt, a_M, a_K, rhoA_min})
    if (!std::isfinite(x) || x < 0) r.fail(fmt::format("pile {}: Newmark parameter {} (dt, a_M, a_K, ρA_min ≥ 0)", spec_.name, x));
  if (rhoA0 != rhoA0_) r.fail(fmt::format("pile {}: ρA {} kg/m in the checkpoint, {} kg/m in the case", spec_.name, rhoA0, rhoA0_));
  const bool started = r.get<std::uint8_t>() != 0;
  beam::Vec v, a;
  if (started) {
    if (!(dt > 0)) r.fail(fmt::format("pile {}: Newmark dt = {} s", spec_.name, dt));
    v = get_vec(r, n, "v");
    a = get_vec(r, n, "a");
  }
  // everything read and checked: put it in
  att_ = std::move(att);
  absorbed_ = std::move(absorbed);
  u_ = u;
  f_prev_ = fp;
  s_ground_ = s_ground;
  nm_.reset();
  dt_ = dt;
  a_M_ = a_M;
  a_K_ = a_K;
  rhoA_min_ = rhoA_min;
  if (started) {
    start(dt, rhoA_min, a_M, a_K);  // props with the glued masses, Newmark (factorised), K, C
    nm_->set_state(u, v, a);
  }
  f_soil_ = fs;
  f_head_ = fh;
  en_ = en;
  strain0_ = strain0;
  beam_->loads() = loads;
  for (size_t e = 0; e < el.size(); ++e) beam_->set_element_loads(e, el[e]);
}

}  // namespace ryudo::coupling
