// polyhit/polygon/geometry.hpp: what the soup knows about one polygon before any test
// packs it: its vertices, its plane and its 2D projection.
//
// The plane is the Newell normal n (twice the vector area, computed in double, scaled by a
// power of two to a largest component in [1, 2)) through the vertex centroid c, both
// rounded to float: n.(x - c) = 0. A polygon with n = 0
// (zero area) is kept and never hit. The tests that find the hit point work relative to
// c, so that a polygon far from the origin keeps its digits. The projection drops the dominant axis of n and keeps
// (axis+1, axis+2) mod 3, so its 2D area has the sign of n[axis].
#pragma once

#include <span>

#include "polyhit/types.hpp"

namespace polyhit::polygon {

struct Geometry {
  std::span<const Vec3> vertices;  // n >= 3, in order, without repeating the first
  float normal[3];
  float centre[3];      // c, the plane's point
  float normal_length;  // |n|
  int axis;             // dropped by the 2D projection
  bool counter_clockwise;  // in the 2D projection
};

// The projected coordinates of v: (v[axis+1], v[axis+2]).
inline void project(const Vec3& v, int axis, float& x, float& y) {
  x = component(v, (axis + 1) % 3);
  y = component(v, (axis + 2) % 3);
}

// v - c, the vertex relative to the plane's point.
inline Vec3 relative(const Vec3& v, const Geometry& g) {
  return {v.x - g.centre[0], v.y - g.centre[1], v.z - g.centre[2]};
}

// The bounding box of the projected vertices relative to c: {min x, min y, max x, max y}.
inline void projected_box(const Geometry& g, float* box) {
  project(relative(g.vertices[0], g), g.axis, box[0], box[1]);
  box[2] = box[0], box[3] = box[1];
  for (const Vec3& v : g.vertices) {
    float x, y;
    project(relative(v, g), g.axis, x, y);
    box[0] = x < box[0] ? x : box[0], box[1] = y < box[1] ? y : box[1];
    box[2] = x > box[2] ? x : box[2], box[3] = y > box[3] ? y : box[3];
  }
}

}  // namespace polyhit::polygon
