// ryudo compare RUN_DIR|SWEEP_DIR... [-o OUT] [--reference GROUP]: one table (OUT.md) and one figure
// (OUT.png) across runs — the countermeasure study — by /usr/bin/python3 tools/compare.py, found as
// app/python_tool.hpp describes; and the seed statistics of every comparison (OUT_seeds.csv,
// OUT_diff.csv, OUT_seeds.md, the intervals in OUT_seeds.png).
//
// Seed statistics: the runs are grouped by everything but the seed (a sweep row by its sweep's group;
// another run by its case file and its resolved.toml without run.name, run.seed, run.threads,
// run.parallel_min_discs); per group and metric the mean, the
// sample sd, the standard error sd/√n and the 95 % Student-t interval mean ± t(0.975, n−1)·se; per
// group against the reference group (the first, or --reference) the difference with its 95 %
// interval: paired by seed where every common seed's two runs start from the same settled state
// (one branched from the other's checkpoint_settle.bin, or both from the same), else Welch's
// unpaired interval; whether the interval excludes 0 (the difference is larger than the packing
// scatter explains) and how many seeds per group a difference of the size seen would need.
#include <gsl/gsl_cdf.h>

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "app/python_tool.hpp"
#include "core/atomic_file.hpp"
#include "core/error.hpp"
#include "io/spec.hpp"
#include "io/sweep.hpp"

