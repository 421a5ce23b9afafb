// ryudo verify pile-dem: the five single-pile cases (cases/single_pile/case1..5.toml) run through the
// pipeline, their beam profiles against Chang's equation for the 10 m free-tip pile with (a) k_h from
// the JRA formula (E0 = 100 MN/m², Table 5's E of the soil, α = 1, B = D = 0.30 m) and (b) the k_h whose head
// deflection equals the DEM's. (a) is the independent reference (#20 item 8): the PASS/FAIL rows of Cases 3 and 5
// (the cases the paper finds matching Chang) are the seed means of head deflection, M_max and its depth against
// Chang (a), 15 %. (b) is fitted to the DEM's own head deflection, so it only says whether the DEM pile bends like
// a Winkler beam at all: INFO. α = 1 is JRA's α for E0 from an in-situ static test (the plate-load test, or SPT's
// 2800 N) under a normal (static) load; the head load here is static and Table 5's E is the modulus of the soil in
// place, not of a laboratory specimen (JRA: α = 4 for E0 from triaxial/unconfined or borehole tests, which read the
// ground softer) nor a seismic case (α = 2, as INFO). Before the cases: the settled soil's own E, measured in situ on
// each seed's packing (soil_modulus.hpp: an oedometric self-weight increment in the middle third of the box),
// against Table 5's 100 MN/m² (10 %), and Chang (a) with that E as INFO.
// What is compared is the response to the head load: the profile at equilibrium
// minus the seated profile (the first rows of pile_0.csv, written before the load starts; seating
// alone moves the head by a few mm and leaves moments in the pile). Chang's pile is the model's:
// the head (load point) pile_ground_below_head_m above the ground surface of the settled discs
// (h, measured at install), L − h below it; depths from that surface. Every case runs with K packing
// seeds (RYUDO_VERIFY_SEEDS, `ryudo verify --seeds K`, default 5), each seed against its own Chang (its h,
// its fitted k_h); the checks are on the seed mean of DEM / Chang. About 10 s per case and seed on one
// core (Case 2 about 60 s).
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/atomic_file.hpp"
#include "coupling/pipeline.hpp"
#include "coupling/simple_shear.hpp"
#include "io/case.hpp"
#include "io/spec_run.hpp"
#include "verification/paths.hpp"
#include "verification/chang/chang.hpp"
#include "verification/pile_dem/peak.hpp"
#include "verification/pile_dem/soil_modulus.hpp"
#include "verification/report.hpp"

