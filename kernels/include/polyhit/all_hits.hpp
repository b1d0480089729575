// polyhit/all_hits.hpp: every hit along each ray, not just the closest.
//
// all_hits(soup, rays, out, options) gives ray i every primitive it meets in
// [tnear, tfar]: out.of(i), ordered by t, ties to the lower prim (then the lower fan).
// Each record's t, u, v, prim and fan are bit for bit what intersect() reports when that
// primitive is the closest (so out.of(i)[0] is intersect()'s answer), on every ISA and
// in every model. Invalid rays (query.hpp) have no records.
//
// Where the ray passes through an edge or vertex that primitives share:
//  - TriangleTest::watertight and PolygonTest::winding decide it by their tie rule, which
//    is consistent between neighbours: where the surface crosses the line there, exactly
//    one record; where it only touches the line (a silhouette), none or two.
//  - The other tests are inclusive on the boundary: every neighbour that touches the
//    point may report it (both, for an edge), and a rounding may also lose it.
// facing is +1 for a front face and -1 for a back face, by the rule that
// Options::cull_backfaces applies (with culling on, every record is +1).
//
// The soup model runs in primitive lanes whatever Options::layout says. `out` is
// overwritten; its vectors keep their capacity, so a loop of queries stops allocating.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "polyhit/options.hpp"
#include "polyhit/polygon_soup.hpp"
#include "polyhit/triangle_soup.hpp"
#include "polyhit/types.hpp"

namespace polyhit {

struct HitRecord {
  float t, u, v;
  std::uint32_t prim;
  std::uint32_t fan;    // polygons and triangulated faces: which fan triangle u, v refer to
  std::int32_t facing;  // +1 front face, -1 back face
};

// Compressed rows: ray i's hits are hits[offsets[i] .. offsets[i + 1]).
struct AllHits {
  std::vector<std::size_t> offsets;
  std::vector<HitRecord> hits;
  std::size_t ray_count() const { return offsets.empty() ? 0 : offsets.size() - 1; }
  std::span<const HitRecord> of(std::size_t ray) const {
    return {hits.data() + offsets[ray], offsets[ray + 1] - offsets[ray]};
  }
};

void all_hits(const TriangleSoup& soup, const RayView& rays, AllHits& out, const TriangleOptions& options = {});
void all_hits(const PolygonSoup& soup, const RayView& rays, AllHits& out, const PolygonOptions& options = {});

}  // namespace polyhit