namespace {
namespace fs = std::filesystem;
using ryudo::io::FlatValue;

struct Opts {
  std::vector<std::string> dirs;
  std::string out, reference;
  std::string python = "/usr/bin/python3";
} o;

struct Rec {
  fs::path dir;
  std::string name, group_key, group;
  std::optional<long> seed;
  std::string settle_id;
  std::string build;  // a sweep row's build of ryudo (sweep_row.json; empty: not recorded, or not a sweep row)
  bool sweep_row = false;
  std::map<std::string, FlatValue> s;
};

// The metrics first reported, in this order; then every other numeric summary key that varies.
const std::vector<std::string> kPrimary = {
    "crest_settlement_m", "crest_settlement_over_H", "crest_settlement_mean_m", "crest_dx_m", "pile_top_dx_m",
    "pile_sigma_max_Pa", "utilisation.SKY400_normal", "utilisation.SKY400_seismic", "utilisation.SKY490_normal",
    "utilisation.SKY490_seismic", "ru_ge_0p8_area", "liquefied_ge_0p95", "u_ratio_max", "u_ratio_mean", "slip_fs_kh",
    "slip_fs_du", "slip_fs_du_FL", "improved_area_m2", "improved_tau_ratio_max", "improved_tau_ratio_mean",
    "improved_soil_tau_ratio_max", "improved_soil_tau_ratio_mean"};
// Set-up, cost and provenance keys: not results.
bool skipped_key(const std::string& k) {
  static const std::set<std::string> skip = {"version", "schema", "wall_time_s", "threads", "threads_used", "peak_rss_bytes", "dt_s",
                                             "dt_crit_s", "dt_over_dt_crit", "dt_shake_s", "dt_before_install_s", "motion_scale",
                                             "motion_polarity", "motion_window_start_s", "shake_duration_s", "H_m", "slip_kh",
                                             "slip_min_depth_m", "slip_through_x_m", "slip_wall_time_s", "base_pga_m_per_s2",
                                             "base_residual_disp_m", "base_residual_vel_m_per_s", "rough_base_discs"};
  if (skip.count(k)) return true;
  for (const char* suf : {"_xc_m", "_yc_m", "_R_m", "_x_entry_m", "_x_exit_m", "_wall_time_s"})
    if (k.size() > std::strlen(suf) && k.compare(k.size() - std::strlen(suf), std::strlen(suf), suf) == 0) return true;
  return false;
}
const std::vector<std::string> kClasses = {"table4_fs_du_class", "table4_fs_kh_class"};

std::optional<double> num(const Rec& r, const std::string& k) {
  auto it = r.s.find(k);
  if (it == r.s.end()) return std::nullopt;
  if (const double* d = std::get_if<double>(&it->second); d && std::isfinite(*d)) return *d;
  if (const bool* b = std::get_if<bool>(&it->second)) return *b ? 1.0 : 0.0;
  return std::nullopt;
}

std::map<std::string, std::string> flat_toml(const fs::path& p) {
  return ryudo::io::read_flat_toml(p, "the resolved.toml ryudo run writes");
}

Rec read_rec(const fs::path& dir) {
  Rec r;
  r.dir = dir;
  r.s = ryudo::io::read_flat_json(dir / "summary.json");
  auto cit = r.s.find("case");
  r.name = cit != r.s.end() && std::holds_alternative<std::string>(cit->second) ? std::get<std::string>(cit->second) : dir.filename().string();
  if (fs::exists(dir / "resolved.toml")) {
    // the case file it came from (two layouts may name the same relative geometry file) and every key but the seed's
    std::smatch m;
    const std::string text = ryudo::read_file(dir / "resolved.toml");
    if (std::regex_search(text, m, std::regex("^# source: (.*)$", std::regex::multiline))) r.group_key = "source=" + m[1].str() + "\n";
    auto f = flat_toml(dir / "resolved.toml");
    if (f.count("run.seed")) r.seed = std::stol(f["run.seed"]);
    for (const char* k : {"run.name", "run.seed", "run.threads", "run.parallel_min_discs"}) f.erase(k);
    for (const auto& [k, v] : f) r.group_key += k + "=" + v + "\n";
  } else {
    r.group_key = "case:" + r.name;
  }
  std::string g, settle_key;
  if (fs::exists(dir / "sweep_row.json")) {
    try {
      auto j = ryudo::io::read_flat_json(dir / "sweep_row.json");
      if (auto it = j.find("group"); it != j.end() && std::holds_alternative<std::string>(it->second)) g = std::get<std::string>(it->second);
      if (auto it = j.find("settle_key"); it != j.end() && std::holds_alternative<std::string>(it->second))
        settle_key = std::get<std::string>(it->second);
      if (auto it = j.find("build"); it != j.end() && std::holds_alternative<std::string>(it->second)) r.build = std::get<std::string>(it->second);
    } catch (const ryudo::InputError&) {
    }
  }
  if (!g.empty()) {
    // a sweep row: its sweep's group (the rows that differ only in the seed), within its sweep folder
    std::error_code ec;
    const fs::path sweep = fs::weakly_canonical(fs::absolute(dir).parent_path(), ec);
    // and its build: rows one build computed are not pooled with another build's (a sweep reruns them; a folder
    // compared half-rerun has both)
    r.group_key = "sweep=" + sweep.string() + "\ngroup=" + g + "\nbuild=" + r.build + "\n";
    r.sweep_row = true;
  } else {
    g = std::regex_replace(r.name, std::regex("[-_]s(eed)?[0-9]+$"), "");
  }
  r.group = g;
  // the settled state the run shook: a sweep row's settle key (the hash of every input that decides it:
  // equal keys, equal settled states, runs being reproducible), else the checkpoint it branched from, else its own
  if (!settle_key.empty()) {
    r.settle_id = "key:" + settle_key + (r.build.empty() ? "" : "@" + r.build);  // one build's settled state
    return r;
  }
  std::error_code ec;
  auto bit = r.s.find("branched_from");
  const fs::path settle = bit != r.s.end() && std::holds_alternative<std::string>(bit->second) ? fs::path(std::get<std::string>(bit->second))
                                                                                               : dir / "checkpoint_settle.bin";
  const fs::path c = fs::weakly_canonical(settle, ec);
  r.settle_id = ec ? settle.lexically_normal().string() : c.string();
  return r;
}

std::vector<fs::path> expand(const std::string& a) {
  const fs::path d(a);
  if (fs::exists(d / "summary.json")) return {d};
  std::vector<fs::path> out;
  if (fs::is_directory(d) && fs::exists(d / "manifest.toml"))  // a sweep folder: its finished rows
    for (auto& e : fs::directory_iterator(d))
      if (e.is_directory() && fs::exists(e.path() / "summary.json")) out.push_back(e.path());
  std::sort(out.begin(), out.end());
  if (out.empty())
    throw ryudo::InputError(a, "summary.json",
                            fs::exists(d / "manifest.toml") ? "a sweep folder without any finished run (summary.json)"
                                                            : "no summary.json in the folder",
                            "a run folder OUT/<name>/ written by `ryudo run`, or a sweep folder OUT/<sweep>/ holding such folders");
  if (fs::exists(d / "manifest.toml")) {
    // the sweep's unfinished rows
    int rows = 0;
    try {
      rows = static_cast<int>(ryudo::io::read_spec(d / "manifest.toml", "a sweep manifest").integer("rows").value_or(0));
    } catch (...) {
    }
    if (rows > static_cast<int>(out.size()))
      fmt::print(stderr, "compare: {}: {} of the sweep's {} rows have finished (summary.json); the others are left out\n", a, out.size(), rows);
  }
  return out;
}

double t975(double df) { return gsl_cdf_tdist_Pinv(0.975, df); }

struct Stat {
  int n = 0;
  double mean = NAN, sd = NAN, se = NAN, t = NAN, lo = NAN, hi = NAN;
};
Stat stat_of(const std::vector<double>& v) {
  Stat s;
  s.n = static_cast<int>(v.size());
  if (s.n == 0) return s;
  double m = 0;
  for (double x : v) m += x;
  s.mean = m / s.n;
  if (s.n < 2) return s;
  double q = 0;
  for (double x : v) q += (x - s.mean) * (x - s.mean);
  s.sd = std::sqrt(q / (s.n - 1));
  s.se = s.sd / std::sqrt(static_cast<double>(s.n));
  s.t = t975(s.n - 1);
  s.lo = s.mean - s.t * s.se;
  s.hi = s.mean + s.t * s.se;
  return s;
}

std::string g6(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }
std::string g10(double v) { return std::isfinite(v) ? fmt::format("{:.10g}", v) : ""; }  // the CSV files
std::string csvq(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// The smallest number of seeds n ≥ 2 at which t(0.975, df(n))·sd(n)/√n falls below |d|.
std::string seeds_needed(double d, const std::function<double(int)>& half_width) {
  if (!(std::fabs(d) > 0)) return "";
  for (int n = 2; n <= 100000; n = n < 50 ? n + 1 : n + n / 10)
    if (half_width(n) < std::fabs(d)) return std::to_string(n);
  return ">100000";
}

// The runs grouped by everything but the seed, groups in order of first appearance; labels (a second group with the same
// label, e.g. another build's rows: "#2", ...).
struct Groups {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Rec*>> runs;
  std::map<std::string, std::string> label;
};
Groups group_runs(const std::vector<Rec>& runs) {
  Groups G;
  std::map<std::string, int> label_count;
  for (const auto& r : runs) {
    if (!G.runs.count(r.group_key)) {
      G.order.push_back(r.group_key);
      std::string l = r.group;
      if (label_count[l]++) l += fmt::format("#{}", label_count[r.group]);
      G.label[r.group_key] = l;
    }
    G.runs[r.group_key].push_back(&r);
  }
  return G;
}

// The metrics: the primary ones present, then the other numeric keys that vary between runs (every piles.* and
// utilisation.* key); `constant`: the numeric keys equal in every run (left out).
std::vector<std::string> pick_metrics(const std::vector<Rec>& runs, std::vector<std::string>& constant) {
  std::vector<std::string> metrics;
  std::set<std::string> all;
  for (const auto& r : runs)
    for (const auto& [k, v] : r.s)
      if (num(r, k)) all.insert(k);
  for (const auto& k : kPrimary)
    if (all.count(k)) metrics.push_back(k);
  for (const auto& k : all) {
    if (std::find(kPrimary.begin(), kPrimary.end(), k) != kPrimary.end() || skipped_key(k)) continue;
    if (k.rfind("piles.", 0) == 0 || k.rfind("utilisation.", 0) == 0) {
      metrics.push_back(k);
      continue;
    }
    std::set<double> vals;
    for (const auto& r : runs)
      if (auto v = num(r, k)) vals.insert(*v);
    if (vals.size() > 1) metrics.push_back(k);
    else constant.push_back(k);
  }
  return metrics;
}

// The reference group: --reference by label, else the first.
std::string reference_group(const Groups& G) {
  if (o.reference.empty()) return G.order.front();
  auto it = std::find_if(G.order.begin(), G.order.end(), [&](const std::string& g) { return G.label.at(g) == o.reference; });
  if (it == G.order.end()) {
    std::string have;
    for (auto& g : G.order) have += (have.empty() ? "" : ", ") + G.label.at(g);
    throw ryudo::InputError("", "--reference", "no group named '" + o.reference + "'", "one of: " + have);
  }
  return *it;
}

// Sweep rows of more than one build of ryudo: each build's rows are groups of their own; the note (stderr and markdown).
std::string builds_note(const std::vector<Rec>& runs) {
  std::set<std::string> builds;
  for (const auto& r : runs)
    if (r.sweep_row) builds.insert(r.build.empty() ? "not recorded" : r.build.substr(0, 16));
  if (builds.size() <= 1) return "";
  std::string list;
  for (const auto& b : builds) list += (list.empty() ? "" : ", ") + b;
  const std::string line = fmt::format("the sweep rows come from {} builds of ryudo ({}): a group's rows of another build are a group "
                                       "of their own (label #2, ...); rerun the sweep with one build to pool them",
                                       builds.size(), list);
  fmt::print(stderr, "compare: {}\n", line);
  return "**Note:** " + line + ".\n\n";
}

// Per group and metric n, mean, sd, se, the 95 % interval: `csv` and `md` rows; the statistics by (group, metric).
std::map<std::pair<std::string, std::string>, Stat> group_stats(const Groups& G, const std::vector<std::string>& metrics,
                                                                std::string& csv, std::string& md) {
  std::map<std::pair<std::string, std::string>, Stat> st;
  for (const auto& g : G.order) {
    std::string seeds;
    for (const Rec* r : G.runs.at(g)) seeds += (seeds.empty() ? "" : ";") + (r->seed ? std::to_string(*r->seed) : std::string("?"));
    for (const auto& m : metrics) {
      std::vector<double> v;
      std::string vs;
      for (const Rec* r : G.runs.at(g))
        if (auto x = num(*r, m)) {
          v.push_back(*x);
          if (!vs.empty()) vs += ';';
          vs += fmt::format("{:.10g}", *x);
        }
      if (v.empty()) continue;
      const Stat s = stat_of(v);
      st[{g, m}] = s;
      const std::string& l = G.label.at(g);
      csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{}\n", csvq(l), csvq(m), s.n, g10(s.mean), g10(s.sd), g10(s.se), g10(s.t),
                         g10(s.lo), g10(s.hi), seeds, vs);
      md += fmt::format("| {} | {} | {} | {} | {} | {} | {} | {} |\n", l, seeds, m, s.n, g6(s.mean), s.n > 1 ? g6(s.sd) : "–",
                        s.n > 1 ? g6(s.se) : "–", s.n > 1 ? fmt::format("[{}, {}]", g6(s.lo), g6(s.hi)) : "one seed: no interval");
    }
  }
  return st;
}

// The Table 4 classes (string keys) tallied per group: markdown rows.
std::string class_tallies(const std::vector<Rec>& runs, const Groups& G) {
  std::string cls;
  for (const auto& k : kClasses) {
    bool any = false;
    for (const auto& r : runs) any |= r.s.count(k) && std::holds_alternative<std::string>(r.s.at(k));
    if (!any) continue;
    for (const auto& g : G.order) {
      std::map<std::string, int> tally;
      for (const Rec* r : G.runs.at(g))
        if (auto it = r->s.find(k); it != r->s.end() && std::holds_alternative<std::string>(it->second)) ++tally[std::get<std::string>(it->second)];
      std::string t;
      for (const auto& [c, n] : tally) t += (t.empty() ? "" : "; ") + fmt::format("{}: {} of {}", c, n, G.runs.at(g).size());
      cls += fmt::format("| {} | {} | {} |\n", G.label.at(g), k, t);
    }
  }
  return cls;
}

// One group's difference from the reference over one metric.
struct Diff {
  double diff = NAN, se = NAN, df = NAN, t = NAN;
  int n = 0, nr = 0;
  std::string needed;
};
// Paired by seed: the mean of the per-seed differences (`common` seeds, runs by seed in `a` (reference) and `b`); false when
// fewer than two seeds have the metric in both.
bool paired_diff(const std::map<long, const Rec*>& a, const std::map<long, const Rec*>& b, const std::vector<long>& common,
                 const std::string& m, Diff& D) {
  std::vector<double> d;
  for (long s : common) {
    auto x = num(*b.at(s), m), y = num(*a.at(s), m);
    if (x && y) d.push_back(*x - *y);
  }
  if (d.size() < 2) return false;
  const Stat sd = stat_of(d);
  D.diff = sd.mean, D.se = sd.se, D.df = sd.n - 1, D.t = sd.t, D.n = D.nr = sd.n;
  D.needed = seeds_needed(D.diff, [&](int k) { return t975(k - 1) * sd.sd / std::sqrt(static_cast<double>(k)); });
  return true;
}
// Unpaired: Welch's interval from the two groups' statistics; false when either has fewer than two runs.
bool welch_diff(const Stat& sa, const Stat& sb, Diff& D) {
  if (sa.n < 2 || sb.n < 2) return false;
  const double va = sa.sd * sa.sd / sa.n, vb = sb.sd * sb.sd / sb.n;
  D.diff = sb.mean - sa.mean, D.se = std::sqrt(va + vb), D.n = sb.n, D.nr = sa.n;
  D.df = va + vb > 0 ? (va + vb) * (va + vb) / (va * va / (sa.n - 1) + vb * vb / (sb.n - 1)) : sa.n + sb.n - 2;
  D.t = t975(D.df);
  const double s2 = sa.sd * sa.sd + sb.sd * sb.sd, s4 = std::pow(sa.sd, 4) + std::pow(sb.sd, 4);
  D.needed = seeds_needed(D.diff, [&](int k) {
    const double dfk = s4 > 0 ? s2 * s2 * (k - 1) / s4 : 2.0 * k - 2;
    return t975(dfk) * std::sqrt(s2 / k);
  });
  return true;
}

// Every group against the reference `ref`, per metric: `dcsv` and `dmd` rows. Paired where every common seed has one run in
// each group and the two start from the same settled state, else Welch.
void differences(const Groups& G, const std::string& ref, const std::vector<std::string>& metrics,
                 const std::map<std::pair<std::string, std::string>, Stat>& st, std::string& dcsv, std::string& dmd) {
  for (const auto& g : G.order) {
    if (g == ref) continue;
    std::map<long, const Rec*> a, b;
    bool dup = false;
    for (const Rec* r : G.runs.at(ref))
      if (r->seed) dup |= !a.emplace(*r->seed, r).second;
    for (const Rec* r : G.runs.at(g))
      if (r->seed) dup |= !b.emplace(*r->seed, r).second;
    std::vector<long> common;
    for (const auto& [s, r] : a)
      if (b.count(s)) common.push_back(s);
    bool paired = !dup && common.size() >= 2 && common.size() == G.runs.at(g).size() && common.size() == G.runs.at(ref).size();
    for (long s : common) paired = paired && a[s]->settle_id == b[s]->settle_id;
    const std::string &lg = G.label.at(g), &lr = G.label.at(ref);
    for (const auto& m : metrics) {
      Diff D;
      if (paired ? !paired_diff(a, b, common, m, D)
                 : !st.count({g, m}) || !st.count({ref, m}) || !welch_diff(st.at({ref, m}), st.at({g, m}), D))
        continue;
      const double lo = D.diff - D.t * D.se, hi = D.diff + D.t * D.se;
      const bool exceeds = lo > 0 || hi < 0;
      dcsv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", csvq(lg), csvq(lr), csvq(m), paired ? "paired" : "welch", D.n,
                          D.nr, g10(D.diff), g10(D.se), g10(D.df), g10(D.t), g10(lo), g10(hi), exceeds ? "yes" : "no", D.needed);
      dmd += fmt::format("| {} − {} | {} | {} | {} | [{}, {}] | {} | {} |\n", lg, lr, m,
                         paired ? fmt::format("paired, {} seeds", D.n) : fmt::format("Welch, {} + {} seeds, df {:.3g}", D.n, D.nr, D.df),
                         g6(D.diff), g6(lo), g6(hi), exceeds ? "**yes**" : "no", D.needed.empty() ? "–" : D.needed);
    }
  }
}