namespace ryudo::verification {
namespace {

struct Prof {
  std::vector<double> d, w, M;
};
// The numeric rows of a CSV file after its header line (rows shorter than min_cols are skipped).
std::vector<std::vector<double>> csv_rows(const std::filesystem::path& p, std::size_t min_cols = 0) {
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
    if (v.size() >= min_cols) rows.push_back(v);
  }
  return rows;
}
// The first (seated, t = 0) and the last (equilibrium) profile of a pile_k.csv.
std::pair<Prof, Prof> first_last_profile(const std::filesystem::path& p) {
  const auto rows = csv_rows(p);
  std::pair<Prof, Prof> pr;
  if (rows.empty()) return pr;
  for (auto [t, out] : {std::pair{rows.front()[0], &pr.first}, std::pair{rows.back()[0], &pr.second}})
    for (auto& r : rows)
      if (r[0] == t) out->d.push_back(r[1]), out->w.push_back(r[2]), out->M.push_back(r[5]);
  return pr;
}
// pile_k_py.csv at its first (seated) and last (equilibrium) time: depth, p (N/m per m), m_soil (N m/m per m),
// and m_soil's bond parts: bond moments (rot) and bond shear × arm (N m/m per m; 0 where the file has none).
struct Py {
  std::vector<double> d, p, m, rot, sh;
};
std::pair<Py, Py> first_last_py(const std::filesystem::path& path) {
  const auto rows = csv_rows(path, 5);
  std::pair<Py, Py> pr;
  if (rows.empty()) return pr;
  for (auto [t, out] : {std::pair{rows.front()[0], &pr.first}, std::pair{rows.back()[0], &pr.second}})
    for (auto& r : rows)
      if (r[0] == t) {
        out->d.push_back(r[1]), out->p.push_back(r[3]), out->m.push_back(r[4]);
        out->rot.push_back(r.size() > 6 ? r[5] : 0.0), out->sh.push_back(r.size() > 6 ? r[6] : 0.0);
      }
  return pr;
}
double summary_number(const std::filesystem::path& p, const std::string& key) {
  std::ifstream f(p);
  std::stringstream ss;
  ss << f.rdbuf();
  const std::string s = ss.str();
  const auto i = s.find("\"" + key + "\"");
  if (i == std::string::npos) return NAN;
  return std::stod(s.substr(s.find(':', i) + 1));
}

// Packing seeds per case: RYUDO_VERIFY_SEEDS (ryudo verify --seeds K), default 5.
int seed_count() {
  const char* e = std::getenv("RYUDO_VERIFY_SEEDS");
  if (!e || !*e) return 5;
  char* end = nullptr;
  const long k = std::strtol(e, &end, 10);
  if (*end || k < 1 || k > 100)
    throw InputError("", "RYUDO_VERIFY_SEEDS", fmt::format("\"{}\"", e), "a whole number of seeds from 1 to 100 (ryudo verify --seeds K)");
  return static_cast<int>(k);
}

constexpr double kEI = 2.06e11 * 1.49e-4, kH = 1e5, kB = 0.30, kL = 10.0;  // Table 5's pile and load
constexpr double kE0 = 1.0e8;  // Table 5's E of the soil (Pa), JRA's E0
constexpr double kAlphaStatic = 1.0, kAlphaSeismic = 2.0;  // JRA's α for E0 from an in-situ static test (normal, seismic)

// Chang's finite pile of Table 5 with k_h, its head h above the ground
chang::FinitePile chang_pile(double kh, double h) {
  chang::Pile p;
  p.EI = kEI; p.kh = kh; p.B = kB; p.H = kH; p.h = h; p.head = chang::Head::Free;
  return chang::FinitePile(p, kL - h, chang::Tip::Free);
}

// k_h whose Chang head deflection equals y0 (bisection in log k_h)
double fit_kh(double y0, double h) {
  double lo = std::log(1e3), hi = std::log(1e11);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (chang_pile(std::exp(mid), h).y_head() > y0 ? lo : hi) = mid;
  }
  return std::exp(0.5 * (lo + hi));
}

// per seed: the DEM figures and their ratios to Chang (b) with the seed's own h and fitted k_h
struct SeedFigures {
  std::vector<double> y0s, Ms, zs, Mbs, zbs, rMs, rzs, rMn, rzn, hs, ras;
  // against Chang (a), JRA α = 1: y0, M_max and its depth ratios; y0 against α = 2 and against the measured soil E
  std::vector<double> rMa, rza, ras2, rasE;
};
// The JRA references of the run: α = 1 and 2 with Table 5's E0, α = 1 with the seed-mean E measured in situ
struct JraRefs {
  chang::JraResult a1, a2, measured;
};

