#include "verification/chang/beam_checks.hpp"

#include <cmath>

#include "beam/section.hpp"
#include "verification/chang/spectrum.hpp"

namespace ryudo::verification {

using namespace ryudo::beam;

CantileverResult cantilever(double P, double L, double EI, int n_el, double dir) {
  const Vec2 t{std::cos(dir), std::sin(dir)};
  Beam b(straight_nodes({0, 0}, t * L, n_el), ElementProps{EI * 100, EI, 0});
  b.fix(0, Dof::X);
  b.fix(0, Dof::Y);
  b.fix(0, Dof::R);
  const Vec2 n = perp(t);
  const size_t tip = b.num_nodes() - 1;
  b.set_load(tip, Dof::X, P * n.x);
  b.set_load(tip, Dof::Y, P * n.y);
  const Vec u = solve_static(b);
  const Profile p = recover(b, u);
  CantileverResult r;
  r.w_tip = p.w.back();
  r.theta_tip = p.theta.back();
  r.w_exact = P * L * L * L / (3 * EI);
  r.theta_exact = P * L * L / (2 * EI);
  r.M_root = p.M.front();
  r.M_root_exact = P * L;  // w = Ps²(3L − s)/6EI ⇒ EI w'' = P(L − s)
  r.V_root = p.V.front();
  r.V_exact = -P;
  return r;
}

FreeVibration ss_free_vibration(int n_el, double periods, double dt_per_T3, MatrixKind mass) {
  const Section s = table6_section();
  const double L = 10.0, EI = kSteelE * s.I, rhoA = kSteelDensity * s.A;
  Beam b(straight_nodes({0, 0}, {L, 0}, n_el), ElementProps{kSteelE * s.A, EI, rhoA});
  b.set_mass_kind(mass);
  for (size_t i = 0; i < b.num_nodes(); ++i) b.fix(i, Dof::X);  // no axial motion
  b.fix(0, Dof::Y);
  b.fix(b.num_nodes() - 1, Dof::Y);
  FreeVibration r;
  for (int m = 1; m <= 3; ++m)
    r.f_exact.push_back(std::pow(m * M_PI / L, 2) * std::sqrt(EI / rhoA) / (2 * M_PI));
  for (double w : natural_frequencies(b, 3)) r.f_eigen.push_back(w / (2 * M_PI));
  const double T3 = 1 / r.f_eigen[2], T1 = 1 / r.f_eigen[0];
  r.dt = T3 / dt_per_T3;
  r.steps = static_cast<int>(std::ceil(periods * T1 / r.dt));
  r.periods_mode1 = r.steps * r.dt / T1;
  NewmarkOptions o;
  o.dt = r.dt;
  Newmark nm(b, o);
  Vec u0 = Vec::Zero(b.num_dofs()), v0 = Vec::Zero(b.num_dofs());
  for (size_t i = 0; i < b.num_nodes(); ++i) {
    const double x = b.nodes()[i].x;
    double w = 0, th = 0;
    for (int m = 1; m <= 3; ++m) {
      const double k = m * M_PI / L;
      w += 1e-3 * std::sin(k * x);
      th += 1e-3 * k * std::cos(k * x);
    }
    u0[Beam::dof(i, Dof::Y)] = i == 0 || i + 1 == b.num_nodes() ? 0.0 : w;
    u0[Beam::dof(i, Dof::R)] = th;
  }
  nm.initialize(u0, v0, Vec::Zero(b.num_dofs()));
  const int probe = Beam::dof(static_cast<size_t>(std::lround(0.3 * n_el)), Dof::Y);
  std::vector<double> sig;
  sig.reserve(r.steps + 1);
  sig.push_back(nm.u()[probe]);
  const double e0 = nm.kinetic_energy() + nm.strain_energy();
  for (int k = 0; k < r.steps; ++k) {
    nm.step(b.loads());
    sig.push_back(nm.u()[probe]);
    const double e = nm.kinetic_energy() + nm.strain_energy();
    r.energy_drift = std::max(r.energy_drift, std::fabs(e / e0 - 1));
  }
  const auto peaks = spectral_peaks(sig, r.dt, 3, 0.5 * r.f_eigen[0], 1.5 * r.f_eigen[2], 8);
  for (const auto& p : peaks) r.f_newmark.push_back(p.frequency);
  return r;
}

}  // namespace ryudo::verification
