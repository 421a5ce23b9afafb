// Options for the calibration's element test: the periodic boundary in x (a simple-shear cell
// without side walls: the setting and the nearest image) and the rule by which the rolling
// resistance of effective-stress contacts follows pore pressure. Its work is done by the neighbour search (neighbour.cpp: wrap at each rebuild, the grid
// wrapping in x, a per-pair image shift) and read by the kernels and measures (Group::psh).
#include <fmt/format.h>

#include <cmath>

#include "core/error.hpp"
#include "dem/model.hpp"
#include "dem/model_impl.hpp"

namespace ryudo::dem {

void Model::set_periodic_x(double x0, double x1) {
  if (!std::isfinite(x0) || !std::isfinite(x1) || (x1 < x0) || (x1 > x0 && x1 - x0 <= 0))
    throw InputError("", "periodic_x", fmt::format("[{}, {}] m", x0, x1), "x0 < x1 (finite, m), or x0 = x1 to switch it off");
  impl_->per_x0 = x1 > x0 ? x0 : 0.0;
  impl_->per_L = x1 > x0 ? x1 - x0 : 0.0;
  impl_->list_dirty = true; impl_->forces_valid = false;
}
bool Model::periodic_x() const { return impl_->per_L > 0; }
double Model::periodic_length() const { return impl_->per_L; }
double Model::periodic_x0() const { return impl_->per_x0; }
double Model::min_image_dx(double dx) const {
  const double L = impl_->per_L;
  return L > 0 ? dx - L * std::round(dx / L) : dx;
}

void Model::set_rolling_cap_rule(RollingCapRule rule) {
  impl_->rolling_effective = rule == RollingCapRule::effective;
  impl_->forces_valid = false;
}
Model::RollingCapRule Model::rolling_cap_rule() const {
  return impl_->rolling_effective ? RollingCapRule::effective : RollingCapRule::total;
}

void Model::set_rolling_stiffness(RollingStiffness rule) {
  impl_->rolling_iwan = rule == RollingStiffness::iwan;
  impl_->forces_valid = false;
}
Model::RollingStiffness Model::rolling_stiffness() const {
  return impl_->rolling_iwan ? RollingStiffness::iwan : RollingStiffness::static_kt;
}

}  // namespace ryudo::dem
