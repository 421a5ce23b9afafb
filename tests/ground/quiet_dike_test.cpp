// A quiet start on a dike section (issue #20 item 4): tests/ground/quiet_dike.toml (347 discs: a 2 m embankment of
// the reduced Yodo-gawa section's No.1 on 4 m of its submerged No.2 sand, the case's contacts), settled as the dike
// cases, held under the drained Iwan shear to stages.settle.iwan_tolerance = 1e-6, then shaken for 5 s by a zero
// motion (docs/effective-stress.md §10.2).
// At rest for 5 s: rms speed of the free discs sqrt(2 KE/M) < 1e-5 m/s, mean U/σ_ini < 1e-3, largest contact
// u/σ_ini < 1e-2, crest settlement < 1 mm. Measured (seed 1, the default shear_update = slip_area since session 15; hold
// 3.68 s to 9.1e-7): 9.5e-7 m/s, 0, 0, 3.8e-7 m (the incremental form: 5.40 s, 1.2e-6 m/s, 0, 0, 5.0e-7 m; second case).
// Before store_fb0() kept the
// static force F^s_0 of a contact past the 0.99 τ_max clamp of the Iwan inverse (it stored A_c 0.99 τ_max, an
// unbalance the hold had not seen) the section moved at 6.9e-5 m/s rms (kinetic energy 3.9e-4 J/m): this check
// failed; on the reduced dike (seed 3) the same restart started the run-away to U/σ_ini 0.16.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "coupling/pipeline.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

namespace {
// The quiet dike shaken 5 s by a zero motion, with `sets` on the case; the checks of the quiet start.
void quiet_dike(const std::vector<std::string>& sets, const std::string& out, const char* what) {
  const auto file = test::source("tests/ground/quiet_dike.toml");
  const auto cs = io::CaseFile::load(file, sets);
  coupling::RunOptions o;
  o.out_root = out;
  o.threads = 1;
  double ke_max = 0, ru_max = 0, ru_contact_max = 0, base_v = 0, mass = 0;
  long n = 0;
  o.test_shake_hook = [&](dem::Model& m) {
    if (n == 0)
      for (std::size_t q = 0; q < m.size(); ++q)
        if (!(m.flags()[q] & dem::kFixed)) mass += m.mass()[q];
    ke_max = std::max(ke_max, m.kinetic_energy());
    if (n++ % 50 == 0) {
      const auto es = m.effective_stress_summary();
      ru_max = std::max(ru_max, es.mean_ratio);
      ru_contact_max = std::max(ru_contact_max, es.max_contact_ratio);
    }
    base_v = std::max(base_v, std::fabs(m.wall_group_velocity(0).x));
  };
  REQUIRE(coupling::run_case(cs, o) == 0);
  const auto dir = std::filesystem::path(o.out_root) / "quiet_dike";
  const std::string sum = test::slurp(dir / "summary.json");
  INFO(sum);
  const double hold = test::json_key(sum, "iwan_equilibrium_unbalanced_ratio");
  const double crest = test::json_key(sum, "crest_settlement_m");
  const double v_rms = std::sqrt(2.0 * ke_max / mass);
  std::printf("quiet dike%s: hold ended at unbalanced ratio %.3g; %ld shake steps, largest kinetic energy %.3g J/m (rms "
              "speed %.3g m/s), largest mean U/sigma_ini %.4g, largest contact u/sigma_ini %.4g, crest settlement %.3g m\n",
              what, hold, n, ke_max, v_rms, ru_max, ru_contact_max, crest);
  CHECK(base_v == 0.0);
  CHECK(hold <= 1e-6);
  CHECK(v_rms < 1e-5);
  CHECK(ru_max < 1e-3);
  CHECK(ru_contact_max < 1e-2);
  CHECK(std::fabs(crest) < 1e-3);
}
}  // namespace

TEST_CASE("a settled dike section shaken by a zero motion stays at rest and builds no pore pressure (quiet start)") {
  quiet_dike({"outputs.vtu_interval_s=100"}, "test_out/ground_quiet_dike", "");
}

