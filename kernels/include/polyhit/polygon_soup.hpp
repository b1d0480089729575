// polyhit/polygon_soup.hpp: a flat soup of planar polygons with any number of vertices.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "polyhit/options.hpp"
#include "polyhit/tests.hpp"
#include "polyhit/types.hpp"

namespace polyhit {

namespace detail {
struct Prepared;
struct SoupCache;
struct SoupAccess;  // the library's own way in (kernels/src/soup_access.hpp)
}  // namespace detail

// Default planarity tolerance: a vertex may lie at most this fraction of the polygon's
// bounding-box diagonal off its plane.
inline constexpr float default_planarity_tolerance = 1e-3f;

// What a polygon soup does with a face off its plane beyond the tolerance:
//   refuse: throw polyhit::Error naming the face and the vertex (the default);
//   split:  replace it by its triangles (polyhit::triangulate), each planar. Queries then
//           report prim = the face and HitView::fan = the triangle (plus the fan triangle
//           of the tests that report one, which is 0 for a triangle).
enum class NonPlanar { refuse, split };

// Face f has the vertices positions[indices[offsets[f]]] ... positions[indices[offsets[f+1]-1]],
// in order; offsets has one more element than there are faces and starts at 0.
//
// The plane of a polygon is its Newell normal n through its vertex centroid c, both
// computed in double and rounded to float: n.(x - c) = 0. n is scaled by a power of two
// so that its largest component is in [1, 2): a polygon's twice-area would overflow
// float from about 10^19 across, and its square in a test from 10^10. Where the Newell normal nearly vanishes
// (|n| < 10^-3 of the sum of |(V_i - c) x (V_{i+1} - c)|: a bowtie whose lobes cancel),
// n is instead the sum of those terms with their signs aligned to the largest one. The constructor throws polyhit::Error naming
// the face when a face has fewer than 3 vertices, an index is out of range, the offsets
// do not increase, or a vertex lies off the plane by more than planarity_tolerance times
// the face's bounding-box diagonal; and naming the vertex when a coordinate is not finite.
// Polygons of zero area are kept and never hit.
//
// halfspace and fan_barycentric need convex polygons: preparing either (explicitly or
// on the first query) throws polyhit::Error naming the first non-convex face.
class PolygonSoup {
 public:
  PolygonSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
              std::span<const std::uint32_t> indices, float planarity_tolerance = default_planarity_tolerance,
              NonPlanar nonplanar = NonPlanar::refuse);
  ~PolygonSoup();
  PolygonSoup(PolygonSoup&&) noexcept;
  PolygonSoup& operator=(PolygonSoup&&) noexcept;

  std::size_t size() const { return offsets_.size() - 1; }  // polygons (after any split)
  // After NonPlanar::split: polygon p's face, and the first fan index it stands for.
  bool split() const { return !face_of_.empty(); }
  std::uint32_t face_of(std::size_t p) const { return face_of_[p]; }
  std::uint32_t fan_base(std::size_t p) const { return fan_base_[p]; }
  std::span<const Vec3> polygon(std::size_t f) const {
    return {vertices_.data() + offsets_[f], offsets_[f + 1] - offsets_[f]};
  }
  Vec3 normal(std::size_t f) const { return planes_[f].normal; }       // the Newell normal, scaled
  Vec3 plane_point(std::size_t f) const { return planes_[f].centre; }  // n.(x - c) = 0
  float normal_length(std::size_t f) const { return planes_[f].length; }  // |n|, rounded once
  bool is_convex(std::size_t f) const { return planes_[f].convex; }

  void prepare(PolygonTest test) const;

 private:
  friend struct detail::SoupAccess;
  const detail::Prepared& prepared(PolygonTest test) const;
  struct Plane {
    Vec3 normal;
    Vec3 centre;
    float length;
    int axis;
    bool counter_clockwise;
    bool convex;
  };
  std::vector<Vec3> vertices_;
  std::vector<std::uint32_t> offsets_;
  std::vector<Plane> planes_;
  std::vector<std::uint32_t> face_of_, fan_base_;  // after a split only
  std::unique_ptr<detail::SoupCache> cache_;
};

// Mean bytes that `test` stores per polygon of this soup, for the ray-packet layout.
std::size_t bytes_per_primitive(const PolygonSoup& soup, PolygonTest test);
// The same per model (see the triangle soup's overload).
std::size_t bytes_per_primitive(const PolygonSoup& soup, PolygonTest test, Model model);

}  // namespace polyhit
