// polyhit/triangle/exact.hpp: TriangleTest::exact, the decisions of real arithmetic.
//
// Definition. o, d, tnear, tfar and the vertices are taken as exact real numbers. With
// A_i = v_i - o, the ray's line passes edge a -> b on the side given by the sign of
//   s(a, b) = det(a - o, b - o, d),
// and the ray hits when s(v0, v1), s(v1, v2), s(v2, v0) share one sign (the line meets
// the triangle) and tnear <= t <= tfar for the exact t = det(A0, A1, A2) / (N.d),
// N = (v1 - v0) x (v2 - v0). A plane parallel to d (N.d = 0), and so a zero-area
// triangle, is a miss. With culling, only d.N < 0 (a front face) is kept.
//
// Tie rule. Where some s is exactly 0 (the line through an edge or a vertex), the signs
// are those of the line moved by o -> o + e1 w1 + e2 w2, with 0 < e2 << e1 -> 0, where w1
// and w2 are the unit vectors of axes k+1 and k+2 (mod 3) and k is the first axis of
// largest |d_k|. For edge e = b - a that makes the sign the first nonzero of
//   s(a, b),  -(e x d)[k+1],  -(e x d)[k+2],
// and the last two are not both zero unless e is parallel to d (then so is the plane).
// It is one translation of one line, the same for every triangle, so a shared edge has
// exactly opposite signs in its two triangles and a line crossing a closed mesh at an
// edge or vertex is claimed by exactly one triangle. t is the unperturbed exact t;
// tnear and tfar are inclusive.
//
// Closest hit: the smallest exact t; equal exact t goes to the lower prim index. The
// output t, u and v (barycentrics of v1 and v2) are each correctly rounded (so also
// faithful, one of the two floats around the exact value), the same bits on every ISA,
// layout and model.
//
// How. A float filter decides almost every lane; the rest go to exact_lane::decide (a
// double filter, then GMP). The filter takes the signs in Moller-Trumbore's form: with
// A0 = v0 - o, R = d x A0, e1 = v1 - v0 and e2 = v2 - v0,
//   s01 = e1 . R,   s20 = -(e2 . R),   s12 = N.d - s01 - s20   (N = e1 x e2),
// which are the determinants above exactly (A1 = A0 + e1, A2 = A0 + e2, and the three
// s sum to N.d). Its bound, in the way of Shewchuk (1997), "Adaptive Precision
// Floating-Point Arithmetic and Fast Robust Geometric Predicates", with u = 2^-24 and
// M >= |A0~|_inf (first |o|_inf + max |v|, one add; the largest |A0~_k| itself only where
// that leaves a lane undecided), E >= |e1~|_1, |e2~|_1 (stored, e~ = fl(v - v0)):
//   A0~ = fl(v0 - o) is within u |A0| of A0; then each R~_k = fl(d_i A0~_j - d_j A0~_i)
//   is within 2u (1 + u) (|d_i| + |d_j|) M of fl's argument and u (|d_i| + |d_j|) M more
//   of R_k, so sum_k |R~_k - R_k| <= 6.01u |d|_1 M and |R~|_inf <= (1 + 3u) |d|_1 M;
//   the dot e~ . R~ adds 3.01u |e~|_1 |R~|_inf, e~'s own rounding u |e~|_1 |R~|_inf,
//   and e's use of R~ for R |e|_inf 6.01u |d|_1 M. So |s01~ - s01|, |s20~ - s20| are at
//   most 10.1u |d|_1 M E <= B = 2^-20 |d|_1 M E (16u, which also covers the roundings of
//   B's three products), plus a floor 2^-147 (E + 1) for gradual underflow (per product at
//   most 2^-150 absolutely: two in each R~_k, one in each term of the dot).
//   s12~ = fl(fl(den~ - s01~) - s20~) is within den~'s bound below, 2B, and its own two
//   roundings, 2.01u (|den~| + |s01~| + |s20~|); with |s~| <= (1 + 7u) |d|_1 M E that is
//   at most 0.26 B + 2.01u (1 + 3u) |d|_inf |N~|_1, and G below holds the last term. So
//   2.5 B + |d|_inf G bounds s12's error (the 2.5 also covers the roundings of the sum).
// One bound serves all three signs: b = 2.5 B + |d|_inf G, rounded as computed, is at
// least B. Range rule: with |d|_1 <= 2^28, |o|_inf <= 2^32 and max |v| <= 2^32, every term
// is finite and so are the products above (M <= 2^33, |e~|_1 < 2^35, |N~|_1 < 2^71, so
// 2^-20 |d|_1 M <= 2^41, B < 2^77, |den~| < 2^100, |T~| < 2^105). A ray beyond it has an
// infinite s_scale, a triangle an infinite E, so b is infinite or NaN and the lane is
// undecided. The depth uses the
// stored normal N~ (exact_lane::depth_terms): den~ = d.N~ and T~ = N~.A0~ are off by
//   |den~ - N.d| <= |d|_inf (sum_i |N~_i - N_i| + 3u |N~|_1) <= |d|_inf G,
//   |T~ - N.A0| <= M (sum_i |N~_i - N_i| + 4u |N~|_1) <= M H    (A0~ adds one rounding),
// plus 2^-140 each for underflow (G stored with 2^-22 |N~|_1 more, for s12 above);
// simd/exact_depth.hpp turns them into t~'s bound. A lane outside them, or within its
// bound of a decision, is decided by exact_lane.
//
// Candidates carry t~ and its bound (in Candidate::U); the drivers order two hits whose
// bounds overlap exactly (exact_lane::compare_t) and refine the winner's t, u, v once per
// ray (exact_lane::refine).
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "polyhit/simd/exact_depth.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/prim_record.hpp"
#include "polyhit/simd/lane_decisions.hpp"
#include "polyhit/triangle/exact_lane.hpp"
#include "polyhit/triangle/exact_refine.hpp"
#include "polyhit/types.hpp"

