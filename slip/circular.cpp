#include "slip/circular.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.hpp"

namespace ryudo::slip {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Crossings of the vertical line at x with the edges of loop p (an edge counts on the half-open
// x range [min, max) so a vertex is never counted twice).
void crossings(const std::vector<Vec2>& p, double x, std::vector<double>& ys) {
  for (size_t i = 0, n = p.size(); i < n; ++i) {
    const Vec2 a = p[i], b = p[(i + 1) % n];
    if (a.x == b.x) continue;
    const double lo = std::min(a.x, b.x), hi = std::max(a.x, b.x);
    if (x < lo || x >= hi) continue;
    ys.push_back(a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x));
  }
}

// Intervals [lo, hi] of the vertical line at x inside the loops (even-odd rule).
void intervals(const std::vector<Vec2>& p, const std::vector<std::vector<Vec2>>* holes, double x,
               std::vector<std::array<double, 2>>& out, std::vector<double>& ys) {
  ys.clear();
  crossings(p, x, ys);
  if (holes)
    for (const auto& h : *holes) crossings(h, x, ys);
  std::sort(ys.begin(), ys.end());
  out.clear();
  for (size_t i = 0; i + 1 < ys.size(); i += 2) out.push_back({ys[i], ys[i + 1]});
}
// Where the lower arc of c between x = xe and xx crosses the polyline of `bar` (the first crossing).
bool arc_crosses(const Circle& c, const Barrier& bar, double xe, double xx, Vec2& at) {
  for (size_t k = 0; k + 1 < bar.line.size(); ++k) {
    const Vec2 p = bar.line[k], d = bar.line[k + 1] - p, f = p - Vec2{c.xc, c.yc};
    const double A = dot(d, d), B = 2 * dot(f, d), C = dot(f, f) - c.R * c.R, disc = B * B - 4 * A * C;
    if (A == 0 || disc < 0) continue;
    for (double sg : {-1.0, 1.0}) {
      const double t = (-B + sg * std::sqrt(disc)) / (2 * A);
      const Vec2 q = p + t * d;
      if (t >= 0 && t <= 1 && q.y <= c.yc && q.x > xe && q.x < xx) {
        at = q;
        return true;
      }
    }
  }
  return false;
}
}  // namespace

bool layer_matches(const std::string& p, const std::string& name) {
  if (!p.empty() && p.back() == '*') return name.compare(0, p.size() - 1, p, 0, p.size() - 1) == 0;
  return p == name;
}

std::vector<LayerCut> layer_cuts(const Result& r, const Section& s) {
  std::vector<LayerCut> out;
  for (const auto& q : r.slices) {
    const std::string name = q.layer >= 0 ? s.layers[q.layer].name : "water";
    const double l = q.b / std::max(1e-12, std::cos(q.alpha));
    if (out.empty() || out.back().layer != name) {
      LayerCut lc;
      lc.layer = name;
      lc.c = q.c;
      lc.phi = q.phi;
      lc.improved = std::find(s.improved.begin(), s.improved.end(), name) != s.improved.end();
      out.push_back(lc);
    }
    out.back().length += l;
  }
  return out;
}

std::vector<Crossing> crossings(const Result& r, const std::vector<Barrier>& lines) {
  std::vector<Crossing> out;
  if (!r.valid) return out;
  for (const auto& b : lines) {
    bool seen = false;  // one structure may be several polylines of the same name
    for (const auto& o : out) seen = seen || o.name == b.name;
    if (Vec2 q; !seen && arc_crosses(r.circle, b, r.x_entry, r.x_exit, q)) out.push_back({b.name, q});
  }
  return out;
}

std::string cuts_text(const std::vector<LayerCut>& cuts) {
  std::string t;
  for (const auto& k : cuts) {
    t += t.empty() ? "" : ", ";
    t += k.improved ? fmt::format("{} (improved ground, c = {:.1f} kPa, φ = {:.1f}°) {:.1f} m", k.layer, k.c / 1e3,
                                  k.phi * 180 / M_PI, k.length)
                    : fmt::format("{} {:.1f} m", k.layer, k.length);
  }
  return t;
}