namespace {
// The message a run of `cs` into `out` (one thread) is refused with; empty when it runs to its end.
std::string refusal(const io::CaseFile& cs, const std::string& out) {
  coupling::RunOptions o;
  o.out_root = out;
  o.threads = 1;
  try {
    coupling::run_case(cs, o);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}
}  // namespace

// The other forms of eq. (5) on the same section (docs/effective-stress.md §9.3, §10.15, §10.17): the incremental form,
// the default until session 15, starts as quietly (measured: hold 5.40 s to 9.7e-7, crest 5.0e-7 m, U 0); `potential`,
// conservative but with an elastic energy that is not convex at most mobilised contacts, never finds the hold's rest
// (ratio 0.039 after 30 s, discs at 1 cm/s).
TEST_CASE("the quiet start with shear_update = incremental; potential's hold is refused", "[shear_area]") {
  quiet_dike({"outputs.vtu_interval_s=100", "materials.No1_embankment.shear_update=incremental",
              "materials.No2_sand.shear_update=incremental"},
             "test_out/ground_quiet_dike_incremental", " (incremental)");
  const auto cs = io::CaseFile::load(test::source("tests/ground/quiet_dike.toml"),
                                     {"outputs.vtu_interval_s=100", "materials.No1_embankment.shear_update=potential",
                                      "materials.No2_sand.shear_update=potential", "stages.shake.duration_s=0.05"});
  const std::string what = refusal(cs, "test_out/ground_quiet_dike_potential");
  std::printf("quiet dike (potential): %s\n", what.c_str());
  CHECK(what.find("stages.settle.iwan_equilibrium") != std::string::npos);
}

// The rest test of the Iwan hold (stages.settle.iwan_rest_speed_m_per_s; docs/effective-stress.md §10.2): the hold's
// mean unbalanced ratio (1e-6) leaves a disc of this section moving at 1.4e-6 m/s (seed 1, slip_area; 4.8e-8 m/s after
// the rest test); held on drained at the
// shake's damping until no free disc moves faster than 1e-6 m/s for 1 s, the shake starts with every free disc below
// that speed. A rest speed the section cannot reach within the hold's time cap is refused, naming where the fastest
// disc is.
namespace {
double first_step_speed(const std::vector<std::string>& sets, const std::string& out) {
  const auto cs = io::CaseFile::load(test::source("tests/ground/quiet_dike.toml"), sets);
  coupling::RunOptions o;
  o.out_root = out;
  o.threads = 1;
  double v0 = -1;
  o.test_shake_hook = [&](dem::Model& m) {
    if (v0 >= 0) return;
    double v2 = 0;
    for (std::size_t q = 0; q < m.size(); ++q)
      if (!(m.flags()[q] & dem::kFixed)) v2 = std::max(v2, m.vx()[q] * m.vx()[q] + m.vy()[q] * m.vy()[q]);
    v0 = std::sqrt(v2);
  };
  REQUIRE(coupling::run_case(cs, o) == 0);
  return v0;
}
}  // namespace

TEST_CASE("the rest test holds the dike section until no free disc moves, and refuses one that does not come to rest") {
  const std::vector<std::string> base{"outputs.vtu_interval_s=100", "stages.shake.duration_s=0.05"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> v = base;
    v.insert(v.end(), extra.begin(), extra.end());
    return v;
  };
  const double v_ratio = first_step_speed(base, "test_out/ground_quiet_dike_rest0");
  const double v_rest = first_step_speed(
      with({"stages.settle.iwan_rest_speed_m_per_s=1e-6", "stages.settle.iwan_rest_time_s=1"}), "test_out/ground_quiet_dike_rest1");
  std::printf("quiet dike: largest free-disc speed at the shake's first step %.3g m/s after the ratio test alone, %.3g m/s "
              "with the rest test (1e-6 m/s for 1 s)\n",
              v_ratio, v_rest);
  CHECK(v_ratio > 1e-6);  // the premise: the ratio test alone leaves a disc moving faster than the rest speed
  CHECK(v_rest <= 1e-6 * 1.01);
  const std::string log = test::slurp(std::filesystem::path("test_out/ground_quiet_dike_rest1") / "quiet_dike" / "run.log");
  CHECK(log.find("Iwan hold at rest") != std::string::npos);
  // a rest speed no packing reaches, within a cap of 25 s (the ratio test ends at 3.68 s): refused, naming the fastest disc
  const auto cs = io::CaseFile::load(
      test::source("tests/ground/quiet_dike.toml"),
      with({"stages.settle.iwan_rest_speed_m_per_s=1e-12", "stages.settle.iwan_t_max_s=25"}));
  const std::string what = refusal(cs, "test_out/ground_quiet_dike_rest2");
  INFO(what);
  CHECK(what.find("the section is not at rest") != std::string::npos);
  CHECK(what.find("stages.settle.iwan_equilibrium") != std::string::npos);
  CHECK((what.find("No1_embankment at x") != std::string::npos || what.find("No2_sand at x") != std::string::npos));
}
