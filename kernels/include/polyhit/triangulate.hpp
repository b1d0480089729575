// polyhit/triangulate.hpp: triangles of a polygon, for the triangle tests on polygon meshes.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit {

// True when no two non-adjacent edges of the polygon cross, in the projection that drops
// the dominant axis of its Newell normal (of its largest fan term when the Newell normal
// nearly vanishes, as in a bowtie). Computed in double.
bool is_simple(std::span<const Vec3> polygon);

// The triangles of a simple polygon, as vertex positions within it: the fan from vertex 0,
// (0, k, k+1) for k = 1 .. n-2, when it is convex (every turn the same way), else ear
// clipping (each ear the first convex corner, in order, with no other vertex in it).
// Empty when the polygon is not simple or has fewer than 3 vertices. A diagonal is shared
// by the two triangles beside it, as the same two vertices, so the watertight test has
// no crack along it.
std::vector<std::array<std::uint32_t, 3>> triangulate(std::span<const Vec3> polygon);

}  // namespace polyhit
