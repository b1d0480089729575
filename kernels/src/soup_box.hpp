// soup_box.hpp (internal): Model::automatic's soup tests each ray packet against the
// soup's padded box (SceneBox) before the kernel, so that rays which pass the scene by
// cost a box test, as they do in the other models, instead of a test per primitive. The
// lanes it drops are only those no kernel could hit: the box holds every block's padded
// box, the ray is padded by its origin's magnitude as in the blocks model's box test,
// each slab's interval is widened past its rounding (simd/slab.hpp), and the segment is
// the models' (depth_rule.hpp: the ray's [tnear, tfar] widened by the test's depth
// margins, or the whole line for the tests whose t may be noise). Included only by the
// per-ISA translation units.
#pragma once

#include "depth_rule.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/slab.hpp"
#include "scene_blocks.hpp"

namespace polyhit::detail {

// The lanes of `valid` whose ray may reach the box.
template <class Method, class Arch>
typename simd::lanes<Arch>::M may_reach_box(const simd::RayLanes<Arch>& r, typename simd::lanes<Arch>::M valid,
                                            const SceneBox& box) {
  using F = typename simd::lanes<Arch>::F;
  using M = typename simd::lanes<Arch>::M;
  using simd::abs, simd::select;
  const F zero(0.f), inf(simd::inf);
  // (selects, not xsimd::max: GCC 12 warns on its AVX-512 intrinsic's undefined operand)
  const auto max3 = [](F a, F b, F c) {
    const F m = select(a > b, a, b);
    return select(m > c, m, c);
  };
  const F o_size = max3(abs(r.o[0]), abs(r.o[1]), abs(r.o[2]));
  const F pad = o_size * F(box_pad);
  // each slab's reciprocal once: d = 0 (the origin must lie in the slab) and |d| < 2^-100
  // (its reciprocal could overflow) leave the slab out, as in the blocks model
  M flat[3], slab[3];
  F inv[3], inv_d(inf);  // inv_d: 1 / |d|, the smallest |1 / d_a| over the slabs
  for (int a = 0; a < 3; ++a) {
    flat[a] = r.d[a] == zero;
    slab[a] = !(flat[a] | (abs(r.d[a]) < F(0x1p-100f)));
    inv[a] = F(1.f) / select(slab[a], r.d[a], F(1.f));
    inv_d = select(slab[a] & (abs(inv[a]) < inv_d), abs(inv[a]), inv_d);
  }
  F tmin(-inf), tmax(inf);
  if constexpr (DepthRule<Method>::prunes) {
    // the margins of depth_rule.hpp, through the rounded reciprocal (they have 8 times
    // the slack of its ulp)
    const F scale = F(DepthRule<Method>::abs) * (o_size + F(box.extent)) * inv_d;
    const F rel(DepthRule<Method>::rel);
    tmin = r.tnear - rel * abs(r.tnear) - scale;
    tmax = r.tfar + rel * abs(r.tfar) + scale;
  }
  M reach = valid;
  for (int a = 0; a < 3; ++a) {
    const F lo = F(box.lo[a]) - pad, hi = F(box.hi[a]) + pad, o = r.o[a];
    reach = reach & !(flat[a] & !((lo <= o) & (o <= hi)));
    const auto [enter, leave] = simd::widened_slab<Arch>((lo - o) * inv[a], (hi - o) * inv[a]);
    tmin = select(slab[a] & (enter > tmin), enter, tmin);
    tmax = select(slab[a] & (leave < tmax), leave, tmax);
  }
  return reach & (tmin <= tmax);
}

}  // namespace polyhit::detail
