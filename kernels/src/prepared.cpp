#include "prepared.hpp"

#include <algorithm>
#include <numeric>

namespace polyhit::detail {

Blocks make_blocks(const Prepared& P, const std::vector<std::size_t>& order, const std::vector<std::size_t>& starts) {
  Blocks out;
  std::size_t i = 0, next_start = 0;
  while (i < order.size()) {
    while (next_start < starts.size() && starts[next_start] <= i) ++next_start;
    const std::size_t limit = next_start < starts.size() ? starts[next_start] : order.size();
    // a block takes up to 16 primitives of one key
    std::size_t end = i;
    while (end < limit && end - i < static_cast<std::size_t>(block_lanes) &&
           (!P.uses_key || P.key[order[end]] == P.key[order[i]]))
      ++end;
    int max_count = 0;
    for (std::size_t j = i; j < end; ++j) max_count = std::max(max_count, P.count[order[j]]);
    const std::size_t head = out.head.size();
    Blocks::Block block{P.uses_key ? P.key[order[i]] : 0, max_count, out.slots.size()};
    const std::size_t slot_rows = P.slot_floats ? static_cast<std::size_t>(max_count + 1) * P.slot_floats : 0;
    out.head.resize(out.head.size() + static_cast<std::size_t>(P.head_floats) * block_lanes, 0.f);
    out.slots.resize(out.slots.size() + slot_rows * block_lanes, 0.f);
    for (int lane = 0; lane < block_lanes; ++lane) {
      const bool real = i + lane < end;
      const std::size_t p = real ? order[i + lane] : 0;
      out.prim.push_back(real ? static_cast<std::int32_t>(p) : -1);
      out.count.push_back(real ? P.count[p] : 0);
      if (!real) continue;
      for (int f = 0; f < P.head_floats; ++f)
        out.head[head + static_cast<std::size_t>(f) * block_lanes + lane] = P.head[p * P.head_floats + f];
      // slots past this polygon's own n+1 repeat its last slot (vertex 0 again), so its dead
      // edges are a point: polygon/exact.hpp counts on that
      for (int s = 0; s <= max_count && P.slot_floats; ++s) {
        const int src = std::min(s, P.count[p]);
        for (int f = 0; f < P.slot_floats; ++f)
          out.slots[block.slots + (static_cast<std::size_t>(s) * P.slot_floats + f) * block_lanes + lane] =
              P.slots[P.slot_offset[p] + static_cast<std::size_t>(src) * P.slot_floats + f];
      }
    }
    out.blocks.push_back(block);
    i = end;
  }
  return out;
}

std::size_t Blocks::bytes() const {
  std::size_t b = blocks.size() * sizeof(Block) + (head.size() + slots.size()) * sizeof(float) +
                  (prim.size() + count.size()) * sizeof(std::int32_t);
  for (const auto& row : box) b += row.size() * sizeof(float);
  for (const auto& row : prim_box) b += row.size() * sizeof(float);
  return b;
}

simd::PrimRecord Prepared::record(std::size_t p) const {
  return {head.data() + p * head_floats, slot_floats ? slots.data() + slot_offset[p] : nullptr, count[p]};
}

const Blocks& Prepared::blocks() const {
  std::call_once(blocks_once_, [this] {
    std::vector<std::size_t> order(prims);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) {
      return uses_key && key[a] != key[b] ? key[a] < key[b] : count[a] < count[b];
    });
    blocks_ = make_blocks(*this, order);
  });
  return blocks_;
}

const Blocks& Prepared::index_blocks() const {
  std::call_once(index_once_, [this] {
    std::vector<std::size_t> order(prims);
    std::iota(order.begin(), order.end(), std::size_t{0});
    index_blocks_ = make_blocks(*this, order);
  });
  return index_blocks_;
}

}  // namespace polyhit::detail
