// ryudo verify slip: the circular-slip method against closed forms, Taylor's chart and the ACADS
// referee slope; Table 4 in both directions; the dike sections' Fs(kh) and Fs(Δu) as information.
// Each reference and its tolerance is stated in verification/slip/README.md.
#include <fmt/format.h>

#include <cmath>

#include "verification/report.hpp"
#include "verification/slip/sections.hpp"
#include "verification/table4.hpp"

namespace {
using namespace ryudo;
using namespace ryudo::slip;
using namespace ryudo::verification;
namespace ref = ryudo::verification::slipref;
constexpr double kDeg = M_PI / 180;

void infinite_slope(Report& rep) {
  // Dry cohesionless slope 1:2, φ = 30°: a large shallow circle tends to the planar slip,
  // Fs = tan φ / tan β, and with k_h: Fs = (cos β − k_h sin β) tan φ / (sin β + k_h cos β).
  const double beta = std::atan(0.5), phi = 30 * kDeg;
  Analyzer a(ref::infinite_slope(beta, phi));
  const Circle c = ref::shallow_circle(beta, 500, 600, 0.5);
  for (auto m : {Method::fellenius, Method::bishop})
    for (double kh : {0.0, 0.18}) {
      Options o;
      o.method = m;
      o.kh = kh;
      o.min_depth = 0.1;
      const double fs = a.evaluate_or_throw(c, o).Fs;
      const double expect = (std::cos(beta) - kh * std::sin(beta)) * std::tan(phi) /
                            (std::sin(beta) + kh * std::cos(beta));
      rep.check("slip/infinite_slope", fmt::format("Fs {} kh={:g} (R={:.0f} m, d=0.5 m)", to_string(m), kh, c.R), fs,
                expect, 0.01);
    }
}

double taylor_ns(double beta, Method m, Result* out = nullptr) {
  Analyzer a(ref::taylor_cut(beta));
  Options o;
  o.method = m;
  o.slices = 200;
  SearchOptions so;
  so.xc_min = 20;
  so.xc_max = 80;
  so.yc_min = 30.5;
  so.yc_max = 70;
  auto r = search(a, o, so);
  if (out) *out = r.critical;
  return ref::kTaylorC / (r.critical.Fs * ref::kTaylorGamma * ref::kTaylorH);
}

void taylor(Report& rep) {
  // Taylor (1937) φ = 0 toe circles: N_s = c / (Fs γ H) = 0.261 at β = 90°, 0.191 at β = 60°
  // (chart values, 3 digits: 1 %). For φ = 0 Bishop and Fellenius coincide.
  for (auto [beta_deg, ns] : {std::pair{90.0, 0.261}, std::pair{60.0, 0.191}}) {
    Result crit;
    const double f = taylor_ns(beta_deg * kDeg, Method::fellenius, &crit);
    rep.check("slip/taylor", fmt::format("N_s beta={:g} deg (phi=0, critical circle)", beta_deg), f, ns, 0.01);
    Analyzer a(ref::taylor_cut(beta_deg * kDeg));
    Options ob;
    ob.method = Method::bishop;
    ob.slices = 200;
    const double fb = a.evaluate(crit.circle, ob).Fs;
    rep.check("slip/taylor", fmt::format("Bishop = Fellenius for phi=0, beta={:g}", beta_deg), fb, crit.Fs, 1e-9);
  }
}

void acads(Report& rep) {
  Analyzer a(ref::acads_1a());
  Options ob, of;
  ob.method = Method::bishop;
  of.method = Method::fellenius;
  auto rb = search(a, ob);
  auto rf = search(a, of);
  rep.check("slip/acads_1a", "Fs Bishop, critical circle (referee 1.00)", rb.critical.Fs, ref::kAcadsReferee, 0.03);
  rep.info("slip/acads_1a", "Fs Fellenius, critical circle", rf.critical.Fs, ref::kAcadsReferee);
  rep.info("slip/acads_1a", "critical circle x_c [m]", rb.critical.circle.xc);
  rep.info("slip/acads_1a", "critical circle y_c [m]", rb.critical.circle.yc);
  rep.info("slip/acads_1a", "critical circle R [m]", rb.critical.circle.R);
  // Bishop ≥ Fellenius, on the Bishop critical circle and for the two minima
  const double ff_on_b = a.evaluate(rb.critical.circle, of).Fs;
  rep.check_true("slip/bishop_ge_fellenius", "Bishop >= Fellenius on the Bishop critical circle",
                 rb.critical.Fs >= ff_on_b, rb.critical.Fs, ff_on_b);
  rep.check_true("slip/bishop_ge_fellenius", "min Bishop >= min Fellenius (ACADS 1a)",
                 rb.critical.Fs >= rf.critical.Fs, rb.critical.Fs, rf.critical.Fs);
  // k_h = 0 → k_h > 0 lowers Fs monotonically (critical circle searched at each k_h)
  double prev = NAN, prev_kh = 0;
  for (double kh : {0.0, 0.05, 0.10, 0.18, 0.25}) {
    Options o = of;
    o.kh = kh;
    const double fs = search(a, o).critical.Fs;
    if (!std::isnan(prev))
      rep.check_true("slip/kh_monotonic", fmt::format("Fs(kh={:g}) < Fs(kh={:g}) (Fellenius, ACADS 1a)", kh, prev_kh),
                     fs < prev, fs, prev);
    prev = fs;
    prev_kh = kh;
  }
}

void table4_rows(Report& rep) {
  namespace t4 = ryudo::verification::table4;
  using t4::FsClass;
  using t4::Rule;
  using M4 = t4::Method;
  // The paper's inverse use (theory.md §8.3): 0.47H, 0.70H, 0.54H.
  struct Row { double s; Rule rule; double fs_hi; };
  for (auto r : {Row{0.47, Rule::interval, 0.8}, Row{0.47, Rule::nearest, 0.8}, Row{0.70, Rule::interval, 0.6},
                 Row{0.70, Rule::nearest, 0.6}, Row{0.54, Rule::interval, 0.6}, Row{0.54, Rule::nearest, 0.8}}) {
    const FsClass c = t4::from_settlement(M4::du, r.s, r.rule);
    rep.check_abs("slip/table4", fmt::format("s/H={:.2f} {} -> '{}': upper Fs", r.s, t4::to_string(r.rule), c.fs_text),
                  c.fs_hi, r.fs_hi, 0);
  }
  // Forward: Fs → settlement class (Fs(kh) has no 0.75H class).
  struct Fw { M4 m; double fs, s; };
  for (auto f : {Fw{M4::kh, 1.05, 0}, Fw{M4::kh, 0.9, 0.25}, Fw{M4::kh, 0.5, 0.5}, Fw{M4::du, 1.0, 0.25},
                 Fw{M4::du, 0.7, 0.5}, Fw{M4::du, 0.6, 0.75}, Fw{M4::du, 0.1, 0.75}})
    rep.check_abs("slip/table4", fmt::format("{} = {:g} -> settlement/H", t4::to_string(f.m), f.fs),
                  t4::from_fs(f.m, f.fs).settlement_over_H, f.s, 0);
  fmt::print("{}\n{}\n", t4::rule_text(M4::du, Rule::interval), t4::rule_text(M4::du, Rule::nearest));
}

void dikes(Report& rep) {
  // Information: the dike sections' safety factors (the side-by-side table in docs/slip.md).
  for (const auto& d : ref::dikes()) {
    Analyzer a(d.section);
    const std::string cn = "slip/" + d.name;
    for (auto m : {Method::fellenius, Method::bishop}) {
      Options okh, odu;
      okh.method = odu.method = m;
      okh.kh = 0.18;
      odu.excess_pressure = true;
      okh.through_x = odu.through_x = d.crest_x;
      const double fkh = search(a, okh, d.search).critical.Fs, fdu = search(a, odu, d.search).critical.Fs;
      rep.info(cn, fmt::format("Fs(kh=0.18) {} through crest", to_string(m)), fkh);
      rep.info(cn, fmt::format("Fs(du) {} through crest", to_string(m)), fdu);
      rep.info(cn, fmt::format("Fs(kh) {} -> settlement/H", to_string(m)),
               table4::from_fs(table4::Method::kh, fkh).settlement_over_H);
      rep.info(cn, fmt::format("Fs(du) {} -> settlement/H", to_string(m)),
               table4::from_fs(table4::Method::du, fdu).settlement_over_H);
    }
  }
}

VerifyRegistrar reg("slip", "circular slip: closed forms, Taylor, ACADS 1(a), Table 4, dike sections",
                    [](Report& rep) {
                      infinite_slope(rep);
                      taylor(rep);
                      acads(rep);
                      table4_rows(rep);
                      dikes(rep);
                    });
}  // namespace
