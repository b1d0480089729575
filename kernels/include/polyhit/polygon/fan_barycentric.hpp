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
#include "polyhit/simd/triple.hpp"

namespace polyhit::polygon {

struct FanBarycentric : simd::PlainRay {
  enum Head { nx, ny, nz, cx, cy, cz, head_count };
  // vertex i - c, and 1 / D(V_0 V_i V_{i+1}) for the fan triangle i-1 (0 where degenerate)
  enum Slot { vx, vy, vz, inv_area, slot_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = true;

  static int pack(const Geometry& g, float* head, float* slots) {
    const float h[head_count] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2]};
    for (int f = 0; f < head_count; ++f) head[f] = h[f];
    const std::size_t n = g.vertices.size();
    const Vec3 a = relative(g.vertices[0], g);
    for (std::size_t i = 0; i <= n; ++i) {
      const Vec3 b = relative(g.vertices[i % n], g);
      const Vec3 c = relative(g.vertices[(i + 1) % n], g);
      const float e1[3] = {b.x - a.x, b.y - a.y, b.z - a.z}, e2[3] = {c.x - a.x, c.y - a.y, c.z - a.z};
      const float area = g.normal[0] * (e1[1] * e2[2] - e1[2] * e2[1]) + g.normal[1] * (e1[2] * e2[0] - e1[0] * e2[2]) +
                         g.normal[2] * (e1[0] * e2[1] - e1[1] * e2[0]);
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
    F n[3], oc[3];
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    const F t = hit.t;

    const F p[3] = {oc[0] + t * r.d[0], oc[1] + t * r.d[1], oc[2] + t * r.d[2]};  // relative to c
    const F a[3] = {prim.slot(0, vx) - p[0], prim.slot(0, vy) - p[1], prim.slot(0, vz) - p[2]};
    F b[3] = {prim.slot(1, vx) - p[0], prim.slot(1, vy) - p[1], prim.slot(1, vz) - p[2]};
    F area_ab = simd::triple<Arch>(n, a, b);  // n.((A-P) x (B-P)), 2 D(ABP) up to |n|
    M found = M(false);
    for (int f = 0; f + 2 <= prim.max_count(); ++f) {
      const F c[3] = {prim.slot(f + 2, vx) - p[0], prim.slot(f + 2, vy) - p[1], prim.slot(f + 2, vz) - p[2]};
      const F area_bc = simd::triple<Arch>(n, b, c);
      const F area_ca = simd::triple<Arch>(n, c, a);
      const F inv = prim.slot(f + 1, inv_area);
      const F l1 = area_bc * inv, l2 = area_ca * inv, l3 = area_ab * inv;
      // the sum is 1 in real arithmetic; >= 0.5 rejects a far hit point that absorbed the
      // vertices (every area rounds to 0), <= 2 rejects inf/NaN (see triangle/barycentric.hpp)
      const F sum = l1 + l2 + l3;
      const M here = prim.live(f + 2) & !found & (l1 >= zero) & (l2 >= zero) & (l3 >= zero) & (sum >= F(0.5f)) &
                     (sum <= F(2.f));
      hit.U = simd::select(here, l2, hit.U);
      hit.V = simd::select(here, l3, hit.V);
      hit.fan = simd::select_int(here, I(f), hit.fan);
      found = found | here;
      // the next fan triangle's D(A, B', P) is this one's -D(A, P, C) = D(C, A, P) negated: exact
      area_ab = simd::negate(area_ca);
      b[0] = c[0], b[1] = c[1], b[2] = c[2];
    }
    return valid & found;
  }
};

}  // namespace polyhit::polygon
