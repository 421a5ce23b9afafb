#include "beam/section.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numbers>

#include "core/error.hpp"

namespace ryudo::beam {

// "--" names command-line options (--t), anything else a table prefix (piles[0].t).
static std::string key_name(const std::string& where, const char* key) {
  return where == "--" ? "--" + std::string(key) : where + "." + key;
}

static void positive(double v, const std::string& where, const char* key, const char* unit) {
  if (!(v > 0) || !std::isfinite(v))
    throw InputError("", key_name(where, key), fmt::format("{} = {:g} {}", key, v, unit),
                     fmt::format("a finite {} > 0", key));
}

Section pipe_section(double D, double t, const std::string& where) {
  positive(D, where, "D", "m");
  if (!(t > 0) || !std::isfinite(t))
    throw InputError("", key_name(where, "t"), fmt::format("wall thickness t = {:g} m", t),
                     "a wall thickness 0 < t ≤ D/2");
  if (t > D / 2)
    throw InputError("", key_name(where, "t"), fmt::format("wall thickness t = {:g} m > D/2 = {:g} m", t, D / 2),
                     "a wall thickness 0 < t ≤ D/2");
  if (D > 20 || t > 1)
    throw InputError("", where, fmt::format("D = {:g} m, t = {:g} m", D, t),
                     "metres (D ≤ 20 m, t ≤ 1 m); given in mm?");
  const double d = D - 2 * t;
  const double pi = std::numbers::pi;
  Section s;
  s.A = pi / 4 * (D * D - d * d);
  s.I = pi / 64 * (D * D * D * D - d * d * d * d);
  s.Z = s.I / (D / 2);
  s.D = D;
  s.per_metre = false;
  s.label = fmt::format("pipe D = {:g} m, t = {:g} mm", D, t * 1e3);
  return s;
}

Section per_metre(const Section& pile, double spacing, const std::string& where) {
  positive(spacing, where, "spacing", "m");
  if (pile.D > 0 && spacing < pile.D)
    throw InputError("", key_name(where, "spacing"),
                     fmt::format("spacing {:g} m smaller than the pile diameter {:g} m", spacing, pile.D),
                     "spacing ≥ D");
  Section s = pile;
  s.A /= spacing;
  s.I /= spacing;
  s.Z /= spacing;
  s.per_metre = true;
  s.label = fmt::format("{} at {:g} m spacing, per metre", pile.label, spacing);
  return s;
}

Section per_metre_values(double A, double I, double D, double Z, const std::string& where) {
  positive(A, where, "A", "m²/m");
  positive(I, where, "I", "m⁴/m");
  Section s;
  s.A = A;
  s.I = I;
  s.D = D;
  if (Z > 0) {
    s.Z = Z;
  } else {
    positive(D, where, "D", "m");
    s.Z = I / (D / 2);
  }
  s.per_metre = true;
  s.label = fmt::format("A, I = {:g} m4/m and D = {:g} m given per metre", s.I, D);
  return s;
}

Section section_AZ(double A, double Z, const std::string& where) {
  positive(A, where, "A", "m²/m");
  positive(Z, where, "Z", "m³/m");
  Section s;
  s.A = A;
  s.Z = Z;
  s.per_metre = true;
  s.label = "A and Z given per metre";
  return s;
}

Section table6_section() {
  Section s = per_metre_values(5.79e-2, 5.69e-3, 1.0, 0, "Table 6");
  s.label = "Table 6 (Naka-gawa pipe pile, per metre)";
  return s;
}

}  // namespace ryudo::beam
