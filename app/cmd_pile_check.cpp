// ryudo pile-check PROFILE.csv --grade SKY400|SKY490|SKK400|SKK490|all [--seismic]
//   section: --case CASE.toml [--pile NAME|K] | --A A --Z Z | --D D --t t [--spacing s]
// PROFILE.csv header: time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m (extra columns
// allowed). σ = |N|/A + |M|/Z at every row; prints the utilisation per grade with the depth and
// time of the maximum. Exit 0 all within the allowable stress, 1 one exceeds it, 2 bad input.
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <optional>
#include <sstream>

#include "app/commands.hpp"
#include "beam/section.hpp"
#include "beam/steel.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "coupling/piles.hpp"
#include "io/spec_pile.hpp"
#include "io/case.hpp"

namespace {

using namespace ryudo;
using namespace ryudo::beam;
using ryudo::coupling::check_section;

const char* kColumns[] = {"time_s", "depth_m", "w_m", "theta_rad", "N_N_per_m", "M_Nm_per_m", "V_N_per_m"};
const char* kHeader = "time_s,depth_m,w_m,theta_rad,N_N_per_m,M_Nm_per_m,V_N_per_m";

struct Opts {
  std::string profile, grade = "all", case_path, csv_out, pile;
  double A = NAN, Z = NAN, D = NAN, t = NAN, spacing = NAN;
  bool seismic = false, sky490_280 = false;
} opts;

std::string trim(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.pop_back();
  size_t i = 0;
  while (i < s.size() && (s[i] == ' ' || s[i] == '\t')) ++i;
  return s.substr(i);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) out.push_back(trim(cur));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

std::vector<StressSample> read_profile(const std::string& path) {
  std::string text;
  try {
    text = read_file(path);
  } catch (const std::exception& e) {
    throw InputError(path, "", "cannot be read", "a readable PROFILE.csv");
  }
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  std::vector<std::string> header;
  while (std::getline(in, line)) {
    ++lineno;
    if (!trim(line).empty()) {
      header = split(trim(line));
      break;
    }
  }
  if (header.empty()) throw InputError(path, "line 1", "an empty file", std::string("the header ") + kHeader);
  int col[7];
  for (int k = 0; k < 7; ++k) {
    col[k] = -1;
    for (size_t j = 0; j < header.size(); ++j)
      if (header[j] == kColumns[k]) col[k] = static_cast<int>(j);
    if (col[k] < 0)
      throw InputError(path, fmt::format("header (line {})", lineno),
                       fmt::format("missing column '{}' in '{}'", kColumns[k], trim(line)),
                       std::string("the header ") + kHeader);
  }
  std::vector<StressSample> out;
  while (std::getline(in, line)) {
    ++lineno;
    const std::string tl = trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    const auto f = split(tl);
    if (f.size() < header.size())
      throw InputError(path, fmt::format("line {}", lineno), fmt::format("{} fields", f.size()),
                       fmt::format("{} fields as in the header", header.size()));
    double v[7];
    for (int k = 0; k < 7; ++k) {
      const std::string& s = f[col[k]];
      const char* b = s.data();
      const char* e = b + s.size();
      auto [p, ec] = std::from_chars(b, e, v[k]);
      if (ec != std::errc() || p != e || !std::isfinite(v[k]))
        throw InputError(path, fmt::format("line {} column {}", lineno, kColumns[k]), fmt::format("'{}'", s),
                         "a finite number (SI units)");
    }
    out.push_back({v[0], v[1], v[4], v[5]});
  }
  if (out.empty()) throw InputError(path, "", "a header and no data rows", "at least one data row");
  return out;
}

// Section from a case file (io::CaseFile, checked against the schema): pile `which` of its
// [piles.<name>] tables, by name or by index in file order (default the first), through
// coupling::pile_section: a steel pipe from D_m, t_m, spacing_m, or I_m4_per_m, A_m2_per_m and
// Z_m3_per_m per metre of wall.
Section section_from_case(const std::string& path, const std::string& which) {
  const auto cs = io::CaseFile::load(path);
  const std::vector<io::PileKeys> piles = io::read_pile_keys(cs);
  std::vector<std::string> names;
  for (const auto& p : piles) names.push_back(p.name);
  if (names.empty()) throw InputError(cs.path().string(), "piles", "no [piles.<name>] table", "a case with piles, or use --A --Z");
  std::size_t at = 0;
  if (which.empty()) {
    at = 0;
  } else if (auto it = std::find(names.begin(), names.end(), which); it != names.end()) {
    at = static_cast<std::size_t>(it - names.begin());
  } else {
    int k = -1;
    const auto [p, ec] = std::from_chars(which.data(), which.data() + which.size(), k);
    std::string have;
    for (const auto& n : names) have += (have.empty() ? "" : ", ") + n;
    if (ec != std::errc() || p != which.data() + which.size() || k < 0 || static_cast<size_t>(k) >= names.size())
      throw InputError(cs.path().string(), "--pile", fmt::format("'{}'", which),
                       fmt::format("a pile of the case by name ({}) or index 0..{}", have, names.size() - 1));
    at = static_cast<std::size_t>(k);
  }
  const std::string& name = names[at];
  Section sec = coupling::pile_section(cs, piles[at]);
  if (!(sec.Z > 0))
    cs.fail("piles." + name + ".Z_m3_per_m", "no section modulus (the run makes no steel check of this pile)",
            "Z_m3_per_m, or D_m and t_m, for the steel check");
  return check_section(sec);
}

Section section_from_opts() {
  const bool az = !std::isnan(opts.A) || !std::isnan(opts.Z);
  const bool pipe = !std::isnan(opts.D) || !std::isnan(opts.t);
  const int given = (!opts.case_path.empty()) + az + pipe;
  if (given != 1)
    throw InputError("", "pile-check", given == 0 ? "no section" : "more than one section",
                     "exactly one of --case CASE.toml, --A A --Z Z, or --D D --t t [--spacing s]");
  if (!opts.case_path.empty()) return section_from_case(opts.case_path, opts.pile);
  if (az) {
    if (std::isnan(opts.A) || std::isnan(opts.Z))
      throw InputError("", std::isnan(opts.A) ? "--A" : "--Z", "missing", "both --A (m²/m) and --Z (m³/m)");
    return section_AZ(opts.A, opts.Z, "--");
  }
  if (std::isnan(opts.D) || std::isnan(opts.t))
    throw InputError("", std::isnan(opts.D) ? "--D" : "--t", "missing", "both --D and --t (m)");
  const Section p = pipe_section(opts.D, opts.t, "--");
  return per_metre(p, std::isnan(opts.spacing) ? 1.0 : opts.spacing, "--");
}

int run() {
  const auto grades = parse_grades(opts.grade, "--grade");
  const Section sec = section_from_opts();
  const auto samples = read_profile(opts.profile);
  const StressMax m = max_stress(samples, sec);
  const LoadCase lc = opts.seismic ? LoadCase::Seismic : LoadCase::Normal;
  CheckOptions co;
  co.seismic_490_is_280 = opts.sky490_280;
  double tmin = samples.front().time, tmax = tmin, dmin = samples.front().depth, dmax = dmin;
  for (auto& s : samples) {
    tmin = std::min(tmin, s.time);
    tmax = std::max(tmax, s.time);
    dmin = std::min(dmin, s.depth);
    dmax = std::max(dmax, s.depth);
  }
  fmt::print("pile-check {}: {} rows, t = {:g} .. {:g} s, depth = {:g} .. {:g} m\n", opts.profile, samples.size(),
             tmin, tmax, dmin, dmax);
  if (std::isinf(sec.A))
    fmt::print("section: {} (A not given: sigma = |M|/Z, Z = {:.6g} m3/m)\n", sec.label, sec.Z);
  else
    fmt::print("section: {} (A = {:.6g} m2/m, Z = {:.6g} m3/m)\n", sec.label, sec.A, sec.Z);
  fmt::print("sigma = |N|/A + |M|/Z, max {:.4f} N/mm2 at depth {:g} m, time {:g} s (N = {:.6g} N/m, M = {:.6g} N m/m)\n",
             m.sigma / 1e6, m.depth, m.time, m.N, m.M);
  fmt::print("{:<8} {:<11} {:<8} {:>14} {:>14} {:>11} {:>12} {:>9} {:>9} {}\n", "grade", "standard", "case",
             "sigma_N/mm2", "allow_N/mm2", "utilisation", "yield_N/mm2", "depth_m", "time_s", "status");
  std::ostringstream csv;
  csv << "grade,standard,load_case,sigma_max_Pa,sigma_allow_Pa,utilisation,sigma_yield_Pa,depth_m,time_s,status\n";
  int failed = 0;
  for (Grade g : grades) {
    const auto r = check(m, g, lc, co);
    const char* status = r.yielded ? "YIELD" : r.passes ? "PASS" : "FAIL";
    failed += !r.passes;
    fmt::print("{:<8} {:<11} {:<8} {:>14.4f} {:>14.4f} {:>11.4f} {:>12.1f} {:>9.4g} {:>9.4g} {}\n", to_string(g),
               grade_props(g).standard, to_string(lc), r.sigma_max / 1e6, r.sigma_allow / 1e6, r.utilisation,
               r.sigma_yield / 1e6, r.depth, r.time, status);
    csv << fmt::format("{},{},{},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},{}\n", to_string(g),
                       grade_props(g).standard, to_string(lc), r.sigma_max, r.sigma_allow, r.utilisation,
                       r.sigma_yield, r.depth, r.time, status);
  }
  if (!opts.csv_out.empty()) write_file_atomic(opts.csv_out, csv.str());
  return failed > 0 ? 1 : 0;
}

ryudo::app::CommandRegistrar reg("pile-check", [](CLI::App& root) {
  auto* sub = root.add_subcommand("pile-check", "steel check sigma = |N|/A + |M|/Z of a pile profile (SKY/SKK grades)");
  sub->add_option("profile", opts.profile, std::string("PROFILE.csv with the header ") + kHeader)->required();
  sub->add_option("--grade", opts.grade, "SKY400, SKY490, SKK400, SKK490, SY295 or all (default all)");
  sub->add_flag("--seismic", opts.seismic, "seismic allowable stresses (x1.5) instead of normal");
  sub->add_flag("--sky490-280", opts.sky490_280, "490 grades: seismic allowable 280 N/mm2 instead of 277.5");
  sub->add_option("--case", opts.case_path, "case file with [piles.<name>] tables (the section of a pile of the run)");
  sub->add_option("--pile", opts.pile, "the pile of --case by name or index in file order (default: the first)");
  sub->add_option("--A", opts.A, "section area per metre of wall, m2/m");
  sub->add_option("--Z", opts.Z, "section modulus per metre of wall, m3/m");
  sub->add_option("--D", opts.D, "pipe outer diameter, m");
  sub->add_option("--t", opts.t, "pipe wall thickness, m");
  sub->add_option("--spacing", opts.spacing, "pile spacing, m (per metre of wall; default 1)");
  sub->add_option("--csv", opts.csv_out, "also write the utilisation table to this CSV");
  return []() -> int { return run(); };
});

}  // namespace
