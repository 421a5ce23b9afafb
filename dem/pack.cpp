#include "dem/pack.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>

#include "core/error.hpp"
#include "core/log.hpp"

namespace ryudo::dem {

double polygon_area(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) a += cross(p[k], p[(k + 1) % p.size()]);
  return std::fabs(0.5 * a);
}

bool point_in_polygon(const std::vector<Vec2>& p, Vec2 q) {
  bool in = false;
  for (std::size_t k = 0, l = p.size() - 1; k < p.size(); l = k++) {
    if ((p[k].y > q.y) != (p[l].y > q.y) &&
        q.x < (p[l].x - p[k].x) * (q.y - p[k].y) / (p[l].y - p[k].y) + p[k].x)
      in = !in;
  }
  return in;
}

namespace {
double seg_dist(Vec2 a, Vec2 b, Vec2 q) {
  const Vec2 e = b - a;
  double t = dot(q - a, e) / dot(e, e);
  t = std::clamp(t, 0.0, 1.0);
  return norm(q - (a + t * e));
}

// A bucket grid over the discs of a model, for coverage queries.
struct Buckets {
  double x0 = 0, y0 = 0, h = 1;
  int nx = 1, ny = 1;
  std::vector<int> start, items;
  explicit Buckets(const Model& m) {
    const auto &x = m.x(), &y = m.y(), &r = m.radius();
    double rmax = 0, xmin = 1e300, ymin = 1e300, xmax = -1e300, ymax = -1e300;
    for (std::size_t s = 0; s < x.size(); ++s) {
      rmax = std::max(rmax, r[s]);
      xmin = std::min(xmin, x[s]); xmax = std::max(xmax, x[s]);
      ymin = std::min(ymin, y[s]); ymax = std::max(ymax, y[s]);
    }
    if (x.empty()) return;
    h = 2 * rmax;
    x0 = xmin; y0 = ymin;
    nx = static_cast<int>((xmax - xmin) / h) + 1;
    ny = static_cast<int>((ymax - ymin) / h) + 1;
    start.assign(static_cast<std::size_t>(nx) * ny + 1, 0);
    std::vector<int> cell(x.size());
    for (std::size_t s = 0; s < x.size(); ++s) {
      cell[s] = cid(x[s], y[s]);
      ++start[cell[s] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    items.resize(x.size());
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (std::size_t s = 0; s < x.size(); ++s) items[fill[cell[s]]++] = static_cast<int>(s);
  }
  int cid(double x, double y) const {
    const int cx = std::clamp(static_cast<int>((x - x0) / h), 0, nx - 1);
    const int cy = std::clamp(static_cast<int>((y - y0) / h), 0, ny - 1);
    return cy * nx + cx;
  }
  bool covered(const Model& m, double px, double py) const {
    if (start.empty()) return false;
    const int cx = static_cast<int>(std::floor((px - x0) / h)), cy = static_cast<int>(std::floor((py - y0) / h));
    const auto &x = m.x(), &y = m.y(), &r = m.radius();
    for (int j = std::max(0, cy - 1); j <= std::min(ny - 1, cy + 1); ++j)
      for (int i = std::max(0, cx - 1); i <= std::min(nx - 1, cx + 1); ++i) {
        const int c = j * nx + i;
        for (int k = start[c]; k < start[c + 1]; ++k) {
          const int s = items[k];
          const double dx = px - x[s], dy = py - y[s];
          if (dx * dx + dy * dy < r[s] * r[s]) return true;
        }
      }
    return false;
  }
};
}  // namespace

double distance_to_polygon_boundary(const std::vector<Vec2>& p, Vec2 q) {
  double d = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < p.size(); ++k) d = std::min(d, seg_dist(p[k], p[(k + 1) % p.size()], q));
  return d;
}

double measured_porosity(const Model& model, const std::vector<Vec2>& window, double margin, double h) {
  if (h <= 0) {
    double rmin = 1e300;
    for (double r : model.radius()) rmin = std::min(rmin, r);
    h = rmin / 6;
  }
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (auto v : window) { xmin = std::min(xmin, v.x); xmax = std::max(xmax, v.x); ymin = std::min(ymin, v.y); ymax = std::max(ymax, v.y); }
  Buckets b(model);
  long in = 0, solid = 0;
  for (double py = ymin + 0.5 * h; py < ymax; py += h)
    for (double px = xmin + 0.5 * h; px < xmax; px += h) {
      const Vec2 q{px, py};
      if (!point_in_polygon(window, q)) continue;
      if (margin > 0 && distance_to_polygon_boundary(window, q) < margin) continue;
      ++in;
      solid += b.covered(model, px, py);
    }
  if (in == 0) return std::numeric_limits<double>::quiet_NaN();
  return 1.0 - static_cast<double>(solid) / static_cast<double>(in);
}

PackResult pack_regions(Model& model, const std::vector<PackRegion>& regions, const PackParams& pp) {
  if (regions.empty()) throw InputError("", "pack", "no region to pack", "at least one polygon region");
  if (!(pp.r_lo > 0 && pp.r_hi >= pp.r_lo))
    throw InputError("", "pack.radius_range", fmt::format("[{}, {}]", pp.r_lo, pp.r_hi), "0 < r_lo <= r_hi");
  double rmax_all = 0, rmin_all = 1e300;
  for (const auto& rg : regions) {
    const std::string where = fmt::format("pack.region[{}]", rg.id);
    if (rg.polygon.size() < 3 || !(polygon_area(rg.polygon) > 0))
      throw InputError("", where, fmt::format("polygon with {} vertices and area {} m^2", rg.polygon.size(),
                                              rg.polygon.size() >= 3 ? polygon_area(rg.polygon) : 0.0),
                       "at least 3 vertices enclosing an area > 0");
    if (!(rg.porosity > 0.08 && rg.porosity < 0.6))
      throw InputError("", where + ".porosity", fmt::format("{}", rg.porosity), "a 2-D porosity in (0.08, 0.6)");
    if (!(rg.r_mean > 0)) throw InputError("", where + ".r_mean", fmt::format("{} m", rg.r_mean), "> 0 m");
    if (!(rg.rho_t > 0)) throw InputError("", where + ".rho_t", fmt::format("{} kg/m^3", rg.rho_t), "> 0 kg/m^3");
    rmax_all = std::max(rmax_all, rg.r_mean * pp.r_hi);
    rmin_all = std::min(rmin_all, rg.r_mean * pp.r_lo);
  }
  // outer boundary: edges not shared by two regions
  struct Edge { Vec2 a, b; };
  std::vector<Edge> edges;
  for (const auto& rg : regions)
    for (std::size_t k = 0; k < rg.polygon.size(); ++k) edges.push_back({rg.polygon[k], rg.polygon[(k + 1) % rg.polygon.size()]});
  const double tol = 1e-9 * (1 + rmax_all);
  auto same = [&](Vec2 p, Vec2 q) { return norm(p - q) < tol; };
  Model tmp;
  std::vector<Vec2> outer_pts;
  for (std::size_t e = 0; e < edges.size(); ++e) {
    bool shared = false;
    for (std::size_t f = 0; f < edges.size() && !shared; ++f)
      if (f != e && ((same(edges[e].a, edges[f].b) && same(edges[e].b, edges[f].a)) ||
                     (same(edges[e].a, edges[f].a) && same(edges[e].b, edges[f].b))))
        shared = true;
    if (!shared && norm(edges[e].b - edges[e].a) > 0) tmp.add_wall({edges[e].a, edges[e].b, 0, 0});
  }
  for (const auto& rg : regions) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (auto v : rg.polygon) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
    log::debug("dem: pack: region {}: {} vertices in [{:.17g}, {:.17g}] x [{:.17g}, {:.17g}], r_mean {:.17g} m, porosity {:.17g}, "
               "rho_t {:.17g} kg/m^3", rg.id, rg.polygon.size(), x0, x1, y0, y1, rg.r_mean, rg.porosity, rg.rho_t);
  }
  log::debug("dem: pack: seed {}, kn {:.17g} N/m, tolerance {:.17g}, mean_overlap {:.17g}, max_overlap {:.17g}, placement {}, "
             "radius range [{}, {}], {} fixed discs", pp.seed, pp.kn, pp.tolerance, pp.mean_overlap, pp.max_overlap,
             pp.placement == PackPlacement::stratified ? "stratified" : "random", pp.r_lo, pp.r_hi, pp.fixed.size());
  std::mt19937_64 rng(pp.seed);
  auto uni = [&]() { return static_cast<double>(rng() >> 11) * 0x1.0p-53; };
  auto clear_of_fixed = [&](Vec2 q, double r) {
    for (const auto& f : pp.fixed)
      if (norm(q - Vec2{f.x, f.y}) < f.r + r) return false;
    return true;
  };
  std::vector<double> rfinal;
  std::vector<int> reg_of;  // index into regions, by creation
  double mean_density = 0;
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const auto& rg = regions[k];
    const double a = rg.r_mean * pp.r_lo, b = rg.r_mean * pp.r_hi;
    const double er2 = (a * a + a * b + b * b) / 3.0;
    double area = polygon_area(rg.polygon);
    for (const auto& f : pp.fixed)  // the fixed discs' area is not the soil's (centre inside: the whole disc)
      if (point_in_polygon(rg.polygon, {f.x, f.y})) area -= M_PI * f.r * f.r;
    const long n = std::lround((1.0 - rg.porosity) * area / (M_PI * er2));
    double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
    for (auto v : rg.polygon) { xmin = std::min(xmin, v.x); xmax = std::max(xmax, v.x); ymin = std::min(ymin, v.y); ymax = std::max(ymax, v.y); }
    // stratified placement: one centre per cell of a grid of about n cells, at a uniform random point
    // of its cell (no density fluctuation longer than a cell). The cells are visited row by row, every
    // other row backwards (a serpentine path, so consecutive cells are neighbours); the n cells kept of
    // the candidates are spread evenly along that path (the empty ones are not clustered), and each run
    // of kStrata consecutive kept cells takes one radius from each of kStrata equal slices of
    // [r_lo, r_hi] R, in random order: the radii stay uniform on the range, and the solid area of a window
    // of many cells does not fluctuate with the number of cells it holds (a random radius per cell, or
    // random empty cells, would give it a fluctuation ∝ √cells, i.e. density differences at every length,
    // which the packing and the settle must even out across the whole region). Then in random order.
    constexpr int kStrata = 8;
    std::vector<Vec2> cand;
    std::vector<double> cand_r;
    std::size_t next_cand = 0;
    if (pp.placement == PackPlacement::stratified) {
      double h = std::sqrt(area / static_cast<double>(std::max(n, 1L)));
      std::vector<Vec2> path;
      for (int pass = 0; pass < 60; ++pass, h *= 0.99) {
        path.clear();
        const int nx = static_cast<int>(std::ceil((xmax - xmin) / h)), ny = static_cast<int>(std::ceil((ymax - ymin) / h));
        for (int j = 0; j < ny; ++j)
          for (int c = 0; c < nx; ++c) {
            const int i = (j % 2 == 0) ? c : nx - 1 - c;
            const Vec2 q{xmin + (i + uni()) * h, ymin + (j + uni()) * h};
            if (q.x < xmax && q.y < ymax && point_in_polygon(rg.polygon, q) &&
                distance_to_polygon_boundary(rg.polygon, q) > pp.initial_scale * b && clear_of_fixed(q, pp.initial_scale * b))
              path.push_back(q);
          }
        if (static_cast<long>(path.size()) >= n) break;
      }
      // n cells evenly along the path (all of them when the path is shorter: the rest are placed at random)
      const std::size_t keep = std::min(path.size(), static_cast<std::size_t>(std::max(n, 0L)));
      const double phase = uni(), stride = keep > 0 ? static_cast<double>(path.size()) / static_cast<double>(keep) : 0.0;
      for (std::size_t k = 0; k < keep; ++k)
        cand.push_back(path[std::min(path.size() - 1, static_cast<std::size_t>((static_cast<double>(k) + phase) * stride))]);
      // radii: each run of kStrata kept cells one from each slice, the slices in random order
      cand_r.resize(cand.size());
      std::array<int, kStrata> slice{};
      for (std::size_t k0 = 0; k0 < cand.size(); k0 += kStrata) {
        for (int q = 0; q < kStrata; ++q) slice[q] = q;
        for (int q = kStrata; q > 1; --q) std::swap(slice[q - 1], slice[static_cast<std::size_t>(rng() % static_cast<unsigned>(q))]);
        for (std::size_t k = k0; k < std::min(cand.size(), k0 + kStrata); ++k)
          cand_r[k] = a + (b - a) * (slice[k - k0] + uni()) / kStrata;
      }
      for (std::size_t k = cand.size(); k > 1; --k) {
        const std::size_t o = static_cast<std::size_t>(rng() % k);
        std::swap(cand[k - 1], cand[o]);
        std::swap(cand_r[k - 1], cand_r[o]);
      }
    }
    for (long d = 0; d < n; ++d) {
      const double r = next_cand < cand.size() ? cand_r[next_cand] : a + (b - a) * uni();
      Vec2 q;
      if (next_cand < cand.size()) {
        tmp.add_disc({cand[next_cand].x, cand[next_cand].y, r * pp.initial_scale, rg.rho_t});
        ++next_cand;
        rfinal.push_back(r);
        reg_of.push_back(static_cast<int>(k));
        continue;
      }
      for (int tries = 0;; ++tries) {
        q = {xmin + (xmax - xmin) * uni(), ymin + (ymax - ymin) * uni()};
        if (point_in_polygon(rg.polygon, q) && distance_to_polygon_boundary(rg.polygon, q) > pp.initial_scale * r &&
            clear_of_fixed(q, pp.initial_scale * r))
          break;
        if (tries > 100000)
          throw InputError("", fmt::format("pack.region[{}]", rg.id), "no room for a disc inside the polygon",
                           "a region wider than a disc diameter");
      }
      tmp.add_disc({q.x, q.y, r * pp.initial_scale, rg.rho_t});
      rfinal.push_back(r);
      reg_of.push_back(static_cast<int>(k));
    }
    mean_density += rg.rho_t;
  }
  mean_density /= regions.size();
  const int nd = static_cast<int>(rfinal.size());
  // fixed discs after the soil discs (ids nd, nd + 1, ...): velocity zero, never scaled
  for (const auto& f : pp.fixed) {
    Disc d = f;
    d.vx = d.vy = d.omega = 0;
    d.flags = kFixed | kNoRotation;
    tmp.add_disc(d);
  }
  const double kn = pp.kn > 0 ? pp.kn : 1e8;
  tmp.set_default_law(LinearLaw::Params{kn, 0.0, 0.0, 0.3, 0.0});
  tmp.set_quiet(true);
  tmp.set_local_damping(0.7);
  tmp.set_overlap_limit(10.0);  // random initial placement overlaps freely
  tmp.set_threads(pp.threads);
  tmp.set_skin(0.3 * rmin_all);
  std::vector<double> factor(regions.size(), 1.0);
  // The stratified start's stress relief acts per vertical strip of each region (about 100 R_mean wide): a wide region
  // jams unevenly (part of it still compressed while another part has come loose), and one factor for the region
  // would shrink the loose parts with the compressed ones. strip_factor[k] holds the strips' factors, interpolated
  // linearly in x between the strips' centres (all 1 until the relief).
  const bool by_strip = pp.placement == PackPlacement::stratified;
  std::vector<double> strip_x0(regions.size(), 0), strip_w(regions.size(), 1);
  std::vector<std::vector<double>> strip_factor(regions.size(), std::vector<double>(1, 1.0));
  if (by_strip)
    for (std::size_t k = 0; k < regions.size(); ++k) {
      double xl = 1e300, xh = -1e300;
      for (auto v : regions[k].polygon) xl = std::min(xl, v.x), xh = std::max(xh, v.x);
      const long ns = std::max(1L, std::lround((xh - xl) / (100.0 * regions[k].r_mean)));
      strip_x0[k] = xl;
      strip_w[k] = (xh - xl) / static_cast<double>(ns);
      strip_factor[k].assign(static_cast<std::size_t>(ns), 1.0);
    }
  auto strip_of = [&](std::size_t k, double x) {
    const long ns = static_cast<long>(strip_factor[k].size());
    return static_cast<std::size_t>(std::clamp(static_cast<long>(std::floor((x - strip_x0[k]) / strip_w[k])), 0L, ns - 1));
  };
  auto strip_scale = [&](std::size_t k, double x) {
    const auto& f = strip_factor[k];
    if (f.size() == 1) return f[0];
    const double u = std::clamp((x - strip_x0[k]) / strip_w[k] - 0.5, 0.0, static_cast<double>(f.size() - 1));
    const std::size_t j = std::min(static_cast<std::size_t>(u), f.size() - 2);
    const double t = u - static_cast<double>(j);
    return f[j] * (1.0 - t) + f[j + 1] * t;
  };
  bool strips_on = false;  // the strip factors apply once the relief has started
  auto set_scale = [&](double s) {
    if (by_strip && strips_on) {
      for (int d = 0; d < nd; ++d)
        tmp.set_disc_radius(d, rfinal[d] * s * factor[reg_of[d]] * strip_scale(reg_of[d], tmp.x()[tmp.slot(d)]));
      return;
    }
    for (int d = 0; d < nd; ++d) tmp.set_disc_radius(d, rfinal[d] * s * factor[reg_of[d]]);
  };
  auto calm = [&]() {
    for (int d = 0; d < nd; ++d) tmp.set_disc_velocity(d, {0, 0}, 0);
  };
  PackResult res;
  const int stages = 20;
  // the time step is fixed from the final (largest) radii so it stays valid throughout
  set_scale(1.0);
  const double dt = tmp.dt();
  set_scale(pp.initial_scale);
  // steps per stage: a few oscillation periods of the lightest disc
  const double period = 2 * M_PI * tmp.critical_dt();
  const long per_stage = std::max(100L, std::lround(4 * period / dt));
  res.steps_per_stage = per_stage;
  for (int st = 1; st <= stages; ++st) {
    set_scale(pp.initial_scale + (1.0 - pp.initial_scale) * st / stages);
    tmp.step(per_stage);
    res.steps += per_stage;
    calm();
  }
  auto relax = [&](long steps) {
    for (int k = 0; k < 4; ++k) {
      tmp.step(steps / 4);
      res.steps += steps / 4;
      calm();
    }
  };
  relax(10 * per_stage);
  // with fixed discs: the soil's porosity in the area the fixed discs leave, on the grid of the soil's
  // smallest radius (solid_all = soil + fixed; n = 1 - soil / (window - fixed))
  Model fixed_only;
  for (const auto& f : pp.fixed) fixed_only.add_disc(f);
  auto measure = [&](std::size_t k) {
    if (pp.fixed.empty()) {
      double n = measured_porosity(tmp, regions[k].polygon, 2 * rmax_all);
      if (!std::isfinite(n)) n = measured_porosity(tmp, regions[k].polygon, 0);
      return n;
    }
    double rmin = 1e300;
    for (int d = 0; d < nd; ++d) rmin = std::min(rmin, tmp.radius()[tmp.slot(d)]);
    const double h = rmin / 6;
    double margin = 2 * rmax_all;
    double n = measured_porosity(tmp, regions[k].polygon, margin, h);
    if (!std::isfinite(n)) margin = 0, n = measured_porosity(tmp, regions[k].polygon, 0, h);
    const double f = 1.0 - measured_porosity(fixed_only, regions[k].polygon, margin, h);
    return f < 1.0 ? 1.0 - (1.0 - n - f) / (1.0 - f) : n;
  };
  std::vector<double> nk(regions.size());
  for (int it = 0; it < pp.max_rescales; ++it) {
    bool ok = true;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      nk[k] = measure(k);
      if (std::fabs(nk[k] - regions[k].porosity) > pp.tolerance) ok = false;
      log::debug("dem: pack region {}: rescale check {}: porosity {:.4f} (target {:.4f}), radius factor {:.6f}", regions[k].id,
                 it, nk[k], regions[k].porosity, factor[k]);
    }
    if (ok) { res.porosity_converged = true; break; }
    for (std::size_t k = 0; k < regions.size(); ++k)
      factor[k] *= std::sqrt((1 - regions[k].porosity) / (1 - nk[k]));
    set_scale(1.0);
    relax(6 * per_stage);
    ++res.rescales;
  }
  // Stress relief: the rescaling to the target porosity near random close packing locks in large
  // overlaps. A servo on the radius factor of each region shrinks its discs by half the excess
  // mean overlap (a uniform shrink by e removes 2 e of every contact overlap), relaxing with zeroed
  // velocities between adjustments, until the mean disc-disc overlap is below
  // mean_overlap * R_mean and the largest below max_overlap * R_mean (or max_relief iterations).
  std::vector<double> ovl_mean(regions.size(), 0), ovl_max(regions.size(), 0);
  // The relief's "largest overlap": with the random start the largest (as always); with the stratified
  // start the 99.9th percentile of the region's disc-disc overlaps, which does not grow with the number
  // of contacts as the largest does (a wider region would otherwise be shrunk looser). ovl_max stays
  // the largest (reported).
  const bool by_quantile = pp.placement == PackPlacement::stratified;
  std::vector<double> ovl_big(regions.size(), 0);
  std::vector<std::vector<double>> ovl_all(regions.size());
  auto overlaps = [&]() {
    std::vector<double> sum(regions.size(), 0);
    std::vector<long> cnt(regions.size(), 0);
    std::fill(ovl_max.begin(), ovl_max.end(), 0.0);
    for (auto& v : ovl_all) v.clear();
    for (const auto& c : tmp.contacts()) {
      if (c.id_j < 0 || c.overlap <= 0) continue;
      if (c.id_i >= nd && c.id_j >= nd) continue;  // two fixed discs
      const int k = reg_of[c.id_i < nd ? c.id_i : c.id_j];  // a soil–fixed contact counts for the soil disc
      sum[k] += c.overlap;
      ++cnt[k];
      ovl_max[k] = std::max(ovl_max[k], c.overlap);
      if (by_quantile) ovl_all[k].push_back(c.overlap);
    }
    for (std::size_t k = 0; k < regions.size(); ++k) {
      ovl_mean[k] = cnt[k] ? sum[k] / cnt[k] : 0.0;
      ovl_big[k] = ovl_max[k];
      if (by_quantile && !ovl_all[k].empty()) {
        auto& v = ovl_all[k];
        const auto q = v.begin() + static_cast<std::ptrdiff_t>(std::floor(0.999 * static_cast<double>(v.size() - 1)));
        std::nth_element(v.begin(), q, v.end());
        ovl_big[k] = *q;
      }
    }
  };
  // The relief rule on the overlaps of a region (or of a strip): ok when the mean and the large overlap are within
  // their bounds; else the factor its radii take: aim at half the allowed mean; a max-only miss shrinks by a fraction
  // of its excess
  struct Relief { bool ok; double factor; };
  auto relief = [&](double mean, double big, double R) -> Relief {
    const bool mean_ok = !(pp.mean_overlap > 0) || mean <= pp.mean_overlap * R;
    const bool max_ok = !(pp.max_overlap > 0) || big <= pp.max_overlap * R;
    if (mean_ok && max_ok) return {true, 1.0};
    double shrink = 0;
    if (!mean_ok) shrink = 0.5 * (mean - 0.5 * pp.mean_overlap * R);
    if (!max_ok) shrink = std::max(shrink, 0.25 * (big - 0.5 * pp.max_overlap * R));
    return {false, 1.0 - shrink / R};
  };
  // per strip (the stratified start): the same rule on each strip's mean and 99.9th percentile of the overlaps of the
  // contacts whose point lies in it
  auto relieve_strips = [&](int it) {
    bool ok = true;
    for (std::size_t k = 0; k < regions.size(); ++k) {
      const std::size_t ns = strip_factor[k].size();
      std::vector<double> sum(ns, 0);
      std::vector<std::vector<double>> all(ns);
      for (const auto& c : tmp.contacts()) {
        if (c.id_j < 0 || c.overlap <= 0) continue;
        if (c.id_i >= nd && c.id_j >= nd) continue;
        if (reg_of[c.id_i < nd ? c.id_i : c.id_j] != static_cast<int>(k)) continue;
        const std::size_t j = strip_of(k, c.cx);
        sum[j] += c.overlap;
        all[j].push_back(c.overlap);
      }
      const double R = regions[k].r_mean;
      double fmin = 1e300, fmax = 0, mmin = 1e300, mmax = 0;
      for (std::size_t j = 0; j < ns; ++j) {
        if (all[j].empty()) continue;
        auto& v = all[j];
        const double mean = sum[j] / static_cast<double>(v.size());
        const auto q = v.begin() + static_cast<std::ptrdiff_t>(std::floor(0.999 * static_cast<double>(v.size() - 1)));
        std::nth_element(v.begin(), q, v.end());
        const double big = *q;
        mmin = std::min(mmin, mean), mmax = std::max(mmax, mean);
        const Relief rl = relief(mean, big, R);
        if (!rl.ok) {
          ok = false;
          strip_factor[k][j] *= rl.factor;
        }
        fmin = std::min(fmin, strip_factor[k][j]), fmax = std::max(fmax, strip_factor[k][j]);
      }
      log::debug("dem: pack region {}: relief check {} by {} strips: strip mean overlap/R {:.3e} to {:.3e}, strip factors {:.6f} "
                 "to {:.6f} (region factor {:.6f})", regions[k].id, it, ns, mmin / R, mmax / R, fmin, fmax, factor[k]);
    }
    return ok;
  };
  res.relief_converged = !(pp.mean_overlap > 0 || pp.max_overlap > 0);
  if (by_strip && (pp.mean_overlap > 0 || pp.max_overlap > 0)) {
    strips_on = true;
    for (int it = 0; it < pp.max_relief; ++it) {
      if (relieve_strips(it)) { res.relief_converged = true; break; }
      set_scale(1.0);
      relax(2 * per_stage);
      ++res.relief_iterations;
    }
  } else if (pp.mean_overlap > 0 || pp.max_overlap > 0) {
    for (int it = 0; it < pp.max_relief; ++it) {
      overlaps();
      bool ok = true;
      for (std::size_t k = 0; k < regions.size(); ++k) {
        const double R = regions[k].r_mean;
        log::debug("dem: pack region {}: relief check {}: overlap/R mean {:.3e}, {} {:.3e}, radius factor {:.6f}", regions[k].id,
                   it, ovl_mean[k] / R, by_quantile ? "99.9th percentile" : "largest", ovl_big[k] / R, factor[k]);
        const Relief rl = relief(ovl_mean[k], ovl_big[k], R);
        if (rl.ok) continue;
        ok = false;
        factor[k] *= rl.factor;
      }
      if (ok) { res.relief_converged = true; break; }
      set_scale(1.0);
      relax(2 * per_stage);
      ++res.relief_iterations;
    }
  }
  overlaps();  // reported in every case
  for (std::size_t k = 0; k < regions.size(); ++k) nk[k] = measure(k);
  // copy into the model, tagging by the centre's region
  std::vector<std::size_t> count(regions.size(), 0);
  for (int d = 0; d < nd; ++d) {
    const std::size_t s = tmp.slot(d);
    const Vec2 q{tmp.x()[s], tmp.y()[s]};
    int k = -1;
    for (std::size_t r = 0; r < regions.size() && k < 0; ++r)
      if (point_in_polygon(regions[r].polygon, q)) k = static_cast<int>(r);
    if (k < 0) {
      double best = 1e300;
      for (std::size_t r = 0; r < regions.size(); ++r) {
        const double dd = distance_to_polygon_boundary(regions[r].polygon, q);
        if (dd < best) { best = dd; k = static_cast<int>(r); }
      }
      // A centre outside every region (not on a shared edge) belongs to a disc the packing drove through the outer walls
      // (once its centre has crossed a wall's line, that wall pushes it further out; seen: verify ground's 48 m No.3 sand
      // column, seed 1, one disc through the right wall): it lies outside the soil, and in a periodic box it reappears
      // across the seam inside another disc. Such a disc is not added.
      if (best > tol) {
        ++res.escaped;
        log::warn("dem: pack: disc {} (r {:.4g} m) was squeezed out of the packing's walls (centre at ({:.4g}, {:.4g}), {:.3g} m "
                  "outside region {}); it is left out", d, tmp.radius()[s], q.x, q.y, best, regions[k].id);
        continue;
      }
    }
    const auto& rg = regions[k];
    Disc disc;
    disc.x = q.x; disc.y = q.y; disc.r = tmp.radius()[s];
    disc.density = rg.rho_t / (1.0 - nk[k]);
    disc.material = rg.material;
    disc.region = rg.id;
    res.disc_ids.push_back(model.add_disc(disc));
    ++count[k];
  }
  for (const auto& f : pp.fixed) res.fixed_ids.push_back(model.add_disc(f));
  for (std::size_t k = 0; k < regions.size(); ++k) {
    PackRegionResult r;
    r.id = regions[k].id;
    r.discs = count[k];
    r.area = polygon_area(regions[k].polygon);
    r.porosity_target = regions[k].porosity;
    r.porosity = nk[k];
    r.rho_d = regions[k].rho_t / (1.0 - nk[k]);
    r.overlap_mean = ovl_mean[k] / regions[k].r_mean;
    r.overlap_max = ovl_max[k] / regions[k].r_mean;
    r.strips = static_cast<int>(strip_factor[k].size());
    r.strip_factor_min = *std::min_element(strip_factor[k].begin(), strip_factor[k].end());
    r.strip_factor_max = *std::max_element(strip_factor[k].begin(), strip_factor[k].end());
    res.regions.push_back(r);
    log::info("dem: pack region {}: {} discs, porosity {:.4f} (target {:.4f}, measured >= 2 R_max from the "
              "boundary), rho_d = {:.1f} kg/m^3, overlap/R mean {:.2e} max {:.2e}", r.id, r.discs, r.porosity,
              r.porosity_target, r.rho_d, r.overlap_mean, r.overlap_max);
    const double p_tolerance_note = std::max(0.01, 2 * pp.tolerance);
    if (std::fabs(r.porosity - r.porosity_target) > p_tolerance_note)
      log::warn("dem: pack region {}: porosity {:.4f} misses the target {:.4f} by more than {:.3f}{}", r.id, r.porosity,
                r.porosity_target, p_tolerance_note,
                (pp.mean_overlap > 0 || pp.max_overlap > 0)
                    ? " (the overlap relief shrank the discs: a target below the random close packing of these radii "
                      "is reached only with locked-in overlaps; the disc density uses the porosity achieved)"
                    : " (the rescaling did not converge; the disc density uses the porosity achieved)");
  }
  log::info("dem: packed in {} steps ({} a stage): {} growth stages and 10 stages' relaxation, {} porosity rescales{}, {} "
            "stress-relief iterations{}{}",
            res.steps, per_stage, stages, res.rescales, res.porosity_converged ? "" : " (not converged)",
            res.relief_iterations, res.relief_converged ? "" : " (not converged)",
            res.escaped ? fmt::format("; {} disc(s) squeezed out through the walls, left out", res.escaped) : std::string());
  (void)mean_density;
  return res;
}

PackResult pack_box(Model& model, double x0, double y0, double x1, double y1, PackRegion region, const PackParams& p) {
  region.polygon = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
  return pack_regions(model, {region}, p);
}

}  // namespace ryudo::dem
