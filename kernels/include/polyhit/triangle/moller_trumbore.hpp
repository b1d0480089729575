// polyhit/triangle/moller_trumbore.hpp: Moller & Trumbore (1997), "Fast, minimum storage
// ray/triangle intersection", in the triple-product form with a precomputed normal.
//
// With E1 = v0 - v1, E2 = v2 - v0, G = E1 x E2 and C = v0 - o, R = d x C:
//   den = d . G,   U = E2 . R,   V = E1 . R,   T = C . G,
// and the hit is u = U/den, v = V/den, t = T/den. This is Cramer's rule on
// o + t d = (1-u-v) v0 + u v1 + v v2, the same system as the textbook form; only the
// grouping of the triple products differs. The lecture's ray-plane step is T/den:
// G is the plane normal (up to sign) and C . G = k - n.o.
#pragma once

#include <array>
#include <cmath>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/types.hpp"

namespace polyhit::triangle {

struct MollerTrumbore {
  // Stored per triangle: v0, E1, E2, G, and 2^-16 |G|_1 for the grazing guard.
  enum Field { v0x, v0y, v0z, e1x, e1y, e1z, e2x, e2y, e2z, gx, gy, gz, g_guard, field_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;

  // Per ray: the ray, and |d|_1 for the grazing guard.
  template <class Arch>
  struct RayData {
    simd::RayLanes<Arch> ray;
    typename simd::lanes<Arch>::F d_l1;
  };
  template <class Arch>
  static RayData<Arch> prepare(const simd::RayLanes<Arch>& ray, int /*ray_axis*/) {
    return {ray, simd::abs(ray.d[0]) + simd::abs(ray.d[1]) + simd::abs(ray.d[2])};
  }

  static int pack(const std::array<Vec3, 3>& p, float* out) {
    const simd::V3<float> v0 = simd::v3(p[0]), e1 = v0 - simd::v3(p[1]), e2 = simd::v3(p[2]) - v0;
    const simd::V3<float> g = simd::cross(e1, e2);
    float values[field_count] = {v0[0], v0[1], v0[2], e1[0], e1[1], e1[2], e2[0], e2[1], e2[2], g[0], g[1], g[2], 0.f};
    // scaling by a power of two is exact (but for subnormals, which only weaken the guard)
    values[g_guard] = 0x1p-16f * (std::fabs(g[0]) + std::fabs(g[1]) + std::fabs(g[2]));
    for (int i = 0; i < field_count; ++i) out[i] = values[i];
    return 0;
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int /*prim_axis*/, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    const auto& r = rd.ray;
    const simd::V3<F> g = simd::fields3(prim, gx);

    // calculate denominator
    const simd::V3<F> c = simd::fields3(prim, v0x) - r.o;
    const simd::V3<F> R = simd::cross(r.d, c);
    const F den = simd::dot(r.d, g);
    const F abs_den = simd::abs(den);

    // perform edge tests, with the signs folded so that inside means U, V >= 0
    const F U = simd::xorsign(simd::dot(simd::fields3(prim, e2x), R), den);
    const F V = simd::xorsign(simd::dot(simd::fields3(prim, e1x), R), den);
    // abs_den <= max_float rejects den = inf/NaN, which would make u, v NaN. den = 0 needs
    // no test of its own: it leaves only U = V = 0, and then t = T/0 is NaN or +-inf, which
    // the depth test rejects (tnear and tfar are clamped to finite values).
    valid = valid & (U >= F(0.f)) & (V >= F(0.f)) & (U + V <= abs_den) & (abs_den <= F(simd::max_float));
    // Grazing guard: below an incidence of about 2^-16 rad (|d.G| <= 2^-16 |d|_1 |G|_1)
    // U, V and den are all rounding noise, and the test would accept coplanar triangles
    // anywhere along the line, with a t that is noise too. It misses there instead, so
    // that its answers do not depend on which primitives a scene model culls.
    valid = valid & (abs_den > rd.d_l1 * prim(g_guard));
    // d . G > 0 is a front face (d . n < 0 with n = (v1-v0) x (v2-v0) = -G).
    if constexpr (Cull) valid = valid & (den > F(0.f));

    // perform depth test (the comparisons are false for NaN)
    const F T = simd::xorsign(simd::dot(c, g), den);
    const F t = T / abs_den;
    valid = valid & (t >= r.tnear) & (t <= r.tfar);

    hit.t = t;
    hit.U = U;
    hit.V = V;
    hit.den = abs_den;
    return valid;
  }
};

}  // namespace polyhit::triangle
