// The cut element's consolidation to σ_v (SimpleShearSpec::cut_consolidation, docs/effective-stress.md §10.13) and the
// packing's placement (SimpleShearSpec::pack_placement). "undrained" (the default, as before) runs the servo that brings
// the cut column to σ_v with the sand's pore law on, so what the cut's rearrangement dissipates is already pore pressure
// when the cyclic test starts (and depends on α); "drained" runs it with u ≡ 0 and restarts the contacts from the drained
// forces (F_b0 stored again, zero energies), as a laboratory consolidates before the undrained test. Checks, on the
// damaged No.2 contacts of ground.toml at σ_ini, 12 m wide, seed 9 (its cut rearranges: 3.4 s of consolidation, U/σ_ini
// 0.19 undrained; most cuts do not: on slip_area, the default since session 15, seeds 1-16 consolidate in 0.30-0.34 s
// with U/σ_ini ≤ 2e-4 except seeds 9 and 15; seed 4, this test's on the incremental form (0.98 s, 0.089), holds on
// slip_area: 0.33 s, 1.7e-4; docs/effective-stress.md §10.17):
// undrained, U/σ_ini > 0.05 before the first cycle; drained, exactly 0, σ'v held within the consolidation tolerance;
// drained, the specimen before the first cycle is the same at α 0.25 and 0.5 (undrained it is not); the drained switch leaves
// an iwan_dry element bit for bit as it was; the prepared column's key is the old text for the
// random placement and another for the stratified one; bad values refused naming the key.
#include <catch2/catch.hpp>

#include <string>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"
#include "tests/iwan/specimen_refusal.hpp"
#include "io/specimen.hpp"
#include "verification/element/case_element.hpp"

using namespace ryudo;
using namespace ryudo::coupling;

namespace {
const std::string kCase = std::string(RYUDO_SOURCE_DIR) + "/cases/yodogawa_damaged/case.toml";

SimpleShearSpec no2_sand(std::uint64_t seed, double alpha = 0.25) {
  const auto em = io::read_element_material(kCase, "No2_sand");
  const auto lm = io::read_layer_material(kCase, "No2_sand", "box", "iwan_dry");
  // ground.toml's No2_sand entry (κ, K_n, μ_r, tan φ_max) with α 0.25
  const verification::element::CalibrationSet set = {
      {"contact_G_factor", 2.58902}, {"kn_N_per_m", 593e6}, {"rolling_friction", 0.2}, {"tan_phi_max", 0.476}};
  SimpleShearCase c = verification::element::case_cyclic_element(lm, em, "cut_consolidation_test", 12.0, set, alpha, 2.0, 1);
  c.spec.seed = seed;
  return c.spec;
}
}  // namespace

TEST_CASE("a drained consolidation of the cut element starts the undrained test at u = 0") {
  SimpleShearSpec s = no2_sand(9);
  const Specimen U = build_specimen(s);
  INFO("undrained: U/sigma_ini " << U.ratio() << " after " << U.consolidation_s << " s");
  CHECK(U.ratio() > 0.05);
  s.cut_consolidation = "drained";
  const Specimen D = build_specimen(s);
  INFO("drained: U/sigma_ini " << D.ratio() << " after " << D.consolidation_s << " s, sigma_v " << D.sigma_v_now());
  CHECK(D.ratio() == 0.0);
  CHECK(D.sigma_v_now() == Approx(s.sigma_v).epsilon(s.consolidation_tolerance));
  CHECK(D.discs == U.discs);  // the same column, cut at the same place
}

TEST_CASE("drained, the element before the first cycle does not depend on alpha; undrained it does") {
  auto same_state = [](const Specimen& A, const Specimen& B) {
    if (A.model.size() != B.model.size()) return false;
    for (std::size_t k = 0; k < A.model.size(); ++k)
      if (A.model.x()[k] != B.model.x()[k] || A.model.y()[k] != B.model.y()[k]) return false;
    return A.consolidation_s == B.consolidation_s;
  };
  SimpleShearSpec a = no2_sand(9, 0.25), b = no2_sand(9, 0.5);
  CHECK_FALSE(same_state(build_specimen(a), build_specimen(b)));  // the cut's rearrangement builds α-dependent pore pressure
  a.cut_consolidation = b.cut_consolidation = "drained";
  CHECK(same_state(build_specimen(a), build_specimen(b)));
}

TEST_CASE("the drained switch leaves a dry element as it was") {
  SimpleShearSpec s = no2_sand(4);
  s.law = "iwan_dry";
  const Specimen A = build_specimen(s);
  s.cut_consolidation = "drained";
  const Specimen B = build_specimen(s);
  REQUIRE(A.model.size() == B.model.size());
  bool same = true;
  for (std::size_t k = 0; k < A.model.size(); ++k)
    same = same && A.model.x()[k] == B.model.x()[k] && A.model.y()[k] == B.model.y()[k];
  CHECK(same);
  CHECK(A.consolidation_s == B.consolidation_s);
}

TEST_CASE("the prepared column's key: the old text for the random placement, another for the stratified one") {
  SimpleShearSpec s = no2_sand(1);
  const std::string k_random = prepared_column_key(s, "b");
  CHECK(k_random.find("pack_placement") == std::string::npos);
  s.pack_placement = "stratified";
  CHECK(prepared_column_key(s, "b") != k_random);
  s.pack_placement = "random";
  s.cut_consolidation = "drained";  // after the cut: not the column's
  CHECK(prepared_column_key(s, "b") == k_random);
}

TEST_CASE("bad cut_consolidation and pack_placement values are refused naming the key") {
  SimpleShearSpec s = no2_sand(1);
  s.cut_consolidation = "partly";
  CHECK(ryudo::test::specimen_refused(s, "specimen.cut_consolidation"));
  s = no2_sand(1);
  s.pack_placement = "grid";
  CHECK(ryudo::test::specimen_refused(s, "specimen.pack_placement"));
}
