// A small dry embankment (a trapezoidal heap of ~300 discs on a rough base, rolling resistance
// 0.2) settled, then left with the base at rest: with the linear law it stands; with iwan_dry and
// contact_area = "initial" (A_c = F_b0/σ_ini frozen at the end of settling, F_b0 = F^n at formation
// for a contact formed later) shear capacity drains from the contacts that carry the load after
// any rearrangement and the heap flows; with contact_area = "current" (A_c = F^n/σ_ini) it comes to
// rest after a one-off adjustment (docs/effective-stress.md, "Contact area"). Printed: contacts
// formed after store_fb0(), the share of contacts with F_b0 < 0.2 F^n, and the mobilised shear
// Σ|F^s| / Σ F^n tan φ at the end of the wait.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/pack.hpp"

using namespace ryudo;
using namespace ryudo::dem;

namespace {

constexpr double kKn = 5e7;
constexpr double kPhiDeg = 35.0;
// σ_ini about the mid-height vertical stress of a 2 m heap; τ_max = σ_ini tan φ
const std::map<std::string, double> kDry = {{"kn_N_per_m", kKn}, {"friction_deg", kPhiDeg}, {"G_Pa", 2e7},
                                            {"tau_max_Pa", 20e3 * 0.7002075382}, {"sigma_ini_Pa", 20e3}};

// Discs of R̄ = 0.1 m, ρ_t = 1900 kg/m³ packed to n = 0.18 inside `polygon` (quiet model).
void packed(Model& m, std::vector<Vec2> polygon, std::uint64_t seed) {
  m.set_quiet(true);
  PackRegion a;
  a.id = 1; a.material = 0; a.rho_t = 1900; a.r_mean = 0.1; a.porosity = 0.18;
  a.polygon = std::move(polygon);
  PackParams pp;
  pp.seed = seed;
  pp.kn = kKn;
  pp.max_rescales = 2;
  pack_regions(m, {a}, pp);
}

struct FlowRun {
  double settle_ratio;      // unbalanced ratio at the end of settling
  double crest_half;        // max downward displacement of the discs starting in the top 2R, half-way [m]
  double crest_settlement;  // the same at the end of the wait [m]
  double max_disp;          // max displacement of any disc [m]
  std::size_t contacts_0, formed;  // touching contacts at store_fb0; contacts at the end not among them
  double weak_share;        // share of the end contacts with F_b0 < 0.2 F^n
  double capacity_ratio;    // Σ|F^s| / Σ F^n tan φ over the end contacts
  // The energy balance of the wait (J/m, Model::set_energy_tracking): gravity's work −ΔPE, and the work the discs did
  // on the tangential contact forces, W_t = −ΔPE − (ΔKE + Δ normal and rolling strain + rolling-cap and local-damping
  // dissipation), from the start of the wait to half-way and to the end. W_t counts every tangential term the
  // effective-stress laws do not report one by one (the Iwan's sliders and stored energy, the shear cap's slip); a
  // passive tangential law keeps it ≥ 0 over any interval (up to the balance's integration error).
  double gravity_half, gravity_end, wt_half, wt_end;
};

// equilibrate_s > 0: after store_fb0(), settle again for this long with the Iwan shear active
// (drained) and local damping, then store F_b0 again (the stage stages.settle.iwan_equilibrium).
FlowRun heap(const LawParams& law, double wait_s, double equilibrate_s = 0.0, double* u_after_drained = nullptr,
             double wait_damping = 0.0) {
  Model m;
  packed(m, {{0, 0}, {7, 0}, {4.5, 1.6}, {2.5, 1.6}}, 3);  // slopes 1:1.56 (32.6°)
  m.add_wall({{-2, 0}, {9, 0}, 0, 0});
  m.set_default_law(law);
  m.set_default_rolling_friction(0.2);
  m.set_gravity({0, -9.81});
  m.set_local_damping(0.7);
  m.step(static_cast<long>(4.0 / m.dt()));
  FlowRun r{};
  r.settle_ratio = m.unbalanced_ratio();
  m.store_fb0();
  if (equilibrate_s > 0) {
    m.set_drained(true);
    m.step(static_cast<long>(equilibrate_s / m.dt()));
    if (u_after_drained) *u_after_drained = m.effective_stress_summary().max_contact_ratio;
    m.set_drained(false);
    m.store_fb0();
  }
  m.set_local_damping(wait_damping);
  m.fix_lowest_layer(0, 0.2);
  std::printf("dt %.6g s, dt_crit %.6g s, k_Iwan max %.4g N/m = %.3f K_n\n", m.dt(), m.critical_dt(), m.es_stiffness_max(), m.es_stiffness_max() / kKn);
  const auto c0 = m.contacts();
  r.contacts_0 = c0.size();
  m.set_energy_tracking(true);
  auto potential = [&] {
    double e = 0;
    for (std::size_t k = 0; k < m.size(); ++k) e += m.mass()[k] * m.gravity_scale()[k] * 9.81 * m.y()[k];
    return e;
  };
  const EnergyTerms e0 = m.energy();
  const double pe0 = potential();
  auto balance = [&](double& gravity, double& wt) {
    const EnergyTerms e = m.energy();
    gravity = pe0 - potential();
    wt = gravity - ((e.kinetic - e0.kinetic) + (e.contact_strain - e0.contact_strain) + e.rolling + e.local_damping +
                    e.slider + e.dashpot);
  };
  std::vector<double> x0(m.size()), y0(m.size());
  double ytop = -1e300;
  for (std::size_t k = 0; k < m.size(); ++k) {
    x0[m.id(k)] = m.x()[k];
    y0[m.id(k)] = m.y()[k];
    ytop = std::max(ytop, m.y()[k]);
  }
  auto crest = [&] {
    double c = 0;
    for (std::size_t k = 0; k < m.size(); ++k)
      if (y0[m.id(k)] > ytop - 0.2) c = std::max(c, y0[m.id(k)] - m.y()[k]);
    return c;
  };
  const long half = static_cast<long>(0.5 * wait_s / m.dt());
  m.step(half);
  r.crest_half = crest();
  balance(r.gravity_half, r.wt_half);
  m.step(half);
  balance(r.gravity_end, r.wt_end);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const int id = m.id(k);
    const double dx = m.x()[k] - x0[id], dy = m.y()[k] - y0[id];
    r.max_disp = std::max(r.max_disp, std::hypot(dx, dy));
    if (y0[id] > ytop - 0.2) r.crest_settlement = std::max(r.crest_settlement, -dy);
  }
  std::map<std::pair<int, int>, int> before;
  for (const auto& c : c0) before[{c.id_i, c.id_j}] = 1;
  const auto c1 = m.contacts();
  std::size_t weak = 0;
  double fs = 0, cap = 0;
  for (const auto& c : c1) {
    if (!before.count({c.id_i, c.id_j}) && !before.count({c.id_j, c.id_i})) ++r.formed;
    if (c.fn > 0 && c.fb0 < 0.2 * c.fn) ++weak;
    fs += std::fabs(c.ft);
    cap += std::max(c.fn, 0.0) * std::tan(kPhiDeg * M_PI / 180.0);
  }
  r.weak_share = c1.empty() ? 0 : static_cast<double>(weak) / c1.size();
  r.capacity_ratio = cap > 0 ? fs / cap : 0;
  return r;
}

