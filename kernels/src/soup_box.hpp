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

// A coherent packet against W boxes at once: bounds, over the packet's lanes, on what each
// lane's own test (PacketBoxes::reach) computes, so that a box no lane's test could pass
// is dropped for the whole packet, and a box some lane may reach is kept.
//
// Why it is conservative. reach takes, on a slab entered by its lo plane (1/d > 0),
// near = ((lo - pad) - o) / d and far = ((hi + pad) - o) / d, each by one rounding per
// step. Rounding is monotone, so with pad <= P, o in [o_lo, o_hi] and 1/d in [i_lo, i_hi]
// over the lanes, (lo - pad) - o >= y = (lo - P) - o_hi, and a product's extreme over
// 1/d's interval is at one of its ends: near >= min(y i_lo, y i_hi). far is bounded above
// the same way, and a slab entered by its hi plane (1/d < 0) with the planes' roles
// swapped. A slab that some lanes enter by lo and others by hi, or lack, gets the whole
// line, as reach gives a lane without it. Then, widening and max/min being monotone, each
// lane's entry is at least this box's, and its exit at most: where the box's entry
// exceeds its exit, every lane's does, and reach would drop the box for every lane.
template <class Method, class Arch>
struct PacketSpan {
  using F = typename simd::lanes<Arch>::F;
  using M = typename simd::lanes<Arch>::M;
  int enters[3] = {};  // +1: every lane enters slab a by its lo plane, -1: by its hi plane, 0: mixed
  // (zeros, unread while culls is false: set so that GCC need not prove it)
  float o_lo[3] = {}, o_hi[3] = {}, inv_lo[3] = {}, inv_hi[3] = {}, pad = 0.f, tnear = 0.f;
  float tfar = 0.f;  // the largest end of the lanes' segments before any hit (PacketBoxes::tfar)
  bool culls;  // two slabs or more have one entry plane for every lane

  // No bounds: every box is kept.
  PacketSpan() : culls(false) {}
  // The bounds over the lanes of `valid` (not empty), all in one pass over the lanes; none
  // unless two slabs have one entry plane for every lane.
  PacketSpan(const PacketBoxes<Method, Arch>& r, M valid) {
    culls = entry_planes(r, valid, enters);
    if (culls) bound(r, valid);
  }

  // Whether the lanes of `valid` share their entry planes on two slabs or more, as a
  // coherent packet's do. (One slab alone seldom drops a box: incoherent packets bucketed
  // by their dominant axis share its sign, and would pay for bounds that save next to
  // nothing.)
  static bool shares_planes(const PacketBoxes<Method, Arch>& r, M valid) {
    int unused[3];
    return entry_planes(r, valid, unused);
  }

  // The largest end of the lanes' segments, from each lane's (PacketBoxes::limit).
  static float far_of(F seg_far, M valid) {
    return -simd::lane_min<Arch>(simd::select(valid, simd::negate(seg_far), F(simd::inf)));
  }

  // Of the W boxes at lo[a][0..W), hi[a][0..W) (SoA rows), those some lane may reach
  // before seg_far.
  M reach(const float* const (&lo)[3], const float* const (&hi)[3], float seg_far) const {
    F near[3], far[3];
    for (int a = 0; a < 3; ++a) {
      if (!enters[a]) {
        near[a] = F(-simd::inf), far[a] = F(simd::inf);
        continue;
      }
      const F l = simd::load_lanes<Arch>(lo[a]), h = simd::load_lanes<Arch>(hi[a]);
      // the lower bound of each lane's (entry plane - o), and the upper of its (exit plane - o);
      // a negative 1/d turns the second into the entry's bound
      const F below = (l - F(pad)) - F(o_hi[a]), above = (h + F(pad)) - F(o_lo[a]);
      const F y_near = enters[a] > 0 ? below : above, y_far = enters[a] > 0 ? above : below;
      const F i0(inv_lo[a]), i1(inv_hi[a]);
      near[a] = simd::min(y_near * i0, y_near * i1);
      far[a] = simd::max(y_far * i0, y_far * i1);
    }
    const auto [tmin, tmax] = simd::joined_span<Arch>(near, far, F(tnear), F(seg_far));
    return tmin <= tmax;
  }

 private:
  // Each slab's entry plane, if shared by the lanes of `valid`; whether two slabs or more have one.
  static bool entry_planes(const PacketBoxes<Method, Arch>& r, M valid, int (&out)[3]) {
    int shared = 0;
    for (int a = 0; a < 3; ++a) {
      const M lo_side = r.slab[a] & r.enters_lo[a], hi_side = simd::and_not(r.slab[a], r.enters_lo[a]);
      out[a] = simd::none(simd::and_not(valid, lo_side)) ? 1 : simd::none(simd::and_not(valid, hi_side)) ? -1 : 0;
      shared += out[a] != 0;
    }
    return shared >= 2;
  }

  // The bounds themselves. Out of line: inlined into the drivers' flattened packet loop,
  // its registers cost that loop more than the call does (up to 20% on packets that never
  // take it).
  [[gnu::noinline]] void bound(const PacketBoxes<Method, Arch>& r, M valid) {
    using simd::select, simd::negate;
    // rows whose smallest lane is each bound (a maximum as the negated minimum)
    const F inf(simd::inf);
    F rows[15];
    for (int a = 0; a < 3; ++a) {
      rows[4 * a] = select(valid, r.o[a], inf), rows[4 * a + 1] = select(valid, negate(r.o[a]), inf);
      rows[4 * a + 2] = select(valid, r.inv[a], inf), rows[4 * a + 3] = select(valid, negate(r.inv[a]), inf);
    }
    rows[12] = select(valid, negate(r.pad), inf);
    rows[13] = select(valid, r.tnear, inf);
    rows[14] = select(valid, negate(r.tfar), inf);
    float m[15];
    simd::lane_minima<Arch>(rows, m);
    for (int a = 0; a < 3; ++a)
      o_lo[a] = m[4 * a], o_hi[a] = -m[4 * a + 1], inv_lo[a] = m[4 * a + 2], inv_hi[a] = -m[4 * a + 3];
    pad = -m[12], tnear = m[13], tfar = -m[14];
  }
};

}  // namespace polyhit::detail
