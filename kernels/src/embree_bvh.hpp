// embree_bvh.hpp (internal): Embree 3's BVH over a soup's spatial blocks, for Model::embree.
//
// Each block of 16 primitives is one Embree user primitive whose bounds are the block's
// padded box (see bvh_pad); Embree builds and traverses the BVH, and its
// intersect/occluded callbacks run polyhit's kernel on the
// block. The same blocks serve the blocks model. No Embree header here: the per-ISA translation units include this file, and
// Embree's inline helpers must be compiled only once, without ISA flags (embree_bvh.cpp).
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "scene_blocks.hpp"

namespace polyhit::detail {

std::unique_ptr<EmbreeBvh, BvhDeleter> build_bvh(const Blocks& blocks, float extent);

// The leaves (groups of at most 16 primitives) of a SAH BVH that Embree's builder
// (rtcBuildBVH) makes over these bounds, in the builder's depth-first order: tighter
// groups than Morton runs, so that a ray enters fewer blocks.
std::vector<std::vector<std::size_t>> sah_leaves(const std::vector<Bounds>& bounds);

// Whether the BVH holds every block: false for an empty scene, and for one whose padded
// box reaches past embree_coordinate_limit, beyond which Embree drops primitives as
// invalid (its FLT_LARGE, 1.844e18); Model::embree then traces the blocks' box list.
inline constexpr double embree_coordinate_limit = 0x1p60;
bool bvh_covers(const EmbreeBvh& bvh);

// The bytes Embree allocated for this BVH, as its memory monitor reported them.
std::size_t bvh_bytes(const EmbreeBvh& bvh);

// Embree's boxes are the blocks' boxes padded further, by bvh_pad times the scene's
// largest |coordinate| R. Embree's own box test (default mode: an approximate reciprocal
// and FMAs) is then conservative for rays that start within the scene's box (|o| <= 2R),
// and the pad covers the kernels' rounding for rays whose |o| <= bvh_origin_limit R,
// as the blocks model's per-ray pad does (scene_drivers.hpp). Other rays take the
// blocks model's path.
inline constexpr float bvh_pad = 0x1p-12f;
inline constexpr float bvh_origin_limit = 64.f;

// Called for each block whose box the ray's segment enters, in Embree's order, with
// Embree's t = the ray's t * scale - shift. It may lower tfar (closest hit) or set it to
// -inf (any hit found: traversal stops).
using LeafFn = void (*)(void* state, unsigned block, float& tfar, float shift, float scale);

// One ray through the BVH: org + t dir for t in [tnear, tfar]. Embree gets the ray from
// the point where it enters the scene's box (so that its tnear is >= 0 and its origin
// near the scene), computed in double and rounded once, and its direction times a power
// of two, 1 / scale, that brings the largest component into [1, 2): Embree refuses (and
// asserts on) a component past 1.8e18, and takes one below 1e-18 as +1e-18 whatever its
// sign, which on a ray as short as 10^-37 per unit t turned it around. Embree's t is then
// a distance along the ray, so shift (where Embree's t = 0 is) and every tfar are floats
// of the scene's scale, not of t's (a box entry at t = -1.9e-46 on a ray of length 7.7e26
// had rounded to 0 and cut the segment short). A scene of extent below 2^-100 gets no BVH.
void bvh_trace(const EmbreeBvh& bvh, LeafFn leaf, void* state, const float org[3], const float dir[3], float tnear,
               float tfar, bool any_hit);

}  // namespace polyhit::detail
