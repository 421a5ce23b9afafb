// A quiet start (issue #20 item 4): a settled section whose base does not move builds no pore pressure
// and stays at rest through the shake stage. The small column of tests/ground/quiet_column.toml (212
// discs of the Yodo-gawa damaged No.2 sand with the case's contacts, settled to the dike cases' 1e-3, the
// Iwan equilibrium to stages.settle.iwan_tolerance = 1e-6) is shaken for 5 s by a zero motion; every step the
// kinetic energy of the model, every 50 steps the mean U/σ_ini over the effective-stress discs
// (docs/effective-stress.md §10.2). It fails with the old order at the end of the Iwan equilibrium (set_drained(false)
// before store_fb0) at any tolerance, and with the new order at the settle's 1e-3.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>

#include "coupling/pipeline.hpp"
#include "dem/model.hpp"
#include "io/case.hpp"
#include "tests/reliability/resume_util.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("a settled column shaken by a zero motion stays at rest and builds no pore pressure (quiet start)") {
  const auto file = test::source("tests/ground/quiet_column.toml");
  const auto cs = io::CaseFile::load(file, {"outputs.vtu_interval_s=100"});
  coupling::RunOptions o;
  o.out_root = "test_out/ground_quiet";
  o.threads = 1;
  double ke0 = -1, ke_max = 0, t_max = 0, ru_max = 0, ru_contact_max = 0, base_v = 0, mass = 0;
  long n = 0;
  o.test_shake_hook = [&](dem::Model& m) {
    const double ke = m.kinetic_energy();
    if (ke0 < 0) {
      ke0 = ke;
      for (std::size_t q = 0; q < m.size(); ++q)
        if (!(m.flags()[q] & dem::kFixed)) mass += m.mass()[q];
    }
    if (ke > ke_max) {
      ke_max = ke;
      t_max = m.time();
    }
    if (n++ % 50 == 0) {
      const auto es = m.effective_stress_summary();
      ru_max = std::max(ru_max, es.mean_ratio);
      ru_contact_max = std::max(ru_contact_max, es.max_contact_ratio);
    }
    base_v = std::max(base_v, std::fabs(m.wall_group_velocity(0).x));
  };
  REQUIRE(coupling::run_case(cs, o) == 0);
  // at rest: the root-mean-square speed of the free discs sqrt(2 KE/M) stays below 1e-5 m/s (a disc
  // moving at it for the whole 5 s travels 5e-5 m, 1.7e-4 R̄: well inside the strain threshold γ_tv)
  const double v_rms = std::sqrt(2.0 * ke_max / mass);
  std::printf("quiet start: %ld shake steps; kinetic energy at the first step %.3g J/m, largest %.3g J/m (t = %.3f s; "
              "rms speed %.3g m/s over %.4g kg/m of free discs); largest mean U/sigma_ini %.4g, largest contact "
              "u/sigma_ini %.4g; |base velocity| <= %.3g m/s\n",
              n, ke0, ke_max, t_max, v_rms, mass, ru_max, ru_contact_max, base_v);
  CHECK(base_v == 0.0);
  CHECK(v_rms < 1e-5);
  // no pore pressure: the mean ratio stays below 1e-3 (the symptom: 0.22 within 0.2 s)
  CHECK(ru_max < 1e-3);
  CHECK(ru_contact_max < 1e-2);

  // history.csv's settle row reports the settled state: after the Iwan hold, the hold's unbalanced ratio (the summary's
  // iwan_equilibrium_unbalanced_ratio, 1e-6 or below here), not the static settle's (settle_unbalanced_ratio, 1e-3)
  const std::string dir = "test_out/ground_quiet/quiet_column";
  const auto sum = test::summary(dir + "/summary.json");
  REQUIRE(sum.count("iwan_equilibrium_unbalanced_ratio"));
  const double hold_ratio = std::stod(sum.at("iwan_equilibrium_unbalanced_ratio"));
  const double settle_ratio = std::stod(sum.at("settle_unbalanced_ratio"));
  std::istringstream hist(read_file(dir + "/history.csv"));
  std::string line, settle_row;
  while (std::getline(hist, line))
    if (line.find(",settle,") != std::string::npos) settle_row = line;
  REQUIRE(!settle_row.empty());
  std::istringstream row(settle_row);
  std::string field;
  for (int k = 0; k < 4; ++k) std::getline(row, field, ',');
  const double row_ratio = std::stod(field);
  std::printf("settle row: unbalanced ratio %.6g; summary: hold %.6g, static settle %.6g\n", row_ratio, hold_ratio,
              settle_ratio);
  CHECK(hold_ratio < settle_ratio);
  CHECK(std::fabs(row_ratio - hold_ratio) <= 1e-5 * hold_ratio);
}