std::string crossings_text(const std::vector<Crossing>& x) {
  std::string t;
  for (const auto& k : x) t += fmt::format("{}{} at ({:.2f}, {:.2f}) m", t.empty() ? "" : ", ", k.name, k.at.x, k.at.y);
  return t.empty() ? "none" : t;
}

const char* to_string(Method m) { return m == Method::bishop ? "bishop" : "fellenius"; }

Method method_from_string(const std::string& s) {
  if (s == "fellenius") return Method::fellenius;
  if (s == "bishop") return Method::bishop;
  throw InputError("", "--method", "'" + s + "'", "fellenius or bishop");
}

void validate(const Options& o) {
  if (!(o.kh >= 0 && o.kh <= 1))
    throw InputError("", "kh", fmt::format("{}", o.kh), "a horizontal seismic coefficient in [0, 1]");
  if (o.slices < 4) throw InputError("", "slices", fmt::format("{}", o.slices), "at least 4 slices");
  if (!(o.min_depth >= 0))
    throw InputError("", "min_depth", fmt::format("{} m", o.min_depth), "a minimum slip depth >= 0 m");
}

Analyzer::Analyzer(Section s) : s_(std::move(s)) {
  validate(s_);
  std::vector<double> xs;
  double ymin = kInf, ymax = -kInf;
  auto add = [&](const std::vector<Vec2>& p) {
    for (auto v : p) {
      xs.push_back(v.x);
      ymin = std::min(ymin, v.y);
      ymax = std::max(ymax, v.y);
    }
  };
  for (auto& L : s_.layers) {
    add(L.polygon);
    for (auto& h : L.holes) add(h);
  }
  add(s_.river_water);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  x0_ = xs.front();
  x1_ = xs.back();
  auto_water_ = s_.river_water.empty() && s_.free_water_from_table && !s_.water_table.empty();
  if (auto_water_)
    for (auto v : s_.water_table)
      if (v.x > x0_ && v.x < x1_) xs.push_back(v.x);
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  y0_ = ymin;
  y1_ = ymax;
  std::vector<std::array<double, 2>> iv;
  std::vector<double> tmp;
  auto envelope = [&](double x, double& top, double& bot) {
    top = -kInf;
    bot = kInf;
    auto one = [&](const std::vector<Vec2>& p) {
      if (p.empty()) return;
      intervals(p, nullptr, x, iv, tmp);
      for (auto& q : iv) {
        top = std::max(top, q[1]);
        bot = std::min(bot, q[0]);
      }
    };
    for (auto& L : s_.layers) {
      intervals(L.polygon, &L.holes, x, iv, tmp);
      for (auto& q : iv) {
        top = std::max(top, q[1]);
        bot = std::min(bot, q[0]);
      }
    }
    one(s_.river_water);
  };
  // Between consecutive vertex abscissae the outline is linear: sample at 1/3 and 2/3 and
  // extend to the ends (exact for non-overlapping polygons; vertical faces fall on breakpoints).
  for (size_t i = 0; i + 1 < xs.size(); ++i) {
    const double xa = xs[i], xb = xs[i + 1], h = xb - xa;
    double t1, b1, t2, b2;
    envelope(xa + h / 3, t1, b1);
    envelope(xa + 2 * h / 3, t2, b2);
    if (!std::isfinite(t1) || !std::isfinite(t2))
      throw InputError(s_.name, "layers",
                       fmt::format("no layer covers x = {:.3f}..{:.3f} m", xa, xb),
                       "layer polygons that cover the section's width without a gap");
    const double ta = t1 - (t2 - t1), tb = t2 + (t2 - t1);
    bot_.push_back({xa, xb, b1 - (b2 - b1), b2 + (b2 - b1)});
    if (!auto_water_) {
      top_.push_back({xa, xb, ta, tb});
      continue;
    }
    // top = max(ground, water table): split where the two lines cross
    const double wa = water_table(xa), wb = water_table(xb);
    const double da = ta - wa, db = tb - wb;
    if (da * db < 0) {
      const double xm = xa + (xb - xa) * da / (da - db), ym = ta + (tb - ta) * (xm - xa) / (xb - xa);
      top_.push_back({xa, xm, std::max(ta, wa), ym});
      top_.push_back({xm, xb, ym, std::max(tb, wb)});
    } else {
      top_.push_back({xa, xb, std::max(ta, wa), std::max(tb, wb)});
    }
    y1_ = std::max({y1_, wa, wb});
  }
}


