// submit.hpp (internal): from a public query to a Job for the kernels. For the generic
// translation units that implement the public API (query.cpp, all_hits.cpp, inside.cpp).
#pragma once

#include <cstdlib>
#include <string>
#include <type_traits>

#include "dispatch.hpp"
#include "embree_bvh.hpp"
#include "polyhit/options.hpp"
#include "polyhit/polygon_soup.hpp"
#include "polyhit/triangle_soup.hpp"
#include "scene_blocks.hpp"
#include "soup_access.hpp"

namespace polyhit::detail {

inline void check_rays(const RayView& r) {
  if (r.count == 0) return;
  // the drivers index rays in 32 bits
  if (r.count > 0xffffffffu)
    throw Error("RayView: " + std::to_string(r.count) + " rays in one call; at most 2^32 - 1 (split the batch)");
  if (!r.org_x || !r.org_y || !r.org_z || !r.dir_x || !r.dir_y || !r.dir_z || !r.tnear || !r.tfar)
    throw Error("RayView: every array must be non-null when count > 0");
}

// A polygon test with the nonzero rule of its own cannot count even-odd (Fill).
template <class Test>
void check_fill(const Options<Test>& options) {
  if constexpr (std::is_same_v<Test, PolygonTest>)
    if (options.fill == Fill::even_odd &&
        (options.test == PolygonTest::winding || options.test == PolygonTest::winding_angle))
      throw Error(std::string("PolygonOptions::fill: the ") + std::string(to_string(options.test)) +
                  " test counts the nonzero rule only; even_odd is the exact test's (or crossing's, which is even-odd)");
}

// Isa::best with no POLYHIT_ISA goes through xsimd::dispatch; anything else is forced.
// The environment is read once: a leaf call per block must not pay for getenv.
inline Isa kernel_isa(Isa requested) {
  static const bool forced = [] {
    const char* env = std::getenv("POLYHIT_ISA");
    return env && *env;
  }();
  if (requested == Isa::best && !forced) return Isa::best;
  return resolve_isa(requested);
}

// The blocks of a model: Morton runs for Model::blocks, SAH leaves for Model::embree.
template <class Soup, class Test>
const SceneModels::Spatial& spatial_model(const Soup& soup, Test test, Model model) {
  SoupCache& cache = cache_of(soup);
  const auto grouping = model == Model::embree ? Grouping::sah : Grouping::morton;
  return cache.models.spatial_of(grouping, static_cast<int>(test), prepared(soup, test), cache.bounds);
}

inline const SceneBox& scene_box_of(SoupCache& cache) {
  std::call_once(cache.box_once, [&] { cache.box = scene_box(cache.bounds); });
  return cache.box;
}

template <class Soup, class Test>
const EmbreeBvh& bvh_model(const Soup& soup, Test test) {
  return cache_of(soup).models.bvh_of(static_cast<int>(test), spatial_model(soup, test, Model::embree));
}

template <class Soup, class Test>
std::size_t model_bytes(const Soup& soup, Test test, Model model) {
  const Model requested = model;
  model = choose_model(model, soup.size());
  if (soup.size() == 0) return 0;
  if (model == Model::soup) {
    std::size_t flat;
    if constexpr (std::is_same_v<Test, TriangleTest>) flat = bytes_per_primitive(test);
    else flat = bytes_per_primitive(soup, test);
    // automatic's soup holds the blocks model's blocks too, for its coherent packets
    if (requested != Model::automatic || soup.size() < soup_box_min_prims) return flat;
    const std::size_t blocks = spatial_model(soup, test, Model::blocks).blocks.bytes();
    return flat + (blocks + soup.size() / 2) / soup.size();
  }
  std::size_t bytes = spatial_model(soup, test, model).blocks.bytes();
  if (model == Model::embree) bytes += bvh_bytes(bvh_model(soup, test));
  return (bytes + soup.size() / 2) / soup.size();
}

// A leaf call: the range and the keep-closer update (PrimRange overloads); else the whole soup.
struct Leaf {
  std::size_t first = 0, count = 0;
  bool active = false;
};

template <class Soup, class Test>
void submit(const Soup& soup, PrimKind kind, const RayView& rays, const HitView* hits, std::uint8_t* occ,
            const Options<Test>& options, Leaf leaf = {}, HitSink* sink = nullptr) {
  check_rays(rays);
  check_fill(options);
  const Isa isa = kernel_isa(options.isa);
  const Prepared& prepared = detail::prepared(soup, options.test);  // may throw (non-convex)
  // a range in primitive lanes uses the index-ordered blocks, which the tests that group
  // primitives by key do not have: those run a range in ray packets
  const int lanes = lane_count(isa == Isa::best ? best_isa() : isa);
  // all hits: the soup in primitive lanes (HitCollector is a Tracer of blocks)
  const Layout layout =
      sink ? Layout::primitive_lanes
      : leaf.active ? (prepared.uses_key || rays.count >= static_cast<std::size_t>(lanes) ? Layout::ray_packets
                                                                                         : Layout::primitive_lanes)
                  : choose_layout(options.layout, rays.count, soup.size(), lanes);
  // a leaf call is a brute-force query over its range: the caller's BVH is the model
  const Model model = leaf.active ? Model::soup : choose_model(options.model, soup.size());
  Job job{kind,
                  static_cast<int>(options.test),
                  options.cull_backfaces,
                  occ != nullptr,
                  layout == Layout::primitive_lanes,
                  SceneModel::soup,
                  &prepared,
                  nullptr,
                  0.f,
                  nullptr,
                  rays,
                  hits ? *hits : HitView{},
                  occ,
                  leaf.active ? leaf.first : 0,
                  leaf.active ? leaf.first + leaf.count : soup.size(),
                  leaf.active,
                  sink};
  job.even_odd = options.fill == Fill::even_odd;
  // ray packets first test the soup's box (soup_box.hpp): automatic's soup, and the
  // blocks and embree models; Model::soup, asked for by name, stays brute force
  const bool box_first = model == Model::soup ? options.model == Model::automatic && soup.size() >= soup_box_min_prims
                                              : layout == Layout::ray_packets;
  if (box_first && !leaf.active && !sink) {
    const SceneBox& box = scene_box_of(cache_of(soup));
    if (!box.empty) job.scene_box = &box;
  }
  if (job.scene_box && model == Model::soup && layout == Layout::ray_packets) {
    // automatic's soup: its coherent packets take the blocks model's path (scene_drivers.hpp)
    const auto& spatial = spatial_model(soup, options.test, Model::blocks);
    job.spatial = &spatial.blocks;
    job.extent = spatial.extent;
  }
  if (model != Model::soup) {
    const auto& spatial = spatial_model(soup, options.test, model);
    job.spatial = &spatial.blocks;
    job.extent = spatial.extent;
    job.model = SceneModel::blocks;
    if (model == Model::embree) {
      job.bvh = &bvh_model(soup, options.test);
      job.model = SceneModel::embree;
      // automatic: its coherent ray packets through the blocks (scene_drivers.hpp)
      job.coherent_blocks = options.model == Model::automatic && layout == Layout::ray_packets &&
                            spatial.blocks.blocks.size() <= coherent_max_blocks;
    }
  }
  if (rays.count) run(job, isa);
}

// Soups whose primitives are parts of the caller's faces (triangulated or split): the
// kernels see the parts, and a hit's (prim, fan) is mapped back to (face, fan of the face).
inline bool has_parts(const TriangleSoup& soup) { return soup.from_faces(); }
inline bool has_parts(const PolygonSoup& soup) { return soup.split(); }
inline void part_to_face(const TriangleSoup& soup, std::uint32_t& prim, std::uint32_t& fan) {
  fan = soup.fan_of(prim), prim = soup.face_of(prim);
}
inline void part_to_face(const PolygonSoup& soup, std::uint32_t& prim, std::uint32_t& fan) {
  fan = soup.fan_base(prim) + fan, prim = soup.face_of(prim);
}

}  // namespace polyhit::detail
