// soup_box.hpp (internal): W rays of a packet against one padded box at a time, the test
// Model::automatic's soup runs against the soup's box (SceneBox) before the kernel, and
// the blocks model's ray packets against each block's box (scene_drivers.hpp). Rays that
// pass the box by then cost a box test instead of a test per primitive. The lanes it drops
// are only those no kernel could hit: the boxes are padded (scene_blocks.hpp; the soup's
// holds every block's), the ray is padded by its origin's magnitude as in the blocks
// model's one-ray test, each slab's interval is widened past its rounding (simd/slab.hpp),
// and the segment is the models' (depth_rule.hpp: the ray's [tnear, tfar] widened by the
// test's depth margins, or the whole line for the tests whose t may be noise). Included
// only by the per-ISA translation units.
#pragma once

#include "depth_rule.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/slab.hpp"
#include "scene_blocks.hpp"

namespace polyhit::detail {

// A packet's rays, set up once for any number of box tests.
template <class Method, class Arch>
struct PacketBoxes {
  using F = typename simd::lanes<Arch>::F;
  using M = typename simd::lanes<Arch>::M;
  static constexpr bool depth = DepthRule<Method>::prunes;
  F o[3], inv[3], pad;
  M flat[3], slab[3];
  M enters_lo[3];  // 1/d > 0: the slab is entered by its lo plane ((lo - o) / d <= (hi - o) / d)
  F rel = F(0.f), scale = F(0.f);  // the depth margin of each lane (depth_rule.hpp), in units of t
  F tnear, tfar;      // the segment searched: [tnear, tfar] past the margins
  F tfar_ray;         // the ray's own tfar, which a closer hit replaces (limit)

  // `extent`: the scene's largest |coordinate|.
  PacketBoxes(const simd::RayLanes<Arch>& r, float extent) {
    using simd::abs, simd::select, simd::mask_not;
    const F zero(0.f), inf(simd::inf);
    // (selects, not xsimd::max: GCC 12 warns on its AVX-512 intrinsic's undefined operand)
    const auto max3 = [](F a, F b, F c) {
      const F m = select(a > b, a, b);
      return select(m > c, m, c);
    };
    const F o_size = max3(abs(r.o[0]), abs(r.o[1]), abs(r.o[2]));
    pad = o_size * F(box_pad);
    // each slab's reciprocal once: d = 0 (the origin must lie in the slab) and |d| < 2^-100
    // (its reciprocal could overflow) leave the slab out, as in the one-ray test
    F inv_d(inf);  // 1 / |d|, the smallest |1 / d_a| over the slabs
    for (int a = 0; a < 3; ++a) {
      o[a] = r.o[a];
      flat[a] = r.d[a] == zero;
      slab[a] = mask_not(flat[a] | (abs(r.d[a]) < F(0x1p-100f)));
      inv[a] = F(1.f) / select(slab[a], r.d[a], F(1.f));
      enters_lo[a] = inv[a] > zero;
      inv_d = select(slab[a] & (abs(inv[a]) < inv_d), abs(inv[a]), inv_d);
    }
    tfar_ray = r.tfar;
    tnear = F(-simd::inf), tfar = F(simd::inf);
    if constexpr (depth) {
      // the margins of depth_rule.hpp, through the rounded reciprocal (they have 8 times
      // the slack of its ulp)
      scale = F(DepthRule<Method>::abs) * (o_size + F(extent)) * inv_d;
      rel = F(DepthRule<Method>::rel);
      tnear = r.tnear - rel * abs(r.tnear) - scale;
      tfar = above(r.tfar);
    }
  }

  // The end of the segment searched once a lane holds a hit at best_t (inf: none yet).
  F limit(F best_t) const {
    if constexpr (!depth) return F(simd::inf);
    else return above(simd::select(best_t < tfar_ray, best_t, tfar_ray));
  }

  // The lanes of `valid` whose ray may reach the box [lo, hi] before `seg_far`. (As the
  // one-ray test, scene_drivers.hpp's RayBoxes: each lane's entry plane by the sign of its
  // 1/d, and the slabs joined before the one widening, simd/slab.hpp's joined_span.)
  M reach(M valid, const float* lo_, const float* hi_, F seg_far) const {
    using simd::select;
    F near[3], far[3];
    M in = valid;
    for (int a = 0; a < 3; ++a) {
      const F lo = F(lo_[a]) - pad, hi = F(hi_[a]) + pad;
      in = simd::and_not(in, simd::and_not(flat[a], (lo <= o[a]) & (o[a] <= hi)));
      const F t0 = (lo - o[a]) * inv[a], t1 = (hi - o[a]) * inv[a];
      // a lane without this slab takes the whole line
      near[a] = select(slab[a], select(enters_lo[a], t0, t1), F(-simd::inf));
      far[a] = select(slab[a], select(enters_lo[a], t1, t0), F(simd::inf));
    }
    const auto [tmin, tmax] = simd::joined_span<Arch>(near, far, tnear, seg_far);
    return in & (tmin <= tmax);
  }
  M reach(M valid, const float* lo, const float* hi) const { return reach(valid, lo, hi, tfar); }

 private:
  F above(F t) const { return t + rel * simd::abs(t) + scale; }
};

// The lanes of `valid` whose ray may reach the soup's box.
template <class Method, class Arch>
typename simd::lanes<Arch>::M may_reach_box(const simd::RayLanes<Arch>& r, typename simd::lanes<Arch>::M valid,
                                            const SceneBox& box) {
  return PacketBoxes<Method, Arch>(r, box.extent).reach(valid, box.lo, box.hi);
}

}  // namespace polyhit::detail
