// polyhit/query.hpp: the two queries, closest hit and any hit.
//
// Semantics, the same for every test and ISA:
//  - A hit needs tnear <= t <= tfar. Ties in t go to the lowest primitive index.
//  - u, v follow Embree: p = (1-u-v) v0 + u v1 + v v2 (for polygons, of fan triangle `fan`).
//  - Both faces are hit unless cull_backfaces is on; a front face has d.n < 0 for
//    n = (v1-v0) x (v2-v0) (polygons: the Newell normal).
//  - Misses, never a crash or NaN output: zero-area primitives; rays parallel to the
//    plane; zero, NaN or infinite origin or direction components; NaN tnear or tfar;
//    tnear > tfar. A miss writes prim = no_hit, t = +inf, u = v = 0.
//  - Results are bit-identical across Isa::scalar, sse4_2, avx2 and avx512 and across
//    both layouts: no FMA, no approximate reciprocal, one order of operations.
// Throws polyhit::Error (before touching the output) for mismatched counts, null
// arrays, an ISA this CPU lacks, or a convex-only test on a non-convex polygon.
#pragma once

#include <cstdint>
#include <limits>
#include <span>

#include "polyhit/options.hpp"
#include "polyhit/polygon_soup.hpp"
#include "polyhit/triangle_soup.hpp"
#include "polyhit/types.hpp"

namespace polyhit {

void intersect(const TriangleSoup& soup, const RayView& rays, const HitView& hits, const TriangleOptions& options = {});
void intersect(const PolygonSoup& soup, const RayView& rays, const HitView& hits, const PolygonOptions& options = {});

// Any hit, with an early exit: occluded[i] = 1 when ray i hits something, else 0.
// This is the collision-detection query: no t, u or v.
void occluded(const TriangleSoup& soup, const RayView& rays, std::span<std::uint8_t> out,
              const TriangleOptions& options = {});
void occluded(const PolygonSoup& soup, const RayView& rays, std::span<std::uint8_t> out,
              const PolygonOptions& options = {});

// ---- leaf calls: polyhit as the leaf test of the caller's own BVH ----
//
// The primitives [first, first + count) of a soup, brute force (no scene model). A hit is
// written only when it is closer than the (t, prim) already in the HitView, ties to the
// lower prim, and a miss writes nothing: initialise t = +inf and prim = no_hit once, then
// call once per leaf the ray reaches, in any order, and the result is the closest hit
// over those leaves, bit for bit what one query over them would give. occluded() writes
// 1 where a ray hits and leaves the rest. Throws polyhit::Error for a range outside the
// soup, or a HitView without t or prim.
//
//   for (const Leaf& leaf : my_bvh.leaves_hit_by(ray))
//     polyhit::intersect(soup, {leaf.first, leaf.count}, one_ray, hit, options);
struct PrimRange {
  std::size_t first = 0;
  std::size_t count = 0;
};

void intersect(const TriangleSoup& soup, PrimRange range, const RayView& rays, const HitView& hits,
               const TriangleOptions& options = {});
void intersect(const PolygonSoup& soup, PrimRange range, const RayView& rays, const HitView& hits,
               const PolygonOptions& options = {});
void occluded(const TriangleSoup& soup, PrimRange range, const RayView& rays, std::span<std::uint8_t> out,
              const TriangleOptions& options = {});
void occluded(const PolygonSoup& soup, PrimRange range, const RayView& rays, std::span<std::uint8_t> out,
              const PolygonOptions& options = {});

// ---- one ray as a struct (rtcIntersect1's shape), and arrays of them ----
//
// The same queries, with the same answers bit for bit: each is the SoA query above on a
// view of the struct (arrays go through a 256-ray buffer on the stack, so they allocate
// nothing either). For a ray at a time these cost a call and a dispatch per ray: batch
// rays into RayViews where you can.
struct Ray {
  Vec3 org;
  Vec3 dir;
  float tnear = 0.f;
  float tfar = std::numeric_limits<float>::infinity();
};
struct Hit {
  float t = std::numeric_limits<float>::infinity();
  float u = 0.f, v = 0.f;
  std::uint32_t prim = no_hit;
  std::uint32_t fan = 0;
  bool hit() const { return prim != no_hit; }
};

Hit intersect(const TriangleSoup& soup, const Ray& ray, const TriangleOptions& options = {});
Hit intersect(const PolygonSoup& soup, const Ray& ray, const PolygonOptions& options = {});
bool occluded(const TriangleSoup& soup, const Ray& ray, const TriangleOptions& options = {});
bool occluded(const PolygonSoup& soup, const Ray& ray, const PolygonOptions& options = {});
// hits.size() must equal rays.size() (Error otherwise, before anything is written).
void intersect(const TriangleSoup& soup, std::span<const Ray> rays, std::span<Hit> hits,
               const TriangleOptions& options = {});
void intersect(const PolygonSoup& soup, std::span<const Ray> rays, std::span<Hit> hits,
               const PolygonOptions& options = {});

}  // namespace polyhit