void print(const char* what, const FlowRun& r) {
  std::printf("heap, %s: settled to %.2e; crest settlement %.4f m half-way, %.4f m after the wait, max |u| %.4f m; contacts %zu at "
              "F_b0, %zu formed later, share with F_b0 < 0.2 F^n %.3f, sum|F^s|/sum F^n tan(phi) %.3f; gravity's work %.4g J/m "
              "half-way, %.4g at the end; work on the tangential forces W_t %.4g J/m half-way, %.4g in the second half\n",
              what, r.settle_ratio, r.crest_half, r.crest_settlement, r.max_disp, r.contacts_0, r.formed, r.weak_share,
              r.capacity_ratio, r.gravity_half, r.gravity_end, r.wt_half, r.wt_end - r.wt_half);
}

}  // namespace

TEST_CASE("dry heap at rest after settling: linear stops, iwan_dry with contact_area = current creeps, initial flows",
          "[dem][iwan][flow]") {
  const double wait = 3.0;
  const auto lin = heap(LinearLaw::Params{kKn, kKn, std::tan(kPhiDeg * M_PI / 180.0), 0.0, 0.0}, wait);
  print("linear", lin);
  // the diagnosis of docs/effective-stress.md §8 was made with the paper's total form of eq. (5)
  const auto ini = heap(make_law("iwan_dry", kDry, {{"contact_area", "initial"}, {"shear_update", "total"}}), wait);
  print("iwan_dry, contact_area = initial", ini);
  const auto cur = heap(make_law("iwan_dry", kDry, {{"contact_area", "current"}, {"shear_update", "total"}}), wait);
  print("iwan_dry, contact_area = current", cur);

  // measured (seed 3, 186 discs): linear 1.8 mm / 1.8 mm; initial 0.43 m / 0.77 m (still flowing);
  // current 0.124 m / 0.145 m: a one-off adjustment of the softer Iwan contacts, then a creep of
  // 2.1 cm in the second half of the wait, 1/16 of the initial rule's. With the dt that ignored the
  // Iwan shear stiffness (1.29x this one) it was 0.107 / 0.110 m (at rest); at dt/2 0.095 / 0.135 m
  // (initial 0.40 / 1.22 m), at dt/4 0.071 / 0.114 m: the creep is real, the stop was not.
  CHECK(lin.crest_settlement < 0.01);
  CHECK(lin.crest_settlement - lin.crest_half < 0.002);
  CHECK(ini.crest_settlement > 0.4);  // the defect: the heap flows with the base at rest
  CHECK(ini.crest_settlement - ini.crest_half > 0.2);
  CHECK(cur.crest_settlement < 0.2);  // the fix: a one-off adjustment, then a slow creep
  CHECK(cur.crest_settlement - cur.crest_half < 0.1 * (ini.crest_settlement - ini.crest_half));
}

