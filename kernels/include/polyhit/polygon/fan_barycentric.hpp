// polyhit/polygon/fan_barycentric.hpp: the lecture's method 4 on the fan from V_0 of a
// convex polygon. After the ray-plane step, each fan triangle (A, B, C) =
// (V_0, V_{f+1}, V_{f+2}) gives lambda_1 = D(PBC)/D(ABC), lambda_2 = D(APC)/D(ABC),
// lambda_3 = D(ABP)/D(ABC) with D(XYZ) = n.((Y-X) x (Z-X)) for the polygon's normal n;
// the first fan triangle with all three >= 0 holds P, and u = lambda_2, v = lambda_3.
// Convex polygons only: the soup refuses others when this test is prepared.
#pragma once

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/polygon/plane_step.hpp"

namespace polyhit::polygon {

struct FanBarycentric : simd::PlainRay {
  enum Head { nx, ny, nz, cx, cy, cz, head_count };
  // vertex i - c, and 1 / D(V_0 V_i V_{i+1}) for the fan triangle i-1 (0 where degenerate)
  enum Slot { vx, vy, vz, inv_area, slot_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = true;
  static constexpr bool convex_only = true;  // the soup refuses others when this test is prepared

  static int pack(const Geometry& g, float* head, float* slots) {
    const float h[head_count] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2]};
    for (int f = 0; f < head_count; ++f) head[f] = h[f];
    const std::size_t n = g.vertices.size();
    const Vec3 a = relative(g.vertices[0], g);
    for (std::size_t i = 0; i <= n; ++i) {
      const Vec3 b = relative(g.vertices[i % n], g);
      const Vec3 c = relative(g.vertices[(i + 1) % n], g);
      const simd::V3<float> n{{g.normal[0], g.normal[1], g.normal[2]}};
      const float area = simd::dot(n, simd::cross(simd::v3(b) - simd::v3(a), simd::v3(c) - simd::v3(a)));
      float* s = slots + i * slot_count;
      s[vx] = b.x, s[vy] = b.y, s[vz] = b.z;
      s[inv_area] = area != 0.f ? 1.f / area : 0.f;
    }
    return 0;
  }


  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    using I = typename simd::lanes<Arch>::I;
    const auto& r = rd.ray;
    const F zero(0.f);
    simd::V3<F> n, oc;
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    const F t = hit.t;

    using V = simd::V3<F>;
    const V p = oc + t * r.d;  // relative to c
    const V a = simd::slot3(prim, 0, vx) - p;
    V b = simd::slot3(prim, 1, vx) - p;
    F area_ab = simd::dot(n, simd::cross(a, b));  // n.((A-P) x (B-P)), 2 D(ABP) up to |n|
    M found = M(false);
    for (int f = 0; f + 2 <= prim.max_count(); ++f) {
      const V c = simd::slot3(prim, f + 2, vx) - p;
      const F area_bc = simd::dot(n, simd::cross(b, c));
      const F area_ca = simd::dot(n, simd::cross(c, a));
      const F inv = prim.slot(f + 1, inv_area);
      const F l1 = area_bc * inv, l2 = area_ca * inv, l3 = area_ab * inv;
      // the sum is 1 in real arithmetic; >= 0.5 rejects a far hit point that absorbed the
      // vertices (every area rounds to 0), <= 2 rejects inf/NaN (see triangle/barycentric.hpp)
      const F sum = l1 + l2 + l3;
      const M here = simd::and_not(prim.live(f + 2), found) & (l1 >= zero) & (l2 >= zero) & (l3 >= zero) & (sum >= F(0.5f)) &
                     (sum <= F(2.f));
      hit.U = simd::select(here, l2, hit.U);
      hit.V = simd::select(here, l3, hit.V);
      hit.fan = simd::select_int(here, I(f), hit.fan);
      found = found | here;
      // the next fan triangle's D(A, B', P) is this one's -D(A, P, C) = D(C, A, P) negated: exact
      area_ab = simd::negate(area_ca);
      b = c;
    }
    return valid & found;
  }
};

}  // namespace polyhit::polygon