// What a Winkler beam (Chang) leaves out: the DEM's soil also puts a moment on the turning pile
// (the proxies' torque, m_soil). Statics from the free head with the load's nodal reactions: the
// moment of the head load and the lateral reactions alone, and with the soil moments (≈ the beam's M).
void soil_moment_rows(Report& rep, const std::string& cn, const std::filesystem::path& run_dir, double khb,
                      const chang::FinitePile& b, const chang::Extremum& eb, double Mm, double xm) {
  const auto [py0, py1] = first_last_py(run_dir / "pile_0_py.csv");
  if (py1.d.size() == py0.d.size() && py1.d.size() > 2) {
    const auto& z = py1.d;
    const size_t n = z.size();
    std::vector<double> trib(n), dp(n), dm(n), dr(n), ds(n);
    for (size_t i = 0; i < n; ++i) {
      trib[i] = 0.5 * ((i > 0 ? z[i] - z[i - 1] : 0.0) + (i + 1 < n ? z[i + 1] - z[i] : 0.0));
      dp[i] = (py1.p[i] - py0.p[i]) * trib[i];
      dm[i] = (py1.m[i] - py0.m[i]) * trib[i];
      dr[i] = (py1.rot[i] - py0.rot[i]) * trib[i];
      ds[i] = (py1.sh[i] - py0.sh[i]) * trib[i];
    }
    std::vector<double> lat(n), with(n);
    double m3 = 0, r3 = 0, s3 = 0, r_top = 0;
    for (size_t k = 0; k < n; ++k) {
      double l = kH * (z[k] - z[0]), wm = 0;
      for (size_t i = 0; i < k; ++i) l -= dp[i] * (z[k] - z[i]), wm += dm[i];
      lat[k] = l, with[k] = l - wm - 0.5 * dm[k];
      if (z[k] < 3.0) m3 += dm[k], r3 += dr[k], s3 += ds[k];
      if (z[k] < eb.x) r_top += dp[k];
    }
    const Peak pl = peak_of(z, lat), pw = peak_of(z, with);
    rep.info(cn, "M_max of the head load and lateral reactions alone vs Chang fitted (N m/m)", pl.M, eb.M);
    rep.info(cn, "its depth vs Chang fitted (m)", pl.z, eb.x);
    rep.info(cn, "M_max with the soil moments too (statics; the beam's M_max above) (N m/m)", pw.M, Mm);
    rep.info(cn, "its depth (m)", pw.z, xm);
    rep.info(cn, "soil moment on the pile in the top 3 m (N m/m)", m3);
    // its parts: the bonds' moments (relative rotation, k̄_n I Δθ), the bonds' shear × arm, and the
    // contacts' (shear × arm, rolling: the rest)
    rep.info(cn, "  of it: bond moments (relative rotation) (N m/m)", r3);
    rep.info(cn, "  of it: bond shear x arm (N m/m)", s3);
    rep.info(cn, "  of it: contacts (shear x arm, rolling) (N m/m)", m3 - r3 - s3);
    // Chang's reaction above its own depth of M_max: k_h B ∫ y dz
    double rc = 0;
    const int N = 400;
    for (int i = 0; i < N; ++i) rc += khb * kB * b.y((i + 0.5) * eb.x / N) * eb.x / N;
    rep.info(cn, "lateral reaction above Chang's depth of M_max vs Chang (N/m)", r_top, rc);
  }
}

// One seed's run of case `cn`: its rows (and, for the first seed, the breakdown); its figures into F
void seed_rows(Report& rep, const std::string& cn, const std::string& sn, bool first, const std::filesystem::path& run_dir,
               const JraRefs& refs, SeedFigures& F) {
  const chang::JraResult& jra = refs.a1;
  const auto [seat, end] = first_last_profile(run_dir / "pile_0.csv");
  const double h = summary_number(run_dir / "summary.json", "pile_ground_below_head_m");
  if (end.M.empty() || seat.M.size() != end.M.size() || !(h >= 0)) {
    rep.check_true(sn, "pile_0.csv with a seated and an equilibrium profile, summary.json ground level", false, 0.0, 1.0);
    return;
  }
  // the load's response: equilibrium − seated
  std::vector<double> w(end.w.size()), M(end.M.size());
  for (size_t i = 0; i < w.size(); ++i) w[i] = end.w[i] - seat.w[i], M[i] = end.M[i] - seat.M[i];
  const Peak pk = peak_of(end.d, M);
  size_t kt = 0;
  for (size_t i = 0; i < M.size(); ++i)
    if (std::fabs(end.M[i]) > std::fabs(end.M[kt])) kt = i;
  const double y0 = w.front(), Mm = pk.M, xm = pk.z;
  const double khb = fit_kh(y0, h);
  const auto b = chang_pile(khb, h);
  const auto eb = b.max_abs_moment();
  const auto a = chang_pile(jra.kh, h);
  const auto ea = a.max_abs_moment();
  F.y0s.push_back(y0), F.Ms.push_back(Mm), F.zs.push_back(xm), F.Mbs.push_back(eb.M), F.zbs.push_back(eb.x), F.hs.push_back(h);
  F.rMs.push_back(Mm / eb.M - 1), F.rzs.push_back(xm / eb.x - 1);
  F.rMn.push_back(pk.M_node / eb.M - 1), F.rzn.push_back(pk.z_node / eb.x - 1);
  F.ras.push_back(y0 / a.y_head());
  F.rMa.push_back(Mm / ea.M), F.rza.push_back(xm / ea.x);
  F.ras2.push_back(y0 / chang_pile(refs.a2.kh, h).y_head());
  if (refs.measured.kh > 0) F.rasE.push_back(y0 / chang_pile(refs.measured.kh, h).y_head());
  rep.info(sn, "head above the ground surface h (m)", h);
  rep.info(sn, "head deflection vs Chang JRA (m)", y0, a.y_head());
  rep.info(sn, "M_max vs Chang JRA (N m/m)", Mm, ea.M);
  rep.info(sn, "depth of M_max vs Chang JRA (m)", xm, ea.x);
  rep.info(sn, "k_h fitted to the head deflection (N/m3)", khb);
  rep.info(sn, "M_max vs Chang fitted k_h (N m/m)", Mm, eb.M);
  rep.info(sn, "depth of M_max vs Chang fitted k_h (m)", xm, eb.x);
  rep.info(sn, "M_max at the node vs Chang fitted k_h (N m/m)", pk.M_node, eb.M);
  rep.info(sn, "depth of the node of M_max vs Chang fitted k_h (m)", pk.z_node, eb.x);
  if (!first) return;
  // the first seed (the case file's): the breakdown (its h, y0, k_h and M_max rows are the seed's above)
  rep.info(cn, "head drift while seating (m)", seat.w.front());
  rep.info(cn, "beam node spacing (m), the resolution of the depth of M_max at the nodes", end.d.size() > 1 ? end.d[1] - end.d[0] : NAN);
  rep.info(cn, "M_max incl. the seated moments (N m/m)", end.M[kt]);
  rep.info(cn, "depth of M_max incl. the seated moments (m)", end.d[kt]);
  rep.info(cn, "k_h JRA (N/m3)", jra.kh);
  soil_moment_rows(rep, cn, run_dir, khb, b, eb, Mm, xm);
}

