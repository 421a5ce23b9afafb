// The periodic simple-shear specimen (SimpleShearSpec::periodic, docs/effective-stress.md §10.5).
// 1. An independent reference: a triangular lattice of equal discs with linear springs (k_n, k_t), periodic in x
//    between a glued base row and a glued platen row, deforms affinely (a Bravais lattice: each disc is a centre of
//    symmetry), so its shear modulus per metre of thickness is exact: G = (√3/4) k_n with central springs, and
//    G = (√3/4)(k_n + 3 k_t) with the discs' rotation locked (the inclined contacts slip by 1.5 γ R̄ tangentially, the
//    horizontal ones not at all). With free rotation and k_t > 0 the discs turn by 3γ/4 and relax the inclined
//    contacts' slip; the horizontal contacts, which would need another rotation, carry no normal force under a
//    vertical load at fixed period (σ_v loads only the inclined contacts), so their Coulomb cap is 0: G = (√3/4) k_n
//    again, up to the glued rows that cannot turn. The platen secant and the interior strain must give these;
//    a lattice column sits on the seam, so discs cross it back and forth while cycling.
// 2. The random periodic specimen builds without side walls and its small cycles hold σ_v.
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

// a periodic lattice specimen: nx discs per row, ny rows, radius R; base row = group 0, top row = group 1
Specimen lattice(double kn, double kt, int nx, int ny, double R, bool no_rotation) {
  Specimen S;
  S.spec.width = 2.0 * R * nx;
  S.spec.radius = R;
  S.spec.porosity = 1.0 - M_PI / (2.0 * std::sqrt(3.0));
  S.spec.unit_weight = 19e3;
  S.spec.sigma_v = 98e3;
  S.spec.law = "linear";
  S.spec.material.kn = kn;
  S.spec.periodic = true;
  S.spec.source = "lattice";
  dem::Model& m = S.model;
  m.set_quiet(true);
  const double h = std::sqrt(3.0) * R, rho = 2650.0;
  S.spec.height = (ny - 1) * h + 2 * R;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      // x = 0 is a lattice site: that column sits on the seam
      const double x = 2.0 * R * i + (j % 2) * R;
      const int id = m.add_disc({x, R + j * h, R, rho, 0, 0});
      if (no_rotation) m.set_disc_flags(id, dem::kNoRotation);
      if (j == 0) S.base.push_back(id);
      if (j == ny - 1) S.platen.push_back(id);
    }
  m.set_law(0, 0, dem::LinearLaw::Params{kn, kt, 0.5, 0.0, 0.0});
  m.set_law(0, 1, dem::LinearLaw::Params{kn, kn, 0.0, 0.0, 0.0});
  for (int id : S.base) m.set_disc_follow_group(id, 0);
  for (int id : S.platen) m.set_disc_follow_group(id, 1);
  S.y_base = R;
  S.y_platen0 = R + (ny - 1) * h;
  const double W = S.spec.width;
  m.set_periodic_x(0.0, W);
  m.add_wall({{-W, 0.0}, {2 * W, 0.0}, 1, 0});
  m.set_gravity({0, 0});
  m.set_local_damping(0.2);
  return S;
}

}  // namespace

TEST_CASE("periodic simple shear: a triangular lattice gives its exact G across the seam") {
  const double kn = 2e8, R = 0.15;
  struct Case { double kt; bool no_rotation; double G; };
  const double c = std::sqrt(3.0) / 4.0;
  for (const Case& k : {Case{0.0, false, c * kn}, Case{1e8, true, c * (kn + 3e8)}, Case{1e8, false, c * kn}}) {
    Specimen S = lattice(kn, k.kt, 10, 12, R, k.no_rotation);
    run_hold(S, 0.5);  // the servo loads the lattice to σ_v
    const auto r = run_small_cycles(S, 2e-5, 3, 0.5);
    std::printf("lattice k_t %.3g, rotation %s: G_secant %.5g Pa, interior %.5g Pa (strain %.4g of %.4g), reference %.5g Pa, "
                "σ_v %.6g Pa\n", k.kt, k.no_rotation ? "locked" : "free", r.G_secant_Pa, r.G_interior_Pa, r.gamma_interior_pp,
                r.gamma_imposed_pp, k.G, r.sigma_v_mean_Pa);
    CHECK(r.G_secant_Pa == Approx(k.G).epsilon(0.02));
    CHECK(r.G_interior_Pa == Approx(k.G).epsilon(0.01));
    CHECK(r.G_interior_median_Pa == Approx(k.G).epsilon(0.01));
    CHECK(r.gamma_interior_pp == Approx(r.gamma_imposed_pp).epsilon(0.02));
    CHECK(std::fabs(r.sigma_v_mean_Pa / 98e3 - 1) < 0.01);
  }
}

