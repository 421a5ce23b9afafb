// `ryudo verify spectra`: the Nigam–Jennings recursion (theory.md §7) against its closed-form SDOF
// checks, and PSA against PEER NGA-West2's own spectra for the four Chino Hills components
// (shared/data/reference/response_spectra/peer_nga_west2.json.gz; h1 = fnames[0] = 360,
// h2 = fnames[1] = 090).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/motion.hpp"
#include "io/motion_spectrum.hpp"
#include "io/paths.hpp"
#include "verification/report.hpp"
#include "verification/spectra/json_lite.hpp"

namespace ryudo::verification {
namespace {

using io::kGravity;

// Tolerances (docs/motions.md states each with its reason).
constexpr double kConstTolM = 1e-14;     // theory §7: recursion error at machine precision
constexpr double kHarmTolExact = 1e-6;   // vs the piecewise-linear (sinc²-reduced) amplitude
constexpr double kHarmTolClosed = 1e-4;  // vs the continuous closed form
constexpr double kPeerTol = 1e-4;        // PSA vs PEER at 5 %, 0.05–5 s (issue 7)
// RotD50 at 2 % vs PEER (0.05–5 s): PEER's file prints 5 significant figures, so its rounding alone
// is up to 5e-5 relative; 180 angles at 1° with the median interpolated between the two middle order
// statistics, as PEER's RotD50 (Boore 2010). The same code against PEER's 5 % RotD50 checks the
// rotation step where h1/h2 are known to agree to 4e-6 (docs/motions.md). Stated tolerance: 1e-4.
constexpr double kRotdTol = 1e-4;
constexpr double kTmin = 0.05, kTmax = 5.0;

void sdof_constant(Report& rep) {
  // theory §7: a_g = a0 from rest, T = 0.5 s, ζ = 0.05, Δt = 0.01 s, 0–20 s.
  const double T = 0.5, z = 0.05, dt = 0.01, a0 = 1.0;
  const size_t n = 2001;
  std::vector<double> a(n, a0);
  const auto h = io::sdof_response(a, dt, T, z);
  const double w = 2 * M_PI / T, wd = w * std::sqrt(1 - z * z), q = z / std::sqrt(1 - z * z);
  double err = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = dt * double(i);
    const double u = -(a0 / (w * w)) * (1 - std::exp(-z * w * t) * (std::cos(wd * t) + q * std::sin(wd * t)));
    err = std::max(err, std::fabs(h.u[i] - u));
  }
  rep.check_abs("spectra/sdof_constant", "max |u - closed form| 0-20 s (m)", err, 0.0, kConstTolM);
}

void sdof_harmonic(Report& rep) {
  // theory §7: a_g = sin Ωt, T_n = 1 s, ζ = 0.05, forcing period 0.8 s (r = 1.25), Δt = 0.002 s, 0–40 s.
  const double Tn = 1.0, z = 0.05, Tf = 0.8, dt = 0.002;
  const double w = 2 * M_PI / Tn, W = 2 * M_PI / Tf, r = W / w;
  const size_t n = 20001;
  std::vector<double> a(n);
  for (size_t i = 0; i < n; ++i) a[i] = std::sin(W * dt * double(i));
  const auto h = io::sdof_response(a, dt, Tn, z);
  double umax = 0, amax = 0;
  for (size_t i = 0; i < n; ++i)
    if (dt * double(i) >= 39.2 - 1e-12) {
      umax = std::max(umax, std::fabs(h.u[i]));
      amax = std::max(amax, std::fabs(h.a_abs[i]));
    }
  const double den = std::sqrt((1 - r * r) * (1 - r * r) + (2 * z * r) * (2 * z * r));
  const double u_closed = (1 / (w * w)) / den;
  const double a_closed = std::sqrt(1 + (2 * z * r) * (2 * z * r)) / den;
  const double x = W * dt / 2, sinc2 = std::pow(std::sin(x) / x, 2);
  rep.check("spectra/sdof_harmonic", "closed-form |u| amplitude vs theory [UT] (m)", u_closed, 0.04395930, 1e-7);
  rep.check("spectra/sdof_harmonic", "closed-form |a_abs| amplitude vs [UT] (m/s2)", a_closed, 1.748949, 1e-6);
  // Steady amplitude of the recursion: least-squares fit A sin Ωt + B cos Ωt over 36-40 s (five forcing
  // periods, four natural periods: the decaying free transient is orthogonal to both over it).
  double ss = 0, cc = 0, sc = 0, us = 0, uc = 0;
  for (size_t i = 0; i < n; ++i) {
    const double t = dt * double(i);
    if (t < 36.0 - 1e-12) continue;
    const double si = std::sin(W * t), co = std::cos(W * t);
    ss += si * si, cc += co * co, sc += si * co, us += h.u[i] * si, uc += h.u[i] * co;
  }
  const double det = ss * cc - sc * sc;
  const double A = (us * cc - uc * sc) / det, B = (uc * ss - us * sc) / det;
  rep.check("spectra/sdof_harmonic", "LS amplitude 36-40 s vs closed form*sinc2 (m)", std::hypot(A, B),
            u_closed * sinc2, kHarmTolExact);
  // The sampled maximum misses the crest by up to (ΩΔt/2)²/2 = 3.1e-5 relative, hence only the 1e-4 row.
  rep.check("spectra/sdof_harmonic", "max|u| 39.2-40 s vs closed form (m)", umax, u_closed, kHarmTolClosed);
  rep.check("spectra/sdof_harmonic", "max|a_abs| 39.2-40 s vs closed form (m/s2)", amax, a_closed, kHarmTolClosed);
}

void sdof_properties(Report& rep, const io::MotionRecord& rec) {
  // zero input -> zero response; linearity in a_g; T -> 0: PSA -> PGA.
  std::vector<double> zero(rec.acc.size(), 0.0);
  const auto z0 = io::spectrum_point(zero, rec.dt, 1.0, 0.05);
  rep.check_abs("spectra/sdof_properties", "zero input: S_d at T = 1 s (m)", z0.sd_m, 0.0, 0.0);
  std::vector<double> scaled(rec.acc);
  for (double& v : scaled) v *= 2.5;
  double lin = 0;
  for (double T : {0.1, 1.0, 3.0}) {
    const double p1 = io::spectrum_point(rec.acc, rec.dt, T, 0.05).psa_m_per_s2;
    const double p2 = io::spectrum_point(scaled, rec.dt, T, 0.05).psa_m_per_s2;
    lin = std::max(lin, std::fabs(p2 - 2.5 * p1) / (2.5 * p1));
  }
  rep.check_abs("spectra/sdof_properties", "linearity: max rel |PSA(2.5a) - 2.5 PSA(a)|", lin, 0.0, 1e-12);
  const auto st = io::motion_stats(rec.acc, rec.dt);
  const double p0 = io::spectrum_point(rec.acc, rec.dt, 1e-3, 0.05).psa_m_per_s2;
  rep.check("spectra/sdof_properties", "PSA(T = 0.001 s) vs PGA (m/s2)", p0, st.pga_m_per_s2, 1e-3);
}

std::string short_name(const std::string& fname) {
  // RSN8883_14383980_13849360.AT2 -> RSN8883_360
  const auto us = fname.find('_');
  const std::string rsn = fname.substr(0, us);
  const auto dot = fname.rfind('.');
  return rsn + "_" + fname.substr(dot - 3, 3);
}

void peer_comparison(Report& rep) {
  const auto root = io::shared_root() / "data";
  const auto ref_path = root / "reference" / "response_spectra" / "peer_nga_west2.json.gz";
  const auto doc = json::parse(json::gunzip_file(ref_path), ref_path.string());
  for (const auto& rec_ref : doc.arr) {
    const std::vector<double> periods = rec_ref.at("period").numbers();
    const auto& fn = rec_ref.at("fnames").arr;
    const std::string rsn = fmt::format("RSN{}", int(rec_ref.at("rsn").num));
    std::vector<io::MotionRecord> comp;
    for (const auto& f : fn) comp.push_back(io::read_motion(root / "ground_motions" / "chino_hills_2008" / f.str));
    std::vector<size_t> idx;
    std::vector<double> tp;
    for (size_t k = 0; k < periods.size(); ++k)
      if (periods[k] >= kTmin - 1e-12 && periods[k] <= kTmax + 1e-12) idx.push_back(k), tp.push_back(periods[k]);
    for (const auto& sp : rec_ref.at("spectra").arr) {
      const double damping = sp.at("damping").num;
      const std::string pct = fmt::format("{:g}pct", damping * 100);
      for (int c = 0; c < 2; ++c) {
        const std::string key = c == 0 ? "h1" : "h2";
        if (!sp.has(key)) continue;
        const auto ref = sp.at(key).numbers();
        const auto s = io::response_spectrum(comp[size_t(c)].acc, comp[size_t(c)].dt, tp, damping);
        const std::string cname = fmt::format("spectra/{}_{}_{}", short_name(fn[size_t(c)].str), key, pct);
        double worst = 0;
        for (size_t j = 0; j < idx.size(); ++j) {
          const auto& row = rep.check(cname, fmt::format("PSA(T={:g} s) [g]", tp[j]), s[j].psa_m_per_s2 / kGravity,
                                      ref[idx[j]], kPeerTol);
          worst = std::max(worst, row.rel_error);
        }
        rep.info(cname, "max rel error over 0.05-5 s", worst);
      }
      if (sp.has("rotd50")) {
        const auto ref = sp.at("rotd50").numbers();
        const auto r = io::rotd50_psa(comp[0].acc, comp[1].acc, comp[0].dt, tp, damping);
        const std::string cname = fmt::format("spectra/{}_rotd50_{}", rsn, pct);
        double worst = 0;
        for (size_t j = 0; j < idx.size(); ++j) {
          const auto& row =
              rep.check(cname, fmt::format("RotD50 PSA(T={:g} s) [g]", tp[j]), r[j] / kGravity, ref[idx[j]], kRotdTol);
          worst = std::max(worst, row.rel_error);
        }
        rep.info(cname, "max rel error over 0.05-5 s", worst);
      }
    }
  }
}

void run(Report& rep) {
  sdof_constant(rep);
  sdof_harmonic(rep);
  const auto kobe = io::read_motion(io::shared_root() / "data" / "ground_motions" / "kobe_1995" / "NIS090.AT2");
  sdof_properties(rep, kobe);
  peer_comparison(rep);
}

VerifyRegistrar reg("spectra",
                    "Nigam-Jennings SDOF closed forms; PSA vs PEER NGA-West2 (Chino Hills, 5 % h1/h2, 2 % and 5 % RotD50)",
                    run);

}  // namespace
}  // namespace ryudo::verification
