// depth_rule.hpp (internal): how far past a hit the culling of the scene models and of
// Model::automatic's soup box (soup_box.hpp) must search. Included only by the per-ISA
// translation units.
//
// The segment searched is [tnear - m, tfar' + m], where tfar' is the closest hit so far
// and m = rel |t| + abs (|o| + R) / |d| (infinity norms; R the scene's largest
// |coordinate|), a bound on how far the kernel's t may be from the t at which the line
// meets the primitive (and so its block's box).
//  watertight: rel 2^-10, abs 2^-16. Its t is a convex combination of its vertices'
//    depths along the ray (the three edge functions share a sign), each within a few
//    ulps of exact, so it stays in the block's depth range however grazing the ray.
//  moller_trumbore: rel = abs = 2^-8. t = T/den with T = C.G, den = d.G; to first
//    order |dt| <= g4 (|C| + |t| |d|) |G|_1 / |den| (g4 = 4u/(1-4u), C = v0 - o
//    rounded). Above its near-grazing band, |den| > 2^-10 |d|_1 |G|_1, so
//    |dt| <= 2^-12 (|t| + (|o| + R)/|d|); the stored G tilts the plane by ~4u, which
//    moves the meeting point by at most 2^-12 R/|d| more. Within the band (down to the
//    grazing guard, 2^-16) t is clamped to the triangle's box (clamp_to_box), so it
//    stays in the block's depth range, as watertight's does. The margin is 8 times the
//    sum.
//  The other tests compute t as a plane distance with no such guard, which at grazing
//  incidence (below ~10^-4 degrees) is noise several times t itself: for them the
//  culling is by the line alone, and depth decides nothing.
#pragma once

#include <cstddef>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/triangle/moller_trumbore.hpp"
#include "polyhit/triangle/watertight.hpp"
#include "polyhit/types.hpp"

namespace polyhit::detail {

// (non-template helpers have internal linkage: see simd/lanes.hpp)
namespace {
inline float max_abs3(float a, float b, float c) {
  const float x = simd::abs(a), y = simd::abs(b), z = simd::abs(c);
  return x > y ? (x > z ? x : z) : (y > z ? y : z);
}

// The depth margins of one ray (see above). The absolute one is at least 2^-148: a t
// below float's least subnormal rounds to 0, however exact the rest (a ray of length
// 2^127 met a triangle 10^-12 away at t = -1.4e-50, which the kernel gives as -0, inside
// [0, tfar]; the embree model's double clip had culled it).
struct DepthMargin {
  float rel;
  float scale;  // abs (|o| + R) / |d|, in units of t
  DepthMargin(const RayView& r, std::size_t i, float extent, float rel_, float abs_)
      : rel(rel_),
        scale(simd::max(abs_ * (max_abs3(r.org_x[i], r.org_y[i], r.org_z[i]) + extent) /
                            max_abs3(r.dir_x[i], r.dir_y[i], r.dir_z[i]),
                        0x1p-148f)) {}
  float below(float t) const { return t - rel * simd::abs(t) - scale; }
  float above(float t) const { return t + rel * simd::abs(t) + scale; }
};
}  // namespace

// Which tests' culling may use depth, and with what margin (see above).
template <class Method>
struct DepthRule {
  static constexpr bool prunes = false;
  static constexpr float rel = 0.f, abs = 0.f;
};
template <>
struct DepthRule<triangle::Watertight> {
  static constexpr bool prunes = true;
  static constexpr float rel = 0x1p-10f, abs = 0x1p-16f;
};
template <>
struct DepthRule<triangle::MollerTrumbore> {
  static constexpr bool prunes = true;
  static constexpr float rel = 0x1p-8f, abs = 0x1p-8f;
};
template <class Method>
DepthMargin depth_margin(const RayView& r, std::size_t i, float extent) {
  return DepthMargin(r, i, extent, DepthRule<Method>::rel, DepthRule<Method>::abs);
}

}  // namespace polyhit::detail
