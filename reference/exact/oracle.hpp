// reference/exact/oracle.hpp: the judge. Exact rational arithmetic (CGAL's
// Exact_predicates_exact_constructions_kernel) on the float inputs, with no tolerance.
// It shares no code with kernels/ and is written for trust, not speed.
//
// Triangles: the ray's line against each edge, by the exact sign of the triple product
// det(A - o, B - o, d) (the orientation of the line about the edge); inside, on an edge, on
// a vertex, or outside; the exact t = (A - o).n / (d.n) and u, v.
// Polygons: the winding number of the polygon about the ray's line, from exact
// orientations in the plane orthogonal to d; the exact t at the polygon's plane as the
// soup defines it (the float Newell normal n through the float centroid c: n.(x - c) = 0).
//
// Rounding to float for comparisons: exact value -> CGAL interval (to_interval, tight
// after exact evaluation) -> both ends rounded to float; when they differ, the exact value
// is compared with the midpoint of the two floats (exactly) and rounded to nearest-even.
// That is one correct rounding of the exact rational.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::exact {

struct Ray {
  Vec3 o, d;
  float tnear, tfar;
};

enum class Where { outside, inside, edge, vertex, degenerate };
const char* to_string(Where w);

// One primitive the ray's line meets (inside or on its boundary) within tnear <= t <= tfar.
struct Hit {
  std::uint32_t prim;
  Where where;          // triangles: inside, edge or vertex; polygons: inside or edge (any boundary)
  int winding;          // polygons: the winding number about the line (0 on the boundary)
  float t;              // correctly rounded
  double u, v;          // barycentrics of v1, v2 (correctly rounded to float); polygons: of the fan
                        // triangle (v0, v[fan+1], v[fan+2]), with the tie rule only (else 0)
  bool t_at_range_end;  // t == tnear or t == tfar exactly
  bool front;           // d.n < 0
  std::uint32_t fan = 0;  // polygons, with the tie rule: the first fan triangle the line crosses
};

struct RayResult {
  bool valid = true;      // false for the rays every test must miss (NaN, inf, zero d, tnear > tfar)
  std::vector<Hit> hits;  // sorted by exact t, then prim
  // the first hit, and whether the tie rule decides it: a boundary point, t exactly at
  // tnear/tfar, or another hit at exactly the same t
  int closest = -1;
  bool closest_is_tie = false;
  // How clear the case is, in double (not exact): over every primitive whose plane the
  // ray meets in range, the smaller of two distances to the primitive's boundary, over
  // its size: from the plane point, less the blur of the primitive's nonplanarity at this
  // incidence, and from the line across the ray (the sheared tests' view); and the
  // relative gap in t between the first two hits (inf with fewer than two). Float tests
  // may differ from each other where these are tiny; the fuzz's agreement threshold and
  // the sweeps' "away from the boundary" apply where both are >= 10^-4.
  double margin = std::numeric_limits<double>::infinity();
  double t_gap = std::numeric_limits<double>::infinity();
};

enum class FillRule { nonzero, even_odd };

// How boundary points are judged: flagged as ties (closest_is_tie; any answer there is
// right), or decided by the exact test's symbolic perturbation (README, "The exact test"),
// implemented here from its description alone.
enum class Ties { flag, perturb };

RayResult trace_triangles(const std::vector<std::array<Vec3, 3>>& tris, const Ray& ray, bool cull = false,
                          Ties ties = Ties::flag);

struct Polygon {
  std::vector<Vec3> vertices;
  Vec3 normal;  // the plane n.(x - c) = 0, as the soup has it
  Vec3 centre;
};
// A polygon counts as hit where its winding about the line is nonzero (`rule` nonzero)
// or odd (even_odd); convex polygons have winding 0 or +-1, so for them both rules agree.
// With the tie rule, the winding number is that of the perturbed line, from the fan
// triangles' perturbed sides, and u, v are those of the first fan triangle it crosses.
RayResult trace_polygons(const std::vector<Polygon>& polys, const Ray& ray, FillRule rule, bool cull = false,
                         Ties ties = Ties::flag);
// The same (flagged ties) under nonzero, then even_odd, in one pass.
std::array<RayResult, 2> trace_polygons_both_rules(const std::vector<Polygon>& polys, const Ray& ray,
                                                   bool cull = false);

// The oracle's view of one ray against one triangle, for --replay diagnoses.
std::string describe_triangle(const std::array<Vec3, 3>& tri, const Ray& ray);
std::string describe_polygon(const Polygon& poly, const Ray& ray);

// True when every turn of the polygon (its consecutive vertex triples, projected by
// dropping `axis`) that is not straight turns the same way, by exact orientation.
bool turns_one_way(const std::vector<Vec3>& poly, int axis);

// Distance between two floats in units in the last place (0 for equal; large for inf).
std::uint32_t ulp_distance(float a, float b);

}  // namespace polyhit::exact
