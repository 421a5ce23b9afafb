#include "verification/ground/layer_water.hpp"

#include <algorithm>
#include <cmath>

#include "core/error.hpp"
#include "coupling/plan.hpp"
#include "io/case.hpp"

namespace ryudo::verification::ground {

LayerWater layer_water(const std::string& case_file, const std::string& name) {
  const io::CaseFile cs = io::CaseFile::load(case_file);
  const coupling::Plan p = coupling::make_plan(cs);
  const coupling::MaterialPlan* mp = nullptr;
  for (const auto& m : p.materials)
    if (m.name == name) mp = &m;
  if (!mp) throw InputError(case_file, "materials." + name, "no such material", "a [materials.NAME] of the case");
  const io::Region* reg = mp->group.empty() ? nullptr : p.geometry.region(mp->group);
  if (!reg) throw InputError(case_file, "materials." + name + ".group", "\"" + mp->group + "\"", "a physical surface of the geometry");
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& loop : reg->loops)
    for (const auto& v : loop) x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  LayerWater w;
  w.area_m2 = reg->area();
  const int n = 400;
  long in = 0, below = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Vec2 q{x0 + (x1 - x0) * (i + 0.5) / n, y0 + (y1 - y0) * (j + 0.5) / n};
      if (!reg->contains(q)) continue;
      ++in;
      if (q.y < p.water_at(q.x)) ++below;
    }
  w.share_below = in ? static_cast<double>(below) / static_cast<double>(in) : 0.0;
  w.submerged = w.share_below >= 0.5;
  return w;
}

}  // namespace ryudo::verification::ground