// Over the seeds of case `cn`: mean, sd and standard error, the checks (strict: Cases 3 and 5, against Chang with
// the JRA k_h); returns the seed mean of M_max / Chang fitted − 1
double seed_stat_rows(Report& rep, const std::string& cn, const SeedFigures& F, bool strict) {
  const auto& [y0s, Ms, zs, Mbs, zbs, rMs, rzs, rMn, rzn, hs, ras, rMa, rza, ras2, rasE] = F;
  // over the seeds: mean, sample standard deviation (n − 1) and standard error of the mean
  const std::string an = fmt::format("{}/seeds", cn);
  using coupling::sample_stats;
  const auto sy = sample_stats(y0s), sh = sample_stats(hs), sM = sample_stats(Ms), sz = sample_stats(zs);
  const auto sMb = sample_stats(Mbs), szb = sample_stats(zbs);
  const auto rM = sample_stats(rMs), rz = sample_stats(rzs), rMN = sample_stats(rMn), rzN = sample_stats(rzn), ra = sample_stats(ras);
  rep.info(an, "seeds run", static_cast<double>(y0s.size()));
  rep.info(an, "h mean (m)", sh.mean);
  rep.info(an, "h sd over seeds (m)", sh.sd);
  rep.info(an, "head deflection mean (m)", sy.mean);
  rep.info(an, "head deflection sd over seeds (m)", sy.sd);
  const auto rMA = sample_stats(rMa), rzA = sample_stats(rza), ra2 = sample_stats(ras2);
  rep.info(an, "head deflection / Chang JRA: sd over seeds", ra.sd);
  rep.info(an, "head deflection / Chang JRA: standard error of the mean", ra.se);
  rep.info(an, "M_max / Chang JRA: standard error of the mean", rMA.se);
  rep.info(an, "depth of M_max / Chang JRA: standard error of the mean", rzA.se);
  rep.info(an, "head deflection / Chang JRA alpha = 2 (seismic), seed mean", ra2.mean, 1.0);
  if (rasE.size() == y0s.size()) rep.info(an, "head deflection / Chang JRA with the soil E measured in situ, seed mean", sample_stats(rasE).mean, 1.0);
  rep.info(an, "M_max mean (N m/m) vs Chang fitted mean", sM.mean, sMb.mean);
  rep.info(an, "M_max sd over seeds (N m/m)", sM.sd);
  rep.info(an, "depth of M_max mean (m) vs Chang fitted mean", sz.mean, szb.mean);
  rep.info(an, "depth of M_max sd over seeds (m)", sz.sd);
  rep.info(an, "M_max / Chang fitted - 1: standard error of the mean", rM.se);
  rep.info(an, "depth / Chang fitted - 1: standard error of the mean", rz.se);
  rep.info(an, "at the nodes: M_max / Chang fitted, seed mean", 1 + rMN.mean, 1.0);
  rep.info(an, "at the nodes: depth / Chang fitted, seed mean", 1 + rzN.mean, 1.0);
  // the independent reference: Chang with the JRA k_h of Table 5's soil (E0 = 1e8 Pa, α = 1)
  const std::string y0q = "head deflection / Chang JRA, seed mean", Mq = "M_max / Chang JRA k_h, seed mean",
                    zq = "depth of M_max / Chang JRA k_h, seed mean";
  if (strict) {
    rep.check(an, y0q, ra.mean, 1.0, 0.15);
    rep.check(an, Mq, rMA.mean, 1.0, 0.15);
    rep.check(an, zq, rzA.mean, 1.0, 0.15);
  } else {
    rep.info(an, y0q, ra.mean, 1.0);
    rep.info(an, Mq, rMA.mean, 1.0);
    rep.info(an, zq, rzA.mean, 1.0);
  }
  // fitted to the DEM's own head deflection: whether the DEM pile bends like a Winkler beam (not a check)
  rep.info(an, "M_max / Chang fitted k_h, seed mean", 1 + rM.mean, 1.0);
  rep.info(an, "depth of M_max / Chang fitted k_h, seed mean", 1 + rz.mean, 1.0);
  return rM.mean;
}

