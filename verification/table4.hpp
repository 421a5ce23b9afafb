#pragma once
// Table 4 of the paper (tables.md; theory.md §8.1, §8.3), the one classifier every dike case uses:
//   crest settlement | Fs(kh)          | Fs(Δu)
//   0                | 1.0 < Fs        | 1.0 < Fs
//   0.25 H           | 0.8 < Fs ≤ 1.0  | 0.8 < Fs ≤ 1.0
//   0.50 H           | Fs ≤ 0.8        | 0.6 < Fs ≤ 0.8
//   0.75 H           | —               | Fs ≤ 0.6
// Forward: a safety factor → the expected crest settlement class.
// Inverse: a computed crest settlement s (as s/H) → the Fs class it implies, by
//   the interval rule (default): s/H ≤ 0 → class 0; 0 < s/H ≤ 0.25 → 0.25H; 0.25 < s/H ≤ 0.50 →
//     0.50H; s/H > 0.50 → 0.75H (Fs(kh): s/H > 0.25 → 0.50H, its last class);
//   the nearest-class rule: the class whose settlement is nearest; ties (s/H = 0.125, 0.375,
//     0.625) go to the larger settlement class (theory.md §8.3 CHOICE).
#include <string>

namespace ryudo::io { class JsonObject; }

namespace ryudo::verification::table4 {

enum class Method { kh, du };   // Fs(kh): seismic coefficient; Fs(Δu): excess pore pressure
enum class Rule { interval, nearest };

const char* to_string(Method m);  // "Fs(kh)", "Fs(du)"
const char* to_string(Rule r);    // "interval", "nearest"
Rule rule_from_string(const std::string& s);  // throws InputError

struct FsClass {
  int index = 0;                  // 0 .. classes(m) − 1, from the stablest
  double fs_lo = 0, fs_hi = 0;    // lo < Fs ≤ hi (lo = −inf or hi = +inf at the ends)
  double settlement_over_H = 0;   // 0, 0.25, 0.5, 0.75
  std::string fs_text;            // e.g. "0.6 < Fs <= 0.8"
  std::string settlement_text;    // e.g. "0.50H"
};

int classes(Method m);                 // 3 for Fs(kh), 4 for Fs(Δu)
FsClass class_at(Method m, int index);
// Fs → the class it falls in (a non-finite or negative Fs is bad input).
FsClass from_fs(Method m, double fs);
// s/H → the Fs class it implies (NaN is bad input).
FsClass from_settlement(Method m, double settlement_over_H, Rule rule = Rule::interval);
// The rule as printable text (one line), for reports and summary.json.
std::string rule_text(Method m, Rule rule);

// summary.json: `table4_fs_du_class`, `table4_fs_kh_class` (the Fs ranges s/H implies),
// `table4_rule` (the rule's text).
void add_settlement(io::JsonObject& j, double settlement_over_H, Rule rule = Rule::interval);
// summary.json: `slip_fs_kh`, `slip_fs_du`, and the settlement classes they predict,
// `table4_settlement_from_fs_kh_over_H`, `table4_settlement_from_fs_du_over_H`.
void add_safety_factors(io::JsonObject& j, double fs_kh, double fs_du);

}  // namespace ryudo::verification::table4
