// Segment walls: adding them, the velocity of a wall group and its accumulated displacement, discs
// that follow a group (the rough base). The walls' motion in the step is step.cpp's move_walls; the
// disc-wall contacts are kernels.hpp's.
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

int Model::add_wall(const Wall& w) {
  if (!std::isfinite(w.a.x) || !std::isfinite(w.a.y) || !std::isfinite(w.b.x) || !std::isfinite(w.b.y) ||
      norm(w.b - w.a) <= 0)
    throw InputError("", "wall", fmt::format("segment ({}, {})-({}, {})", w.a.x, w.a.y, w.b.x, w.b.y),
                     "two distinct finite end points (m)");
  if (w.group < 0 || w.group > 1023)
    throw InputError("", "wall", fmt::format("group {}", w.group), "a wall group id in [0, 1023]");
  if (w.material < 0 || w.material > 4095)
    throw InputError("", "wall", fmt::format("material {}", w.material), "a material id in [0, 4095]");
  walls_.push_back(w);
  if (static_cast<int>(wall_v_.size()) <= w.group) {
    wall_v_.resize(w.group + 1, Vec2{});
    wall_disp_.resize(w.group + 1, Vec2{});
    impl_->wall_disp_since.resize(w.group + 1, Vec2{});
  }
  impl_->list_dirty = true; impl_->forces_valid = false; impl_->laws_dirty = true;
  return static_cast<int>(walls_.size()) - 1;
}

void Model::set_wall_group_velocity(int group, Vec2 v) {
  if (group < 0) throw InputError("", "wall group", fmt::format("{}", group), "a group id >= 0");
  if (group >= static_cast<int>(wall_v_.size())) {
    wall_v_.resize(group + 1, Vec2{});
    wall_disp_.resize(group + 1, Vec2{});
    impl_->wall_disp_since.resize(group + 1, Vec2{});
  }
  wall_v_[group] = v;
}

Vec2 Model::wall_group_velocity(int group) const {
  return group >= 0 && group < static_cast<int>(wall_v_.size()) ? wall_v_[group] : Vec2{};
}

Vec2 Model::wall_group_displacement(int group) const {
  return group >= 0 && group < static_cast<int>(wall_disp_.size()) ? wall_disp_[group] : Vec2{};
}

int Model::fix_lowest_layer(int group, double thickness) {
  double ymin = kInf;
  for (const auto& w : walls_)
    if (w.group == group) ymin = std::min({ymin, w.a.y, w.b.y});
  if (!std::isfinite(ymin))
    throw InputError("", "fix_lowest_layer", fmt::format("wall group {} has no walls", group), "an existing group");
  int n = 0;
  for (std::size_t s = 0; s < x_.size(); ++s)
    if (y_[s] - r_[s] <= ymin + thickness) {
      set_disc_follow_group(id_[s], group);
      ++n;
    }
  return n;
}

}  // namespace ryudo::dem