double Analyzer::top(double x) const {
  if (!(x >= x0_ && x <= x1_)) return kNaN;
  auto it = std::upper_bound(top_.begin(), top_.end(), x, [](double v, const Seg& s) { return v < s.xb; });
  if (it == top_.end()) --it;
  return it->ya + (it->yb - it->ya) * (x - it->xa) / (it->xb - it->xa);
}

double Analyzer::bottom(double x) const {
  if (!(x >= x0_ && x <= x1_)) return kNaN;
  auto it = std::upper_bound(bot_.begin(), bot_.end(), x, [](double v, const Seg& s) { return v < s.xb; });
  if (it == bot_.end()) --it;
  return it->ya + (it->yb - it->ya) * (x - it->xa) / (it->xb - it->xa);
}

double Analyzer::water_table(double x) const {
  const auto& w = s_.water_table;
  if (w.empty()) return -kInf;
  if (x <= w.front().x) return w.front().y;
  if (x >= w.back().x) return w.back().y;
  auto it = std::upper_bound(w.begin(), w.end(), x, [](double v, const Vec2& p) { return v < p.x; });
  const Vec2 b = *it, a = *(it - 1);
  return a.y + (b.y - a.y) * (x - a.x) / (b.x - a.x);
}

// Weight, centroid, base material and stresses of the column at x above the arc point y_base.
void Analyzer::column(double x, double yb, Slice& sl) const {
  thread_local std::vector<std::array<double, 2>> iv;
  thread_local std::vector<double> tmp;
  double ws = 0, mom = 0, ww = 0, soil_top = -kInf;
  int base = -2;
  for (size_t k = 0; k < s_.layers.size(); ++k) {
    const Layer& L = s_.layers[k];
    intervals(L.polygon, &L.holes, x, iv, tmp);
    for (auto& q : iv) {
      soil_top = std::max(soil_top, q[1]);
      if (q[0] <= yb && yb <= q[1] && (base < 0 || yb < q[1])) base = static_cast<int>(k);
      if (q[1] <= yb) continue;
      const double lo = std::max(q[0], yb), h = q[1] - lo;
      ws += L.unit_weight * h;
      mom += L.unit_weight * h * 0.5 * (lo + q[1]);
    }
  }
  if (!s_.river_water.empty()) {
    intervals(s_.river_water, nullptr, x, iv, tmp);
    for (auto& q : iv) {
      if (base == -2 && q[0] <= yb && yb <= q[1]) base = -1;
      if (q[1] <= yb) continue;
      ww += s_.unit_weight_water * (q[1] - std::max(q[0], yb));
    }
  } else if (auto_water_) {
    const double wt = water_table(x), g = std::isfinite(soil_top) ? soil_top : -kInf;
    if (wt > g && std::isfinite(g)) {
      if (base == -2 && yb >= g && yb <= wt) base = -1;
      if (wt > yb) ww += s_.unit_weight_water * (wt - std::max(g, yb));
    }
  }
  sl.layer = base;
  sl.y_top = soil_top;
  sl.W_soil = ws * sl.b;
  sl.W = (ws + ww) * sl.b;
  sl.y_centroid = ws > 0 ? mom / ws : yb;
  sl.sigma_v = ws + ww;
  sl.u = s_.unit_weight_water * std::max(0.0, water_table(x) - yb);
  sl.sigma_v_eff = std::max(0.0, sl.sigma_v - sl.u);
  if (base >= 0) {
    sl.c = s_.layers[base].c;
    sl.phi = s_.layers[base].phi;
  } else {
    sl.c = sl.phi = 0;
  }
}

