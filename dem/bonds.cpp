// Bonds (parallel-bond-like overlay, docs/dem.md "Bonds"): making them between touching pairs and
// reading them. Their force update in the step is bonds.hpp's bond_pass.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.hpp"
#include "core/log.hpp"
#include "core/timer.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"

namespace ryudo::dem {

int Model::bond_pairs(const std::function<bool(int, int)>& which, const BondParams& p, double gap_m) {
  auto bad = [](const char* key, double v, const char* expected) {
    throw InputError("", std::string("bond.") + key, fmt::format("{} = {}", key, v), expected);
  };
  if (!(p.kn_per_area > 0) || !std::isfinite(p.kn_per_area)) bad("kn_per_area", p.kn_per_area, "a stiffness per area > 0 Pa/m");
  if (!(p.ks_per_area >= 0) || !std::isfinite(p.ks_per_area)) bad("ks_per_area", p.ks_per_area, "a stiffness per area >= 0 Pa/m");
  if (!(p.tensile_Pa > 0)) bad("tensile_Pa", p.tensile_Pa, "a tensile strength > 0 Pa (infinity: unbreakable)");
  if (!(p.shear_Pa > 0)) bad("shear_Pa", p.shear_Pa, "a shear strength > 0 Pa (infinity: unbreakable)");
  if (!(p.radius_factor > 0) || !std::isfinite(p.radius_factor)) bad("radius_factor", p.radius_factor, "a factor > 0");
  if (!(p.moment_factor >= 0) || !std::isfinite(p.moment_factor)) bad("moment_factor", p.moment_factor, "a factor >= 0 (0: pinned, no bond moment)");
  if (!(gap_m >= 0) || !std::isfinite(gap_m)) bad("gap_m", gap_m, "a gap >= 0 m");
  Bonds& B = impl_->bonds;
  const std::size_t n = x_.size();
  if (n < 2) return 0;
  // candidate pairs from a cell grid of size 2 R_max + gap, by stable id
  double rmax = 0, xmin = kInf, ymin = kInf;
  for (std::size_t s = 0; s < n; ++s) { rmax = std::max(rmax, r_[s]); xmin = std::min(xmin, x_[s]); ymin = std::min(ymin, y_[s]); }
  const double h = 2 * rmax + gap_m;
  std::map<std::pair<long, long>, std::vector<int>> cells;  // set-up only
  for (std::size_t s = 0; s < n; ++s)
    cells[{static_cast<long>((x_[s] - xmin) / h), static_cast<long>((y_[s] - ymin) / h)}].push_back(static_cast<int>(s));
  std::vector<std::pair<int, int>> found;
  for (const auto& [c, list] : cells)
    for (long dy = -1; dy <= 1; ++dy)
      for (long dx = -1; dx <= 1; ++dx) {
        auto it = cells.find({c.first + dx, c.second + dy});
        if (it == cells.end()) continue;
        for (int a : list)
          for (int b : it->second) {
            const int ia = id_[a], ib = id_[b];
            if (ia >= ib) continue;
            const double d = std::hypot(x_[a] - x_[b], y_[a] - y_[b]);
            if (d - r_[a] - r_[b] > gap_m) continue;
            found.push_back({ia, ib});
          }
      }
  std::sort(found.begin(), found.end());
  found.erase(std::unique(found.begin(), found.end()), found.end());
  int added = 0;
  for (const auto& [ia, ib] : found) {
    const std::uint64_t key = key_of(ia, ib);
    if (std::binary_search(B.keys.begin(), B.keys.end(), key)) continue;
    if (!which(ia, ib)) continue;
    const std::size_t a = slot_of_id_[ia], b = slot_of_id_[ib];
    const double rb = p.radius_factor * std::min(r_[a], r_[b]);
    const double area = 2.0 * rb, inertia = 8.0 * rb * rb * rb / 12.0;
    B.id_i.push_back(ia); B.id_j.push_back(ib);
    B.si.push_back(static_cast<int>(a)); B.sj.push_back(static_cast<int>(b));
    B.kn.push_back(p.kn_per_area * area); B.ks.push_back(p.ks_per_area * area); B.km.push_back(p.moment_factor * p.kn_per_area * inertia);
    B.area.push_back(area); B.inertia.push_back(inertia); B.rb.push_back(rb);
    B.tensile.push_back(p.tensile_Pa); B.shear.push_back(p.shear_Pa);
    B.fn.push_back(0); B.fs.push_back(0); B.mom.push_back(0); B.e_break.push_back(0); B.broken.push_back(0);
    ++added;
  }
  B.keys.clear();
  for (std::size_t k = 0; k < B.size(); ++k) B.keys.push_back(key_of(B.id_i[k], B.id_j[k]));
  std::sort(B.keys.begin(), B.keys.end());
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->dt_ready = false;
  return added;
}

std::size_t Model::bond_count(bool intact_only) const {
  const Bonds& B = impl_->bonds;
  if (!intact_only) return B.size();
  std::size_t k = 0;
  for (auto b : B.broken) k += !b;
  return k;
}

std::size_t Model::bonds_broken() const { return bond_count(false) - bond_count(true); }

std::vector<BondRecord> Model::bonds() const {
  const Bonds& B = impl_->bonds;
  std::vector<BondRecord> out(B.size());
  for (std::size_t k = 0; k < B.size(); ++k) {
    BondRecord& r = out[k];
    r.id_i = B.id_i[k]; r.id_j = B.id_j[k]; r.intact = !B.broken[k];
    r.fn = B.fn[k]; r.fs = B.fs[k]; r.moment = B.mom[k];
    r.sigma = -B.fn[k] / B.area[k] + std::fabs(B.mom[k]) * B.rb[k] / B.inertia[k];
    r.tau = std::fabs(B.fs[k]) / B.area[k];
    r.area = B.area[k]; r.rb = B.rb[k];
  }
  return out;
}

}  // namespace ryudo::dem
