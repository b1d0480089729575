// polyhit/inside.hpp: point-in-mesh, the lecture's crossing and winding tests one
// dimension up.
//
// The winding number of a closed mesh about a point p is the signed count of the
// surface's crossings along one ray from p: +1 where the ray leaves through a face whose
// normal (the culling rule's n, query.hpp) points along the ray, -1 where it enters
// through one that points against it. For a closed mesh with outward normals it is 1
// inside, 0 outside, and 2 inside two nested shells.
//
// The ray: from p along point_ray, a direction parallel to no axis-aligned or 45-degree
// face. Its whole line is traced as all_hits() traces it: the tie rule claims a crossing
// at a shared edge or vertex exactly once, so no crossing is lost or counted twice,
// whatever the line passes through. Whether a crossing lies ahead of p is then decided
// exactly, by the sign of p against the primitive's plane (a double filter with
// Shewchuk's error bound, GMP beyond it), so p's own position is never rounded.
//
// On the surface: a point that lies exactly on a primitive the line crosses (p on its
// plane, exact) is flagged on_surface, and its winding counts only the crossings
// strictly ahead. A point on an edge or vertex where the line only touches the surface
// (on the silhouette seen along point_ray) is flagged only if the tie rule gives that
// touch a record, and a point on a face parallel to point_ray is not flagged.
//
// Tests: TriangleTest::watertight and exact, and PolygonTest::winding, the ones whose tie rule is
// consistent between neighbours; any other throws polyhit::Error.
// Throws polyhit::Error (before writing any output) for a mesh that is not closed (a
// boundary, non-manifold or inconsistently oriented edge, named) unless allow_open, for
// a point with a non-finite coordinate (named by index), and for mismatched sizes.
#pragma once

#include <cstdint>
#include <span>

#include "polyhit/options.hpp"
#include "polyhit/polygon_soup.hpp"
#include "polyhit/triangle_soup.hpp"
#include "polyhit/types.hpp"

namespace polyhit {

// The direction of every point's ray: (1, 1/phi, 1/phi^2), phi the golden ratio.
inline constexpr Vec3 point_ray{1.f, 0.618034f, 0.381966f};

// Points as arrays of x, y and z, like RayView.
struct PointView {
  const float* x;
  const float* y;
  const float* z;
  std::size_t count;
};

// Per point: the winding number, and (when non-null) 1 when the point is on the surface.
struct WindingView {
  std::int32_t* winding;
  std::uint8_t* on_surface = nullptr;
  std::size_t count = 0;
};

template <class Test>
struct InsideOptions {
  Test test = default_test<Test>;
  Isa isa = Isa::best;
  Model model = Model::automatic;
  bool allow_open = false;  // count crossings on a mesh that is not closed (the result is then not a winding number)
};

void winding_numbers(const TriangleSoup& soup, const PointView& points, const WindingView& out,
                     const InsideOptions<TriangleTest>& options = {});
void winding_numbers(const PolygonSoup& soup, const PointView& points, const WindingView& out,
                     const InsideOptions<PolygonTest>& options = {});

// out[i] = 1 when point i is inside by `fill`: winding != 0 (nonzero) or odd (even_odd).
void inside(const TriangleSoup& soup, const PointView& points, std::span<std::uint8_t> out, Fill fill = Fill::nonzero,
            const InsideOptions<TriangleTest>& options = {});
void inside(const PolygonSoup& soup, const PointView& points, std::span<std::uint8_t> out, Fill fill = Fill::nonzero,
            const InsideOptions<PolygonTest>& options = {});

}  // namespace polyhit
