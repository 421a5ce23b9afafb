// A settled box of >= 2,000 discs, frictionless side walls, width 4x depth, fully below the water
// table (buoyancy by gravity scaling): porosity within 0.01 of the target, sigma'v(z) by
// Love-Weber averaging in bands of 4 diameters within 5 % of gamma' z below the top layer.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "dem/pack.hpp"
#include "dem/settle.hpp"

using namespace ryudo;
using namespace ryudo::dem;

TEST_CASE("settled box under gravity and buoyancy", "[dem][settle]") {
  const double W = 20.0, H = 5.0, Rm = 0.1, n_target = 0.16, rho_t = 2000.0, rho_w = 1000.0, g = 9.81;
  Model m;
  PackRegion reg;
  reg.id = 7;
  reg.material = 0;
  reg.rho_t = rho_t;
  reg.r_mean = Rm;
  reg.porosity = n_target;
  PackParams pp;
  pp.seed = 42;
  pp.kn = 5e7;
  const PackResult pr = pack_box(m, 0, 0, W, H, reg, pp);
  REQUIRE(pr.regions.size() == 1);
  const double n_pack = pr.regions[0].porosity;
  std::printf("packed %zu discs, porosity %.4f (target %.4f), rho_d %.1f kg/m^3\n", m.size(), n_pack, n_target,
              pr.regions[0].rho_d);
  REQUIRE(m.size() >= 2000);
  // walls: base (group 0, friction), frictionless sides (group 1)
  m.add_wall({{-1, 0}, {W + 1, 0}, 2, 0});
  m.add_wall({{0, -1}, {0, 3 * H}, 1, 1});
  m.add_wall({{W, -1}, {W, 3 * H}, 1, 1});
  m.set_law(0, 0, LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.0});
  m.set_law(0, 1, LinearLaw::Params{5e7, 5e7, 0.0, 0.1, 0.0});
  m.set_law(0, 2, LinearLaw::Params{5e7, 5e7, 0.5, 0.1, 0.0});
  m.set_gravity({0, -g});
  const int nb = apply_buoyancy(m, [](double) { return 1e9; }, {{7, rho_t}}, rho_w);
  CHECK(nb == static_cast<int>(m.size()));
  SettleParams sp;
  sp.tolerance = 1e-4;
  sp.t_max = 20.0;
  const SettleResult sr = settle(m, sp);
  std::printf("settled: ratio %.3e after %.3f s (%ld steps)\n", sr.ratio, sr.time, sr.steps);
  CHECK(sr.ratio <= 1e-4);
  // surface from the solid area and the porosity measured after settling
  double solid = 0, rmax = 0;
  for (std::size_t s = 0; s < m.size(); ++s) {
    solid += M_PI * m.radius()[s] * m.radius()[s];
    rmax = std::max(rmax, m.radius()[s]);
  }
  double ytop = 0;
  for (std::size_t s = 0; s < m.size(); ++s) ytop = std::max(ytop, m.y()[s]);
  const std::vector<Vec2> win{{0, 0}, {W, 0}, {W, ytop - 4 * rmax}, {0, ytop - 4 * rmax}};
  const double n_settled = measured_porosity(m, win, 2 * rmax);
  const double dn = std::fabs(n_settled - n_target);
  std::printf("porosity after settling (>= 2 R_max from the walls, below the top layer): measured %.4f reference %.4f "
              "abs_error %.4f tolerance 0.01 %s\n", n_settled, n_target, dn, dn <= 0.01 ? "PASS" : "FAIL");
  CHECK(dn <= 0.01);
  CHECK(std::fabs(n_pack - n_target) <= 0.01);
  const double y_s = solid / ((1 - n_settled) * W);
  const double gamma_p = (rho_t - rho_w) * g;
  const double band = 4 * 2 * Rm;
  const auto prof = stress_profile(m, band, 0, W, 0, y_s);
  int checked = 0;
  for (const auto& b : prof) {
    if (b.y_hi > y_s - 2 * band) continue;  // below the top layer
    const double ref = gamma_p * (y_s - b.y_mid);
    const double err = std::fabs(b.syy - ref) / ref;
    std::printf("band y %.2f-%.2f m: sigma'v measured %.1f Pa reference gamma' z %.1f Pa rel_error %.3e tolerance 0.05 "
                "%s; K0 = %.3f\n", b.y_lo, b.y_hi, b.syy, ref, err, err <= 0.05 ? "PASS" : "FAIL", b.k0);
    CHECK(err <= 0.05);
    ++checked;
  }
  CHECK(checked >= 3);
  // F_b0 stored for every touching contact
  std::size_t with_fb0 = 0, touching = 0;
  for (const auto& c : m.contacts()) {
    ++touching;
    with_fb0 += c.fb0 > 0;
  }
  std::printf("contacts %zu, with F_b0 > 0: %zu\n", touching, with_fb0);
  CHECK(with_fb0 >= touching * 9 / 10);
}
