#pragma once
// Packing by radius expansion to a target porosity inside a box or inside polygon regions.
// Seeded and deterministic. Discs are created with reduced radii at random positions, grown in
// stages while a frictionless, gravity-free relaxation with strong local damping removes the
// overlaps, and finally rescaled until the porosity measured away from the outer boundary meets the
// target, then (PackParams::mean_overlap / max_overlap > 0) shrunk by a servo on each region's radius
// factor until the contact overlaps are small fractions of R (stress relief; the porosity reached
// is reported). Each disc is tagged with the region its centre lies in; density per region
// rho_d = rho_t / (1 - n_achieved).
#include <cstdint>
#include <vector>

#include "core/vec2.hpp"
#include "dem/model.hpp"

namespace ryudo::dem {

struct PackRegion {
  int id = 0;                    // region id stored on each disc
  std::vector<Vec2> polygon;     // vertices (m), either orientation, not self-intersecting
  int material = 0;              // material id of its discs
  double rho_t = 2000.0;         // bulk (saturated) density kg/m^3; rho_d = rho_t/(1 - n_achieved)
  double r_mean = 0.3;           // mean radius R (m); radii uniform in R [r_lo, r_hi]
  double porosity = 0.16;        // target 2-D porosity
};

// Where the discs start (radii at initial_scale): `random` uniform in the polygon (rejection sampling);
// `stratified` one per cell of a grid of about as many cells as discs, uniform within its cell, so the
// start has no density fluctuation longer than a cell (a random start has them at every length, which
// the packing and the settling must then even out across the whole region); its stress relief also
// takes the 99.9th percentile of the disc-disc overlaps for `max_overlap` instead of the largest, which
// grows with the number of contacts. Together: a packed state that does not depend on the region's size.
enum class PackPlacement : std::uint8_t { random = 0, stratified = 1 };

struct PackParams {
  PackPlacement placement = PackPlacement::random;
  double r_lo = 0.833, r_hi = 1.167;  // radius range as factors of r_mean
  std::uint64_t seed = 1;
  double kn = 0;                  // packing stiffness N/m per metre (0: 1e3 * rho_t * g * r_mean-ish default)
  double tolerance = 0.003;       // |n_achieved - target| to stop the rescaling
  int max_rescales = 8;
  double initial_scale = 0.6;     // radii start at this fraction of their final size
  int threads = 1;
  // Stress relief after the rescaling (0 disables a bound): the radius factor of each region is
  // reduced until the mean disc-disc overlap <= mean_overlap * R_mean and the largest
  // <= max_overlap * R_mean, so the packed assembly is nearly stress-free. The porosity then
  // achieved may exceed the target; it is reported, not forced.
  double mean_overlap = 0;         // e.g. 2e-4
  double max_overlap = 0;          // e.g. 5e-3
  int max_relief = 30;            // servo iterations at most
  // Fixed discs present during the packing (pile proxies, coupling/piles.cpp install = "packed"): not
  // scaled and not moved, the soil is grown around them, their area is left out of the disc count and
  // of the measured porosity, no initial centre is placed inside one; they are added to `model` after
  // the soil discs, as given (PackResult::fixed_ids). Empty (the default): packing bit for bit as before.
  std::vector<Disc> fixed;
};

struct PackRegionResult {
  int id = 0;
  std::size_t discs = 0;
  double area = 0;                // polygon area (m^2)
  double porosity_target = 0, porosity = 0;  // achieved, measured >= 2 R_max from the outer boundary
  double rho_d = 0;               // disc density used (kg/m^3)
  double overlap_mean = 0, overlap_max = 0;  // disc-disc overlaps at the end, as fractions of r_mean
  // the stratified start's relief: its strips (about 100 r_mean wide) and the range of their radius factors (1 and 1
  // for the random start, whose relief has one factor a region)
  int strips = 1;
  double strip_factor_min = 1, strip_factor_max = 1;
};

struct PackResult {
  std::vector<PackRegionResult> regions;
  std::vector<int> disc_ids;      // ids in `model` of the discs added
  std::vector<int> fixed_ids;     // ids in `model` of PackParams::fixed, in order
  long steps = 0;                 // relaxation steps of the packing model, every phase together
  int rescales = 0;               // porosity rescales run (each followed by 6 stages' worth of relaxation)
  int relief_iterations = 0;      // stress-relief servo adjustments run (each followed by 2 stages' worth)
  long steps_per_stage = 0;       // steps of one growth stage (4 periods of the lightest disc)
  bool porosity_converged = false;  // the rescaling met PackParams::tolerance within max_rescales
  bool relief_converged = false;    // the relief met its bounds within max_relief (true when it is off)
  int escaped = 0;                  // discs squeezed out through the outer walls during the packing: left out
};

// Adds packed discs to `model` (which may already hold walls; its own walls are not used for
// packing: the outer boundary of the union of the regions is). A disc whose centre ends outside every
// region (squeezed out through the outer walls) is left out, with a warning (PackResult::escaped). Throws InputError on a degenerate
// polygon or target porosity outside (0.08, 0.6).
PackResult pack_regions(Model& model, const std::vector<PackRegion>& regions, const PackParams& params = {});
// A box [x0, x1] x [y0, y1] as one region.
PackResult pack_box(Model& model, double x0, double y0, double x1, double y1, PackRegion region,
                    const PackParams& params = {});

// Geometry helpers (also used by measures).
double polygon_area(const std::vector<Vec2>& poly);  // absolute area
bool point_in_polygon(const std::vector<Vec2>& poly, Vec2 p);
double distance_to_polygon_boundary(const std::vector<Vec2>& poly, Vec2 p);

// Porosity by point sampling (grid spacing h, default R_min/6) over the points of `window` (a
// polygon) that lie at least `margin` from its boundary.
double measured_porosity(const Model& model, const std::vector<Vec2>& window, double margin, double h = 0);

}  // namespace ryudo::dem
