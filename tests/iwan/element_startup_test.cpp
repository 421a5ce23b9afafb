// The cut element's start-up (docs/effective-stress.md §10.13, §10.16): the first quarter cycle of the stress-controlled test at a
// tiny load, CSR 0.02 (τ_d 3 % of τ_max), on the damaged No.2 contacts at σ_ini, 24 m, packing seed 4, the cut consolidated
// drained (calibrate --case's α stage). Measured: U/σ_ini at the first reversal and the platen's work ∫τ dγ over the first
// quarter.
// - With the static stage at the schema's 30° (the contacts of session 12's entry without its static friction): at α 0.05 the
//   load's own work makes a little pore pressure (checked: U/σ_ini < 0.01, work > 0); at α 0.25 the pore pressure runs away
//   while the specimen does work on the platen (U/σ_ini 0.31, −1.45 J/m³ when this test was written): the settled contacts
//   start up to 0.73 τ_max up their Iwan skeleton, the few that pass γ_tv first lower F^s = S r T, their neighbours slip, and
//   the specimen collapses under σ_v (§10.16). That case is tagged [!shouldfail]: it states a quiet first quarter (U/σ_ini
//   < 0.05, positive work) and is expected to fail while the law starts every contact on its first-loading branch.
// - On ground.toml's No2_sand entry (its static friction 18°: T_0 ≤ 0.5 τ_max at the switch, §10.16) the same α 0.25 starts
//   quietly, and strain-controlled cycles below the volumetric threshold strain (γ_a 3e-5 < γ_tv 1e-4) build no pore pressure.
#include <catch2/catch.hpp>

#include <string>

#include "coupling/simple_shear.hpp"
#include "io/ground.hpp"
#include "io/specimen.hpp"
#include "verification/element/case_element.hpp"

using namespace ryudo;
using namespace ryudo::coupling;

namespace {
const std::string kCase = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";

struct FirstQuarter {
  double ru = 0, work = 0, gamma = 0;
  bool reached = false;
};

// the contacts of session 12's entry, the static stage at the schema's 30° (the case's friction_deg default)
const verification::element::CalibrationSet kSet30 = {
    {"contact_G_factor", 2.58902}, {"kn_N_per_m", 593e6}, {"rolling_friction", 0.2}, {"tan_phi_max", 0.476}};

// ground.toml's No2_sand entry at R̄ 0.3 m
const io::GroundCalibration& entry() {
  static const auto g = io::read_ground(std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/ground.toml");
  for (const auto& e : g.entries)
    if (e.material == "No2_sand" && e.radius == 0.3) return e;
  FAIL("ground.toml has no No2_sand entry at 0.3 m");
  return g.entries.front();
}
// its set (without alpha: α is the test's)
verification::element::CalibrationSet entry_set() {
  verification::element::CalibrationSet set;
  for (const auto& v : entry().set)
    if (v.key != "alpha") set.emplace_back(v.key, v.value);
  return set;
}
// the tangential form the entry holds for (its condition; calibrate --case --shear-update), empty: the case's
std::string entry_form() {
  for (const auto& cd : entry().conditions)
    if (cd.key == "shear_update" && cd.str) return *cd.str;
  return "";
}

SimpleShearCase startup_case(double alpha, const verification::element::CalibrationSet& set, const std::string& form = "") {
  const auto em = io::read_element_material(kCase, "No2_sand");
  auto lm = io::read_layer_material(kCase, "No2_sand", "box", "iwan_dry");
  if (!form.empty()) lm.shear_update = form;
  SimpleShearCase c = verification::element::case_cyclic_element(lm, em, "element_startup_test", 24.0, set, alpha, 2.0, 1);
  c.spec.seed = 4;
  c.spec.cut_consolidation = "drained";
  return c;
}

FirstQuarter first_quarter(double alpha, const verification::element::CalibrationSet& set, const std::string& form = "") {
  SimpleShearCase c = startup_case(alpha, set, form);
  Specimen S = build_specimen(c.spec);
  const CyclicResult r = run_cyclic(S, 0.02, 2.0, 1, 20);
  FirstQuarter q;
  for (std::size_t k = 1; k < r.samples.size(); ++k) {
    const auto &a = r.samples[k - 1], &b = r.samples[k];
    if (b.half_cycle > 0) break;
    q.work += 0.5 * (a.tau + b.tau) * (b.gamma - a.gamma);
    q.gamma = b.gamma;
  }
  q.reached = !r.reversals.empty();
  if (q.reached) q.ru = r.reversals.front().ru;
  return q;
}
}  // namespace

TEST_CASE("element start-up at CSR 0.02, alpha 0.05, static stage 30 deg: quiet") {
  const FirstQuarter q = first_quarter(0.05, kSet30);
  INFO("alpha 0.05: U/sigma_ini " << q.ru << " at the first reversal, platen work " << q.work << " J/m3 to gamma " << q.gamma);
  REQUIRE(q.reached);
  CHECK(q.ru < 0.01);
  CHECK(q.work > 0.0);
}

TEST_CASE("element start-up at CSR 0.02, alpha 0.25, static stage 30 deg: quiet (fails today)",
          "[!shouldfail]") {
  const FirstQuarter q = first_quarter(0.25, kSet30);
  INFO("alpha 0.25: U/sigma_ini " << q.ru << " at the first reversal, platen work " << q.work << " J/m3 to gamma " << q.gamma);
  REQUIRE(q.reached);
  CHECK(q.ru < 0.05);
  CHECK(q.work > 0.0);
}

TEST_CASE("element start-up at CSR 0.02, alpha 0.25, on ground.toml's No2_sand entry: quiet") {
  const auto set = entry_set();
  const FirstQuarter q = first_quarter(0.25, set, entry_form());
  INFO("alpha 0.25 on the entry: U/sigma_ini " << q.ru << " at the first reversal, platen work " << q.work << " J/m3 to gamma "
                                                << q.gamma);
  REQUIRE(q.reached);
  CHECK(q.ru < 0.05);
  CHECK(q.work > 0.0);
}

TEST_CASE("strain cycles below gamma_tv on ground.toml's No2_sand entry build no pore pressure (alpha 0.25)") {
  // γ_a 3e-5 (the volumetric threshold strain is 1e-4: Dobry et al. 1982), 3 cycles at 2 Hz, the same specimen
  SimpleShearCase c = startup_case(0.25, entry_set(), entry_form());
  Specimen S = build_specimen(c.spec);
  run_small_cycles(S, 3e-5, 3, 2.0);
  INFO("U/sigma_ini after 3 cycles at 3e-5: " << S.ratio());
  CHECK(S.ratio() < 0.01);
}
