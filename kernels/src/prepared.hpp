// prepared.hpp (internal): one test's precomputed data over one soup, in both layouts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <new>
#include <vector>

#include "polyhit/simd/prim_record.hpp"

namespace polyhit::detail {

template <class T, std::size_t Align = 64>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U, Align>&) {}
  template <class U>
  struct rebind {
    using other = AlignedAllocator<U, Align>;
  };
  T* allocate(std::size_t n) { return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(Align))); }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(Align)); }
  bool operator==(const AlignedAllocator&) const { return true; }
};
template <class T>
using aligned_vector = std::vector<T, AlignedAllocator<T>>;

// Primitive-lane blocks hold this many primitives; a narrower ISA walks a block in
// sub-blocks of its width. 16 is the widest (AVX-512) and every width divides it.
inline constexpr int block_lanes = 16;

// The SoA copy for Layout::primitive_lanes. Primitives are sorted by (key, vertex
// count) so that each block has one key (the projection axis, for the tests that
// group by it) and its lanes run loops of similar length; padding lanes have prim -1.
struct Blocks {
  struct Block {
    int key;
    int max_count;           // the longest polygon's vertex count (0 for triangles)
    std::size_t slots;       // offset in `slots`: (max_count + 1) * slot_floats * 16 floats
  };
  std::vector<Block> blocks;
  // head_floats * 16 floats per block, so block b's start is computed from b alone: its
  // loads need not wait for blocks[b] (a cache miss of its own in a large scene)
  aligned_vector<float> head;
  aligned_vector<float> slots;
  aligned_vector<std::int32_t> prim;   // 16 per block
  aligned_vector<std::int32_t> count;  // 16 per block

  // The spatial models only (scene_blocks.hpp): each block's padded box, as six SoA rows
  // (lo x, y, z, hi x, y, z) padded to a multiple of 16 blocks.
  aligned_vector<float> box[6];
  // Model::blocks only, up to packet_max_blocks blocks (scene_blocks.hpp): each
  // primitive's padded box, in the block's lanes (16 per block, rows as `box`; a lane
  // without a primitive holds an empty box), which a coherent packet tests all at once
  // (soup_box.hpp, PacketSpan).
  aligned_vector<float> prim_box[6];

  std::size_t bytes() const;
};

struct Prepared;

// Blocks of the primitives in `order`: each block takes up to 16 consecutive primitives
// of one key (for the tests that group by key), and a new block starts at each position
// listed in `starts` (ascending).
Blocks make_blocks(const Prepared& P, const std::vector<std::size_t>& order, const std::vector<std::size_t>& starts = {});

struct Prepared {
  int head_floats = 0;  // fixed fields per primitive
  int slot_floats = 0;  // fields per vertex slot (polygons); a polygon of n vertices has n + 1 slots
  std::size_t prims = 0;
  aligned_vector<float> head;             // prims * head_floats
  std::vector<std::int8_t> key;           // per primitive (projection axis, or 0)
  std::vector<std::int32_t> count;        // per primitive vertex count (0 for triangles)
  std::vector<std::size_t> slot_offset;   // per primitive, in floats
  aligned_vector<float> slots;
  bool uses_key = false;

  // Primitive p's stored data, as the exact tests' hooks read it. Out of line (prepared.cpp):
  // an inline member would be one weak symbol for every ISA's TU (simd/lanes.hpp).
  simd::PrimRecord record(std::size_t p) const;

  const Blocks& blocks() const;           // built once, on first use
  // Blocks in index order, block b holding primitives [16 b, 16 b + 16): for leaf calls
  // on ranges. Only for the tests that do not group primitives by key.
  const Blocks& index_blocks() const;

 private:
  mutable std::once_flag blocks_once_, index_once_;
  mutable Blocks blocks_, index_blocks_;
};

}  // namespace polyhit::detail
