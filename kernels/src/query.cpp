#include "polyhit/query.hpp"

#include <cstdlib>
#include <string>

#include "dispatch.hpp"
#include "prepared.hpp"

namespace polyhit {

namespace {

void check_rays(const RayView& r) {
  if (r.count == 0) return;
  if (!r.org_x || !r.org_y || !r.org_z || !r.dir_x || !r.dir_y || !r.dir_z || !r.tnear || !r.tfar)
    throw Error("RayView: every array must be non-null when count > 0");
}

// Isa::best with no POLYHIT_ISA goes through xsimd::dispatch; anything else is forced.
Isa kernel_isa(Isa requested) {
  const char* env = std::getenv("POLYHIT_ISA");
  if (requested == Isa::best && !(env && *env)) return Isa::best;
  return resolve_isa(requested);
}

template <class Soup, class Test>
void submit(const Soup& soup, detail::PrimKind kind, const RayView& rays, const HitView* hits, std::uint8_t* occ,
            const Options<Test>& options) {
  check_rays(rays);
  const Isa isa = kernel_isa(options.isa);
  const detail::Prepared& prepared = soup.prepared(options.test);  // may throw (non-convex)
  const Layout layout =
      choose_layout(options.layout, rays.count, soup.size(), lane_count(isa == Isa::best ? best_isa() : isa));
  detail::Job job{kind,   static_cast<int>(options.test), options.cull_backfaces, occ != nullptr,
                  layout == Layout::primitive_lanes, &prepared, rays, hits ? *hits : HitView{}, occ};
  if (rays.count) detail::run(job, isa);
}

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

void intersect(const TriangleSoup& soup, const RayView& rays, const HitView& hits, const TriangleOptions& options) {
  check_hits(rays, hits);
  submit(soup, detail::PrimKind::triangles, rays, &hits, nullptr, options);
}

void intersect(const PolygonSoup& soup, const RayView& rays, const HitView& hits, const PolygonOptions& options) {
  check_hits(rays, hits);
  submit(soup, detail::PrimKind::polygons, rays, &hits, nullptr, options);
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