// The defaults (contact_area = current, shear_update = slip_area since session 15) after an Iwan equilibrium, and the
// incremental form kept as an option (docs/effective-stress.md §9, §10.15, §10.17). At the cases' damping (0.157) the
// heap stands. Undamped it is a heap at its limit with no damping at small strain (Masing's rule), in an equilibrium a
// disturbance can grow from: on the packing seeds 1-4 of this heap the undamped crest settlement after 3 s is 0.348 /
// 0.000 / 0.174 / 0.000 m on slip_area and 0.341 / 0.005 / 0.046 / 0.002 m on the incremental form (seed 3 is this
// test's), both seed 1s still moving. So how far it slumps is not a property of the law; what is, is where the energy
// comes from: the tangential contact forces must not return energy (W_t ≥ 0 over each half of the wait), the slump
// being paid by gravity. The tolerance is 1 % of gravity's work over the wait, the balance's resolution (the
// effective-stress laws' tangential work is the balance's residual; dem_energy_test closes it to 1 % of the energy in
// play). The paper's total form, which returns more work than it took when S varies (§9 item 1), is the negative
// control: after its slump, nearly at rest, its contacts return energy in the second half.
TEST_CASE("dry heap: the defaults (current area, slip_area eq. 5) after an Iwan equilibrium stand at the cases' damping, "
          "and undamped the tangential forces do not feed the motion",
          "[dem][iwan][flow]") {
  const double wait = 3.0;
  const auto none = std::map<std::string, std::string>{};
  const auto a = heap(make_law("iwan_dry", kDry, none), wait, 2.0);
  print("iwan_dry defaults, Iwan equilibrium, no damping in the wait", a);
  const auto b = heap(make_law("iwan_dry", kDry, none), wait, 2.0, nullptr, 0.157);
  print("iwan_dry defaults, Iwan equilibrium, local damping 0.157 in the wait", b);
  const auto i = heap(make_law("iwan_dry", kDry, {{"shear_update", "incremental"}}), wait, 2.0, nullptr, 0.157);
  print("iwan_dry, incremental eq. 5, Iwan equilibrium, local damping 0.157 in the wait", i);
  const auto t = heap(make_law("iwan_dry", kDry, {{"shear_update", "total"}}), wait, 2.0, nullptr, 0.157);
  print("iwan_dry, total eq. 5, Iwan equilibrium, local damping 0.157 in the wait", t);
  const auto tu = heap(make_law("iwan_dry", kDry, {{"shear_update", "total"}}), wait, 2.0);
  print("iwan_dry, total eq. 5, Iwan equilibrium, no damping in the wait", tu);
  // at the cases' damping (measured, seed 3): slip_area 0.0000 m, incremental 0.0000 m (0.030 m before §9.2's band)
  CHECK(b.crest_settlement < 0.05);
  CHECK(b.crest_settlement - b.crest_half < 0.002);
  CHECK(i.crest_settlement < 0.05);
  CHECK(i.crest_settlement - i.crest_half < 0.002);
  // undamped: the motion is gravity's work, the tangential forces take energy in each half
  const double tol = 0.01 * a.gravity_end;
  CHECK(a.gravity_end > 0.0);
  CHECK(a.wt_half >= -tol);
  CHECK(a.wt_end - a.wt_half >= -tol);
  // the negative control: the total form's contacts return energy in the second half (they can fail this check)
  CHECK(tu.wt_end - tu.wt_half < -0.01 * tu.gravity_end);
}

