// The element test's small-strain G as a laboratory takes it (docs/effective-stress.md §10.1): strain-controlled
// small cycles about the consolidated state. Reduced specimen (3 m × 3 m, R̄ = 0.15 m, Table 2 contacts, iwan_dry).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "core/error.hpp"
#include "coupling/simple_shear.hpp"
#include "tests/table12_specimen.hpp"

using namespace ryudo;
using namespace ryudo::coupling;

namespace {
SimpleShearSpec reduced() {
  return ryudo::test::table12_specimen("iwan_dry", false);
}
}  // namespace

TEST_CASE("small cycles: a closed loop about the consolidated state, its secant and the interior strain") {
  Specimen base = build_specimen(reduced());
  Specimen S = base;
  const auto r = run_small_cycles(S, 2e-5, 3, 0.5);
  std::printf("small cycles: G_secant %.4g Pa, damping %.3f, tau+ %.4g tau- %.4g Pa, interior %.3g of %.3g, sigma_v %.6g Pa\n",
              r.G_secant_Pa, r.damping, r.tau_plus_Pa, r.tau_minus_Pa, r.gamma_interior_pp, r.gamma_imposed_pp, r.sigma_v_mean_Pa);
  // the loop closes about the consolidated state and the specimen resists: τ+ > τ−, G between 0.1 and 2 G0
  CHECK(r.tau_plus_Pa > r.tau_minus_Pa);
  CHECK(r.G_secant_Pa > 1e6);  // the first-loading fit of §10.1 found 0.35 MPa: a specimen that does not resist
  CHECK(r.G_secant_Pa < 2 * 73.6e6);
  CHECK(r.damping >= 0);
  CHECK(r.damping < 0.3);
  CHECK(r.gamma_imposed_pp == Approx(4e-5).epsilon(0.02));
  CHECK(std::fabs(r.sigma_v_mean_Pa / 98e3 - 1) < 0.01);  // the servo holds σ_v
  // the same specimen, the same cycles: bit for bit (no hidden state)
  Specimen S2 = base;
  CHECK(run_small_cycles(S2, 2e-5, 3, 0.5).G_secant_Pa == r.G_secant_Pa);
  // bad input
  Specimen S3 = base;
  CHECK_THROWS_AS(run_small_cycles(S3, 0.0, 3, 0.5), InputError);
  CHECK_THROWS_AS(run_small_cycles(S3, 1e-5, 0, 0.5), InputError);
}

TEST_CASE("a specimen file's test.g_measure: window | small_cycles, anything else named with its line") {
  const auto dir = std::filesystem::path("test_out/small_cycles");
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& extra) {
    const auto f = dir / "spec.toml";
    std::ofstream(f) << "[specimen]\nwidth_m = 3.0\nheight_m = 3.0\nradius_m = 0.15\nunit_weight_N_per_m3 = 19e3\nsigma_v_Pa = 98e3\n"
                        "[material]\nlaw = \"iwan_dry\"\nkn_N_per_m = 200e6\nfriction_deg = 20.0\nG_Pa = 73.6e6\ntau_max_Pa = 59e3\n"
                        "sigma_ini_Pa = 98e3\n[test]\n"
                     << extra;
    return f.string();
  };
  CHECK(read_simple_shear_case(write("")).g_measure == "window");
  const auto c = read_simple_shear_case(write("g_measure = \"small_cycles\"\nsmall_amplitude = 2e-5\n"));
  CHECK(c.g_measure == "small_cycles");
  CHECK(c.small_amplitude == 2e-5);
  try {
    read_simple_shear_case(write("g_measure = \"cycles\"\n"));
    FAIL("accepted");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.find("test.g_measure (line 15)") != std::string::npos);
    CHECK(m.find("small_cycles") != std::string::npos);
  }
  CHECK_THROWS_AS(read_simple_shear_case(write("small_amplitude = 0.5\n")), InputError);
}