double Analyzer::fs_for(const std::vector<Slice>& sl, const Circle& c, const Options& o, int s,
                        Result& r) const {
  double den = 0, wsum = 0;
  for (const auto& q : sl) {
    const double sa = s * (q.x - c.xc) / c.R;
    den += q.W * sa + o.kh * q.W_soil * (c.yc - q.y_centroid) / c.R;
    wsum += q.W;
  }
  if (!(den > 1e-6 * wsum)) return kInf;  // no (or a vanishing) driving moment this way
  double num = 0;
  for (const auto& q : sl) {  // modified Fellenius, theory.md §8.2
    const double sa = s * (q.x - c.xc) / c.R, ca = (c.yc - q.y_base) / c.R, l = q.b / ca;
    const double nprime = std::max(0.0, (q.W - q.u * q.b) * ca - o.kh * q.W_soil * sa - q.du * l);
    num += q.c * l + nprime * std::tan(q.phi);
  }
  double F = num / den;
  r.iterations = 0;
  r.m_alpha_floored = 0;
  if (o.method == Method::bishop && F > 0) {  // simplified Bishop, iterated
    for (int it = 0; it < o.max_iterations; ++it) {
      double nb = 0;
      int floored = 0;
      for (const auto& q : sl) {
        const double sa = s * (q.x - c.xc) / c.R, ca = (c.yc - q.y_base) / c.R, tp = std::tan(q.phi);
        double ma = ca + sa * tp / F;
        const double floor_ma = std::min(0.2, ca);  // never below cos α: φ = 0 keeps c·l exact
        if (ma < floor_ma) { ma = floor_ma; ++floored; }
        nb += (q.c * q.b + std::max(0.0, q.W - q.u * q.b - q.du * q.b) * tp) / ma;
      }
      const double Fn = nb / den;
      r.iterations = it + 1;
      r.m_alpha_floored = floored;
      num = nb;
      const bool done = std::fabs(Fn - F) <= o.tolerance * std::fabs(Fn);
      F = Fn;
      if (done) break;
    }
  }
  r.resisting = num;
  r.driving = den;
  return F;
}

