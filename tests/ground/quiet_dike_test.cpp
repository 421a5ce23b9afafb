// A quiet start on a dike section (issue #20 item 4): tests/ground/quiet_dike.toml (347 discs: a 2 m embankment of
// the reduced Yodo-gawa section's No.1 on 4 m of its submerged No.2 sand, the case's contacts), settled as the dike
// cases, held under the drained Iwan shear to stages.settle.iwan_tolerance = 1e-6, then shaken for 5 s by a zero
// motion (docs/effective-stress.md §10.2).
// At rest for 5 s: rms speed of the free discs sqrt(2 KE/M) < 1e-5 m/s, mean U/σ_ini < 1e-3, largest contact
// u/σ_ini < 1e-2, crest settlement < 1 mm. Measured (seed 1): 2.9e-6 m/s, 0, 0, 8.6e-8 m. Before store_fb0() kept the
// static force F^s_0 of a contact past the 0.99 τ_max clamp of the Iwan inverse (it stored A_c 0.99 τ_max, an
// unbalance the hold had not seen) the section moved at 6.9e-5 m/s rms (kinetic energy 3.9e-4 J/m): this check
// failed; on the reduced dike (seed 3) the same restart started the run-away to U/σ_ini 0.16.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "coupling/pipeline.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("a settled dike section shaken by a zero motion stays at rest and builds no pore pressure (quiet start)") {
  const auto file = test::source("tests/ground/quiet_dike.toml");
  const auto cs = io::CaseFile::load(file, {"outputs.vtu_interval_s=100"});
  coupling::RunOptions o;
  o.out_root = "test_out/ground_quiet_dike";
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
  std::printf("quiet dike: hold ended at unbalanced ratio %.3g; %ld shake steps, largest kinetic energy %.3g J/m (rms "
              "speed %.3g m/s), largest mean U/sigma_ini %.4g, largest contact u/sigma_ini %.4g, crest settlement %.3g m\n",
              hold, n, ke_max, v_rms, ru_max, ru_contact_max, crest);
  CHECK(base_v == 0.0);
  CHECK(hold <= 1e-6);
  CHECK(v_rms < 1e-5);
  CHECK(ru_max < 1e-3);
  CHECK(ru_contact_max < 1e-2);
  CHECK(std::fabs(crest) < 1e-3);
}
