#include "verification/table4.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>

#include "core/error.hpp"
#include "io/json.hpp"

namespace ryudo::verification::table4 {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
// Class boundaries on Fs (theory.md §8.1): Fs(kh) 1.0, 0.8; Fs(Δu) 1.0, 0.8, 0.6.
constexpr double kBounds[] = {1.0, 0.8, 0.6};
}  // namespace

const char* to_string(Method m) { return m == Method::kh ? "Fs(kh)" : "Fs(du)"; }
const char* to_string(Rule r) { return r == Rule::interval ? "interval" : "nearest"; }

Rule rule_from_string(const std::string& s) {
  if (s == "interval") return Rule::interval;
  if (s == "nearest") return Rule::nearest;
  throw InputError("", "table4 rule", "'" + s + "'", "interval or nearest");
}

int classes(Method m) { return m == Method::kh ? 3 : 4; }

FsClass class_at(Method m, int i) {
  const int n = classes(m);
  if (i < 0 || i >= n)
    throw InputError("", "table4 class", fmt::format("index {}", i), fmt::format("0..{}", n - 1));
  FsClass c;
  c.index = i;
  c.fs_hi = i == 0 ? kInf : kBounds[i - 1];
  c.fs_lo = i == n - 1 ? -kInf : kBounds[i];
  c.settlement_over_H = 0.25 * i;
  if (i == 0)
    c.fs_text = fmt::format("{:.1f} < Fs", c.fs_lo);
  else if (i == n - 1)
    c.fs_text = fmt::format("Fs <= {:.1f}", c.fs_hi);
  else
    c.fs_text = fmt::format("{:.1f} < Fs <= {:.1f}", c.fs_lo, c.fs_hi);
  c.settlement_text = i == 0 ? "0" : fmt::format("{:.2f}H", c.settlement_over_H);
  return c;
}

FsClass from_fs(Method m, double fs) {
  if (!std::isfinite(fs) || fs < 0)
    throw InputError("", std::string("table4 ") + to_string(m), fmt::format("Fs = {}", fs),
                     "a finite safety factor >= 0");
  const int n = classes(m);
  for (int i = 0; i < n - 1; ++i)
    if (fs > kBounds[i]) return class_at(m, i);
  return class_at(m, n - 1);
}

FsClass from_settlement(Method m, double s, Rule rule) {
  if (std::isnan(s))
    throw InputError("", "table4 settlement", "s/H = NaN", "a crest settlement ratio s/H");
  const int n = classes(m);
  int i;
  if (rule == Rule::interval) {
    i = s <= 0 ? 0 : std::max(1, static_cast<int>(std::ceil(s / 0.25)));
  } else {
    i = static_cast<int>(std::floor(s / 0.25 + 0.5));  // ties to the larger settlement
  }
  i = std::max(0, std::min(n - 1, i));
  return class_at(m, i);
}

std::string rule_text(Method m, Rule rule) {
  const int n = classes(m);
  std::string t = fmt::format("Table 4 {} from s/H, {} rule: ", to_string(m), to_string(rule));
  for (int i = 0; i < n; ++i) {
    const FsClass c = class_at(m, i);
    std::string range;
    if (rule == Rule::interval) {
      if (i == 0) range = "s/H <= 0";
      else if (i == n - 1) range = fmt::format("s/H > {:.2f}", 0.25 * (i - 1));
      else range = fmt::format("{:.2f} < s/H <= {:.2f}", 0.25 * (i - 1), 0.25 * i);
    } else {
      const double lo = 0.25 * i - 0.125, hi = 0.25 * i + 0.125;
      if (i == 0) range = fmt::format("s/H < {:.3f}", hi);
      else if (i == n - 1) range = fmt::format("s/H >= {:.3f}", lo);
      else range = fmt::format("{:.3f} <= s/H < {:.3f}", lo, hi);
    }
    t += fmt::format("{}{} -> {} (settlement class {})", i ? "; " : "", range, c.fs_text, c.settlement_text);
  }
  return t;
}

void add_settlement(io::JsonObject& j, double s, Rule rule) {
  j.set("table4_fs_du_class", from_settlement(Method::du, s, rule).fs_text);
  j.set("table4_fs_kh_class", from_settlement(Method::kh, s, rule).fs_text);
  j.set("table4_rule", rule_text(Method::du, rule));
}

void add_safety_factors(io::JsonObject& j, double fs_kh, double fs_du) {
  j.set("slip_fs_kh", fs_kh);
  j.set("slip_fs_du", fs_du);
  if (std::isfinite(fs_kh)) j.set("table4_settlement_from_fs_kh_over_H", from_fs(Method::kh, fs_kh).settlement_over_H);
  if (std::isfinite(fs_du)) j.set("table4_settlement_from_fs_du_over_H", from_fs(Method::du, fs_du).settlement_over_H);
}

}  // namespace ryudo::verification::table4