Result Analyzer::evaluate(const Circle& c, const Options& o) const {
  Result r;
  r.circle = c;
  auto reject = [&](std::string why) {
    r.valid = false;
    r.reason = std::move(why);
    r.Fs = kInf;
    return r;
  };
  if (!(c.R > 0) || !std::isfinite(c.xc) || !std::isfinite(c.yc))
    return reject(fmt::format("radius {} m is not positive", c.R));
  const double xl = c.xc - c.R, xr = c.xc + c.R;
  auto yarc = [&](double x) {
    const double d = x - c.xc;
    return c.yc - std::sqrt(std::max(0.0, c.R * c.R - d * d));
  };
  // Breakpoints: outline vertices and outline ∩ lower arc.
  std::vector<double> bp{std::max(xl, x0_), std::min(xr, x1_)};
  if (bp[0] >= bp[1]) return reject("the circle lies beside the section");
  for (const auto& sg : top_) {
    if (sg.xb < bp[0] || sg.xa > bp[1]) continue;
    bp.push_back(std::clamp(sg.xa, bp[0], bp[1]));
    const double m = (sg.yb - sg.ya) / (sg.xb - sg.xa), d = sg.ya - m * sg.xa - c.yc;
    const double A = 1 + m * m, B = -2 * c.xc + 2 * m * d, C = c.xc * c.xc + d * d - c.R * c.R;
    const double disc = B * B - 4 * A * C;
    if (disc < 0) continue;
    for (double sg2 : {-1.0, 1.0}) {
      const double x = (-B + sg2 * std::sqrt(disc)) / (2 * A);
      if (x < sg.xa || x > sg.xb || x < bp[0] || x > bp[1]) continue;
      if (m * x + d > 1e-12 * c.R) continue;  // upper half of the circle
      bp.push_back(x);
    }
  }
  std::sort(bp.begin(), bp.end());
  bp.erase(std::unique(bp.begin(), bp.end(), [](double a, double b) { return b - a < 1e-12; }), bp.end());
  std::vector<std::array<double, 2>> spans;
  for (size_t i = 0; i + 1 < bp.size(); ++i) {
    const double xm = 0.5 * (bp[i] + bp[i + 1]);
    if (top(xm) - yarc(xm) <= 0) continue;
    if (!spans.empty() && spans.back()[1] >= bp[i] - 1e-12)
      spans.back()[1] = bp[i + 1];
    else
      spans.push_back({bp[i], bp[i + 1]});
  }
  if (spans.empty()) return reject("the circle does not cut the section");
  // Each piece of the arc below the surface bounds its own slip mass (a rigid rotation about
  // the centre); the lowest valid Fs counts.
  Result best;
  bool have = false;
  std::string why;
  for (const auto& sp : spans) {
    Result t = evaluate_span(c, o, sp[0], sp[1]);
    if (t.valid && (!have || t.Fs < best.Fs)) {
      best = std::move(t);
      have = true;
    } else if (!t.valid && why.empty()) {
      why = t.reason;
    }
  }
  if (!have) return reject(spans.size() == 1 ? why : fmt::format("{} pieces, none valid: {}", spans.size(), why));
  return best;
}

