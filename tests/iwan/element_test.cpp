// The 0-D cyclic simple-shear driver (verification/element/element_driver.hpp) against the [UT]
// numbers of theory.md §2.6 (Table 1/2 values, default reading unless stated).
#include <catch2/catch.hpp>

#include <cmath>

#include "verification/element/element_driver.hpp"

using namespace ryudo::verification::element;
using ryudo::dem::contact::EnergyChoice;
using ryudo::dem::contact::MvChoice;

namespace {
double NL(double csr, Options o, Material m = {}) {
  const auto r = run_stress_controlled(m, o, csr);
  REQUIRE(r.liquefied);
  return r.N_L;
}
Options with(MvChoice mv, EnergyChoice e, Reversal rev) {
  Options o;
  o.mv = mv;
  o.energy = e;
  o.reversal = rev;
  return o;
}
}  // namespace

TEST_CASE("exact-reversal driver: N_L at CSR 0.14/0.20/0.21/0.30 (three readings)", "[element][exact]") {
  const double csr[] = {0.14, 0.20, 0.21, 0.30};
  const double def[] = {62.5, 21, 18.5, 6.5};
  const double scaled[] = {83, 25, 21, 6.5};  // Δγ = γ_r/40 exactly
  const double bulk[] = {32, 11, 9.5, 3};
  for (int i = 0; i < 4; ++i) {
    INFO("CSR " << csr[i]);
    CHECK(NL(csr[i], with(MvChoice::oedometric, EnergyChoice::unscaled, Reversal::exact)) == def[i]);
    CHECK(NL(csr[i], with(MvChoice::oedometric, EnergyChoice::scaled, Reversal::exact)) == scaled[i]);
    CHECK(NL(csr[i], with(MvChoice::bulk, EnergyChoice::unscaled, Reversal::exact)) == bulk[i]);
  }
}

TEST_CASE("exact-reversal driver: counts do not depend on the strain step", "[element][exact]") {
  for (double spg : {160.0, 640.0}) {
    Options o;
    o.steps_per_gamma_r = spg;
    CHECK(NL(0.20, o) == 21);
    CHECK(NL(0.30, o) == 6.5);
    o.mv = MvChoice::bulk;
    CHECK(NL(0.21, o) == 9.5);
  }
  // The r-scaled reading is first-order in the step (theory.md §2.6): γ_r/80 gives 84 at 0.14.
  Options o = with(MvChoice::oedometric, EnergyChoice::scaled, Reversal::exact);
  o.steps_per_gamma_r = 80;
  CHECK(NL(0.14, o) == 84);
}

TEST_CASE("exact-reversal driver: u/σ_ini at the end of cycles 1–6, CSR 0.20", "[element][exact]") {
  const double ref[] = {0.03073, 0.06792, 0.09761, 0.12407, 0.14878, 0.17251};
  const auto r = run_stress_controlled({}, {}, 0.20);
  REQUIRE(r.ru_end_of_cycle.size() >= 6);
  for (int k = 0; k < 6; ++k) CHECK(std::fabs(r.ru_end_of_cycle[k] - ref[k]) <= 1e-4);
  Options d;
  d.iwan = IwanKind::discrete;
  const auto rd = run_stress_controlled({}, d, 0.20);
  const double refd[] = {0.030693, 0.068037, 0.098030, 0.124576, 0.149172, 0.173059};
  for (int k = 0; k < 6; ++k) CHECK(std::fabs(rd.ru_end_of_cycle[k] - refd[k]) <= 5e-7);
  CHECK(rd.N_L == r.N_L);
  // The lower clamp u ≥ 0 changes neither counts nor cycle ends.
  Options neg;
  neg.negative_u = true;
  const auto rn = run_stress_controlled({}, neg, 0.20);
  CHECK(rn.N_L == r.N_L);
  for (int k = 0; k < 6; ++k) CHECK(rn.ru_end_of_cycle[k] == Approx(r.ru_end_of_cycle[k]).epsilon(1e-12));
}

TEST_CASE("exact-reversal driver: α and β sensitivity at CSR 0.21", "[element][exact]") {
  const double alpha[] = {0.07, 0.10, 0.14, 0.20};
  const double b102[] = {36, 25.5, 18.5, 13};
  const double b0[] = {17, 12, 8.5, 6};
  for (int i = 0; i < 4; ++i) {
    Material m;
    m.alpha = alpha[i];
    CHECK(NL(0.21, {}, m) == b102[i]);
    m.beta = 0;
    CHECK(NL(0.21, {}, m) == b0[i]);
  }
}