int seed_statistics(const std::vector<Rec>& runs, const std::string& prefix) {
  const Groups G = group_runs(runs);
  std::vector<std::string> constant;
  const std::vector<std::string> metrics = pick_metrics(runs, constant);
  const std::string ref = reference_group(G);
  std::string csv = "group,metric,n,mean,sd,se,t975,ci95_lo,ci95_hi,seeds,values\n";
  std::string md = "## Seed statistics\n\n" + builds_note(runs);
  md += "Runs grouped by everything but the packing seed (their resolved case without run.name, run.seed, run.threads); per group\n"
        "the mean, the sample sd, se = sd/√n and the 95 % Student-t interval mean ± t(0.975, n−1)·se (with 3 seeds t = 4.30, so the\n"
        "interval is ±2.48 sd).\n\n";
  md += "| group | seeds | metric | n | mean | sd | se | 95 % interval |\n|---|---|---|---|---|---|---|---|\n";
  const auto st = group_stats(G, metrics, csv, md);
  const std::string cls = class_tallies(runs, G);
  if (!cls.empty()) md += "\n| group | class | runs per class |\n|---|---|---|\n" + cls;
  if (!constant.empty()) {
    md += "\nThe same in every run (left out):";
    for (const auto& k : constant) md += " " + k;
    md += "\n";
  }
  std::string dcsv = "group,reference,metric,pairing,n,n_ref,difference,se,df,t975,ci95_lo,ci95_hi,exceeds_scatter,seeds_needed\n";
  std::string dmd;
  differences(G, ref, metrics, st, dcsv, dmd);
  if (!dmd.empty()) {
    md += "\n### Differences against " + G.label.at(ref) +
          "\n\nPaired by seed where both runs of every seed start from the same settled state (one branched from the other's\n"
          "checkpoint_settle.bin, or both from the same), else Welch's unpaired interval. *Exceeds scatter*: the 95 % interval\n"
          "excludes 0. *Seeds needed*: the fewest seeds per group at which a difference of the size seen would have a 95 %\n"
          "interval excluding 0, with the sd seen.\n\n"
          "| difference | metric | pairing | difference | 95 % interval | exceeds scatter | seeds needed |\n"
          "|---|---|---|---|---|---|---|\n" + dmd;
  }
  ryudo::write_file_atomic(prefix + "_seeds.csv", csv);
  ryudo::write_file_atomic(prefix + "_diff.csv", dcsv);
  ryudo::write_file_atomic(prefix + "_seeds.md", md);
  return 0;
}

