// The cut element's start-up (docs/effective-stress.md §10.13): the first quarter cycle of the stress-controlled test at a
// tiny load, CSR 0.02 (τ_d 3 % of τ_max), on the damaged No.2 contacts of ground.toml at σ_ini, 24 m, packing seed 4, the cut
// consolidated drained (calibrate --case's α stage). Measured: U/σ_ini at the first reversal and the platen's work ∫τ dγ over
// the first quarter. At α 0.05 the load's own work makes a little pore pressure (checked: U/σ_ini < 0.01, work > 0). At α 0.25
// the pore pressure runs away while the specimen does work on the platen (U/σ_ini 0.31, −1.45 J/m³ when this test was written):
// stored energy of the prepared state counted by eq. (9), #20 item 4's start-up in the element. That case is tagged
// [!shouldfail] — it states what the law should do (a quiet first quarter: U/σ_ini < 0.05, positive work) and is expected to
// fail until the law's start-up is fixed; when it passes, Catch reports it and the tag goes.
#include <catch2/catch.hpp>

#include <string>

#include "coupling/simple_shear.hpp"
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

FirstQuarter first_quarter(double alpha) {
  const auto em = io::read_element_material(kCase, "No2_sand");
  const auto lm = io::read_layer_material(kCase, "No2_sand", "box", "iwan_dry");
  const verification::element::CalibrationSet set = {
      {"contact_G_factor", 2.58902}, {"kn_N_per_m", 593e6}, {"rolling_friction", 0.2}, {"tan_phi_max", 0.476}};
  SimpleShearCase c = verification::element::case_cyclic_element(lm, em, "element_startup_test", 24.0, set, alpha, 2.0, 1);
  c.spec.seed = 4;
  c.spec.cut_consolidation = "drained";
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

TEST_CASE("element start-up at CSR 0.02, alpha 0.05: quiet") {
  const FirstQuarter q = first_quarter(0.05);
  INFO("alpha 0.05: U/sigma_ini " << q.ru << " at the first reversal, platen work " << q.work << " J/m3 to gamma " << q.gamma);
  REQUIRE(q.reached);
  CHECK(q.ru < 0.01);
  CHECK(q.work > 0.0);
}

TEST_CASE("element start-up at CSR 0.02, alpha 0.25: quiet (fails today)",
          "[!shouldfail]") {
  const FirstQuarter q = first_quarter(0.25);
  INFO("alpha 0.25: U/sigma_ini " << q.ru << " at the first reversal, platen work " << q.work << " J/m3 to gamma " << q.gamma);
  REQUIRE(q.reached);
  CHECK(q.ru < 0.05);
  CHECK(q.work > 0.0);
}
