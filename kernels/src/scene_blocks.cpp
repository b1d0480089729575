#include "scene_blocks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>

#include "embree_bvh.hpp"

namespace polyhit::detail {

namespace {

// 10 bits of x spread to every third bit.
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

std::vector<std::size_t> morton_order(const std::vector<Bounds>& bounds) {
  double lo[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, hi[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const Bounds& b : bounds)
    for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], double(b.lo[a])), hi[a] = std::max(hi[a], double(b.hi[a]));
  std::vector<std::uint32_t> code(bounds.size());
  for (std::size_t p = 0; p < bounds.size(); ++p) {
    std::uint32_t c = 0;
    for (int a = 0; a < 3; ++a) {
      const double centre = 0.5 * (double(bounds[p].lo[a]) + double(bounds[p].hi[a]));
      const double span = hi[a] - lo[a];
      const double unit = span > 0 ? (centre - lo[a]) / span : 0.0;
      c |= spread_bits(static_cast<std::uint32_t>(std::clamp(unit * 1024.0, 0.0, 1023.0))) << a;
    }
    code[p] = c;
  }
  std::vector<std::size_t> order(bounds.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return code[a] < code[b]; });
  return order;
}

}  // namespace

Bounds bounds_of(std::span<const Vec3> points) {
  Bounds b{{HUGE_VALF, HUGE_VALF, HUGE_VALF}, {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF}};
  for (const Vec3& v : points)
    for (int a = 0; a < 3; ++a) b.lo[a] = std::min(b.lo[a], component(v, a)), b.hi[a] = std::max(b.hi[a], component(v, a));
  return b;
}

namespace {
// b padded by box_pad of its largest |coordinate|, which `size` receives: every box the
// culling tests (a block's, the soup's) is padded this one way.
Bounds padded(const Bounds& b, float& size) {
  size = 0.f;
  for (int a = 0; a < 3; ++a) size = std::max({size, std::fabs(b.lo[a]), std::fabs(b.hi[a])});
  const float pad = size * box_pad + 0x1p-100f;
  Bounds out;
  for (int a = 0; a < 3; ++a) out.lo[a] = b.lo[a] - pad, out.hi[a] = b.hi[a] + pad;
  return out;
}

constexpr Bounds empty_bounds{{HUGE_VALF, HUGE_VALF, HUGE_VALF}, {-HUGE_VALF, -HUGE_VALF, -HUGE_VALF}};
}  // namespace

SceneBox scene_box(const std::vector<Bounds>& bounds) {
  SceneBox box;
  if (bounds.empty()) return box;
  Bounds all = empty_bounds;
  for (const Bounds& b : bounds)
    for (int a = 0; a < 3; ++a) all.lo[a] = std::min(all.lo[a], b.lo[a]), all.hi[a] = std::max(all.hi[a], b.hi[a]);
  // padded as a block's box, from the largest size, so it holds every block's box
  const Bounds b = padded(all, box.extent);
  for (int a = 0; a < 3; ++a) box.lo[a] = b.lo[a], box.hi[a] = b.hi[a];
  box.empty = false;
  return box;
}

