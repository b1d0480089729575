// polyhit/polygon/exact_lane.hpp: the scalar, exact half of PolygonTest::exact, for the
// lanes its float filter cannot certify, for ordering hits and for the final hit's t, u,
// v and fan. Defined in kernels/src/exact_polygon.cpp (double with certified bounds, then
// GMP), in a translation unit without ISA flags, so every ISA's kernel gets the same
// answers. The definition and its tie rule are in polygon/exact.hpp.
#pragma once

#include <cstdint>

#include "polyhit/triangle/exact_lane.hpp"

namespace polyhit::polygon::exact_lane {

using Ray = triangle::exact_lane::Ray;
using Decision = triangle::exact_lane::Decision;

// The polygon as stored: the soup's plane n.(x - c) = 0 and the vertices, xyz each.
struct Poly {
  const float* normal;
  const float* centre;
  const float* vertices;
  int count;
};

// Does the ray hit the polygon (front faces only with cull), by the fill rule?
Decision decide(const Ray& ray, const Poly& poly, bool cull, bool even_odd);

// The sign of t_a - t_b, exactly, for two polygons the ray's line meets (o and d only).
int compare_t(const Ray& ray, const Poly& a, const Poly& b);

// The hit's t (correctly rounded), its fan triangle (v0, v[fan+1], v[fan+2]): the first
// one the line crosses under the tie rule, and there the barycentrics u, v of v[fan+1]
// and v[fan+2], correctly rounded.
void refine(const Ray& ray, const Poly& poly, float& t, float& u, float& v, std::uint32_t& fan);

}  // namespace polyhit::polygon::exact_lane
