// The in-situ modulus measurement of `ryudo verify pile-dem` (verification/pile_dem/soil_modulus.hpp) on a soil
// whose modulus is known in closed form: a hexagonal (triangular) lattice of equal discs with linear contacts on a
// frictionless base, periodic in x (ε_xx = 0 exactly: the oedometric test) or between frictionless side walls (the
// walls are contact springs: ε_xx ≠ 0, the measurement's 2 × 2 solve). Every disc of the lattice is a centre of symmetry,
// so a uniform strain moves it affinely and the 2-D elastic constants are those of the contact springs (normal kn,
// tangential kt; per metre of thickness, Pa):
//   λ = (√3/4)(kn − kt),  μ = (√3/4)(kn + kt),  M = λ + 2μ = (√3/4)(3 kn + kt)
// (kt = 0: the central-force triangular net, λ = μ = √3 kn/4, ν = 1/4, E = 2μ(1 + ν) = 5√3 kn/8; kt = kn: λ = 0,
// M = √3 kn, ν = 0, E = √3 kn). The window's edges lie midway between rows and between disc centres, so the
// Love–Weber mean counts whole rows of whole cells and the displacement differences span the same rows and columns;
// what is left is the lattice's boundary rows (walls, base) and the rest tolerance. Tolerance 2 % (a wrong factor
// in M, λ or E, or the increment's sign, is ≥ 25 % off; a window edge through disc centres is 5 % off).
// Not a reference: the walled lattice with kt = 0, whose rows of 29 discs (one R short of each wall) spread sideways
// under their own weight while the rows of 30 are held, so it is not one uniform solid (measured λ +11 %).
#include <catch2/catch.hpp>

#include <cmath>

#include "dem/model.hpp"
#include "verification/pile_dem/soil_modulus.hpp"

using namespace ryudo;

namespace {

constexpr double kR = 0.1, kKn = 1.0e8, kRho = 2000.0;
constexpr int kCols = 30, kRows = 40;
const double kDy = std::sqrt(3.0) * kR;  // row spacing

dem::Model lattice(double kt, bool periodic) {
  dem::Model m;
  const double W = 2 * kR * kCols;
  for (int j = 0; j < kRows; ++j) {
    const bool odd = j % 2 == 1;
    for (int i = 0; i < (odd && !periodic ? kCols - 1 : kCols); ++i) {
      dem::Disc d;
      d.x = kR + 2 * kR * i + (odd ? kR : 0.0);
      if (d.x >= W) d.x -= W;  // periodic: the odd rows' last disc sits on the seam
      d.y = kR + kDy * j;
      d.r = kR;
      d.density = kRho;
      d.material = 0;
      m.add_disc(d);
    }
  }
  const double H = kR * 2 + kDy * kRows + 1.0;
  if (periodic) {
    m.add_wall({{-1.0, 0}, {W + 1.0, 0}, 1, 0});  // base, past the seam on both sides
    m.set_periodic_x(0, W);
  } else {
    m.add_wall({{0, 0}, {W, 0}, 1, 0});  // base
    m.add_wall({{0, 0}, {0, H}, 1, 0});  // left
    m.add_wall({{W, H}, {W, 0}, 1, 0});  // right
  }
  dem::LinearLaw::Params soil;
  soil.kn = kKn;
  soil.kt = kt;
  soil.mu = 10.0;  // no sliding: the lattice is elastic
  m.set_default_law(soil);
  dem::LinearLaw::Params wall;
  wall.kn = kKn;  // frictionless walls: the side walls hold ε_xx = 0 and carry no weight
  m.set_law(0, 1, wall);
  m.set_gravity({0, -9.81});
  return m;
}

verification::SoilModulus measure(double kt, bool periodic) {
  dem::Model m = lattice(kt, periodic);
  verification::SoilModulusOptions o;
  o.tolerance = 1e-6;
  o.y_lo = kR + 6.5 * kDy;                            // midway between rows 6 and 7
  o.depth_top = kR + 6.5 * kDy;                       // surface − depth_top: midway between rows kRows − 7 and kRows − 8
  o.half_band = kDy;                                  // the displacement at an edge: the mean of the two rows beside it
  const double W = 2 * kR * kCols;
  return verification::measure_modulus(m, W / 3 + 0.5 * kR, 2 * W / 3 + 0.5 * kR, 0.0, o);  // edges between centres
}

void check_close(double measured, double expected, double tol) {
  INFO("measured " << measured << ", expected " << expected);
  CHECK(std::fabs(measured - expected) <= tol * std::fabs(expected));
}

}  // namespace

TEST_CASE("the in-situ modulus of a periodic triangular lattice of central springs (kt = 0) is its closed form",
          "[pile][soil_modulus]") {
  const auto s = measure(0.0, true);
  const double s3 = std::sqrt(3.0);
  for (const auto* st : {&s.loading, &s.unloading}) {
    check_close(st->M, 0.75 * s3 * kKn, 0.02);
    check_close(st->lambda, 0.25 * s3 * kKn, 0.02);
    check_close(st->nu, 0.25, 0.02);
    check_close(st->E, 0.625 * s3 * kKn, 0.02);
  }
  CHECK(s.loading.dsyy_ratio > 0);  // the window's stress follows the increment's sign...
  CHECK(s.unloading.dsyy_ratio < 0);
  CHECK(s.loading.dv > 0);          // ...and the column shortens when it is loaded, lengthens when unloaded
  CHECK(s.unloading.dv < 0);
  check_close(s.loading.dsyy_ratio, 0.1, 0.02);  // gravity +10 %: the stress of the window rises by 10 %
}

TEST_CASE("with tangential springs kt = kn the lattice has λ = 0 and E = √3 kn, periodic and between walls", "[pile][soil_modulus]") {
  for (bool periodic : {true, false}) {
  INFO((periodic ? "periodic" : "walls"));
  const auto s = measure(kKn, periodic);
  const double s3 = std::sqrt(3.0);
  check_close(s.loading.M, s3 * kKn, 0.02);
  check_close(s.loading.E, s3 * kKn, 0.02);
  CHECK(std::fabs(s.loading.lambda) <= 0.02 * s3 * kKn);
  CHECK(std::fabs(s.loading.nu) <= 0.02);
  if (periodic) CHECK(std::fabs(s.loading.exx_over_eyy) < 1e-3);  // the period holds ε_xx
  }
}