Result Analyzer::evaluate_span(const Circle& c, const Options& o, double xe, double xx) const {
  Result r;
  r.circle = c;
  auto reject = [&](std::string why) {
    r.valid = false;
    r.reason = std::move(why);
    r.Fs = kInf;
    r.slices.clear();
    return r;
  };
  const double xl = c.xc - c.R, xr = c.xc + c.R;
  auto yarc = [&](double x) {
    const double d = x - c.xc;
    return c.yc - std::sqrt(std::max(0.0, c.R * c.R - d * d));
  };
  if (xe <= x0_ + 1e-9 && xl < x0_ - 1e-9)
    return reject(fmt::format("the circle leaves the section through its side x = {} m", x0_));
  if (xx >= x1_ - 1e-9 && xr > x1_ + 1e-9)
    return reject(fmt::format("the circle leaves the section through its side x = {} m", x1_));
  if (xe <= xl + 1e-9 || xx >= xr - 1e-9)
    return reject("the circle's centre lies below the ground where the arc ends");
  if (std::isfinite(o.through_x) && !(xe < o.through_x && o.through_x < xx))
    return reject(fmt::format("the slip mass ({:.3f}..{:.3f} m) does not reach x = {:.3f} m", xe, xx, o.through_x));
  for (const auto& bar : s_.barriers)
    if (Vec2 q; arc_crosses(c, bar, xe, xx, q))
      return reject(fmt::format("the slip surface crosses '{}' at ({:.3f}, {:.3f}) m", bar.name, q.x, q.y));
  r.x_entry = xe;
  r.x_exit = xx;
  const int n = o.slices;
  const double b = (xx - xe) / n;
  r.slices.resize(n);
  double depth = 0;
  for (int i = 0; i < n; ++i) {
    Slice& q = r.slices[i];
    q.b = b;
    q.x = xe + (i + 0.5) * b;
    q.y_base = yarc(q.x);
    if (q.y_base < bottom(q.x) - 1e-9)
      return reject(fmt::format("the circle leaves the section through its base at x = {:.3f} m "
                                "(arc at y = {:.3f} m, base at y = {:.3f} m)",
                                q.x, q.y_base, bottom(q.x)));
    column(q.x, q.y_base, q);
    if (q.layer == -2)
      return reject(fmt::format("the slip surface at ({:.3f}, {:.3f}) m lies in no layer", q.x, q.y_base));
    depth = std::max(depth, q.y_top - q.y_base);
  }
  if (c.xc > xe && c.xc < xx && c.yc - c.R < bottom(c.xc) - 1e-9)
    return reject(fmt::format("the circle leaves the section through its base at x = {:.3f} m", c.xc));
  if (depth < o.min_depth)
    return reject(fmt::format("slip depth {:.3f} m is below the minimum {:.3f} m", depth, o.min_depth));
  if (!o.must_cut.empty()) {
    bool cut = false;
    for (const auto& q : r.slices)
      if (q.layer >= 0)
        for (const auto& p : o.must_cut) cut = cut || layer_matches(p, s_.layers[q.layer].name);
    if (!cut) return reject("the slip surface does not cut the required layers");
  }
  // Excess pore pressure at the slice bases (section.hpp, order 1–4).
  for (auto& q : r.slices) {
    q.du = 0;
    if (!o.excess_pressure || q.layer < 0) continue;
    const Layer& L = s_.layers[q.layer];
    if (s_.excess_pressure) {
      q.du = s_.excess_pressure({q.x, q.y_base}, L, q.sigma_v_eff);
    } else if (L.du_ratio >= 0) {
      if (q.u > 0) q.du = L.du_ratio * q.sigma_v_eff;  // below the water table only
    } else if (L.R_L > 0 && q.u > 0 && q.sigma_v_eff > 0) {
      const double z = std::max(0.0, q.y_top - q.y_base);
      const double rd = std::max(0.0, 1 - 0.015 * z);  // JRA r_d
      const double Lload = rd * s_.kh_liquefaction * q.sigma_v / q.sigma_v_eff;
      q.F_L = Lload > 0 ? L.R_L / Lload : kInf;
      const double Lu = q.F_L <= 1 ? 1.0 : std::pow(q.F_L, -7.0);
      q.du = Lu * q.sigma_v_eff;
    }
  }
  Result tmp = r;
  double best = kInf;
  int dir = 0;
  for (int s : {+1, -1}) {
    if (o.direction == Direction::toward_minus_x && s != +1) continue;
    if (o.direction == Direction::toward_plus_x && s != -1) continue;
    Result t;
    const double F = fs_for(r.slices, c, o, s, t);
    if (F < best) {
      best = F;
      dir = s;
      tmp.resisting = t.resisting;
      tmp.driving = t.driving;
      tmp.iterations = t.iterations;
      tmp.m_alpha_floored = t.m_alpha_floored;
    }
  }
  if (!std::isfinite(best)) return reject("the slip mass does not drive in the allowed direction");
  r.resisting = tmp.resisting;
  r.driving = tmp.driving;
  r.iterations = tmp.iterations;
  r.m_alpha_floored = tmp.m_alpha_floored;
  r.Fs = best;
  r.direction = dir;
  for (auto& q : r.slices) q.alpha = std::asin(std::clamp(dir * (q.x - c.xc) / c.R, -1.0, 1.0));
  r.valid = true;
  return r;
}

void Analyzer::check_layers(const Options& o) const {
  for (const auto& p : o.must_cut) {
    bool any = false;
    for (const auto& L : s_.layers) any = any || layer_matches(p, L.name);
    if (!any) {
      std::string names;
      for (const auto& L : s_.layers) names += (names.empty() ? "" : ", ") + L.name;
      throw InputError(s_.name, "cut", "no layer named '" + p + "'", "one of the section's layers: " + names);
    }
  }
}