TEST_CASE("literal fixed-step driver of §2.6 (its own numbers)", "[element][fixed]") {
  const double csr[] = {0.14, 0.20, 0.21, 0.30};
  const double def[] = {59, 20.5, 18, 6.5};
  const double scaled[] = {78.5, 24, 20.5, 6.5};
  const double bulk[] = {30, 10.5, 9, 3};
  for (int i = 0; i < 4; ++i) {
    INFO("CSR " << csr[i]);
    CHECK(NL(csr[i], with(MvChoice::oedometric, EnergyChoice::unscaled, Reversal::fixed_step)) == def[i]);
    CHECK(NL(csr[i], with(MvChoice::oedometric, EnergyChoice::scaled, Reversal::fixed_step)) == scaled[i]);
    CHECK(NL(csr[i], with(MvChoice::bulk, EnergyChoice::unscaled, Reversal::fixed_step)) == bulk[i]);
  }
  Options o;
  o.reversal = Reversal::fixed_step;
  const auto r = run_stress_controlled({}, o, 0.20);
  const double ref[] = {0.030541, 0.067490, 0.098757, 0.127461, 0.153767, 0.176294};
  for (int k = 0; k < 6; ++k) CHECK(std::fabs(r.ru_end_of_cycle[k] - ref[k]) <= 1e-4);
  o.iwan = IwanKind::discrete;
  const auto rd = run_stress_controlled({}, o, 0.20);
  const double refd[] = {0.033141, 0.069338, 0.100255, 0.128374, 0.154675, 0.177283};
  for (int k = 0; k < 6; ++k) CHECK(std::fabs(rd.ru_end_of_cycle[k] - refd[k]) <= 1e-4);
  CHECK(rd.N_L == r.N_L);
  // α sensitivity of this variant.
  const double alpha[] = {0.07, 0.10, 0.14, 0.20};
  const double b102[] = {35, 24.5, 18, 12.5};
  const double b0[] = {16.5, 11.5, 8.5, 6};
  Options f;
  f.reversal = Reversal::fixed_step;
  for (int i = 0; i < 4; ++i) {
    Material m;
    m.alpha = alpha[i];
    CHECK(NL(0.21, f, m) == b102[i]);
    m.beta = 0;
    CHECK(NL(0.21, f, m) == b0[i]);
  }
  // With γ_r/160 the variant moves toward the exact-reversal limit.
  f.steps_per_gamma_r = 160;
  CHECK(NL(0.14, f) == 62);
  CHECK(NL(0.20, f) == 21);
}

TEST_CASE("single-contact [UT] values for the §1.5 strain sequence (u unclamped)", "[element][pore]") {
  Material m;
  const double gr = m.tau_max / m.G0;
  const auto r = run_strain_path(m, {}, {gr, -gr, gr, 0.5 * gr, 10.5 * gr}, gr / 40);
  REQUIRE(r.ends.size() == 5);
  const double u[] = {-0.734893, 5.557510, 9.889831, 17.261085, -6.444047};  // kPa
  for (int k = 0; k < 5; ++k) CHECK(std::fabs(r.ends[k].u_raw / 1e3 - u[k]) <= 0.5e-6);
  CHECK(r.ends[0].eps_n == Approx(8.759115e-5).epsilon(1e-6));
  CHECK(r.ends[0].eps_p == Approx(-9.507989e-5).epsilon(1e-6));
  CHECK(r.ends[4].eps_n == Approx(6.871585e-4).epsilon(1e-6));
  CHECK(r.ends[4].eps_p == Approx(-7.528249e-4).epsilon(1e-6));
  CHECK(r.ends[0].ru == 0.0);  // clamped to u ≥ 0 by default
}

TEST_CASE("double-amplitude criterion stops at the first reversal with DA ≥ 5 %", "[element]") {
  Options o;
  o.da_criterion = true;
  o.da_limit = 1e-3;  // small enough to be reached first
  const auto r = run_stress_controlled({}, o, 0.20);
  REQUIRE(r.liquefied);
  CHECK(r.criterion == "double_amplitude");
  CHECK(r.max_double_amplitude >= 1e-3);
  CHECK(r.N_L == 0.5 * r.half_cycles);
}
