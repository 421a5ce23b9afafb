// eq10_energy = relative | nonnegative (docs/effective-stress.md §7.2): E_e of eq. (10) counts from
// the static state (energies zeroed there), so unloading a statically sheared contact makes it
// negative and −βE_e/σ_ini raises u. "nonnegative" uses max(E_e, 0) (the paper's stored energy
// Σ τ_i²/2G_i ≥ 0). The two are identical whenever E_e ≥ 0 (a contact from the virgin state).
#include <catch2/catch.hpp>

#include <cstdio>
#include <map>
#include <string>
#include <variant>

#include "dem/laws.hpp"

using namespace ryudo;
using namespace ryudo::dem;
using Shear = contact::SandClosed;

namespace {
Shear::Params params(const std::string& eq10, double alpha) {
  const std::map<std::string, double> v = {{"kn_N_per_m", 1e8}, {"friction_deg", 30}, {"G_Pa", 5e7},
                                           {"K_Pa", 1e8},       {"tau_max_Pa", 6e4},  {"sigma_ini_Pa", 1e5},
                                           {"alpha", alpha},    {"beta", 1.02},       {"gamma_tv", 0.0}};
  return std::get<IwanClosedLaw::Params>(make_law("iwan_sand", v, {{"eq10_energy", eq10}})).es;
}
struct Out {
  double u_max = 0, u_end = 0, Ee_min = 0, Fs_end = 0;
};
// F_b0 = 5e4 N/m (A_c = 0.5 m), static shear Fs0, then strain legs (Δγ per step, steps)
Out walk(const Shear::Params& p, double Fs0, const std::vector<std::pair<double, int>>& legs) {
  Shear::State s = Shear::initial(p, 5e4, Fs0, 1e5);
  Out o;
  for (const auto& [dg, n] : legs)
    for (int k = 0; k < n; ++k) {
      const auto r = Shear::step(p, s, {dg, 5e4, 0.5});
      Shear::commit(s, r.trial);
      o.u_max = std::max(o.u_max, r.u);
      o.u_end = r.u;
      o.Fs_end = r.Fs;
      o.Ee_min = std::min(o.Ee_min, s.pore.W - s.pore.Wd);
    }
  return o;
}
}  // namespace

TEST_CASE("eq10_energy: unloading a statically sheared contact", "[eq10]") {
  // T_0 = 0.5 τ_max, α = 0 so only eq. (10) acts; unload by 2e-4 (0.17 γ_r) and back, 5 times
  const double Fs0 = 0.5 * 6e4 * 0.5;
  std::vector<std::pair<double, int>> legs;
  for (int c = 0; c < 5; ++c) legs.insert(legs.end(), {{-1e-6, 200}, {1e-6, 200}});
  const auto rel = walk(params("relative", 0.0), Fs0, legs);
  const auto non = walk(params("nonnegative", 0.0), Fs0, legs);
  std::printf("static T_0 = 0.5 tau_max, alpha 0: min E_e %.4g J/m3; max u/sigma_ini relative %.5f, nonnegative %.5f "
              "(reference 0)\n",
              rel.Ee_min, rel.u_max / 1e5, non.u_max / 1e5);
  CHECK(rel.Ee_min < 0);
  CHECK(rel.u_max > 1e-3 * 1e5);  // the defect: u from the dilative term alone
  CHECK(non.u_max == 0.0);
}

TEST_CASE("eq10_energy: identical from the virgin state (E_e >= 0)", "[eq10]") {
  std::vector<std::pair<double, int>> legs = {{2e-6, 500}, {-2e-6, 900}, {2e-6, 700}, {-2e-6, 300}};
  const auto rel = walk(params("relative", 0.1), 0.0, legs);
  const auto non = walk(params("nonnegative", 0.1), 0.0, legs);
  std::printf("virgin, alpha 0.1: u/sigma_ini at the end relative %.8f nonnegative %.8f; min E_e %.3g\n", rel.u_end / 1e5,
              non.u_end / 1e5, rel.Ee_min);
  CHECK(rel.Ee_min >= 0);
  CHECK(rel.u_end > 0);
  CHECK(rel.u_end == non.u_end);  // bit-identical
  CHECK(rel.Fs_end == non.Fs_end);
}
