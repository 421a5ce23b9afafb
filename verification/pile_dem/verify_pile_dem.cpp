// ryudo verify pile-dem: the five single-pile cases (cases/single_pile/case1..5.toml) run through the
// pipeline, their beam profiles against Chang's equation for the 10 m free-tip pile with (a) k_h from
// the JRA formula (E0 = 100 MN/m², α = 1, B = D = 0.30 m) and (b) the k_h whose head deflection
// equals the DEM's. About 5 s per case on one core.
#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "coupling/pipeline.hpp"
#include "io/case.hpp"
#include "verification/chang/chang.hpp"
#include "verification/report.hpp"

namespace ryudo::verification {
namespace {

struct Prof {
  std::vector<double> d, w, M;
};
Prof last_profile(const std::filesystem::path& p) {
  std::ifstream f(p);
  std::string line, last_t;
  std::getline(f, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(f, line)) {
    std::vector<double> v;
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) v.push_back(std::stod(c));
    rows.push_back(v);
  }
  Prof pr;
  if (rows.empty()) return pr;
  const double t = rows.back()[0];
  for (auto& r : rows)
    if (r[0] == t) pr.d.push_back(r[1]), pr.w.push_back(r[2]), pr.M.push_back(r[5]);
  return pr;
}

void run(Report& rep) {
  const double EI = 2.06e11 * 1.49e-4, H = 1e5, B = 0.30, L = 10.0;
  const auto out = std::filesystem::path("out") / "verification" / "pile_dem";
  const auto jra = chang::jra_kh(1e8, 1.0, EI, B, 0.30);
  auto pile = [&](double kh) {
    chang::Pile p;
    p.EI = EI; p.kh = kh; p.B = B; p.H = H; p.h = 0; p.head = chang::Head::Free;
    return chang::FinitePile(p, L, chang::Tip::Free);
  };
  double dM4 = NAN, dM5 = NAN;
  for (int c = 1; c <= 5; ++c) {
    const char* root = std::getenv("RYUDO_ROOT");  // the repository (default: the working directory)
    const auto file = std::filesystem::path(root ? root : ".") / "cases" / "single_pile" / fmt::format("case{}.toml", c);
    auto cs = io::CaseFile::load(file);
    coupling::RunOptions o;
    o.out_root = out;
    o.threads = 1;
    coupling::run_case(cs, o);
    const Prof pr = last_profile(out / cs.name() / "pile_0.csv");
    size_t k = 0;
    for (size_t i = 0; i < pr.M.size(); ++i)
      if (std::fabs(pr.M[i]) > std::fabs(pr.M[k])) k = i;
    const double y0 = pr.w.front(), Mm = pr.M[k], xm = pr.d[k];
    const std::string cn = fmt::format("pile-dem/case{}", c);
    const auto a = pile(jra.kh);
    const auto ea = a.max_abs_moment();
    rep.info(cn, "k_h JRA (N/m3)", jra.kh);
    rep.info(cn, "head deflection vs Chang JRA (m)", y0, a.y_head());
    rep.info(cn, "M_max vs Chang JRA (N m/m)", Mm, ea.M);
    rep.info(cn, "depth of M_max vs Chang JRA (m)", xm, ea.x);
    // (b) k_h fitted to the DEM head deflection (bisection in log k_h)
    double lo = std::log(1e3), hi = std::log(1e11);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (pile(std::exp(mid)).y_head() > y0 ? lo : hi) = mid;
    }
    const double khb = std::exp(0.5 * (lo + hi));
    const auto b = pile(khb);
    const auto eb = b.max_abs_moment();
    rep.info(cn, "k_h fitted to the head deflection (N/m3)", khb);
    const bool strict = c == 3 || c == 5;
    if (strict) {
      rep.check(cn, "M_max vs Chang fitted k_h (N m/m)", Mm, eb.M, 0.15);
      rep.check(cn, "depth of M_max vs Chang fitted k_h (m)", xm, eb.x, 0.15);
    } else {
      rep.info(cn, "M_max vs Chang fitted k_h (N m/m)", Mm, eb.M);
      rep.info(cn, "depth of M_max vs Chang fitted k_h (m)", xm, eb.x);
    }
    if (c == 4) dM4 = std::fabs(Mm - eb.M) / std::fabs(eb.M);
    if (c == 5) dM5 = std::fabs(Mm - eb.M) / std::fabs(eb.M);
  }
  rep.info("pile-dem/case4-vs-case5", "|ΔM_max| case 4 vs case 5 (fitted; paper: case 4 larger)", dM4, dM5);
}

VerifyRegistrar reg("pile-dem", "single pile in DEM soil (Table 5, Cases 1-5) vs Chang's equation", run);

}  // namespace
}  // namespace ryudo::verification
