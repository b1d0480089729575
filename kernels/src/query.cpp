#include "polyhit/query.hpp"

#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "submit.hpp"

namespace polyhit {

namespace {

using detail::Leaf;
using detail::submit;
using detail::model_bytes;

void check_hits(const RayView& rays, const HitView& hits) {
  if (hits.count != rays.count)
    throw Error("HitView has " + std::to_string(hits.count) + " elements for " + std::to_string(rays.count) + " rays");
}

void check_out(const RayView& rays, std::span<std::uint8_t> out) {
  if (out.size() != rays.count)
    throw Error("occlusion output has " + std::to_string(out.size()) + " elements for " + std::to_string(rays.count) +
                " rays");
}

}  // namespace

namespace {
template <class Soup>
Leaf leaf_of(const Soup& soup, PrimRange range) {
  if (range.first > soup.size() || range.count > soup.size() - range.first)
    throw Error("PrimRange [" + std::to_string(range.first) + ", +" + std::to_string(range.count) +
                ") is outside the soup's " + std::to_string(soup.size()) + " primitives");
  return {range.first, range.count, true};
}
void check_keep_closer(const HitView& hits) {
  if (hits.count && (!hits.t || !hits.prim))
    throw Error("a leaf call keeps the closer hit, so HitView::t and HitView::prim must be given");
}
}  // namespace

namespace {
// Soups whose primitives are parts of faces map prim back to faces; a range of parts
// would not mean what the caller asked.
using detail::has_parts;

template <class Soup, class Test>
void leaf_intersect(const Soup& soup, detail::PrimKind kind, PrimRange range, const RayView& rays, const HitView& hits,
                    const Options<Test>& options) {
  check_hits(rays, hits);
  check_keep_closer(hits);
  if (has_parts(soup)) throw Error("a leaf call needs a soup whose primitives are its faces (none triangulated or split)");
  submit(soup, kind, rays, &hits, nullptr, options, leaf_of(soup, range));
}
}  // namespace

void intersect(const TriangleSoup& soup, PrimRange range, const RayView& rays, const HitView& hits,
               const TriangleOptions& options) {
  leaf_intersect(soup, detail::PrimKind::triangles, range, rays, hits, options);
}
void intersect(const PolygonSoup& soup, PrimRange range, const RayView& rays, const HitView& hits,
               const PolygonOptions& options) {
  leaf_intersect(soup, detail::PrimKind::polygons, range, rays, hits, options);
}
void occluded(const TriangleSoup& soup, PrimRange range, const RayView& rays, std::span<std::uint8_t> out,
              const TriangleOptions& options) {
  check_out(rays, out);
  submit(soup, detail::PrimKind::triangles, rays, nullptr, out.data(), options, leaf_of(soup, range));
}
void occluded(const PolygonSoup& soup, PrimRange range, const RayView& rays, std::span<std::uint8_t> out,
              const PolygonOptions& options) {
  check_out(rays, out);
  submit(soup, detail::PrimKind::polygons, rays, nullptr, out.data(), options, leaf_of(soup, range));
}

std::size_t bytes_per_primitive(const TriangleSoup& soup, TriangleTest test, Model model) {
  return model_bytes(soup, test, model);
}
std::size_t bytes_per_primitive(const PolygonSoup& soup, PolygonTest test, Model model) {
  return model_bytes(soup, test, model);
}

namespace {
// The closest hit, with prim and fan mapped back to the faces (detail::part_to_face),
// or straight through for a soup without parts.
template <class Soup, class Test>
void intersect_faces(const Soup& soup, detail::PrimKind kind, const RayView& rays, const HitView& hits,
                     const Options<Test>& options) {
  check_hits(rays, hits);
  if (!has_parts(soup)) return submit(soup, kind, rays, &hits, nullptr, options);
  std::vector<std::uint32_t> scratch;
  HitView h = hits;
  if (!h.prim && h.fan) scratch.resize(rays.count), h.prim = scratch.data();
  submit(soup, kind, rays, &h, nullptr, options);
  if (!h.prim) return;
  for (std::size_t i = 0; i < rays.count; ++i) {
    if (h.prim[i] == no_hit) continue;
    std::uint32_t fan = h.fan ? h.fan[i] : 0;
    detail::part_to_face(soup, h.prim[i], fan);
    if (h.fan) h.fan[i] = fan;
  }
}
}  // namespace

void intersect(const TriangleSoup& soup, const RayView& rays, const HitView& hits, const TriangleOptions& options) {
  intersect_faces(soup, detail::PrimKind::triangles, rays, hits, options);
}

void intersect(const PolygonSoup& soup, const RayView& rays, const HitView& hits, const PolygonOptions& options) {
  intersect_faces(soup, detail::PrimKind::polygons, rays, hits, options);
}

void occluded(const TriangleSoup& soup, const RayView& rays, std::span<std::uint8_t> out,
              const TriangleOptions& options) {
  check_out(rays, out);
  submit(soup, detail::PrimKind::triangles, rays, nullptr, out.data(), options);
}

void occluded(const PolygonSoup& soup, const RayView& rays, std::span<std::uint8_t> out,
              const PolygonOptions& options) {
  check_out(rays, out);
  submit(soup, detail::PrimKind::polygons, rays, nullptr, out.data(), options);
}

}  // namespace polyhit
