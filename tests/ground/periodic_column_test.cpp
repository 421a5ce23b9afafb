// geometry.periodic_x (issue #20 item 6, docs/effective-stress.md §10.5): the small column of
// tests/ground/quiet_column.toml periodic in x. The model has no side walls and wraps in x, and a zero motion
// leaves it at rest (the quiet start holds without walls too: rms speed < 1e-5 m/s over 2 s). The run also sets
// run.rolling_cap_rule = total (the same as the default effective while u = 0) and checks that the model got it. Its settled σ'_v
// in 1.5 m bands over the period against the discs' own buoyant weight above each band's middle is printed, not
// checked: on this 212-disc column the Love–Weber band reads −12.5 % / +1.8 % periodic and −12.2 % / +1.7 % with
// the rigid walls (the band measure's scatter on a thin column, not the seam). A gmsh case with the key is
// refused, naming the file and the key.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include "coupling/pipeline.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"
#include "io/case.hpp"
#include "tests/test_util.hpp"

using namespace ryudo;

TEST_CASE("a periodic column: no side walls, its weight on the base, at rest under a zero motion") {
  const auto file = test::source("tests/ground/quiet_column.toml");
  const auto cs = io::CaseFile::load(file, {"outputs.vtu_interval_s=100", "geometry.periodic_x=true", "stages.shake.duration_s=2.0",
                                                "run.rolling_cap_rule=total", "run.rolling_stiffness=static_kt"});
  coupling::RunOptions o;
  o.out_root = "test_out/ground_periodic";
  o.threads = 1;
  bool first = true;
  double ke_max = 0, mass = 0, worst = 0;
  int bands = 0;
  o.test_shake_hook = [&](dem::Model& m) {
    if (first) {
      first = false;
      CHECK(m.periodic_x());
      CHECK(m.periodic_length() == 12.0);
      CHECK(m.wall_count() == 1);  // the base only
      CHECK(m.rolling_cap_rule() == dem::Model::RollingCapRule::total);  // run.rolling_cap_rule (u = 0 at rest: as effective)
      double ytop = -1e300, ybot = 1e300, R = 0;
      for (std::size_t s = 0; s < m.size(); ++s) {
        ytop = std::max(ytop, m.y()[s] + m.radius()[s]);
        ybot = std::min(ybot, m.y()[s] - m.radius()[s]);
        R += m.radius()[s] / m.size();
        if (!(m.flags()[s] & dem::kFixed)) mass += m.mass()[s];
      }
      std::size_t cc = 0;
      for (const auto& c : m.contacts())
        if (c.id_j >= 0) ++cc;
      std::printf("periodic column: %zu discs, %zu disc-disc contacts (2 C/N = %.2f)\n", m.size(), cc, 2.0 * cc / m.size());
      for (const auto& b : dem::stress_profile(m, 1.5, 0.0, 12.0, ybot, ytop)) {
        if (ytop - b.y_mid < 1.5 || b.y_mid < ybot + 1.0) continue;  // as verify ground: away from the surface and the base layer
        double w = 0;
        for (std::size_t s = 0; s < m.size(); ++s)
          if (m.y()[s] > b.y_mid) w += m.mass()[s] * m.gravity_scale()[s] * 9.81;
        w /= 12.0;
        std::printf("periodic column: band at y %.2f m: sigma'_v %.5g Pa, buoyant weight above %.5g Pa (%+.2f %%), K0 %.3f\n", b.y_mid,
                    b.syy, w, 100 * (b.syy / w - 1), b.k0);
        worst = std::max(worst, std::fabs(b.syy / w - 1));
        ++bands;
      }
    }
    ke_max = std::max(ke_max, m.kinetic_energy());
  };
  REQUIRE(coupling::run_case(cs, o) == 0);
  const double v_rms = std::sqrt(2.0 * ke_max / mass);
  std::printf("periodic column: %d bands, worst sigma'_v error %.2f %%; largest rms speed %.3g m/s over 2 s of zero motion\n", bands,
              100 * worst, v_rms);
  CHECK(bands >= 2);
  CHECK(v_rms < 1e-5);
}

TEST_CASE("geometry.periodic_x on a gmsh case is refused with the file and the key") {
  const auto r = test::run_ryudo("run " + test::source("tests/slip/dike_case.toml").string() +
                                 " --set geometry.periodic_x=true --out test_out/ground_periodic_gmsh");
  INFO(r.output);
  CHECK(r.rc == 2);
  CHECK(r.output.find("geometry.periodic_x") != std::string::npos);
  CHECK(r.output.find("dike_case.toml") != std::string::npos);
}

TEST_CASE("run.rolling_stiffness = iwan reaches the model of a case") {
  const auto cs = io::CaseFile::load(test::source("tests/ground/quiet_column.toml"),
                                     {"outputs.vtu_interval_s=100", "stages.shake.duration_s=0.05", "run.rolling_stiffness=iwan"});
  coupling::RunOptions o;
  o.out_root = "test_out/ground_rolling_iwan";
  o.threads = 1;
  int seen = 0;
  o.test_shake_hook = [&](dem::Model& m) {
    if (seen++ == 0) {
      CHECK(m.rolling_stiffness() == dem::Model::RollingStiffness::iwan);
      CHECK(m.rolling_cap_rule() == dem::Model::RollingCapRule::effective);  // the case default since 2026-12-24
    }
  };
  REQUIRE(coupling::run_case(cs, o) == 0);
  CHECK(seen > 0);
}
