// The element specimen cut from a settled column (SimpleShearSpec::preparation = "column", docs/effective-stress.md
// §10.8): a periodic column of the packing settles under its buoyant weight as a case's ground does, its lowest
// `height` becomes the specimen, the discs above and its top layer follow the platen, and the servo brings σ'v at
// mid-height to σ_v. Checks: σ'v at mid-height is held; the specimen carries its own weight (overburden_mid); the
// small-strain cycles hold σ'v; bad input is refused naming the key. The column's G against the servo-consolidated
// specimen's at the same σ_v is printed, not checked: the 1.9× this test once required was measured while the servo
// counted the platen's own weight (the column stood at ≈ 2 σ_v; 6c2be5a); at the right stress one seed gives 1.14×
// (17.5 vs 15.3 MPa), within the element's seed scatter of G (sd 12–16 %, docs/effective-stress.md §10.10), so no
// bound on that ratio is supported by one seed. The contacts' own σ'v at mid-height is column_stress_test's check.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"
#include "tests/iwan/specimen_refusal.hpp"

using namespace ryudo;
using namespace ryudo::coupling;

namespace {
SimpleShearSpec no2(double sigma_v, const std::string& prep) {
  SimpleShearSpec s;
  s.source = "column_specimen_test";
  s.width = 12.0;
  s.height = prep == "column" ? 6.0 : 12.0;
  s.periodic = true;
  s.radius = 0.3;
  s.porosity = 0.16;
  s.unit_weight = 19000;
  s.sigma_v = sigma_v;
  s.law = "iwan_dry";
  s.rolling_friction = 0.2;
  s.pack_mean_overlap = 2e-4;
  s.pack_max_overlap = 5e-3;
  s.max_consolidation_s = 60;
  s.preparation = prep;
  s.pack_tolerance = prep == "column" ? 0.005 : 0.003;
  s.material.kn = 593e6;
  s.material.friction_deg = 30.0;
  s.material.G = 58.83e6;
  s.material.tau_max = 87.1e3;
  s.material.sigma_ini = 134.1e3;
  return s;
}
}  // namespace

TEST_CASE("a specimen cut from a settled column holds sigma'v at mid-height through small cycles") {
  const double sv = 49.63e3;
  Specimen C = build_specimen(no2(sv, "column"));
  const double gp = 19000.0 - 9810.0;
  const double H = C.y_platen0 - C.y_base;
  CHECK(C.sigma_v_now() == Approx(sv).epsilon(5e-3));
  CHECK(C.column_height > 8.0);  // 6 m + (σ_v − γ' 3 m)/γ'
  CHECK(C.platen.size() > 30);   // the discs above the cut ride with the platen
  CHECK(C.overburden_mid > 0.6 * gp * 0.5 * H);
  CHECK(C.overburden_mid < 1.1 * gp * 0.5 * H);
  CHECK(C.body_force == Approx(9.81 * (19000.0 / 9.81 - 1000.0) / (19000.0 / 9.81)));
  const auto rc = run_small_cycles(C, 2e-5, 1, 0.5);
  const auto rs = [&] {
    Specimen S = build_specimen(no2(sv, "servo"));
    return run_small_cycles(S, 2e-5, 1, 0.5);
  }();
  INFO("column G " << rc.G_secant_Pa << " Pa, servo G " << rs.G_secant_Pa << " Pa");
  CHECK(rc.sigma_v_mean_Pa == Approx(sv).epsilon(0.02));
  CHECK(rc.G_secant_Pa > 0);
  CHECK(rs.G_secant_Pa > 0);
}

TEST_CASE("the column preparation refuses what it cannot build, naming the key") {
  auto s = no2(49.63e3, "column");
  s.preparation = "settle";
  CHECK(ryudo::test::specimen_refused(s, "specimen.preparation"));
  s = no2(49.63e3, "column");
  s.periodic = false;
  CHECK(ryudo::test::specimen_refused(s, "specimen.periodic_x"));
  s = no2(5e3, "column");  // below the 6 m specimen's own weight at mid-height
  CHECK(ryudo::test::specimen_refused(s, "specimen.sigma_v_Pa"));
  s = no2(49.63e3, "column");
  s.consolidation_gravity = 2.0;
  CHECK(ryudo::test::specimen_refused(s, "specimen.consolidation_gravity_m_per_s2"));
}
