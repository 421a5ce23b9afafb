#include "slip/section.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"

namespace ryudo::slip {

double signed_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (size_t i = 0, n = p.size(); i < n; ++i) a += cross(p[i], p[(i + 1) % n]);
  return 0.5 * a;
}

static void check_polygon(const Section& s, const std::string& where, const std::vector<Vec2>& p) {
  if (p.size() < 3)
    throw InputError(s.name, where + ".polygon", fmt::format("{} vertices", p.size()),
                     "at least 3 vertices (x, y) in m");
  for (size_t i = 0; i < p.size(); ++i)
    if (!std::isfinite(p[i].x) || !std::isfinite(p[i].y))
      throw InputError(s.name, fmt::format("{}.polygon[{}]", where, i), "a non-finite coordinate",
                       "finite x, y in m");
  if (std::fabs(signed_area(p)) < 1e-9)
    throw InputError(s.name, where + ".polygon", "zero area", "a polygon enclosing an area");
}

void validate(const Section& s) {
  if (s.layers.empty())
    throw InputError(s.name, "layers", "no layers", "at least one layer polygon with strength");
  for (size_t k = 0; k < s.layers.size(); ++k) {
    const Layer& L = s.layers[k];
    const std::string where = fmt::format("layers[{}] ({})", k, L.name);
    check_polygon(s, where, L.polygon);
    for (size_t h = 0; h < L.holes.size(); ++h) check_polygon(s, fmt::format("{}.holes[{}]", where, h), L.holes[h]);
    if (!(L.unit_weight > 0) || !std::isfinite(L.unit_weight))
      throw InputError(s.name, where + ".unit_weight",
                       std::isnan(L.unit_weight) ? std::string("missing")
                                                 : fmt::format("{} N/m³", L.unit_weight),
                       "a unit weight > 0 in N/m³ (e.g. 18000)");
    if (L.unit_weight < 1000)
      throw InputError(s.name, where + ".unit_weight", fmt::format("{} N/m³", L.unit_weight),
                       "a unit weight in N/m³ (given in kN/m³?)");
    if (std::isnan(L.phi) || std::isnan(L.c))
      throw InputError(s.name, where, "a layer without strength (phi or c missing)",
                       "both a friction angle phi and a cohesion c (c = 0 or phi = 0 allowed)");
    if (!(L.phi >= 0) || !(L.phi < M_PI / 2))
      throw InputError(s.name, where + ".phi", fmt::format("{} rad", L.phi),
                       "0 <= phi < pi/2 rad (angles are in degrees only in files)");
    if (!(L.c >= 0) || !std::isfinite(L.c))
      throw InputError(s.name, where + ".c", fmt::format("{} Pa", L.c), "c >= 0 in Pa");
    if (L.du_ratio > 1.0 + 1e-12)
      throw InputError(s.name, where + ".du_ratio", fmt::format("{}", L.du_ratio),
                       "an excess-pore-pressure ratio L_u in [0, 1]");
    if (!(L.R_L >= 0) || !std::isfinite(L.R_L))
      throw InputError(s.name, where + ".R_L", fmt::format("{}", L.R_L), "R_L >= 0 (0: not liquefiable)");
  }
  for (size_t i = 1; i < s.water_table.size(); ++i)
    if (!(s.water_table[i].x > s.water_table[i - 1].x))
      throw InputError(s.name, fmt::format("water_table[{}]", i),
                       fmt::format("x = {} after x = {}", s.water_table[i].x, s.water_table[i - 1].x),
                       "a polyline with x strictly increasing");
  if (s.water_table.size() == 1)
    throw InputError(s.name, "water_table", "one point", "a polyline of at least 2 points, or none");
  if (!s.river_water.empty()) check_polygon(s, "river_water", s.river_water);
  for (size_t b = 0; b < s.barriers.size(); ++b)
    if (s.barriers[b].line.size() < 2)
      throw InputError(s.name, fmt::format("barriers[{}] ({})", b, s.barriers[b].name),
                       fmt::format("{} points", s.barriers[b].line.size()), "a polyline of at least 2 points");
  if (!(s.unit_weight_water > 0))
    throw InputError(s.name, "unit_weight_water", fmt::format("{} N/m³", s.unit_weight_water),
                     "γ_w > 0 in N/m³ (9810)");
  if (!(s.kh_liquefaction >= 0 && s.kh_liquefaction <= 1))
    throw InputError(s.name, "kh_liquefaction", fmt::format("{}", s.kh_liquefaction), "k_h in [0, 1]");
}

void apply_structures(Section& s, const std::string& mode) {
  if (mode != "walls" && mode != "ignore" && mode != "barrier")
    throw InputError(s.name, "structures", "'" + mode + "'", "walls (default), ignore or barrier");
  if (mode == "ignore") return;
  std::vector<Barrier> keep;
  for (auto& b : s.structures)
    (mode == "barrier" || b.wall ? s.barriers : keep).push_back(std::move(b));
  s.structures = std::move(keep);
}

}  // namespace ryudo::slip
