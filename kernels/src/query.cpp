#include "polyhit/query.hpp"

#include <cstdlib>
#include <string>
#include <type_traits>
#include <vector>

#include "dispatch.hpp"
#include "embree_bvh.hpp"
#include "scene_blocks.hpp"

namespace polyhit {

namespace {

void check_rays(const RayView& r) {
  if (r.count == 0) return;
  if (!r.org_x || !r.org_y || !r.org_z || !r.dir_x || !r.dir_y || !r.dir_z || !r.tnear || !r.tfar)
    throw Error("RayView: every array must be non-null when count > 0");
}

// Isa::best with no POLYHIT_ISA goes through xsimd::dispatch; anything else is forced.
// The environment is read once: a leaf call per block must not pay for getenv.
Isa kernel_isa(Isa requested) {
  static const bool forced = [] {
    const char* env = std::getenv("POLYHIT_ISA");
    return env && *env;
  }();
  if (requested == Isa::best && !forced) return Isa::best;
  return resolve_isa(requested);
}

// The blocks of a model: Morton runs for Model::blocks, SAH leaves for Model::embree.
template <class Soup, class Test>
const detail::SceneModels::Spatial& spatial_model(const Soup& soup, Test test, Model model) {
  detail::SoupCache& cache = soup.cache();
  const auto grouping = model == Model::embree ? detail::Grouping::sah : detail::Grouping::morton;
  return cache.models.spatial_of(grouping, static_cast<int>(test), soup.prepared(test), cache.bounds);
}

template <class Soup, class Test>
const detail::EmbreeBvh& bvh_model(const Soup& soup, Test test) {
  return soup.cache().models.bvh_of(static_cast<int>(test), spatial_model(soup, test, Model::embree));
}

template <class Soup, class Test>
std::size_t model_bytes(const Soup& soup, Test test, Model model) {
  model = choose_model(model, soup.size());
  if (soup.size() == 0) return 0;
  if (model == Model::soup) {
    if constexpr (std::is_same_v<Test, TriangleTest>) return bytes_per_primitive(test);
    else return bytes_per_primitive(soup, test);
  }
  std::size_t bytes = spatial_model(soup, test, model).blocks.bytes();
  if (model == Model::embree) bytes += detail::bvh_bytes(bvh_model(soup, test));
  return (bytes + soup.size() / 2) / soup.size();
}

// A leaf call: the range and the keep-closer update (PrimRange overloads); else the whole soup.
struct Leaf {
  std::size_t first = 0, count = 0;
  bool active = false;
};

template <class Soup, class Test>
void submit(const Soup& soup, detail::PrimKind kind, const RayView& rays, const HitView* hits, std::uint8_t* occ,
            const Options<Test>& options, Leaf leaf = {}) {
  check_rays(rays);
  const Isa isa = kernel_isa(options.isa);
  const detail::Prepared& prepared = soup.prepared(options.test);  // may throw (non-convex)
  // a range in primitive lanes uses the index-ordered blocks, which the tests that group
  // primitives by key do not have: those run a range in ray packets
  const int lanes = lane_count(isa == Isa::best ? best_isa() : isa);
  const Layout layout =
      leaf.active ? (prepared.uses_key || rays.count >= static_cast<std::size_t>(lanes) ? Layout::ray_packets
                                                                                         : Layout::primitive_lanes)
                  : choose_layout(options.layout, rays.count, soup.size(), lanes);
  // a leaf call is a brute-force query over its range: the caller's BVH is the model
  const Model model = leaf.active ? Model::soup : choose_model(options.model, soup.size());
  detail::Job job{kind,
                  static_cast<int>(options.test),
                  options.cull_backfaces,
                  occ != nullptr,
                  layout == Layout::primitive_lanes,
                  detail::SceneModel::soup,
                  &prepared,
                  nullptr,
                  0.f,
                  nullptr,
                  rays,
                  hits ? *hits : HitView{},
                  occ,
                  leaf.active ? leaf.first : 0,
                  leaf.active ? leaf.first + leaf.count : soup.size(),
                  leaf.active};
  if (model != Model::soup) {
    const auto& spatial = spatial_model(soup, options.test, model);
    job.spatial = &spatial.blocks;
    job.extent = spatial.extent;
    job.model = detail::SceneModel::blocks;
    if (model == Model::embree) {
      job.bvh = &bvh_model(soup, options.test);
      job.model = detail::SceneModel::embree;
    }
  }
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
bool has_parts(const TriangleSoup& soup) { return soup.from_faces(); }
bool has_parts(const PolygonSoup& soup) { return soup.split(); }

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
// A soup whose primitives are parts of the caller's faces (triangulated or split): the
// kernels see the parts, and prim and fan are mapped back to the faces after.
template <class Soup, class Test, class FaceOf, class FanOf>
void intersect_parts(const Soup& soup, detail::PrimKind kind, const RayView& rays, const HitView& hits,
                     const Options<Test>& options, FaceOf face_of, FanOf fan_of) {
  std::vector<std::uint32_t> scratch;
  HitView h = hits;
  if (!h.prim && h.fan) scratch.resize(rays.count), h.prim = scratch.data();
  submit(soup, kind, rays, &h, nullptr, options);
  if (!h.prim) return;
  for (std::size_t i = 0; i < rays.count; ++i) {
    const std::uint32_t p = h.prim[i];
    if (p == no_hit) continue;
    if (h.fan) h.fan[i] = fan_of(p, h.fan[i]);
    h.prim[i] = face_of(p);
  }
}
}  // namespace

void intersect(const TriangleSoup& soup, const RayView& rays, const HitView& hits, const TriangleOptions& options) {
  check_hits(rays, hits);
  if (!soup.from_faces()) return submit(soup, detail::PrimKind::triangles, rays, &hits, nullptr, options);
  intersect_parts(
      soup, detail::PrimKind::triangles, rays, hits, options, [&](std::uint32_t p) { return soup.face_of(p); },
      [&](std::uint32_t p, std::uint32_t) { return soup.fan_of(p); });
}

void intersect(const PolygonSoup& soup, const RayView& rays, const HitView& hits, const PolygonOptions& options) {
  check_hits(rays, hits);
  if (!soup.split()) return submit(soup, detail::PrimKind::polygons, rays, &hits, nullptr, options);
  intersect_parts(
      soup, detail::PrimKind::polygons, rays, hits, options, [&](std::uint32_t p) { return soup.face_of(p); },
      [&](std::uint32_t p, std::uint32_t fan) { return soup.fan_base(p) + fan; });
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
