// polyhit/triangle/watertight.hpp: Woop, Benthin & Wald (2013), "Watertight Ray/Triangle
// Intersection", JCGT 2(1), with an exact tie rule for points on edges and vertices.
//
// The ray is mapped to the +z axis of a sheared space (simd/sheared_space.hpp). Every
// vertex is transformed on its own, so a vertex shared by two triangles lands on the same
// float point for both, and the
// 2D edge functions U, V, W of a shared edge are exact negatives of each other. With
// exact signs (simd/exact_edge.hpp) the inside decision is that of the exact
// arithmetic on those points: no cracks between triangles and no double hits.
//
// Packets may mix rays of any dominant axis: the sheared space permutes each lane's
// components (a packet-uniform index where the lanes agree, else a per-lane register
// permute, or selects on SSE4.2), so
// the drivers need not bucket rays by axis, and a ray's answer does not depend on its
// packet.
#pragma once

#include <array>
#include <cstddef>

#include "polyhit/simd/exact_edge.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/ray_axis.hpp"
#include "polyhit/simd/sheared_space.hpp"
#include "polyhit/types.hpp"

namespace polyhit::triangle {

struct Watertight {
  // Stored per triangle: the three vertices.
  enum Field { ax, ay, az, bx, by, bz, cx, cy, cz, field_count };
  static constexpr bool buckets_rays_by_axis = false;
  // ... but from this many primitives on, where the ISA has no lane permute (SSE4.2),
  // regrouping the rays into uniform packets (once per ray) costs less than the per-lane
  // selects (per test): README, "Performance"
  static constexpr std::size_t buckets_rays_from = 64;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;
  // a line through a shared edge or vertex of a closed mesh is claimed exactly once
  static constexpr bool partitions_shared_edges = true;

  static int pack(const std::array<Vec3, 3>& p, float* out) {
    const float values[field_count] = {p[0].x, p[0].y, p[0].z, p[1].x, p[1].y, p[1].z, p[2].x, p[2].y, p[2].z};
    for (int i = 0; i < field_count; ++i) out[i] = values[i];
    return 0;
  }

  template <class Arch>
  using RayData = simd::ShearedSpace<Arch>;

  template <class Arch>
  static RayData<Arch> prepare(const simd::RayLanes<Arch>& ray, int key) {
    return simd::ShearedSpace<Arch>::make(ray, key);
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int /*prim_axis*/, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    const auto& r = rd.ray;

    // the vertices in the ray's sheared space, and their unscaled z relative to o
    F x[3], y[3], z[3];
    for (int i = 0; i < 3; ++i) rd.field_vertex(prim, ax + 3 * i, x[i], y[i], z[i]);
    const F &Akz = z[0], &Bkz = z[1], &Ckz = z[2];

    // calculate scaled barycentric coordinates: U for edge B->C, V for C->A, W for A->B
    F U = x[2] * y[1] - y[2] * x[1];
    F V = x[0] * y[2] - y[0] * x[2];
    F W = x[1] * y[0] - y[1] * x[0];
    const F zero(0.f);
    M inside = ((U > zero) & (V > zero) & (W > zero)) | ((U < zero) & (V < zero) & (W < zero));

    // a zero edge function needs its exact sign, and maybe the tie rule; so does a NaN one
    const M needs_exact = valid & (simd::zero_or_nan(U) | simd::zero_or_nan(V) | simd::zero_or_nan(W));
    if (simd::any(needs_exact)) [[unlikely]] {
      const EdgeFunctions<Arch> e = resolve_exact<Arch>(needs_exact, {{x[0], x[1], x[2]}}, {{y[0], y[1], y[2]}},
                                                        {U, V, W, inside});
      U = e.U, V = e.V, W = e.W, inside = e.inside;
    }

    // calculate determinant; det > 0 is a front face, d.n < 0 for n = (v1-v0) x (v2-v0)
    // (README, "Semantics": Faces). det = 0
    // needs no test: t = T/0 is NaN or +-inf, which the depth test rejects.
    const F det = U + V + W;
    valid = valid & inside & (simd::abs(det) <= F(simd::max_float));
    if constexpr (Cull) valid = valid & (det > zero);
    // No lane inside: skip the depth and its division (the same answers either way).
    if (simd::none(valid)) {
      hit = {};
      return valid;
    }

    // the hit distance from the vertices' depths along the ray
    // (the depths unscaled, and 1/d_kz applied once, last: scaled first, a ray of length
    // 10^12 made T about 10^-48 on a triangle 10^-12 across, which underflowed to t = 0)
    const F T = U * Akz + V * Bkz + W * Ckz;
    const F t = (T / det) * rd.sz;
    valid = valid & (t >= r.tnear) & (t <= r.tfar);

    hit.t = t;
    hit.U = V;  // u is the weight of v1, whose opposite edge is C->A
    hit.V = W;
    hit.den = det;
    return valid;
  }

  // The edge functions and the inside mask.
  template <class Arch>
  struct EdgeFunctions {
    typename simd::lanes<Arch>::F U, V, W;
    typename simd::lanes<Arch>::M inside;
  };

  // Lane by lane: exact signs in double and the tie rule, for the lanes in `which`.
  // Rare, so kept out of the loop it would otherwise be flattened into, and given its
  // arguments by value: by reference, the loop stored x, y and the edge functions to the
  // stack on every iteration, for a call it seldom makes.
  template <class Arch>
  [[gnu::noinline]] static EdgeFunctions<Arch> resolve_exact(typename simd::lanes<Arch>::M which,
                                                             simd::V3<typename simd::lanes<Arch>::F> x,
                                                             simd::V3<typename simd::lanes<Arch>::F> y,
                                                             EdgeFunctions<Arch> e) {
    constexpr std::size_t Wd = simd::lanes<Arch>::width;
    bool lane[Wd], in[Wd];
    simd::store_mask_lanes<Arch>(lane, which);
    simd::store_mask_lanes<Arch>(in, e.inside);
    const simd::LaneArray<Arch> X[3] = {simd::LaneArray<Arch>(x[0]), simd::LaneArray<Arch>(x[1]),
                                        simd::LaneArray<Arch>(x[2])};
    const simd::LaneArray<Arch> Y[3] = {simd::LaneArray<Arch>(y[0]), simd::LaneArray<Arch>(y[1]),
                                        simd::LaneArray<Arch>(y[2])};
    simd::LaneArray<Arch> u(e.U), v(e.V), w(e.W);
    for (std::size_t i = 0; i < Wd; ++i) {
      if (!lane[i]) continue;
      const int su = simd::exact_edge_sign(X[1][i], Y[1][i], X[2][i], Y[2][i], u[i]);
      const int sv = simd::exact_edge_sign(X[2][i], Y[2][i], X[0][i], Y[0][i], v[i]);
      const int sw = simd::exact_edge_sign(X[0][i], Y[0][i], X[1][i], Y[1][i], w[i]);
      in[i] = su != 0 && su == sv && sv == sw;
    }
    return {u.get(), v.get(), w.get(), simd::load_mask_lanes<Arch>(in)};
  }
};

}  // namespace polyhit::triangle