namespace polyhit::triangle {

struct Exact {
  // Stored per triangle: the three vertices as given (the hooks below read them), the
  // rounded normal and its error terms (exact_lane::depth_terms), max |v|, the rounded
  // edges e1~, e2~ from v0, E = max(|e1~|_1, |e2~|_1) and the floor 2^-147 (E + 1).
  enum Field {
    v0x, v0y, v0z, v1x, v1y, v1z, v2x, v2y, v2z,
    nx, ny, nz, den_err, t_err, radius,
    e1x, e1y, e1z, e2x, e2y, e2z, e_sum, s_floor,
    field_count
  };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;
  // a line through a shared edge or vertex of a closed mesh is claimed exactly once
  static constexpr bool partitions_shared_edges = true;
  // The drivers order hits with order_t and finish the closest with refine (see above).
  static constexpr bool exact_order = true;

  static int pack(const std::array<Vec3, 3>& p, float* out) {
    const float values[9] = {p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z};
    for (int i = 0; i < 9; ++i) out[i] = values[i];
    exact_lane::depth_terms(values, out + nx);
    // G, widened by s12's roundings (see above); rounded up, as its terms were
    const float n1 = std::fabs(out[nx]) + std::fabs(out[ny]) + std::fabs(out[nz]);
    out[den_err] = (out[den_err] + 0x1p-22f * n1) * (1.f + 0x1p-20f);
    out[radius] = 0.f;
    for (int i = 0; i < 9; ++i) out[radius] = std::fmax(out[radius], std::fabs(values[i]));
    float l1[2] = {0.f, 0.f};
    for (int k = 0; k < 3; ++k) {
      out[e1x + k] = values[3 + k] - values[k], out[e2x + k] = values[6 + k] - values[k];
      l1[0] += std::fabs(out[e1x + k]), l1[1] += std::fabs(out[e2x + k]);
    }
    // rounded up: each sum of three is within 2u of exact, and so is the floor's; infinite
    // for a triangle beyond the range rule (see above)
    out[e_sum] = out[radius] <= 0x1p32f ? std::fmax(l1[0], l1[1]) * (1.f + 0x1p-20f) : simd::inf;
    out[s_floor] = (out[e_sum] + 1.f) * 0x1p-147f * (1.f + 0x1p-20f);
    return 0;
  }

