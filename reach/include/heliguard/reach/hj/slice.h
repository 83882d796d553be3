// Zero-level slices of a value function: the set {V < 0} in a plane of two axes, as polygons.
#pragma once

#include <heliguard/reach/flat_polygon.h>
#include <heliguard/reach/hj/value_function.h>

namespace heliguard::reach::hj {

/// The region {V < 0} in the plane of bounded axes `axis_a` (the polygon's x) and `axis_b` (its
/// y), every other axis d at coordinate fixed[d] (fixed has dimensions() entries; those of a and b
/// are ignored), the value interpolated multilinearly there. Marching squares on the grid's
/// nodes of that plane, crossings placed by linear interpolation along cell edges (kept 1e-6 of
/// the edge away from its ends, so a node valued exactly 0 does not pinch a ring), saddle cells
/// resolved by the cell's mean. Where the region reaches the grid's edge, the ring closes along
/// the edge. Outer rings are counter-clockwise and holes clockwise; every ring is checked simple
/// with CGAL. Empty when no node of the plane is negative. Throws std::invalid_argument for bad
/// axes or a fixed coordinate outside the grid.
FlatPolygon ZeroLevelSlice(const ValueFunction& value, int axis_a, int axis_b, const double* fixed);

}  // namespace heliguard::reach::hj