Blocks spatial_blocks(const Prepared& P, const std::vector<Bounds>& bounds, Grouping grouping, float& extent) {
  // groups of primitives: runs of 16 in Morton order, or Embree's SAH leaves
  std::vector<std::vector<std::size_t>> groups;
  if (grouping == Grouping::sah && P.uses_key) {
    // one builder run per key, so that every leaf holds one key and fills its block
    std::vector<std::vector<std::size_t>> by_key(256);
    for (std::size_t p = 0; p < bounds.size(); ++p) by_key[static_cast<std::uint8_t>(P.key[p])].push_back(p);
    for (const auto& members : by_key) {
      if (members.empty()) continue;
      std::vector<Bounds> sub(members.size());
      for (std::size_t i = 0; i < members.size(); ++i) sub[i] = bounds[members[i]];
      for (auto& leaf : sah_leaves(sub)) {
        for (std::size_t& p : leaf) p = members[p];
        groups.push_back(std::move(leaf));
      }
    }
  } else if (grouping == Grouping::sah) {
    groups = sah_leaves(bounds);
  } else {
    const std::vector<std::size_t> morton = morton_order(bounds);
    for (std::size_t i = 0; i < morton.size(); i += block_lanes)
      groups.emplace_back(morton.begin() + i, morton.begin() + std::min(morton.size(), i + block_lanes));
  }
  // one open block per key, emitted when full or when its group ends (SAH: the leaf's
  // primitives stay together); Morton runs of other keys carry on into the next group
  std::vector<std::size_t> order, starts;
  order.reserve(bounds.size());
  std::vector<std::vector<std::size_t>> open(256);
  const auto emit = [&](std::vector<std::size_t>& run) {
    if (run.empty()) return;
    starts.push_back(order.size());
    order.insert(order.end(), run.begin(), run.end());
    run.clear();
  };
  for (const auto& group : groups) {
    for (std::size_t p : group) {
      auto& run = open[P.uses_key ? static_cast<std::uint8_t>(P.key[p]) : 0];
      run.push_back(p);
      if (run.size() == static_cast<std::size_t>(block_lanes)) emit(run);
    }
    if (grouping == Grouping::sah)
      for (auto& run : open) emit(run);
  }
  for (auto& run : open) emit(run);

  Blocks out = make_blocks(P, order, starts);
  const std::size_t n = out.blocks.size();
  const std::size_t rows = (n + block_lanes - 1) / block_lanes * block_lanes;
  for (auto& row : out.box) row.assign(rows, 0.f);
  extent = 0.f;
  for (std::size_t b = 0; b < n; ++b) {
    Bounds block = empty_bounds;
    for (int lane = 0; lane < block_lanes; ++lane) {
      const std::int32_t p = out.prim[b * block_lanes + lane];
      if (p < 0) continue;
      for (int a = 0; a < 3; ++a)
        block.lo[a] = std::min(block.lo[a], bounds[p].lo[a]), block.hi[a] = std::max(block.hi[a], bounds[p].hi[a]);
    }
    float size;
    const Bounds box = padded(block, size);
    extent = std::max(extent, size);
    for (int a = 0; a < 3; ++a) out.box[a][b] = box.lo[a], out.box[3 + a][b] = box.hi[a];
  }
  if (grouping == Grouping::morton && n <= packet_max_blocks) {
    // (empty: lo above hi, finite, so that the packets' bounds stay free of NaN)
    constexpr float big = std::numeric_limits<float>::max();
    for (int a = 0; a < 3; ++a)
      out.prim_box[a].assign(out.prim.size(), big), out.prim_box[3 + a].assign(out.prim.size(), -big);
    for (std::size_t lane = 0; lane < out.prim.size(); ++lane) {
      const std::int32_t p = out.prim[lane];
      if (p < 0) continue;
      float size;
      const Bounds box = padded(bounds[p], size);
      for (int a = 0; a < 3; ++a) out.prim_box[a][lane] = box.lo[a], out.prim_box[3 + a][lane] = box.hi[a];
    }
  }
  return out;
}

const SceneModels::Spatial& SceneModels::spatial_of(Grouping grouping, int slot, const Prepared& P,
                                                    const std::vector<Bounds>& bounds) {
  Spatial& out = spatial[static_cast<int>(grouping)][slot];
  std::call_once(spatial_once[static_cast<int>(grouping)][slot],
                 [&] { out.blocks = spatial_blocks(P, bounds, grouping, out.extent); });
  return out;
}

const EmbreeBvh& SceneModels::bvh_of(int slot, const Spatial& S) {
  std::call_once(bvh_once[slot], [&] { bvh[slot] = build_bvh(S.blocks, S.extent); });
  return *bvh[slot];
}

}  // namespace polyhit::detail