TEST_CASE("set_drained: iwan_sand builds no pore pressure while drained and is itself again after", "[dem][iwan][flow]") {
  std::map<std::string, double> sand = kDry;
  sand["K_Pa"] = 1e8;
  sand["alpha"] = 0.5;
  sand["beta"] = 0.5;
  sand["gamma_tv"] = 0.0;  // the paper's law: any slider work would build u
  double u_drained = -1;
  const auto r = heap(make_law("iwan_sand", sand, {{"contact_area", "current"}}), 1.0, 2.0, &u_drained);
  print("iwan_sand (gamma_tv = 0), contact_area = current, after the Iwan equilibrium", r);
  std::printf("largest contact u/sigma_ini at the end of the drained stage: %.3g\n", u_drained);
  CHECK(u_drained == 0.0);
  // and a model never drained steps bit-identically to one drained and restored before any step
  auto build = [&](bool toggle) {
    Model m;
    packed(m, {{0, 0}, {2, 0}, {2, 1}, {0, 1}}, 5);
    m.add_wall({{-1, 0}, {3, 0}, 0, 0});
    m.set_default_law(make_law("iwan_sand", sand, std::map<std::string, std::string>{}));
    m.set_gravity({0, -9.81});
    m.step(2000);
    m.store_fb0();
    if (toggle) {
      m.set_drained(true);
      CHECK(m.drained());
      m.set_drained(false);
    }
    CHECK_FALSE(m.drained());
    m.set_gravity({2.0, -9.81});  // shear it
    m.step(2000);
    std::vector<double> out(m.x());
    out.insert(out.end(), m.y().begin(), m.y().end());
    out.push_back(m.effective_stress_summary().max_contact_ratio);
    return out;
  };
  const auto a = build(false), b = build(true);
  REQUIRE(a.size() == b.size());
  std::size_t diff = 0;
  for (std::size_t k = 0; k < a.size(); ++k) diff += a[k] != b[k];
  std::printf("never drained vs drained and restored: %zu differing values of %zu (u/sigma_ini max %.3g)\n", diff, a.size(), a.back());
  CHECK(diff == 0);
  CHECK(a.back() > 0.0);  // the shear did build pore pressure
}