ryudo::app::CommandRegistrar reg("compare", [](CLI::App& root) {
  auto* sub = root.add_subcommand(
      "compare", "one table (OUT.md) and one figure (OUT.png) across run folders: settlement/H, pile top, pile stress vs "
                 "SKY400/SKY490, Table 4 class, liquefied area; with the seed statistics (OUT_seeds.*) of every group of runs");
  sub->add_option("run_dirs", o.dirs, "run folders OUT/<name>/ written by `ryudo run` (each holds summary.json), or sweep folders OUT/<sweep>/")
      ->required();
  sub->add_option("-o,--output", o.out, "output path without extension (default: <parent of the first run>/compare)");
  sub->add_option("--reference", o.reference, "the group the differences are taken against (default: the first group)");
  return []() -> int {
    std::vector<std::string> args;
    std::vector<Rec> runs;
    for (const auto& d : o.dirs)
      for (const auto& p : expand(d)) {
        args.push_back(p.string());
        runs.push_back(read_rec(p));
      }
    const std::string out = o.out.empty() ? (fs::absolute(runs.front().dir).parent_path() / "compare").string() : o.out;
    seed_statistics(runs, out);
    args.insert(args.end(), {"-o", out, "--seeds", out});
    return ryudo::app::run_python(o.python, ryudo::app::find_tool_script("compare.py"), args,
                                  "/usr/bin/python3 with matplotlib and meshio");
  };
});
}  // namespace