Result Analyzer::evaluate_or_throw(const Circle& c, const Options& o) const {
  validate(o);
  check_layers(o);
  Result r = evaluate(c, o);
  if (!r.valid)
    throw InputError(s_.name, fmt::format("circle (x_c = {} m, y_c = {} m, R = {} m)", c.xc, c.yc, c.R),
                     r.reason, "a circle that cuts the section once and stays inside it");
  return r;
}

// ---------------------------------------------------------------------------------------------
namespace {
struct Cand {
  double xc, yc, yt, fs;
};

// Nelder–Mead on (x_c, y_c, y_t), R = y_c − y_t; invalid circles count as +inf.
Cand nelder_mead(const Analyzer& a, const Options& o, Cand start, std::array<double, 3> step,
                 int max_eval, int& evals) {
  auto f = [&](const std::array<double, 3>& p) {
    ++evals;
    if (p[1] - p[2] <= 0) return kInf;
    Result r = a.evaluate({p[0], p[1], p[1] - p[2]}, o);
    return r.valid ? r.Fs : kInf;
  };
  std::array<std::array<double, 3>, 4> P;
  std::array<double, 4> F;
  P[0] = {start.xc, start.yc, start.yt};
  F[0] = start.fs;
  for (int i = 0; i < 3; ++i) {
    P[i + 1] = P[0];
    P[i + 1][i] += step[i];
    F[i + 1] = f(P[i + 1]);
    if (!std::isfinite(F[i + 1])) {
      P[i + 1][i] = P[0][i] - step[i];
      F[i + 1] = f(P[i + 1]);
    }
  }
  int used = 0;
  while (used < max_eval) {
    std::array<int, 4> idx{0, 1, 2, 3};
    std::sort(idx.begin(), idx.end(), [&](int i, int j) { return F[i] < F[j]; });
    auto Ps = P;
    auto Fs = F;
    for (int i = 0; i < 4; ++i) { P[i] = Ps[idx[i]]; F[i] = Fs[idx[i]]; }
    double size = 0;
    for (int i = 1; i < 4; ++i)
      for (int d = 0; d < 3; ++d) size = std::max(size, std::fabs(P[i][d] - P[0][d]));
    if (size < 1e-4 && std::isfinite(F[3]) && F[3] - F[0] <= 1e-10 * F[0]) break;
    std::array<double, 3> cen{0, 0, 0};
    for (int i = 0; i < 3; ++i)
      for (int d = 0; d < 3; ++d) cen[d] += P[i][d] / 3;
    auto lerp = [&](double t) {
      std::array<double, 3> q;
      for (int d = 0; d < 3; ++d) q[d] = cen[d] + t * (P[3][d] - cen[d]);
      return q;
    };
    auto xr = lerp(-1);
    double fr = f(xr);
    ++used;
    if (fr < F[0]) {
      auto xe = lerp(-2);
      double fe = f(xe);
      ++used;
      if (fe < fr) { P[3] = xe; F[3] = fe; } else { P[3] = xr; F[3] = fr; }
    } else if (fr < F[2]) {
      P[3] = xr;
      F[3] = fr;
    } else {
      auto xc = fr < F[3] ? lerp(-0.5) : lerp(0.5);
      double fc = f(xc);
      ++used;
      if (fc < std::min(fr, F[3])) {
        P[3] = xc;
        F[3] = fc;
      } else {
        for (int i = 1; i < 4; ++i) {
          for (int d = 0; d < 3; ++d) P[i][d] = P[0][d] + 0.5 * (P[i][d] - P[0][d]);
          F[i] = f(P[i]);
          ++used;
        }
      }
    }
  }
  int b = 0;
  for (int i = 1; i < 4; ++i)
    if (F[i] < F[b]) b = i;
  return {P[b][0], P[b][1], P[b][2], F[b]};
}
}  // namespace

