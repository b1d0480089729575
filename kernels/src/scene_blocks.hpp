// scene_blocks.hpp (internal): the data of Model::blocks and Model::embree, built once per
// soup and test: Morton-ordered blocks of 16 primitives, each with one padded box.
#pragma once

#include <cstddef>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <vector>

#include "polyhit/types.hpp"
#include "prepared.hpp"
#include "winding_grid.hpp"

namespace polyhit::detail {

// A primitive's axis-aligned bounds, exact (the min and max of its float vertices).
struct Bounds {
  float lo[3], hi[3];
};
Bounds bounds_of(std::span<const Vec3> points);

// Boxes are padded by this fraction of their largest |coordinate| (64 float ulps, which
// covers the rounding of every test's inside decision away from the exact primitive),
// and the slab test pads each ray the same way by its origin's largest |coordinate|.
inline constexpr float box_pad = 0x1p-18f;

// A soup's box, for Model::automatic's soup (soup_box.hpp): the union of its primitives'
// bounds, padded as a block's box is (box_pad of its largest |coordinate|, `extent`), so
// it holds every block's box. Empty for a soup with no primitives.
struct SceneBox {
  float lo[3] = {0.f, 0.f, 0.f}, hi[3] = {0.f, 0.f, 0.f};
  float extent = 0.f;
  bool empty = true;
};
SceneBox scene_box(const std::vector<Bounds>& bounds);

// Blocks of spatially coherent primitives, with their padded boxes; `extent` receives
// the scene's largest |coordinate|.
//   Morton (Model::blocks): primitives sorted by the Morton code of their bounds' centres
//   (10 bits per axis over the scene's box), cut into runs of 16.
//   SAH (Model::embree): each leaf of Embree's SAH builder (sah_leaves) is a block; for
//   the tests that group by key, one builder run per key.
// The tests that group primitives by key fill one open block per key, in that order,
// so blocks stay full and coherent.
enum class Grouping { morton, sah };
// The blocks model traces ray packets through at most this many blocks (scene_drivers.hpp),
// and only then keeps each primitive's box (Blocks::prim_box).
inline constexpr std::size_t packet_max_blocks = 16;
// automatic's embree model sends coherent packets through its blocks (the blocks model's
// packet path, a pass over every block's box per packet) up to this many blocks: measured
// on polyhit-bench's model/auto cases, coherent rays, 1.5x the embree model at 92 blocks
// (K = 1,024) and 0.65-0.8x at 375 (K = 4,096); 128 is between (README, "Scene models").
inline constexpr std::size_t coherent_max_blocks = 128;
Blocks spatial_blocks(const Prepared& P, const std::vector<Bounds>& bounds, Grouping grouping, float& extent);

struct EmbreeBvh;
struct BvhDeleter {
  void operator()(EmbreeBvh* bvh) const;
};

// A soup's models, per test slot: built on first use (thread-safe), then read-only.
struct SceneModels {
  static constexpr int max_tests = 8;
  struct Spatial {
    Blocks blocks;
    float extent = 0.f;  // the scene's largest |coordinate|
  };
  // by Grouping: morton for Model::blocks, sah for Model::embree
  std::once_flag spatial_once[2][max_tests], bvh_once[max_tests];
  Spatial spatial[2][max_tests];
  std::unique_ptr<EmbreeBvh, BvhDeleter> bvh[max_tests];

  const Spatial& spatial_of(Grouping grouping, int slot, const Prepared& P, const std::vector<Bounds>& bounds);
  const EmbreeBvh& bvh_of(int slot, const Spatial& sah);
};

// Per-soup cache: the prepared tests, filled once per test, the primitives' bounds
// (computed with the soup) and the scene models built over them.
struct SoupCache {
  static constexpr int max_tests = SceneModels::max_tests;
  std::once_flag once[max_tests];
  Prepared prepared[max_tests];
  std::vector<Bounds> bounds;
  std::once_flag box_once;
  SceneBox box;  // made on first use (submit.hpp, scene_box_of)
  SceneModels models;
  // inside.hpp's check, made once: empty when the soup is a closed mesh
  std::once_flag closed_once;
  std::string open_edge;
  Error::Item open_item;
  float extent = 0;  // the largest |coordinate| of the primitives' boxes, made with the check
  // and its winding grid, built on the first large query of a closed soup
  std::once_flag grid_once;
  std::unique_ptr<WindingGrid> grid;
};

}  // namespace polyhit::detail