// The settled soil's E in situ on each seed's packing of Case 1 (the soil keys of Cases 1-5 are the same and are
// packed and settled before any pile or modifier): rows per seed and over the seeds; returns the seed-mean E (Pa)
double soil_modulus_rows(Report& rep, const std::filesystem::path& file, int K) {
  const auto base = io::CaseFile::load(file);
  const long seed0 = io::read_run_specs(base).run.seed;
  std::vector<double> E, Eu, M, lam, nu;
  const std::string an = "pile-dem/soil";
  for (int j = 0; j < K; ++j) {
    const auto cs = j == 0 ? base : io::CaseFile::load(file, {fmt::format("run.seed={}", seed0 + j)});
    const SoilModulus s = measure_soil_modulus(cs);
    const std::string sn = fmt::format("{}/seed{}", an, seed0 + j);
    if (j == 0) {
      rep.info(an, "window x from (m)", s.x_lo, s.x_hi);
      rep.info(an, "window y from (m)", s.y_lo, s.y_hi);
      rep.info(an, "discs in the box, in the window's x range", static_cast<double>(s.discs), static_cast<double>(s.window_discs));
    }
    rep.info(sn, "unbalanced ratio after settling, after the first rest", s.settle_ratio, s.rest_ratio);
    rep.info(sn, "K0 = sxx/syy before the increment", s.K0);
    rep.info(sn, "self-weight increment: integral dsyy / syy (gravity +10 %)", s.loading.dsyy_ratio, 0.1);
    rep.info(sn, "mean vertical strain of the increment", s.loading.strain);
    rep.info(sn, "loading: constrained modulus M (Pa)", s.loading.M);
    rep.info(sn, "loading: lambda = dsxx/deps_yy (Pa)", s.loading.lambda);
    rep.info(sn, "loading: nu", s.loading.nu);
    rep.info(sn, "loading: E (Pa) vs Table 5", s.loading.E, kE0);
    rep.info(sn, "unloading: M (Pa)", s.unloading.M);
    rep.info(sn, "unloading: E (Pa) vs Table 5", s.unloading.E, kE0);
    rep.info(sn, "unloading: nu", s.unloading.nu);
    E.push_back(s.loading.E), Eu.push_back(s.unloading.E), M.push_back(s.loading.M), lam.push_back(s.loading.lambda),
        nu.push_back(s.loading.nu);
  }
  using coupling::sample_stats;
  const auto sE = sample_stats(E), sEu = sample_stats(Eu), sM = sample_stats(M), sl = sample_stats(lam), sn = sample_stats(nu);
  rep.info(an, "seeds", static_cast<double>(K));
  rep.info(an, "loading: M seed mean (Pa), sd", sM.mean, sM.sd);
  rep.info(an, "loading: lambda seed mean (Pa), sd", sl.mean, sl.sd);
  rep.info(an, "loading: nu seed mean, sd", sn.mean, sn.sd);
  rep.info(an, "loading: E sd over seeds (Pa), standard error", sE.sd, sE.se);
  rep.info(an, "unloading: E seed mean (Pa) vs Table 5", sEu.mean, kE0);
  rep.info(an, "unloading: E sd over seeds (Pa), standard error", sEu.sd, sEu.se);
  // the soil the JRA reference assumes: Table 5's E, 10 % (the in-situ tolerance of #20 items 1 and 6)
  rep.check(an, "E of the settled soil in situ (loading), seed mean, vs Table 5 (Pa)", sE.mean, kE0, 0.10);
  return sE.mean;
}