  template <class Arch>
  struct RayData {
    using F = typename simd::lanes<Arch>::F;
    simd::RayLanes<Arch> ray;
    F s_scale;  // 2^-20 |d|_1 (inf beyond the range rule): B = s_scale M E + the triangle's floor
    F d_max;    // |d|_inf
    F o_max;    // |o|_inf
  };
  template <class Arch>
  static RayData<Arch> prepare(const simd::RayLanes<Arch>& ray, int /*ray_axis*/) {
    using F = typename simd::lanes<Arch>::F;
    const F l1 = simd::abs(ray.d[0]) + simd::abs(ray.d[1]) + simd::abs(ray.d[2]);
    using simd::max;
    const F d_max = max(simd::abs(ray.d[0]), max(simd::abs(ray.d[1]), simd::abs(ray.d[2])));
    const F o_max = max(simd::abs(ray.o[0]), max(simd::abs(ray.o[1]), simd::abs(ray.o[2])));
    // the range rule (see above): a ray beyond it gets an infinite s_scale
    const F s_scale = simd::select((l1 <= F(0x1p28f)) & (o_max <= F(0x1p32f)), l1 * F(0x1p-20f), F(simd::inf));
    return {ray, s_scale, d_max, o_max};
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int /*prim_axis*/, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    const auto& r = rd.ray;
    using simd::max, simd::min;
    hit.t = F(simd::inf), hit.U = F(0.f);

    // the edge signs in Moller-Trumbore's form (see above)
    const simd::V3<F> a0 = simd::fields3(prim, v0x) - r.o;
    const simd::V3<F> R = simd::cross(r.d, a0);
    const simd::V3<F> n = simd::fields3(prim, nx);
    const F den = simd::dot(n, r.d);
    const F s01 = simd::dot(simd::fields3(prim, e1x), R);
    const F s20 = simd::negate(simd::dot(simd::fields3(prim, e2x), R));
    const F s12 = den - s01 - s20;
    const F den_bound = rd.d_max * prim(den_err) + F(0x1p-140f);
    [[maybe_unused]] const F abs_den = simd::abs(den);

    // M, first as |o|_inf + max |v| (one add; rounding is monotone, so |A0~| is at most
    // that), and only where that leaves a lane undecided, as |A0~|_inf itself
    F m = rd.o_max + prim(radius);
    M edges_hit, edges_miss, unsure;
    // The signs relative to den~'s (with culling, negated: a front face has all three
    // negative), and one bound b for all three (see above). The lane hits where the least
    // exceeds b; it misses where the least is below -b and den's sign is certain: a hit's
    // three signs are den's. (Lanes out of range have b infinite or NaN: neither holds.)
    const auto relative = [&](F x) { return Cull ? simd::negate(x) : simd::xorsign(x, den); };
    const F least = min(min(relative(s01), relative(s20)), relative(s12));
    const auto classify = [&] {
      const F bound = rd.s_scale * m * prim(e_sum) + prim(s_floor);
      const F b = bound * F(2.5f) + den_bound;
      edges_hit = least > b;
      edges_miss = least < simd::negate(b);
      if constexpr (!Cull) edges_miss = edges_miss & (abs_den > den_bound);
      unsure = simd::and_not(valid, edges_hit | edges_miss);
    };
    const auto tighten = [&] { m = max(simd::abs(a0[0]), max(simd::abs(a0[1]), simd::abs(a0[2]))); };
    classify();
    bool tight = false;
    // (the rare paths are marked unlikely so that GCC keeps the loop's values in
    // registers and spills them only around decide_lanes' call)
    if (simd::any(unsure)) [[unlikely]] {
      tighten(), tight = true;
      classify();
    }
    M accept = valid & edges_hit;

    if (simd::any(accept)) {
      // depth: t~ = T~ / den~ and its bound (see above)
      const F T = simd::dot(n, a0);
      const auto depth = [&] { return simd::exact_depth<Arch>(T, den, m * prim(t_err) + F(0x1p-140f), den_bound, r); };
      simd::ExactDepth<Arch> z = depth();
      const auto undecided = [&] { return simd::and_not(accept, z.sure & (z.inside | z.outside)); };
      if (!tight && simd::any(undecided())) [[unlikely]] tighten(), z = depth();
      unsure = unsure | undecided();
      accept = accept & z.sure & z.inside;
      hit.t = z.t;
      hit.U = z.err;
    }
    if (simd::any(unsure)) [[unlikely]] {
      // the vertices by value: the fetch's address would otherwise escape, and the loop
      // would keep it in memory
      simd::LaneArray<Arch> v[9];
      for (int f = 0; f < 9; ++f) v[f] = simd::LaneArray<Arch>(prim(f));
      const simd::LaneAnswers<Arch> d = decide_lanes<Cull, Arch>(unsure, r, v, {accept, hit.t, hit.U});
      accept = d.accept, hit.t = d.t, hit.U = d.err;
    }
    hit.V = F(0.f);
    hit.den = F(1.f);
    return accept;
  }

  // Lane by lane, for the lanes in `which`: exact_lane::decide. Rare on any but
  // adversarial rays, and kept out of the loop it would otherwise be flattened into.
  template <bool Cull, class Arch>
  [[gnu::noinline]] static simd::LaneAnswers<Arch> decide_lanes(typename simd::lanes<Arch>::M which,
                                                                 const simd::RayLanes<Arch>& r,
                                                                 const simd::LaneArray<Arch> (&v)[9],
                                                                 simd::LaneAnswers<Arch> in) {
    return simd::decide_each_lane<Arch>(which, r, in, [&](const simd::ScalarRay& ray, std::size_t j) {
      float tri[9];
      for (int f = 0; f < 9; ++f) tri[f] = v[f][j];
      return exact_lane::decide(ray, tri, Cull);
    });
  }

  // The drivers' hooks (exact_order): the sign of t_a - t_b, and the hit's output. Defined
  // in kernels/src/exact_triangle.cpp: inline, each would be one weak symbol for every
  // ISA's TU (simd/lanes.hpp).
  static int order_t(const exact_lane::Ray& ray, const simd::PrimRecord& a, const simd::PrimRecord& b);
  static void refine(const exact_lane::Ray& ray, const simd::PrimRecord& prim, float& t, float& u, float& v,
                     std::uint32_t& fan);
  // A packet's final hits at once (exact_refine.hpp; lanes with prim < 0 have none).
  template <class Arch>
  static void refine_packet(const simd::RayLanes<Arch>& rays, typename simd::lanes<Arch>::I prim, const float* head,
                            std::size_t head_floats, std::size_t stride, typename simd::lanes<Arch>::F& t,
                            typename simd::lanes<Arch>::F& u, typename simd::lanes<Arch>::F& v) {
    triangle::refine_packet<Arch>(rays, prim, head, head_floats, stride, t, u, v);
  }
};

}  // namespace polyhit::triangle
