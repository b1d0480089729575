// polyhit/polygon/exact.hpp: PolygonTest::exact, the decisions of real arithmetic.
//
// Definition. o, d, tnear, tfar, the vertices and the soup's plane n.(x - c) = 0 (its
// float n and c) are taken as exact real numbers. The ray hits when the winding number of
// the polygon's boundary about the ray's line is nonzero (Fill::nonzero, the default) or
// odd (Fill::even_odd), d.n != 0, and tnear <= t <= tfar for t = n.(c - o) / (n.d), the
// exact t at the soup's plane. With culling, only d.n < 0 (a front face) is kept.
//
// The winding number is that of the boundary projected along d. Edge a -> b is seen
// through the same signs det(a - o, b - o, d) as the triangle test (triangle/exact.hpp),
// and points on the boundary are decided by its tie rule, the one translation of the line
// o -> o + e1 w1 + e2 w2 (0 < e2 << e1 -> 0; w1, w2 the unit vectors of axes k+1, k+2, k
// the first axis of largest |d_k|). So a polygon and the fan of triangles from its vertex
// 0 claim the same lines, and a line crossing a closed mesh of polygons at a shared edge
// or vertex is claimed by exactly one.
//
// Output: t correctly rounded; fan, the first fan triangle (v0, v[fan+1], v[fan+2]) the
// perturbed line crosses, and there u and v, the barycentrics of v[fan+1] and v[fan+2]
// as the triangle test reports them, correctly rounded. Closest hit: the smallest exact
// t; equal exact t goes to the lower prim index.
//
// How. Rays are bucketed by the dominant axis k of d and its sign s. With A = v - o
// rounded, each vertex projects along d to
//   X = A_{k+1} |d_k| - A_k s d_{k+1},   Y = A_{k+2} |d_k| - A_k s d_{k+2},
// which is |d_k| times its position in the plane x_k = 0 (so the origin is the line).
// The winding number counts, with Sunday's rule, the edges that cross the half-line
// Y = 0 < X: upward (Y_a <= 0 < Y_b) when D = X_a Y_b - Y_a X_b > 0, downward when D < 0.
// Where every Y and every straddling edge's D is certainly nonzero, the line misses the
// boundary, and the count is the winding number whatever the tie rule or the projection
// axis (the tie rule's k may differ from the bucket's on ties of |d|). Otherwise the lane
// goes to exact_lane::decide.
//
// The filter's bounds, with M >= every |A~| (first |o|_inf + max |v|, then the largest
// itself), a = |d_k| = |d|_inf, m = M a + 2^-119 and u = 2^-24:
//   |A~ - A| <= u |A|; X~ adds three roundings, so |X~ - X| <= (4u + O(u^2)) M 2a <= 2^-21 m,
//   and |X~| <= 2.01 m (the same for Y);
//   |D~ - D| <= 2 (2.01 m 2^-21 m + 2.01 m 2^-21 m) + 3u 8.1 m^2 <= 11.1 2^-21 m^2 < 2^-17 m^2,
// plus 2^-140 for underflow (the 2^-119 in m covers it in X and Y). A lane is certified
// only where 2^-17 m^2 <= 2^100, so no product overflows. The depth test is
// simd/exact_depth.hpp's, with T~ = n.(c - o)~ within 4.01u |n|_1 M0 <= 2^-21 |n|_1 M0
// (M0 = |o|_inf + max |v| bounds |c - o|, c being a mean of the vertices) and den~ = n.d
// within 3u |n|_1 a <= 2^-22 |n|_1 a, plus 2^-140 each. Before the depth, a lane whose line
// certainly passes outside a ball about c holding every vertex is a miss.
//
// Convex polygons first take a cheaper test, which decides most lanes before the winding
// loop. Let the polygon's 2D projection a (drop the dominant axis of n) be strictly convex
// and turning once, exactly (exact_lane::convex_lines, at pack time). The line meets the
// plane at P (t exact), and seen along d each vertex v sits at its projection v' onto the
// plane along d, |v' - v| <= |n.(v - c)| |d| / |n.d| <= rho. A convex polygon's winding
// number does not change while no edge passes P, so with dist_i the signed distance of
// P from edge i's line (positive inside a):
//   every dist_i > rho: |winding| = 1, a hit under both fill rules;
//   some dist_i < -rho: P is outside conv(a) grown by rho, which holds conv(a'): a miss.
// The float test evaluates s_i = l_i.(P~ - c) - w_i with the stored lines (within 2^-23 of
// the exact unit normals and offsets, relative to c) at P~ = t~ d - (c - o)~, whose
// coordinates are within err a + 2^-23 (|P~| + m) of P's (err: the depth's bound on t). So
// |s_i - dist_i| <= 2 err a + 2^-21 m + 2^-20 |P~|_1 + slack, slack = 2^-21 max |v - c|_1
// covering the lines and s's three roundings, and rho <= lift a / |den~| with lift = 3.6
// max |n.(v - c)| (|d| <= sqrt 3 a, |n.d| >= |den~| / 2 when the depth is sure). A lane
// whose min_i s_i is beyond that bound either way is decided; the others take the loop.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include "polyhit/polygon/exact_lane.hpp"
#include "polyhit/polygon/exact_refine.hpp"
#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/exact_depth.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/prim_record.hpp"
#include "polyhit/simd/lane_decisions.hpp"

