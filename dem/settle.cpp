#include "dem/settle.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "core/log.hpp"

namespace ryudo::dem {

int apply_buoyancy(Model& model, const std::function<double(double)>& wt, const std::map<int, double>& rho_t,
                   double rho_w) {
  int n = 0;
  for (std::size_t s = 0; s < model.size(); ++s) {
    const int id = model.id(s);
    auto it = rho_t.find(model.region()[s]);
    double scale = 1.0;
    if (it != rho_t.end() && model.y()[s] < wt(model.x()[s])) {
      if (!(it->second > rho_w))
        throw InputError("", fmt::format("region {}", model.region()[s]),
                         fmt::format("rho_t = {} kg/m^3 below the water table", it->second),
                         fmt::format("rho_t > rho_w = {} kg/m^3", rho_w));
      scale = (it->second - rho_w) / it->second;
      ++n;
    }
    model.set_gravity_scale(id, scale);
  }
  return n;
}

SettleResult settle(Model& model, const SettleParams& p) {
  const double a0 = model.local_damping();
  model.set_local_damping(p.local_damping);
  const double t0 = model.time();
  const long s0 = model.steps_done();
  SettleResult r;
  for (;;) {
    model.step(p.check_interval);
    r.ratio = model.unbalanced_ratio();
    const double t = model.time() - t0;
    if (r.ratio <= p.tolerance && t >= p.min_time) break;
    if (t >= p.t_max) {
      model.set_local_damping(a0);
      throw Error(ExitCode::check_failed,
                  fmt::format("dem: settle: the unbalanced-force ratio is {:.3g} after {:.4g} s ({} steps), above the "
                              "tolerance {:.3g}; raise settle t_max or loosen the tolerance",
                              r.ratio, t, model.steps_done() - s0, p.tolerance));
    }
  }
  model.set_local_damping(a0);
  r.time = model.time() - t0;
  r.steps = model.steps_done() - s0;
  if (p.store_fb0) model.store_fb0();
  log::info("dem: settled in {:.4g} s ({} steps): mean |unbalanced| / mean |contact force| = {:.3g} (tolerance {:.3g})",
            r.time, r.steps, r.ratio, p.tolerance);
  return r;
}

std::vector<StressBand> stress_profile(const Model& m, double band, double x_lo, double x_hi, double y_lo, double y_hi) {
  if (!(band > 0)) throw InputError("", "stress_profile.band", fmt::format("{} m", band), "> 0 m");
  if (!(x_hi > x_lo)) throw InputError("", "stress_profile.x", fmt::format("[{}, {}]", x_lo, x_hi), "x_lo < x_hi");
  if (!(y_hi > y_lo)) {
    y_lo = 1e300; y_hi = -1e300;
    for (std::size_t s = 0; s < m.size(); ++s) {
      y_lo = std::min(y_lo, m.y()[s] - m.radius()[s]);
      y_hi = std::max(y_hi, m.y()[s] + m.radius()[s]);
    }
  }
  const int nb = std::max(1, static_cast<int>(std::floor((y_hi - y_lo) / band)));
  std::vector<StressBand> out(nb);
  for (int b = 0; b < nb; ++b) {
    out[b].y_lo = y_lo + b * band;
    out[b].y_hi = out[b].y_lo + band;
    out[b].y_mid = out[b].y_lo + 0.5 * band;
  }
  auto band_of = [&](std::size_t s) {
    const double x = m.x()[s], y = m.y()[s];
    if (x < x_lo || x >= x_hi || y < y_lo) return -1;
    const int b = static_cast<int>((y - y_lo) / band);
    return b < nb ? b : -1;
  };
  for (std::size_t s = 0; s < m.size(); ++s)
    if (int b = band_of(s); b >= 0) ++out[b].discs;
  const auto cs = m.contacts();
  auto add = [&](std::size_t s, double lx, double ly, double fx, double fy) {
    const int b = band_of(s);
    if (b < 0) return;
    out[b].sxx -= lx * fx;
    out[b].syy -= ly * fy;
    out[b].sxy -= 0.5 * (lx * fy + ly * fx);
  };
  for (const auto& c : cs) {
    const double fx = c.fn * c.nx - c.ft * c.ny, fy = c.fn * c.ny + c.ft * c.nx;  // on i
    const std::size_t si = m.slot(c.id_i);
    add(si, m.min_image_dx(c.cx - m.x()[si]), c.cy - m.y()[si], fx, fy);
    if (c.id_j >= 0) {
      const std::size_t sj = m.slot(c.id_j);
      add(sj, m.min_image_dx(c.cx - m.x()[sj]), c.cy - m.y()[sj], -fx, -fy);
    }
  }
  const double area = (x_hi - x_lo) * band;
  for (auto& b : out) {
    b.sxx /= area; b.syy /= area; b.sxy /= area;
    b.k0 = b.syy != 0 ? b.sxx / b.syy : 0;
  }
  return out;
}

}  // namespace ryudo::dem
