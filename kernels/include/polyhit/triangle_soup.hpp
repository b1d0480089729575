// polyhit/triangle_soup.hpp: a flat soup of triangles, the whole scene model.
#pragma once

#include <array>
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

// Triangle i is (positions[indices[3i]], positions[indices[3i+1]], positions[indices[3i+2]]).
// The constructor copies and checks the input: an index count that is not a multiple of
// 3, an index out of range, or a non-finite coordinate throws polyhit::Error naming the
// triangle or vertex. Zero-area triangles are kept and are never hit.
//
// Each test precomputes what it needs once, on first use or in prepare(); that is
// thread-safe, and afterwards the soup is read-only, so any number of threads may
// query it at once.
class TriangleSoup {
 public:
  TriangleSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> indices);
  // A polygon mesh, face f = positions[indices[offsets[f]]] ... positions[indices[offsets[f+1]-1]],
  // with every face triangulated (polyhit::triangulate: a fan when convex, ear clipping
  // when concave). Queries then report prim = the face index and HitView::fan = which of
  // its triangles u and v refer to; ties in t go to the lower (face, triangle). Throws
  // polyhit::Error naming the face that has under 3 vertices, an index out of range, or
  // edges that cross (no triangulation).
  TriangleSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
               std::span<const std::uint32_t> indices);
  ~TriangleSoup();
  TriangleSoup(TriangleSoup&&) noexcept;
  TriangleSoup& operator=(TriangleSoup&&) noexcept;

  std::size_t size() const { return corners_.size(); }  // triangles (after triangulation)
  // For a soup built from faces: triangle i's face, and its index in that face's triangles.
  bool from_faces() const { return !face_of_.empty(); }
  std::uint32_t face_of(std::size_t i) const { return face_of_[i]; }
  std::uint32_t fan_of(std::size_t i) const { return fan_of_[i]; }
  const std::array<Vec3, 3>& triangle(std::size_t i) const { return corners_[i]; }

  // Precompute `test`'s data now rather than on the first query.
  void prepare(TriangleTest test) const;


 private:
  friend struct detail::SoupAccess;
  const detail::Prepared& prepared(TriangleTest test) const;
  void finish();  // the corners' bounds, for the scene models

  std::vector<std::array<Vec3, 3>> corners_;
  std::vector<std::uint32_t> face_of_, fan_of_;  // from faces only
  std::unique_ptr<detail::SoupCache> cache_;
};

// Bytes that `test` stores per triangle for the ray-packet layout (the SoA copy for
// primitive lanes holds the same fields, padded to blocks of 16).
std::size_t bytes_per_primitive(TriangleTest test);

// Mean bytes per triangle that `test` stores in `model` (Model::automatic: the model
// choose_model picks for this soup): the soup's fields, the blocks' SoA copy with its
// boxes, and for Model::embree also the BVH's bytes as Embree's memory monitor counts
// them. Builds the model if it is not built yet.
std::size_t bytes_per_primitive(const TriangleSoup& soup, TriangleTest test, Model model);

}  // namespace polyhit
