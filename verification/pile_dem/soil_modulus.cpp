#include "verification/pile_dem/soil_modulus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <vector>

#include "core/error.hpp"
#include "coupling/plan.hpp"
#include "coupling/stages.hpp"
#include "dem/model.hpp"
#include "dem/settle.hpp"

namespace ryudo::verification {
namespace {

// Local damping 0.7 until the unbalanced ratio is at most tol (checked every 0.01 s, after at least 0.1 s).
void rest(dem::Model& m, double tol, double t_max, SoilModulusStep* out, const std::string& what) {
  const double alpha0 = m.local_damping();
  m.set_local_damping(0.7);
  const double dt = m.dt();
  const long check = std::max<long>(1, static_cast<long>(0.01 / dt));
  double t = 0;
  long n = 0;
  double ratio = INFINITY;
  while (t < t_max) {
    m.step(1);
    t += dt;
    if (++n % check == 0 && t > 0.1 && (ratio = m.unbalanced_ratio()) <= tol) break;
  }
  m.set_local_damping(alpha0);
  if (!(ratio <= tol))
    throw Error(ExitCode::check_failed, fmt::format("soil modulus: the {} did not come to rest (unbalanced ratio {:.3g} > {:.3g} after {:.3g} s)", what,
                               m.unbalanced_ratio(), tol, t_max));
  if (out) out->ratio = ratio, out->time = t;
}

struct State {
  std::map<int, Vec2> p;          // disc id → centre
  std::vector<dem::StressBand> bands;
};

State state_of(const dem::Model& m, const SoilModulus& w, double band) {
  State s;
  for (size_t k = 0; k < m.size(); ++k) s.p[m.id(k)] = {m.x()[k], m.y()[k]};
  s.bands = dem::stress_profile(m, band, w.x_lo, w.x_hi, w.y_lo, w.y_hi);
  return s;
}

// The mean displacement from a to b of the discs whose centres (in a) lie within h of the line y = c (vertical: the
// discs in x_lo..x_hi; the vertical displacement) or x = c (horizontal: the discs in y_lo..y_hi; the horizontal one).
double mean_disp(const State& a, const State& b, const SoilModulus& w, bool vertical, double c, double h) {
  double sum = 0;
  long n = 0;
  for (const auto& [id, pa] : a.p) {
    const auto ib = b.p.find(id);
    if (ib == b.p.end()) continue;
    const bool in = vertical ? (pa.x >= w.x_lo && pa.x < w.x_hi && std::fabs(pa.y - c) <= h)
                             : (pa.y >= w.y_lo && pa.y < w.y_hi && std::fabs(pa.x - c) <= h);
    if (!in) continue;
    sum += vertical ? ib->second.y - pa.y : ib->second.x - pa.x;
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : NAN;
}

SoilModulusStep step_figures(const State& a, const State& b, const SoilModulus& w, double h) {
  SoilModulusStep r;
  double isyy = 0, isxx = 0, syy0 = 0;
  for (size_t i = 0; i < a.bands.size() && i < b.bands.size(); ++i) {
    const double dy = b.bands[i].y_hi - b.bands[i].y_lo;
    isyy += (b.bands[i].syy - a.bands[i].syy) * dy;
    isxx += (b.bands[i].sxx - a.bands[i].sxx) * dy;
    syy0 += a.bands[i].syy * dy;
  }
  const double H = w.y_hi - w.y_lo;
  r.dv = mean_disp(a, b, w, true, w.y_lo, h) - mean_disp(a, b, w, true, w.y_hi, h);
  r.du = mean_disp(a, b, w, false, w.x_lo, h) - mean_disp(a, b, w, false, w.x_hi, h);
  const double eyy = r.dv / H, exx = r.du / (w.x_hi - w.x_lo), syy = isyy / H, sxx = isxx / H;  // compression > 0
  r.strain = std::fabs(eyy);
  r.exx_over_eyy = exx / eyy;
  r.dsyy_ratio = syy0 != 0 ? isyy / syy0 : NAN;
  // Δσ_yy = M ε_yy + λ ε_xx, Δσ_xx = λ ε_yy + M ε_xx (isotropic, plane strain)
  const double det = eyy * eyy - exx * exx;
  r.M = (syy * eyy - sxx * exx) / det;
  r.lambda = (sxx * eyy - syy * exx) / det;
  r.mu = 0.5 * (r.M - r.lambda);
  r.nu = r.lambda / (2 * (r.lambda + r.mu));
  r.E = 2 * r.mu * (1 + r.nu);
  return r;
}

}  // namespace

SoilModulus measure_modulus(dem::Model& m, double x_lo, double x_hi, double base_y, const SoilModulusOptions& opt) {
  SoilModulus w;
  w.discs = static_cast<long>(m.size());
  w.x_lo = x_lo;
  w.x_hi = x_hi;
  SoilModulusStep first;
  rest(m, opt.tolerance, opt.t_max, &first, "soil before the increment");
  w.rest_ratio = first.ratio;
  w.surface = -INFINITY;
  for (size_t k = 0; k < m.size(); ++k)
    if (m.x()[k] >= w.x_lo && m.x()[k] < w.x_hi) {
      w.surface = std::max(w.surface, m.y()[k] + m.radius()[k]);
      ++w.window_discs;
    }
  w.y_lo = base_y + opt.y_lo;
  w.y_hi = w.surface - opt.depth_top;
  if (!(w.y_hi > w.y_lo + 4 * opt.half_band))
    throw InputError("soil modulus", "", fmt::format("a soil {:.3g} m deep", w.surface - base_y),
                     fmt::format("at least {:.3g} m of soil for the modulus window", opt.y_lo + opt.depth_top + 4 * opt.half_band));
  const double band = (w.y_hi - w.y_lo) / std::max(1.0, std::round((w.y_hi - w.y_lo) / (2 * opt.half_band)));
  const State a = state_of(m, w, band);
  {
    double sxx = 0, syy = 0;
    for (const auto& s : a.bands) sxx += s.sxx, syy += s.syy;
    w.K0 = syy != 0 ? sxx / syy : NAN;
  }
  const Vec2 g0 = m.gravity();
  m.set_gravity(g0 * (1 + opt.dg));
  rest(m, opt.tolerance, opt.t_max, &w.loading, "loaded soil");
  const State s1 = state_of(m, w, band);
  m.set_gravity(g0);
  rest(m, opt.tolerance, opt.t_max, &w.unloading, "unloaded soil");
  const State s2 = state_of(m, w, band);
  const SoilModulusStep lr = w.loading, ur = w.unloading;
  w.loading = step_figures(a, s1, w, opt.half_band);
  w.unloading = step_figures(s1, s2, w, opt.half_band);
  w.loading.ratio = lr.ratio, w.loading.time = lr.time, w.unloading.ratio = ur.ratio, w.unloading.time = ur.time;
  return w;
}

SoilModulus measure_soil_modulus(const io::CaseFile& cs, const SoilModulusOptions& opt) {
  const coupling::Plan plan = coupling::make_plan(cs);
  coupling::Built b = coupling::build_model(plan, 1);
  coupling::pack_stage(b, plan);
  const coupling::SettleReport settled = coupling::settle_stage(b, plan);
  const double width = plan.geometry.hi.x - plan.geometry.lo.x;
  SoilModulus w = measure_modulus(b.model, plan.geometry.lo.x + width / 3, plan.geometry.hi.x - width / 3, plan.geometry.lo.y, opt);
  w.settle_ratio = settled.ratio;
  return w;
}

}  // namespace ryudo::verification
