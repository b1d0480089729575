// polyhit/weights.hpp: every vertex's weight at a point of a polygon.
#pragma once

#include <span>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit {

// Generalised barycentric coordinates of p with respect to the polygon's vertices:
// weights summing to 1 with sum w_i v_i = p, for p on the polygon. Wachspress
// coordinates for a convex polygon (non-negative there), mean-value coordinates
// otherwise (Floater 2003; those can be negative outside the kernel of a concave polygon).
// Computed in double, in the polygon's plane. At a vertex the weight is 1 there;
// on an edge it is the linear interpolation of its two ends.
std::vector<double> vertex_weights(std::span<const Vec3> polygon, const Vec3& p);
std::vector<double> wachspress_weights(std::span<const Vec3> polygon, const Vec3& p);
std::vector<double> mean_value_weights(std::span<const Vec3> polygon, const Vec3& p);

}  // namespace polyhit