TEST_CASE("periodic specimen: no side walls, built and cycled; the specimen file's periodic_x") {
  SimpleShearSpec s = ryudo::test::table12_specimen("iwan_dry", false);
  s.periodic = true;
  Specimen S = build_specimen(s);
  CHECK(S.model.periodic_x());
  CHECK(S.model.periodic_length() == 3.0);
  CHECK(S.model.wall_count() == 2);  // base and top only
  CHECK(S.segments == 0);
  const auto r = run_small_cycles(S, 2e-5, 3, 0.5);
  std::printf("periodic 3 m specimen: %zu discs, G_secant %.4g Pa, interior %.4g Pa, σ_v %.6g Pa\n", S.discs, r.G_secant_Pa,
              r.G_interior_Pa, r.sigma_v_mean_Pa);
  CHECK(r.G_secant_Pa > 1e6);  // mechanics only (an uncalibrated 3 m specimen): tests/ground/calibrated_specimen_test checks G, τ of a calibrated one
  CHECK(std::fabs(r.sigma_v_mean_Pa / 98e3 - 1) < 0.01);
  SimpleShearSpec narrow = s;
  narrow.width = 1.0;  // under 8 R̄
  CHECK_THROWS_AS(build_specimen(narrow), InputError);

  const auto dir = std::filesystem::path("test_out/periodic_shear");
  std::filesystem::create_directories(dir);
  auto write = [&](const std::string& extra) {
    const auto f = dir / "spec.toml";
    std::ofstream(f) << "[specimen]\nwidth_m = 3.0\nheight_m = 3.0\nradius_m = 0.15\nunit_weight_N_per_m3 = 19e3\nsigma_v_Pa = 98e3\n"
                     << extra
                     << "[material]\nlaw = \"iwan_dry\"\nkn_N_per_m = 200e6\nfriction_deg = 20.0\nG_Pa = 73.6e6\ntau_max_Pa = 59e3\n"
                        "sigma_ini_Pa = 98e3\n";
    return f.string();
  };
  CHECK_FALSE(read_simple_shear_case(write("")).spec.periodic);
  CHECK(read_simple_shear_case(write("periodic_x = true\n")).spec.periodic);
  CHECK(read_simple_shear_case(write("")).spec.rolling_cap_rule == "effective");  // the default since 2026-12-24
  CHECK(read_simple_shear_case(write("rolling_cap_rule = \"total\"\n")).spec.rolling_cap_rule == "total");
  CHECK(read_simple_shear_case(write("rolling_cap_rule = \"effective\"\n")).spec.rolling_cap_rule == "effective");
  {
    SimpleShearSpec bad = s;
    bad.rolling_cap_rule = "eff";
    CHECK_THROWS_AS(build_specimen(bad), InputError);
    bad = s;
    bad.rolling_stiffness = "kt";
    CHECK_THROWS_AS(build_specimen(bad), InputError);
  }
  CHECK(read_simple_shear_case(write("rolling_stiffness = \"iwan\"\n")).spec.rolling_stiffness == "iwan");
  {
    SimpleShearSpec iw = s;
    iw.rolling_friction = 0.2;
    iw.rolling_stiffness = "iwan";
    Specimen Si = build_specimen(iw);
    CHECK(Si.model.rolling_stiffness() == dem::Model::RollingStiffness::iwan);
  }
  try {
    read_simple_shear_case(write("periodic_x = 1\n"));
    FAIL("accepted");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("specimen.periodic_x (line 7)") != std::string::npos);
  }
}
