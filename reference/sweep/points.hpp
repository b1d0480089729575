// reference/sweep/points.hpp: the sweeps' scenes and rays, one point per parameter value.
//
// Each sweep varies one condition where the methods fail; a point is one value of it
// with its cases (scenes and rays). Every result is later judged by the exact oracle.
#pragma once

#include <string>
#include <vector>

#include "fuzz/workloads.hpp"
#include "polyhit/polygon_soup.hpp"

namespace polyhit::sweep {

struct Point {
  std::string param;  // what varies: "k_ulps", "offset", "angle_deg", ...
  double value = 0;   // its value (for categories, the category's index)
  std::string label;  // its value as text
  std::vector<fuzz::Case> cases;
  bool polygons = false;
  bool count_claims = false;  // count cracks and double hits with one query per primitive
  float planarity_tolerance = default_planarity_tolerance;
  bool timed = false;         // record the time per ray-primitive test
  double distance = 0;        // winding-angle-error: distance to the boundary over the size
  // poly-concave: whether the float polygons are concave by exact orientation; the
  // convex-only tests must then refuse them.
  bool exactly_concave = false;
  // poly-nonplanar: whether the default planarity tolerance would refuse these polygons
  bool default_refuses = false;
  // winding-angle-error: the face each ray of the (single) case aims at
  std::vector<std::uint32_t> aimed_face;
};

// Triangles: edge-distance, shared-edges, grazing, magnitude, sliver. Polygons:
// poly-shared-edges, poly-vertex-on-ray, poly-concave, poly-self-intersecting,
// poly-nonplanar, poly-size, winding-angle-error.
const std::vector<std::string>& sweep_names();
bool is_polygon_sweep(const std::string& name);
// The points of one sweep, with about `rays` rays per point.
std::vector<Point> make_sweep(const std::string& name, std::size_t rays, std::uint64_t seed);

}  // namespace polyhit::sweep
