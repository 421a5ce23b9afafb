// ryudo verify element: the Iwan models and the 0-D effective-stress element test against the
// [UT] numbers of theory.md §1.3, §1.5, §1.6, §2.1 and §2.6 (Table 1/2 values).
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "dem/contact/iwan.hpp"
#include "dem/contact/pore.hpp"
#include "verification/element/element_driver.hpp"
#include "verification/element/iwan_compare.hpp"
#include "verification/report.hpp"

namespace {

using namespace ryudo::verification;
using namespace ryudo::verification::element;
using namespace ryudo::dem::contact;

constexpr double G0 = 73.6e6, TMAX = 59.0e3;
constexpr double PI = 3.14159265358979323846;

void closed_form_rows(Report& rep) {
  const auto p = Hyperbola::make(G0, TMAX);
  const double gr = p.gamma_r;
  struct Leg {
    double to;
    const char* name;
    double T, Wd, Ee;  // kPa
  };
  const Leg legs[] = {{+1.0, "0->+1", 29.500000, 5.3778441e-3, 9.1351268e-3},
                      {-1.0, "+1->-1", -29.500000, 1.6133532e-2, 9.1351268e-3},
                      {+1.0, "-1->+1", 29.500000, 2.6889221e-2, 9.1351268e-3},
                      {+0.5, "+1->+0.5", 5.900000, 2.7240433e-2, 2.0406975e-3},
                      {+10.5, "+0.5->+10.5", 53.869565, 3.3097989e-1, 7.2330240e-2}};
  const std::string c = "element/iwan_closed_sequence";
  IwanClosed::State s;
  double wd_after_first = 0, T_first = 0, wd_loop_end = 0;
  int i = 0;
  for (const auto& L : legs) {
    const double from = s.gamma, to = L.to * gr;
    const int n = 40 * static_cast<int>(std::ceil(std::fabs(to - from) / gr));
    for (int k = 1; k <= n; ++k) {
      const double g = k == n ? to : from + (to - from) * k / n;
      s = IwanClosed::advanced(p, s, {g - s.gamma});
    }
    rep.check(c, fmt::format("T_kPa after {} γr", L.name), s.T / 1e3, L.T, 1e-6);
    rep.check(c, fmt::format("W_d_kPa after {} γr", L.name), s.Wd / 1e3, L.Wd, 1e-6);
    rep.check(c, fmt::format("E_e_kPa after {} γr", L.name), s.stored_energy() / 1e3, L.Ee, 1e-6);
    if (i == 0) {
      wd_after_first = s.Wd;
      T_first = s.T;
    }
    if (i == 2) wd_loop_end = s.Wd;
    ++i;
  }
  const double loop = wd_loop_end - wd_after_first;
  rep.check("element/masing", "loop W_d_kPa at γa = γr (theory §1.5)", loop / 1e3, 0.02151138, 1e-6);
  const double h = loop / (4.0 * PI * 0.5 * T_first * gr);
  rep.check("element/masing", "damping h(γa = γr) closed form", h, 0.1447745, 1e-6);
  rep.check("element/masing", "damping h formula (theory §1.3)", Hyperbola::masing_damping(1.0), 0.1447745, 1e-6);

  // Discrete M = 50 Masing damping from a computed loop (reported).
  const auto pd = IwanDiscrete::Params::make(G0, TMAX);
  IwanDiscrete::State sd;
  auto go = [&](double to) {
    const double from = sd.gamma;
    for (int k = 1; k <= 400; ++k) sd = IwanDiscrete::advanced(pd, sd, {from + (to - from) * k / 400 - sd.gamma});
  };
  go(gr);
  const double w0 = sd.Wd, Ta = sd.T;
  go(-gr);
  go(gr);
  rep.info("element/masing", "damping h(γa = γr) discrete M=50", (sd.Wd - w0) / (4.0 * PI * 0.5 * Ta * gr), 0.1447745);
}

void comparison_rows(Report& rep) {
  const std::string c = "element/iwan_discrete_vs_closed";
  const auto a = compare_discrete_closed<50>(G0, TMAX, 50, 1e-2, 1e2);
  rep.check_true(c, "M=50 max|ΔT|/τmax < 4e-3 (§1.2 history)", a.max_T_err < 4e-3, a.max_T_err, 4e-3);
  rep.check(c, "M=50 max|ΔT|/τmax vs §1.2 table", a.max_T_err, 2.39e-3, 0.011e-3 / 2.39e-3);
  rep.check_true(c, "M=50 max rel err W_d < 3 %", a.max_Wd_err < 0.03, a.max_Wd_err, 0.03);
  rep.check(c, "M=50 max rel err W_d vs §1.2 table", a.max_Wd_err, 2.97e-3, 0.011e-3 / 2.97e-3);
  rep.check_true(c, "M=50 max rel err E_e < 3 %", a.max_Ee_err < 0.03, a.max_Ee_err, 0.03);
  rep.check(c, "M=50 max rel err E_e vs §1.2 table", a.max_Ee_err, 3.63e-3, 0.011e-3 / 3.63e-3);
  rep.check(c, "M=50 Σ τ_y/τ_max", a.strength_ratio, 0.9901, 0.5e-4 / 0.9901);
  rep.check_abs(c, "M=50 W − (E_e + W_d) relative", a.identity_err, 0.0, 1e-12);
  rep.check_abs(c, "Masing rule 4: state change after an inner loop / τmax", a.rule4_err, 0.0, 1e-9);
  const auto b = compare_discrete_closed<200>(G0, TMAX, 200, 1e-3, 1e3);
  rep.check_true(c, "M=200 (1e-3,1e3) max|ΔT|/τmax < 6e-4", b.max_T_err < 6e-4, b.max_T_err, 6e-4);
  rep.check(c, "M=200 max|ΔT|/τmax vs §1.2 table", b.max_T_err, 3.09e-4, 0.011e-4 / 3.09e-4);
  rep.check(c, "M=200 max rel err W_d vs §1.2 table", b.max_Wd_err, 5.92e-4, 0.011e-4 / 5.92e-4);
  rep.check(c, "M=200 max rel err E_e vs §1.2 table", b.max_Ee_err, 4.96e-4, 0.011e-4 / 4.96e-4);
  rep.info(c, "T error ratio M=50 / M=200 (ref: §1.2 table ratio)", a.max_T_err / b.max_T_err, 2.39e-3 / 3.09e-4);
  // The other histories of §1.6 (M = 50): T within the history-independent 4e-3, energies 3 %.
  struct H {
    const char* name;
    std::vector<double> path;
  };
  const H hs[] = {{"monotonic to 20 γr", {20.0}},
                  {"cycles at 0.1 γr", {0.1, -0.1, 0.1, -0.1, 0.1}},
                  {"cycles at 1 γr", {1, -1, 1, -1, 1}},
                  {"cycles at 10 γr", {10, -10, 10, -10, 10}},
                  {"nested 8,-6,4,-2,1,-0.5,3,-7,8", {8, -6, 4, -2, 1, -0.5, 3, -7, 8}},
                  {"crossing the largest past strain", {2, -1, 1.5, -3, 4, -0.5, 6, -6}}};
  for (const auto& h : hs) {
    const auto r = compare_on_path<50>(G0, TMAX, 50, 1e-2, 1e2, h.path);
    rep.check_true(c, fmt::format("M=50 {}: max|ΔT|/τmax < 4e-3", h.name), r.max_T_err < 4e-3, r.max_T_err, 4e-3);
    rep.check_true(c, fmt::format("M=50 {}: W_d, E_e rel err < 3 %", h.name),
                   r.max_Wd_err < 0.03 && r.max_Ee_err < 0.03, std::max(r.max_Wd_err, r.max_Ee_err), 0.03);
  }
}

void pore_rows(Report& rep) {
  const std::string c = "element/pore_single_contact";
  const Material m;
  PoreParams pp = pore_params(m, {});
  rep.check(c, "PEC_kPa (§2.1)", pp.pec() / 1e3, 0.6990525, 1e-6);
  rep.check(c, "PEC/σ_ini", pp.pec() / m.sigma_ini, 0.007133189, 1e-6);
  rep.check(c, "m_v_per_kPa", pp.mv * 1e3, 5.0951173e-6, 1e-7);
  const double gr = m.tau_max / m.G0;
  const auto r = run_strain_path(m, {}, {gr, -gr, gr, 0.5 * gr, 10.5 * gr}, gr / 40);
  const char* names[] = {"0->+1", "+1->-1", "-1->+1", "+1->+0.5", "+0.5->+10.5"};
  const double u[] = {-0.734893, 5.557510, 9.889831, 17.261085, -6.444047};
  for (int k = 0; k < 5; ++k)
    rep.check_abs(c, fmt::format("u_kPa unclamped after {} γr", names[k]), r.ends[k].u_raw / 1e3, u[k], 0.5e-6);
  rep.check(c, "ε_n after 0->+1 γr", r.ends[0].eps_n, 8.759115e-5, 1e-6);
  rep.check(c, "ε_p after 0->+1 γr", r.ends[0].eps_p, -9.507989e-5, 1e-6);
  rep.check(c, "ε_n after ->+10.5 γr", r.ends[4].eps_n, 6.871585e-4, 1e-6);
  rep.check(c, "ε_p after ->+10.5 γr", r.ends[4].eps_p, -7.528249e-4, 1e-6);
}

void driver_rows(Report& rep) {
  const double csr[] = {0.14, 0.20, 0.21, 0.30};
  struct Col {
    const char* name;
    MvChoice mv;
    EnergyChoice e;
    Reversal rev;
    double N[4];
  };
  const Col cols[] = {
      {"exact default", MvChoice::oedometric, EnergyChoice::unscaled, Reversal::exact, {62.5, 21, 18.5, 6.5}},
      {"exact scaled energies", MvChoice::oedometric, EnergyChoice::scaled, Reversal::exact, {83, 25, 21, 6.5}},
      {"exact m_v=1/K", MvChoice::bulk, EnergyChoice::unscaled, Reversal::exact, {32, 11, 9.5, 3}},
      {"fixed-step default", MvChoice::oedometric, EnergyChoice::unscaled, Reversal::fixed_step, {59, 20.5, 18, 6.5}},
      {"fixed-step scaled energies", MvChoice::oedometric, EnergyChoice::scaled, Reversal::fixed_step, {78.5, 24, 20.5, 6.5}},
      {"fixed-step m_v=1/K", MvChoice::bulk, EnergyChoice::unscaled, Reversal::fixed_step, {30, 10.5, 9, 3}},
  };
  for (const auto& col : cols) {
    const std::string c = std::string("element/driver_") + (col.rev == Reversal::exact ? "exact" : "fixed_step");
    for (int i = 0; i < 4; ++i) {
      Options o;
      o.mv = col.mv;
      o.energy = col.e;
      o.reversal = col.rev;
      const auto r = run_stress_controlled({}, o, csr[i]);
      rep.check_abs(c, fmt::format("N_L {} CSR {:.2f}", col.name, csr[i]), r.liquefied ? r.N_L : NAN, col.N[i], 0.0);
    }
  }
  // Cycle-end values at CSR 0.20, both drivers, both Iwan models.
  struct Ends {
    const char* c;
    Reversal rev;
    IwanKind iwan;
    double tol;
    double v[6];
  };
  const Ends ends[] = {
      {"element/driver_exact", Reversal::exact, IwanKind::closed, 1e-4, {0.03073, 0.06792, 0.09761, 0.12407, 0.14878, 0.17251}},
      {"element/driver_exact", Reversal::exact, IwanKind::discrete, 5e-7, {0.030693, 0.068037, 0.098030, 0.124576, 0.149172, 0.173059}},
      {"element/driver_fixed_step", Reversal::fixed_step, IwanKind::closed, 1e-4, {0.030541, 0.067490, 0.098757, 0.127461, 0.153767, 0.176294}},
      {"element/driver_fixed_step", Reversal::fixed_step, IwanKind::discrete, 1e-4, {0.033141, 0.069338, 0.100255, 0.128374, 0.154675, 0.177283}},
  };
  for (const auto& e : ends) {
    Options o;
    o.reversal = e.rev;
    o.iwan = e.iwan;
    const auto r = run_stress_controlled({}, o, 0.20);
    const char* model = e.iwan == IwanKind::closed ? "closed" : "discrete M=50";
    for (int k = 0; k < 6; ++k)
      rep.check_abs(e.c, fmt::format("u/σini end of cycle {} CSR 0.20 {}", k + 1, model),
                    k < static_cast<int>(r.ru_end_of_cycle.size()) ? r.ru_end_of_cycle[k] : NAN, e.v[k], e.tol);
    rep.check_abs(e.c, fmt::format("N_L CSR 0.20 {}", model), r.N_L, e.rev == Reversal::exact ? 21.0 : 20.5, 0.0);
  }
  // Step independence of the exact driver.
  for (double spg : {160.0, 640.0}) {
    Options o;
    o.steps_per_gamma_r = spg;
    const auto r = run_stress_controlled({}, o, 0.20);
    rep.check_abs("element/driver_exact", fmt::format("N_L CSR 0.20 at Δγ = γr/{:.0f}", spg), r.N_L, 21.0, 0.0);
  }
  // The volumetric threshold γ_tv (case default; the rows above are the paper's law, γ_tv = 0):
  // how far it moves the [UT] quantities. Counts are unchanged; cycle ends move by a few 1e-4.
  {
    Options o;
    o.gamma_tv = kDefaultGammaTv;
    const auto rd = run_stress_controlled({}, o, 0.20);
    const double ref[] = {0.03073, 0.06792, 0.09761, 0.12407, 0.14878, 0.17251};
    for (int k = 0; k < 6 && k < static_cast<int>(rd.ru_end_of_cycle.size()); ++k)
      rep.info("element/threshold", fmt::format("u/σini end of cycle {} CSR 0.20, γ_tv = {:g} (ref: γ_tv = 0 [UT])", k + 1,
                                                kDefaultGammaTv),
               rd.ru_end_of_cycle[k], ref[k]);
    for (int i = 0; i < 4; ++i)
      rep.info("element/threshold", fmt::format("N_L CSR {:.2f}, γ_tv = {:g} (ref: γ_tv = 0 [UT])", csr[i], kDefaultGammaTv),
               run_stress_controlled({}, o, csr[i]).N_L, cols[0].N[i]);
  }
  // α, β sensitivity at CSR 0.21.
  const double alpha[] = {0.07, 0.10, 0.14, 0.20};
  const double b102[] = {36, 25.5, 18.5, 13}, b0[] = {17, 12, 8.5, 6};
  for (int i = 0; i < 4; ++i) {
    Material m;
    m.alpha = alpha[i];
    rep.check_abs("element/driver_exact", fmt::format("N_L CSR 0.21 α={:.2f} β=1.02", alpha[i]),
                  run_stress_controlled(m, {}, 0.21).N_L, b102[i], 0.0);
    m.beta = 0;
    rep.check_abs("element/driver_exact", fmt::format("N_L CSR 0.21 α={:.2f} β=0", alpha[i]),
                  run_stress_controlled(m, {}, 0.21).N_L, b0[i], 0.0);
  }
}

ryudo::verification::VerifyRegistrar reg(
    "element",
    "Iwan closed form and discrete M=50, pore law and the 0-D cyclic element driver vs theory.md [UT]",
    [](Report& rep) {
      closed_form_rows(rep);
      comparison_rows(rep);
      pore_rows(rep);
      driver_rows(rep);
    });

}  // namespace
