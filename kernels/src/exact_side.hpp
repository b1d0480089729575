// exact_side.hpp (internal): exact signs of a point against a plane, for float inputs
// taken as exact reals. A double filter decides almost every case; the rest go to GMP.
#pragma once

#include "polyhit/types.hpp"

namespace polyhit::detail {

// The sign of ((b - a) x (c - a)) . (p - a): +1 when p is on the side the triangle's
// normal (the culling rule's n) points to, -1 on the other, 0 on its plane.
int side_of_triangle_plane(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p);

// The sign of n . (p - c), for the plane n . (x - c) = 0.
int side_of_plane(const Vec3& n, const Vec3& c, const Vec3& p);

}  // namespace polyhit::detail