SearchResult search(const Analyzer& a, const Options& o, const SearchOptions& so) {
  validate(o);
  a.check_layers(o);
  SearchResult out;
  const double H = a.y_max() - a.y_min();
  auto pick = [](double v, double d) { return std::isnan(v) ? d : v; };
  const double x0 = pick(so.xc_min, a.x_min()), x1 = pick(so.xc_max, a.x_max());
  const double y0 = pick(so.yc_min, a.y_max() + 0.5), y1 = pick(so.yc_max, a.y_max() + H);
  const double t0 = pick(so.yt_min, a.y_min() + 0.01), t1 = pick(so.yt_max, a.y_max() - o.min_depth);
  if (!(x1 > x0) || !(y1 > y0) || !(t1 > t0) || so.nx < 2 || so.ny < 2 || so.nt < 2)
    throw InputError(a.section().name, "search",
                     fmt::format("centre box x {}..{}, y {}..{}, tangent levels {}..{}, grid {}x{}x{}",
                                 x0, x1, y0, y1, t0, t1, so.nx, so.ny, so.nt),
                     "non-empty ranges and at least 2 points in each direction");
  const double dx = (x1 - x0) / (so.nx - 1), dy = (y1 - y0) / (so.ny - 1), dt = (t1 - t0) / (so.nt - 1);
  out.xs.resize(so.nx);
  out.ys.resize(so.ny);
  for (int i = 0; i < so.nx; ++i) out.xs[i] = x0 + i * dx;
  for (int j = 0; j < so.ny; ++j) out.ys[j] = y0 + j * dy;
  out.fs_grid.assign(static_cast<size_t>(so.nx) * so.ny, kInf);
  std::vector<Cand> cands;
  for (int j = 0; j < so.ny; ++j)
    for (int i = 0; i < so.nx; ++i) {
      Cand best{out.xs[i], out.ys[j], 0, kInf};
      for (int k = 0; k < so.nt; ++k) {
        const double yt = t0 + k * dt;
        if (yt >= out.ys[j]) continue;
        ++out.circles_tried;
        Result r = a.evaluate({out.xs[i], out.ys[j], out.ys[j] - yt}, o);
        if (!r.valid) continue;
        ++out.circles_valid;
        if (r.Fs < best.fs) best = {out.xs[i], out.ys[j], yt, r.Fs};
      }
      out.fs_grid[static_cast<size_t>(j) * so.nx + i] = best.fs;
      if (std::isfinite(best.fs)) cands.push_back(best);
    }
  if (cands.empty()) {
    out.critical.valid = false;
    out.critical.reason = fmt::format("none of {} trial circles gives a slip mass that drives", out.circles_tried);
    return out;
  }
  std::sort(cands.begin(), cands.end(), [](auto& p, auto& q) { return p.fs < q.fs; });
  std::vector<Cand> starts;
  for (const auto& c : cands) {
    bool near = false;
    for (const auto& s : starts)
      if (std::fabs(s.xc - c.xc) <= 2.5 * dx && std::fabs(s.yc - c.yc) <= 2.5 * dy) near = true;
    if (!near) starts.push_back(c);
    if (static_cast<int>(starts.size()) >= so.refine_starts) break;
  }
  Cand best = cands.front();
  for (const auto& s : starts) {
    int evals = 0;
    Cand r = nelder_mead(a, o, s, {0.5 * dx, 0.5 * dy, 0.5 * dt}, so.refine_evaluations, evals);
    out.circles_tried += evals;
    // a restart from the result removes a collapsed simplex
    Cand r2 = nelder_mead(a, o, r, {0.1 * dx, 0.1 * dy, 0.1 * dt}, so.refine_evaluations / 2, evals);
    out.circles_tried += evals;
    if (r2.fs < r.fs) r = r2;
    if (r.fs < best.fs) best = r;
  }
  out.critical = a.evaluate({best.xc, best.yc, best.yc - best.yt}, o);
  return out;
}

}  // namespace ryudo::slip
