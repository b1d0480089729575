// polyhit/polygon/exact_lane.hpp: the scalar, exact half of PolygonTest::exact, for the
// lanes its float filter cannot certify, for ordering hits and for the final hit's t, u,
// v and fan. Defined in kernels/src/exact_polygon.cpp (double with certified bounds, then
// GMP), in a translation unit without ISA flags, so every ISA's kernel gets the same
// answers. The definition and its tie rule are in polygon/exact.hpp.
#pragma once

#include <cstdint>

#include "polyhit/triangle/exact_lane.hpp"
#include "polyhit/types.hpp"

namespace polyhit::polygon::exact_lane {

using Ray = triangle::exact_lane::Ray;
using Decision = triangle::exact_lane::Decision;

// The polygon as stored: the soup's plane n.(x - c) = 0 and the vertices, xyz each,
// `stride` floats apart.
struct Poly {
  const float* normal;
  const float* centre;
  const float* vertices;
  int count;
  int stride = 3;
};

// Does the ray hit the polygon (front faces only with cull), by the fill rule?
Decision decide(const Ray& ray, const Poly& poly, bool cull, bool even_odd);

// The sign of t_a - t_b, exactly, for two polygons the ray's line meets (o and d only).
int compare_t(const Ray& ray, const Poly& a, const Poly& b);

// The hit's t (correctly rounded), its fan triangle (v0, v[fan+1], v[fan+2]): the first
// one the line crosses under the tie rule, and there the barycentrics u, v of v[fan+1]
// and v[fan+2], correctly rounded.
void refine(const Ray& ray, const Poly& poly, float& t, float& u, float& v, std::uint32_t& fan);

// The convex fast path's data (polygon/exact.hpp), for vertices v[0..count) whose 2D
// projection (coordinates axis+1, axis+2) is strictly convex and turns once, decided
// exactly: edge i's unit inward normal and offset relative to the projected c, in
// lines[i * stride + 0..2], and the bounds lift (3.6 max |n.(v - c)|) and slack (2^-21 max
// |v - c|_1, projected), rounded up. Any other polygon gets slack = inf and zero lines.
struct ConvexBounds {
  float lift, slack;
};
ConvexBounds convex_lines(const Vec3* v, int count, const float (&normal)[3], const float (&centre)[3], int axis,
                          float* lines, int stride);

}  // namespace polyhit::polygon::exact_lane
