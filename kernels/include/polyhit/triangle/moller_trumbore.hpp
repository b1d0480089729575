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
#include "polyhit/simd/slab.hpp"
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
    const F guard = rd.d_l1 * prim(g_guard);
    valid = valid & (abs_den > guard);
    // d . G > 0 is a front face (d . n < 0 with n = (v1-v0) x (v2-v0) = -G).
    if constexpr (Cull) valid = valid & (den > F(0.f));
    // No lane inside: skip the division (the lanes' answers are the same either way).
    if (simd::none(valid)) {
      hit = {};
      return valid;
    }

    F t = simd::xorsign(simd::dot(c, g), den) / abs_den;
    // Near-grazing band, 2^-16 to 2^-10 rad (a factor 2^6 of the guard, exact): t may err
    // by up to ~2^-6 (|t| + (|o| + R)/|d|) there, so it is held to the triangle's own box
    // (clamp_to_box). Above the band it errs by at most ~2^-12 of that, which is what
    // lets the scene models prune by depth (scene_drivers.hpp). A wider band would allow
    // a smaller margin, but more packets would enter it; this check costs the ray-packet
    // loop about 13% (README, "Depth").
    const auto band = valid & (abs_den <= guard * F(0x1p6f));
    if (simd::any(band)) [[unlikely]] {
      const HeldDepth<Arch> held = clamp_to_box<Arch>(band, r, prim, t);
      t = held.t;
      valid = valid & held.keep;
    }

    // perform depth test (the comparisons are false for NaN)
    valid = valid & (t >= r.tnear) & (t <= r.tfar);

    hit.t = t;
    hit.U = U;
    hit.V = V;
    hit.den = abs_den;
    return valid;
  }

  // For the lanes in `band`: t clamped into the depth range over which the line crosses
  // the triangle's box, and a miss where it does not cross it (so no true hit is lost).
  // The box is the reconstructed vertices' bounds (v1 = v0 - E1, v2 = v0 + E2, each within
  // an ulp of |v|) padded by 2^-20 of its largest |coordinate|, and each slab's t is
  // widened past its rounding (simd/slab.hpp). So
  // t stays within the box, as the true meeting point does: a scene model that culls a
  // block by depth culls no hit the soup would take. Only +, -, / and compares: the same
  // bits on every ISA. Rare, so kept out of the loop.
  // (by value, not by reference: an escaping t and valid would be stored to memory on
  // every iteration of the hot loop, for the rare call's sake)
  template <class Arch>
  struct HeldDepth {
    typename simd::lanes<Arch>::F t;
    typename simd::lanes<Arch>::M keep;  // false: a band lane whose line misses the box
  };
  template <class Arch, class Fetch>
  [[gnu::noinline]] static HeldDepth<Arch> clamp_to_box(typename simd::lanes<Arch>::M band,
                                                        const simd::RayLanes<Arch>& r, const Fetch& prim,
                                                        typename simd::lanes<Arch>::F t) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    const simd::V3<F> v0 = simd::fields3(prim, v0x);
    const simd::V3<F> v1 = v0 - simd::fields3(prim, e1x), v2 = v0 + simd::fields3(prim, e2x);
    const auto min3 = [](F a, F b, F c) { a = simd::select(b < a, b, a); return simd::select(c < a, c, a); };
    const auto max3 = [](F a, F b, F c) { a = simd::select(b > a, b, a); return simd::select(c > a, c, a); };
    F lo[3], hi[3], size(0.f);
    for (int a = 0; a < 3; ++a) {
      lo[a] = min3(v0[a], v1[a], v2[a]), hi[a] = max3(v0[a], v1[a], v2[a]);
      size = max3(size, simd::abs(lo[a]), simd::abs(hi[a]));
    }
    const F pad = size * F(0x1p-20f), zero(0.f);
    F enter(-simd::inf), leave(simd::inf);
    M crosses = band;
    for (int a = 0; a < 3; ++a) {
      const F l = lo[a] - pad, h = hi[a] + pad;
      // a zero component: the slab holds the whole line, or none of it
      const M sloped = r.d[a] != zero;
      crosses = crosses & (sloped | ((l <= r.o[a]) & (r.o[a] <= h)));
      const auto [near, far] = simd::widened_slab<Arch>((l - r.o[a]) / r.d[a], (h - r.o[a]) / r.d[a]);
      enter = simd::select(sloped & (near > enter), near, enter);
      leave = simd::select(sloped & (far < leave), far, leave);
    }
    crosses = crosses & (enter <= leave);
    const F held = simd::select(t < enter, enter, simd::select(t > leave, leave, t));
    const M keep = crosses | simd::mask_not(band);
    return {simd::select(crosses, held, t), keep};
  }
};

}  // namespace polyhit::triangle