void run(Report& rep) {
  const auto out = out_root() / "verification" / "pile_dem";  // under ryudo verify --out
  const int K = seed_count();
  rep.info("pile-dem", "packing seeds per case (ryudo verify --seeds K)", K);
  JraRefs refs;
  refs.a1 = chang::jra_kh(kE0, kAlphaStatic, kEI, kB, 0.30);
  refs.a2 = chang::jra_kh(kE0, kAlphaSeismic, kEI, kB, 0.30);
  const double E_soil = soil_modulus_rows(rep, project_file("cases/single_pile/case1.toml"), K);
  if (E_soil > 0) refs.measured = chang::jra_kh(E_soil, kAlphaStatic, kEI, kB, 0.30);
  rep.info("pile-dem", "k_h JRA: E0 = Table 5's, alpha = 1 (the reference) (N/m3)", refs.a1.kh);
  rep.info("pile-dem", "k_h JRA: alpha = 2 (seismic) (N/m3)", refs.a2.kh);
  rep.info("pile-dem", "k_h JRA: alpha = 1, E0 = the soil's E measured in situ (N/m3)", refs.measured.kh);
  double dM4 = NAN, dM5 = NAN;
  // the run folders of this verify, for tools/fig_pile.py (older seed folders may lie beside them)
  std::string manifest = "case,seed,folder\n";
  for (int c = 1; c <= 5; ++c) {
    const auto file = project_file(fmt::format("cases/single_pile/case{}.toml", c));  // $RYUDO_ROOT, else the source tree
    const std::string cn = fmt::format("pile-dem/case{}", c);
    const bool strict = c == 3 || c == 5;
    SeedFigures F;
    const auto base = io::CaseFile::load(file);
    const long seed0 = io::read_run_specs(base).run.seed;
    for (int j = 0; j < K; ++j) {
      std::vector<std::string> ov;
      if (j > 0) {
        ov.push_back(fmt::format("run.seed={}", seed0 + j));
        ov.push_back(fmt::format("run.name=\"{}_seed{}\"", base.name(), seed0 + j));
      }
      const auto cs = j == 0 ? base : io::CaseFile::load(file, ov);
      coupling::RunOptions o;
      o.out_root = out;
      o.threads = 1;
      coupling::run_case(cs, o);
      manifest += fmt::format("{},{},{}\n", c, seed0 + j, cs.name());
      seed_rows(rep, cn, fmt::format("{}/seed{}", cn, seed0 + j), j == 0, out / cs.name(), refs, F);
    }
    if (F.y0s.empty()) continue;
    const double rM = seed_stat_rows(rep, cn, F, strict);
    if (c == 4) dM4 = std::fabs(rM);
    if (c == 5) dM5 = std::fabs(rM);
  }
  write_file_atomic(out / "runs.csv", manifest);
  rep.info("pile-dem/case4-vs-case5", "|ΔM_max| case 4 vs case 5 (fitted, seed mean; paper: case 4 larger)", dM4, dM5);
}

VerifyRegistrar reg("pile-dem", "single pile in DEM soil (Table 5, Cases 1-5) vs Chang's equation", run);

}  // namespace
}  // namespace ryudo::verification
