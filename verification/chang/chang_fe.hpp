#pragma once
// The finite-element counterpart of a Chang pile: a vertical beam from the head (x = −h) to the tip
// (x = L), lateral Winkler springs k_h·B below ground (consistent by default), head load H (and a
// head moment), the tip free/pinned/fixed, the axial DOF of the tip node fixed (no axial springs).
// Element length ≤ le_max, with a node at the ground surface.
#include <vector>

#include "beam/beam.hpp"
#include "verification/chang/chang.hpp"

namespace ryudo::verification::chang {

struct FeResult {
  std::vector<double> x;  // depth of each node (−h at the head), m
  beam::Profile profile;  // w = y, θ = y', M = EI y'' (curvature), M_end, V
  int elements = 0;
  double y_head() const { return profile.w.front(); }
  // Largest nodal M (free head: max; fixed head: the first underground extremum when
  // `first_underground` is set), refined by the vertex of the parabola through the node and its
  // neighbours.
  Extremum nodal_max(bool first_underground = false, bool use_end_forces = false) const;
};

FeResult solve_fe(const Pile& p, double L, Tip tip, double le_max,
                  beam::MatrixKind springs = beam::MatrixKind::Consistent);
// Same with the number of elements below ground given (above ground: ceil(h/le) with le = L/n).
FeResult solve_fe_n(const Pile& p, double L, Tip tip, int n_below,
                    beam::MatrixKind springs = beam::MatrixKind::Consistent);

}  // namespace ryudo::verification::chang
