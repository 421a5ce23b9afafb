#include "verification/slip/sections.hpp"

#include <cmath>

#include "core/error.hpp"

namespace ryudo::verification::slipref {

using slip::Layer;
using slip::Section;

namespace {
constexpr double kDeg = M_PI / 180;

Layer layer(std::string name, std::vector<Vec2> poly, double gamma_kN, double phi_rad, double c_Pa,
            double R_L = 0) {
  Layer L;
  L.name = std::move(name);
  L.polygon = std::move(poly);
  L.unit_weight = gamma_kN * 1e3;
  L.phi = phi_rad;
  L.c = c_Pa;
  L.R_L = R_L;
  return L;
}
// A sand from Table 3: φ = atan(τ_f / σ'_v) (decisions.md G).
double phi_of(double tau_f, double sigma_v) { return std::atan(tau_f / sigma_v); }
std::vector<Vec2> band(double y0, double y1, double w = 100) { return {{0, y0}, {w, y0}, {w, y1}, {0, y1}}; }
}  // namespace

Section infinite_slope(double beta, double phi) {
  Section s;
  s.name = "infinite_slope";
  const double L = 1000;
  s.layers.push_back(layer("soil", {{0, -100}, {L, -100}, {L, L * std::tan(beta)}, {0, 0}}, 20.0, phi, 0));
  return s;
}

slip::Circle shallow_circle(double beta, double s1, double s2, double d) {
  const Vec2 t{std::cos(beta), std::sin(beta)}, n{-std::sin(beta), std::cos(beta)};
  const double chord = s2 - s1, R = chord * chord / (8 * d) + d / 2;
  const Vec2 mid = t * (0.5 * (s1 + s2)), c = mid + n * (R - d);
  return {c.x, c.y, R};
}

Section taylor_cut(double beta) {
  Section s;
  s.name = "taylor_cut";
  const double xt = 50 + kTaylorH / std::tan(beta);
  s.layers.push_back(layer("clay", {{0, 0}, {100, 0}, {100, 30}, {xt, 30}, {50, 20}, {0, 20}},
                           kTaylorGamma / 1e3, 0, kTaylorC));
  return s;
}

Section acads_1a() {
  Section s;
  s.name = "acads_1a";
  s.layers.push_back(layer("soil", {{20, 20}, {70, 20}, {70, 35}, {50, 35}, {30, 25}, {20, 25}}, 20.0,
                           19.6 * kDeg, 3.0e3));
  return s;
}

Dike yodogawa_damaged(bool clay_phi) {
  Dike d;
  d.name = "yodogawa_damaged";
  d.description = "Yodo-gawa damaged (Torishima), sections.md §3.1, Table 3 strengths";
  Section& s = d.section;
  s.name = d.name;
  s.unit_weight_water = 10.0e3;  // the Table 3 reading (sections.md §1)
  const double clay4_phi = clay_phi ? phi_of(202.6, 259.4) : 0, clay4_c = clay_phi ? 0 : 202.6e3;
  s.layers = {
      layer("No6_bearing", band(0, 5), 18.0, phi_of(298.5, 382.1), 0),
      layer("No5_sand", band(5, 10), 19.5, phi_of(283.9, 338.4), 0, 0.291),
      layer("No4_clay", band(10, 27), 16.5, clay4_phi, clay4_c),
      layer("No3_sand", band(27, 32), 19.5, phi_of(146.0, 180.4), 0, 0.251),
      layer("No2_sand", {{0, 32}, {100, 32}, {100, 37}, {66.8, 37}, {36, 37}, {30, 34}, {0, 34}}, 19.0,
            phi_of(87.1, 134.1), 0, 0.191),
      layer("No1_embankment",
            {{36, 37}, {66.8, 37}, {54.4, 43.2}, {50.4, 43.2}, {50.4, 42.7}, {48.4, 42.7}, {48.4, 43.2}}, 18.0,
            phi_of(39.1, 55.8), 0),
      // L-shaped concrete parapet (≈ 35 kN/m), strong: circles go under it
      layer("parapet", {{48.4, 42.7}, {50.4, 42.7}, {50.4, 43.2}, {48.8, 43.2}, {48.8, 44.4}, {48.4, 44.4}}, 24.0,
            0, 1e7),
  };
  s.water_table = {{0, 37}, {100, 37}};
  d.H = 6.2;
  d.crest_x = 51.4;
  d.crest_y = 43.2;
  d.search.xc_min = 20;
  d.search.xc_max = 82;
  d.search.yc_min = 44.0;
  d.search.yc_max = 80;
  d.search.yt_min = 12;
  d.search.yt_max = 42;
  return d;
}

Dike yodogawa_undamaged(bool clay_phi) {
  Dike d;
  d.name = "yodogawa_undamaged";
  d.description = "Yodo-gawa non-damaged (Takami, major bed), sections.md §3.2, Table 3 strengths";
  Section& s = d.section;
  s.name = d.name;
  s.unit_weight_water = 10.0e3;
  auto clay = [&](double tau, double sv) { return clay_phi ? std::pair{phi_of(tau, sv), 0.0} : std::pair{0.0, tau * 1e3}; };
  const auto c3 = clay(117.6, 150.5), c5 = clay(197.9, 253.25);
  s.layers = {
      layer("No7_bearing", band(0, 5), 18.0, phi_of(303.5, 388.5), 0),
      layer("No6_sand", band(5, 12), 19.5, phi_of(281.3, 335.25), 0, 0.292),
      layer("No5_clay", band(12, 27), 16.5, c5.first, c5.second),
      layer("No4_sand", band(27, 32), 19.5, phi_of(146.4, 180.75), 0, 0.244),
      layer("No3_clay", band(32, 34), 16.5, c3.first, c3.second),
      layer("No2_sand", {{8, 34}, {100, 34}, {100, 37}, {68, 37}, {36, 37}, {36, 37.5}, {15, 37.5}}, 19.0,
            phi_of(84.7, 130.5), 0, 0.253),
      layer("No1_embankment", {{36, 37}, {68, 37}, {55, 43.5}, {48, 43.5}, {36, 37.5}}, 18.0, phi_of(41.0, 58.5), 0),
  };
  s.water_table = {{0, 37}, {100, 37}};
  d.H = 6.5;
  d.crest_x = 51.5;
  d.crest_y = 43.5;
  d.search.xc_min = 20;
  d.search.xc_max = 84;
  d.search.yc_min = 44.0;
  d.search.yc_max = 80;
  d.search.yt_min = 12;
  d.search.yt_max = 42.5;
  return d;
}

Dike nakagawa_existing() {
  Dike d;
  d.name = "nakagawa_existing";
  d.description = "Naka-gawa existing (sheet pile only), sections.md §4.3, Table 8 strengths";
  Section& s = d.section;
  s.name = d.name;
  s.unit_weight_water = 9.81e3;  // the Table 8 reading (sections.md §1)
  s.layers = {
      layer("L8_clay", band(0, 3.2), 16.2, 0, 143.2e3),
      layer("L7_clay", band(3.2, 7), 16.2, 0, 112.8e3),
      layer("L6_clay", band(7, 10.8), 16.2, 0, 89.3e3),
      layer("L5_clay", band(10.8, 14.6), 16.2, 0, 65.7e3),
      layer("L4_clay", band(14.6, 18.4), 16.2, 0, 52.0e3),
      layer("L3_sand", {{0, 18.4}, {100, 18.4}, {100, 25.8}, {25, 25.8}, {25, 23}, {0, 23}}, 18.6, 35.4 * kDeg, 0,
            0.24),
      layer("L2_embB", {{25, 25.8}, {100, 25.8}, {100, 27.4}, {59, 27.4}, {56.6, 28.6}, {27.4, 28.6}, {25, 27.4}},
            18.6, 30 * kDeg, 0, 0.19),
      layer("L1_embA", {{27.4, 28.6}, {56.6, 28.6}, {45, 34.4}, {39, 34.4}}, 16.7, 30 * kDeg, 0),
  };
  s.water_table = {{0, 28.6}, {45, 28.6}, {59, 27.4}, {100, 27.4}};
  s.barriers.push_back({"sheet_pile_existing", {{25, 27.4}, {25, 17.4}}});
  d.H = 7.0;
  d.crest_x = 42;
  d.crest_y = 34.4;
  d.search.xc_min = 15;
  d.search.xc_max = 75;
  d.search.yc_min = 35.0;
  d.search.yc_max = 70;
  d.search.yt_min = 5;
  d.search.yt_max = 33.4;
  return d;
}

std::vector<Dike> dikes() { return {yodogawa_damaged(), yodogawa_undamaged(), nakagawa_existing()}; }

Dike dike(const std::string& name) {
  for (auto& d : dikes())
    if (d.name == name) return d;
  throw InputError("", "section", "no built-in section named '" + name + "'",
                   "yodogawa_damaged, yodogawa_undamaged or nakagawa_existing");
}

}  // namespace ryudo::verification::slipref