namespace polyhit::polygon {

template <bool EvenOdd>
struct ExactRule {
  // radius: max |v|; n1: |n|_1; ball: r^2 for a ball about c that holds every vertex;
  // plane_axis: the axis the 2D projection drops; lift, slack: the convex test's bounds
  enum Head { nx, ny, nz, cx, cy, cz, radius, n1, ball, plane_axis, lift, slack, head_count };
  // vertex i, and edge i's line (convex polygons); slot n repeats slot 0
  enum Slot { vx, vy, vz, lx, ly, lw, slot_count };
  static constexpr bool buckets_rays_by_axis = true;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = true;
  // a line through a shared edge or vertex of a closed mesh is claimed exactly once
  static constexpr bool partitions_shared_edges = true;
  // The drivers order hits with order_t and finish the closest with refine (see above).
  static constexpr bool exact_order = true;

  static int pack(const Geometry& g, float* head, float* slots) {
    float r = 0.f;
    const std::size_t n = g.vertices.size();
    for (std::size_t i = 0; i <= n; ++i) {
      const Vec3& v = g.vertices[i % n];
      slots[i * slot_count + vx] = v.x, slots[i * slot_count + vy] = v.y, slots[i * slot_count + vz] = v.z;
      r = std::fmax(r, std::fmax(std::fabs(v.x), std::fmax(std::fabs(v.y), std::fabs(v.z))));
    }
    const double l1 = std::fabs(double(g.normal[0])) + std::fabs(double(g.normal[1])) + std::fabs(double(g.normal[2]));
    double r2 = 0;
    for (const Vec3& v : g.vertices) {
      const double e[3] = {double(v.x) - g.centre[0], double(v.y) - g.centre[1], double(v.z) - g.centre[2]};
      r2 = std::fmax(r2, e[0] * e[0] + e[1] * e[1] + e[2] * e[2]);
    }
    const exact_lane::ConvexBounds convex =
        exact_lane::convex_lines(g.vertices.data(), int(n), g.normal, g.centre, g.axis, slots + lx, slot_count);
    for (int f = lx; f <= lw; ++f) slots[n * slot_count + f] = slots[f];
    // rounded up, l1 by its own roundings, r2 also by the cull's (see test)
    const float h[head_count] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2], r,
                                 static_cast<float>(l1 * (1 + 0x1p-20)), static_cast<float>(r2 * (1 + 0x1p-16)),
                                 static_cast<float>(g.axis), convex.lift, convex.slack};
    for (int f = 0; f < head_count; ++f) head[f] = h[f];
    return 0;
  }

  template <class Arch>
  struct RayData {
    using F = typename simd::lanes<Arch>::F;
    simd::RayLanes<Arch> ray;
    int k;          // the bucket's axis
    F dk, dx, dy;   // |d_k|, s d_{k+1}, s d_{k+2}
    F o_max;        // |o|_inf
    F d2;           // |d|^2
  };
  template <class Arch>
  static RayData<Arch> prepare(const simd::RayLanes<Arch>& ray, int key) {
    using F = typename simd::lanes<Arch>::F;
    const int k = key / 2;
    const auto flip = [&](F x) { return key & 1 ? simd::negate(x) : x; };
    const auto max = [](F a, F b) { return simd::select(a > b, a, b); };
    const F o_max = max(simd::abs(ray.o[0]), max(simd::abs(ray.o[1]), simd::abs(ray.o[2])));
    const F d2 = ray.d[0] * ray.d[0] + ray.d[1] * ray.d[1] + ray.d[2] * ray.d[2];
    return {ray, k, flip(ray.d[k]), flip(ray.d[(k + 1) % 3]), flip(ray.d[(k + 2) % 3]), o_max, d2};
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int /*prim_axis*/, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    using I = typename simd::lanes<Arch>::I;
    const auto& r = rd.ray;
    using simd::max, simd::min;
    hit.t = F(simd::inf), hit.U = hit.V = F(0.f), hit.den = F(1.f), hit.fan = I(0);

    // First, a line farther from c than the ball's radius misses the polygon (under the
    // tie rule too), whatever its depth: a packet whose lines all pass outside ends here,
    // before the depth's division. w = (c - o) x d has |w~ - w| <= 14u |c - o| |d|, so |w~|^2 is
    // within 2^-19 |c - o|^2 |d|^2 of the exact |w|^2 = dist^2 |d|^2; the stored r^2 has
    // 2^-16 to spare for the rest of the roundings. Infinite or NaN terms never cull.
    const simd::V3<F> oc = simd::fields3(prim, cx) - r.o;
    const simd::V3<F> w = simd::cross(oc, r.d);
    const F q = simd::dot(w, w);
    const F oo = simd::dot(oc, oc);
    const M near = simd::and_not(valid, q - oo * rd.d2 * F(0x1p-18f) > prim(ball) * rd.d2 + F(0x1p-100f));
    if (simd::none(near)) return near;

    // depth at the soup's plane
    const simd::V3<F> n = simd::fields3(prim, nx);
    const F T = simd::dot(n, oc);
    const F den = simd::dot(n, r.d);
    F m = rd.o_max + prim(radius);
    const simd::ExactDepth<Arch> z = simd::exact_depth<Arch>(T, den, prim(n1) * m * F(0x1p-21f) + F(0x1p-140f),
                                                             prim(n1) * rd.dk * F(0x1p-22f) + F(0x1p-140f), r);
    M facing = z.sure;
    if constexpr (Cull) facing = facing & (den < F(0.f));
    const M culled = Cull ? simd::and_not(z.sure, den < F(0.f)) : M(false);
    M unsure = simd::and_not(simd::and_not(near, culled), z.sure & (z.inside | z.outside));
    const M live = near & facing & z.inside;
    M accept(false);

    M open = live;  // the lanes the winding loop decides
    if (simd::any(live)) {
      // the convex test (above): P~ - c in the 2D projection, and the least s_i
      const F p[3] = {z.t * r.d[0] - oc[0], z.t * r.d[1] - oc[1], z.t * r.d[2] - oc[2]};
      const M drop0 = prim(plane_axis) == F(0.f), drop1 = prim(plane_axis) == F(1.f);
      const F px = simd::select(drop0, p[1], simd::select(drop1, p[2], p[0]));
      const F py = simd::select(drop0, p[2], simd::select(drop1, p[0], p[1]));
      F least(simd::inf);
      for (int i = 0; i < prim.max_count(); ++i)
        least = min(least, prim.slot(i, lx) * px + (prim.slot(i, ly) * py - prim.slot(i, lw)));
      const F bound = prim(lift) * rd.dk * z.inv + F(2.02f) * z.err * rd.dk +
                      (simd::abs(px) + simd::abs(py)) * F(0x1p-20f) + m * F(0x1p-21f) + prim(slack) + F(0x1p-126f);
      const M inside = least > bound;
      accept = live & inside;
      open = simd::and_not(live, inside | (least < simd::negate(bound)));
      hit.t = z.t;
      hit.U = z.err;
    }
    if (simd::any(open)) {
      // the winding number about the line, and the smallest |Y| and straddling |D| it read
      const int k = rd.k, kx = (k + 1) % 3, ky = (k + 2) % 3;
      const auto project = [&](int i, F& X, F& Y) {
        const F a0 = prim.slot(i, vx + k) - r.o[k];
        X = (prim.slot(i, vx + kx) - r.o[kx]) * rd.dk - a0 * rd.dx;
        Y = (prim.slot(i, vx + ky) - r.o[ky]) * rd.dk - a0 * rd.dy;
      };
      const F zero(0.f);
      F X1, Y1;
      project(0, X1, Y1);
      F min_y = simd::abs(Y1), min_d(simd::inf);
      F winding(0.f);
      M odd(false), up1 = Y1 > zero;
      // No live() masks: a lane's slots past its own n + 1 repeat vertex 0 (prepared.cpp),
      // so its dead edges are the point v0, whose |Y| is already in min_y and which
      // straddles nothing (up1 == up, X and Y being computed alike).
      for (int i = 0; i < prim.max_count(); ++i) {
        F X2, Y2;
        project(i + 1, X2, Y2);
        min_y = min(min_y, simd::abs(Y2));
        const M up = Y2 > zero;
        const M straddles = simd::mask_xor(up1, up);
        const F D = X1 * Y2 - Y1 * X2;
        min_d = simd::select(straddles, min(min_d, simd::abs(D)), min_d);
        // upward with D > 0 or downward with D < 0; D = 0 (or NaN) leaves the lane uncertified
        const M crosses = simd::and_not(straddles, simd::mask_xor(up, D > zero));
        if constexpr (EvenOdd) odd = simd::mask_xor(odd, crosses);
        else winding = winding + simd::select(crosses, simd::select(up, F(1.f), F(-1.f)), zero);
        X1 = X2, Y1 = Y2, up1 = up;
      }
      const auto certified = [&] {
        const F ma = m * rd.dk + F(0x1p-119f);
        const F bound_d = ma * ma * F(0x1p-17f) + F(0x1p-140f);
        return (min_y > ma * F(0x1p-21f)) & (min_d > bound_d) & (bound_d <= F(0x1p100f));  // false for inf
      };
      M sure = certified();
      if (simd::any(simd::and_not(open, sure))) {
        // the largest |A~| itself, which may be far below |o|_inf + max |v|
        m = zero;
        for (int i = 0; i < prim.max_count(); ++i) {
          const M lv = prim.live(i);
          for (int c = 0; c < 3; ++c) m = simd::select(lv, max(m, simd::abs(prim.slot(i, vx + c) - r.o[c])), m);
        }
        sure = certified();
      }
      unsure = unsure | simd::and_not(open, sure);
      accept = accept | (open & sure & (EvenOdd ? odd : (winding != zero)));
    }
    if (simd::any(unsure)) {
      const simd::LaneAnswers<Arch> d = decide_lanes<Cull, Arch>(unsure, r, prim, {accept, hit.t, hit.U});
      accept = d.accept, hit.t = d.t, hit.U = d.err;
    }
    return accept;
  }

  // Lane by lane, for the lanes in `which`: exact_lane::decide.
  template <bool Cull, class Arch, class Fetch>
  [[gnu::noinline]] static simd::LaneAnswers<Arch> decide_lanes(typename simd::lanes<Arch>::M which,
                                                                 const simd::RayLanes<Arch>& r, const Fetch& prim,
                                                                 simd::LaneAnswers<Arch> in) {
    constexpr std::size_t W = simd::lanes<Arch>::width;
    simd::LaneArray<Arch> plane[6];
    for (int f = 0; f < 6; ++f) plane[f] = simd::LaneArray<Arch>(prim(nx + f));
    const int slots = prim.max_count() + 1;
    std::vector<simd::LaneArray<Arch>> v(static_cast<std::size_t>(slots) * slot_count);
    for (int i = 0; i < slots; ++i)
      for (int c = 0; c < slot_count; ++c) v[std::size_t(i) * slot_count + c] = simd::LaneArray<Arch>(prim.slot(i, c));
    // each lane's vertex count: the edges live in it
    int count[W] = {};
    for (int i = 0; i < prim.max_count(); ++i) {
      bool live[W];
      simd::store_mask_lanes<Arch>(live, prim.live(i));
      for (std::size_t j = 0; j < W; ++j) count[j] += live[j];
    }
    // one lane's vertices: a buffer of this function's own (a std::vector<float> here
    // would be a template instance that names no ISA: tests/isa_symbols.cmake)
    struct Buffer {
      float* p;
      explicit Buffer(std::size_t n) : p(new float[n]) {}
      ~Buffer() { delete[] p; }
    } verts(v.size());
    return simd::decide_each_lane<Arch>(which, r, in, [&](const simd::ScalarRay& ray, std::size_t j) {
      for (std::size_t f = 0; f < v.size(); ++f) verts.p[f] = v[f][j];
      const float nc[6] = {plane[0][j], plane[1][j], plane[2][j], plane[3][j], plane[4][j], plane[5][j]};
      return exact_lane::decide(ray, {nc, nc + 3, verts.p, count[j], slot_count}, Cull, EvenOdd);
    });
  }

  // The drivers' hooks (exact_order): the sign of t_a - t_b, and the hit's output. Defined,
  // for both fill rules, in kernels/src/exact_polygon.cpp: inline, each would be one weak
  // symbol for every ISA's TU (simd/lanes.hpp).
  static int order_t(const exact_lane::Ray& ray, const simd::PrimRecord& a, const simd::PrimRecord& b);
  static void refine(const exact_lane::Ray& ray, const simd::PrimRecord& prim, float& t, float& u, float& v,
                     std::uint32_t& fan);
  // A packet's final hits at once (lanes with a null record have none): polygon/exact_refine.hpp.
  template <class Arch>
  static void refine_lanes(std::size_t n, const exact_lane::Ray* rays, const simd::PrimRecord* const* prims, float* t,
                           float* u, float* v, std::int32_t* fan) {
    polygon::refine_lanes<ExactRule, Arch>(n, rays, prims, t, u, v, fan);
  }
};

// The registry's method (nonzero); the drivers run ExactRule<true> for Fill::even_odd.
struct Exact : ExactRule<false> {
  using EvenOdd = ExactRule<true>;
};

}  // namespace polyhit::polygon
