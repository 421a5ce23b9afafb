#pragma once
// Where a case's layer lies against the case's water table (issue #20 item 3): the element cut from a settled column of the
// layer (coupling::SimpleShearSpec::preparation = "column") settles under the buoyant weight (γ_t − γ_w) below the water and
// under γ_t above it. The material's law does not tell: the Yodo-gawa damaged section's No1_embankment (iwan_dry) lies wholly
// above the water table, its No6_bearing (iwan_dry, non-liquefiable) wholly below it.
#include <string>

namespace ryudo::verification::ground {

struct LayerWater {
  double area_m2 = 0;         // the material's region (its group's physical surface)
  double share_below = 0;     // the share of that area below the water table (0 without a water table)
  bool submerged = false;     // share_below ≥ 0.5: the layer's column settles under the buoyant weight
};

// The material `name` of the case file `case_file`: its region from the case's geometry and the water table of its
// [geometry] (coupling::make_plan), sampled on a 400 × 400 grid over the region's bounding box. Throws InputError naming
// the case and `materials.<name>` when the case has no such material.
LayerWater layer_water(const std::string& case_file, const std::string& name);

}  // namespace ryudo::verification::ground
