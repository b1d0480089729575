// polyhit/triangle/barycentric.hpp: the lecture's method 4. Intersect the plane n.x = k,
// then take barycentric coordinates as ratios of signed areas:
//   lambda1 = D(PBC)/D(ABC),  lambda2 = D(APC)/D(ABC),  lambda3 = D(ABP)/D(ABC),
// where D(XYZ) = n.((Y-X) x (Z-X)) / 2 is the area signed by the side of n, and
// D(ABC) = n.n / 2. The point is inside when all three are >= 0.
//
// Everything is relative to A (the plane's point): P - A = (o - A) + t d, so the areas
// keep their digits when the triangle is far from the origin.
#pragma once

#include <array>
#include <cmath>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/simd/plane.hpp"
#include "polyhit/triangle/scaled_normal.hpp"
#include "polyhit/types.hpp"

namespace polyhit::triangle {

struct Barycentric : simd::PlainRay {
  // Stored per triangle: A, B - A, C - A, n = 2^s (B-A) x (C-A) (scaled_normal.hpp: else
  // n.n leaves float for a triangle 10^10 across, or 10^-10), and 1/(n.(B-A) x (C-A)).
  enum Field { ax, ay, az, bx, by, bz, cx, cy, cz, nx, ny, nz, inv_nn, field_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;

  static int pack(const std::array<Vec3, 3>& p, float* out) {
    const simd::V3<float> a = simd::v3(p[0]), e1 = simd::v3(p[1]) - a, e2 = simd::v3(p[2]) - a;
    const auto [n, s] = scaled_normal(e1, e2);
    const float nn = simd::dot(n, n);  // 2^s times n.((B-A) x (C-A))
    const float inv = nn > 0.f ? std::ldexp(1.f / nn, s) : 0.f;
    const float values[field_count] = {p[0].x, p[0].y, p[0].z, e1[0], e1[1], e1[2], e2[0], e2[1], e2[2],
                                       n[0],   n[1],   n[2],   std::isfinite(inv) ? inv : 0.f};
    for (int i = 0; i < field_count; ++i) out[i] = values[i];
    return 0;
  }


  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    const auto& r = rd.ray;
    using V = simd::V3<F>;
    const V n = simd::fields3(prim, nx);
    const F zero(0.f);

    // intersect the plane through A
    const V oa = r.o - simd::fields3(prim, ax);
    const F t = simd::intersect_plane<Cull, Arch>(valid, r, n, oa);

    // the hit point relative to A, and each vertex relative to it
    const V p = oa + t * r.d;
    const V a{{simd::negate(p[0]), simd::negate(p[1]), simd::negate(p[2])}};
    const V b = simd::fields3(prim, bx) - p;
    const V c = simd::fields3(prim, cx) - p;

    // signed areas, each n.((Y-P) x (Z-P)), over the full triangle's n.n
    const F inv = prim(inv_nn);
    const F l1 = simd::dot(n, simd::cross(b, c)) * inv;
    const F l2 = simd::dot(n, simd::cross(c, a)) * inv;
    const F l3 = simd::dot(n, simd::cross(a, b)) * inv;
    // l1 + l2 + l3 = 1 exactly in real arithmetic. The bounds reject inf/NaN from overflow,
    // and a hit point so far out on the plane (t ~ 10^6 on a unit triangle) that B - P and
    // C - P round to -P: then every area is 0, which would pass for "inside".
    valid = valid & (l1 >= zero) & (l2 >= zero) & (l3 >= zero) & (l1 + l2 + l3 >= F(0.5f)) &
            (l1 + l2 + l3 <= F(2.f));

    hit.t = t;
    hit.U = l2;
    hit.V = l3;
    hit.den = F(1.f);
    return valid;
  }
};

}  // namespace polyhit::triangle
