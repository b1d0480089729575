// polyhit/triangle/halfspace.hpp: the lecture's method 3. Intersect the plane n.x = k,
// drop the dominant axis of n, and test the hit point against the three 2D edge
// functions E_i(P) = (V_{i+1} - V_i) x (P - V_i). Inside is all E_i >= 0 once the edges
// are oriented counter-clockwise; the E_i, normalised by their sum, are the
// barycentric coordinates (each is twice the area of the sub-triangle opposite V_{i+2}).
// Coordinates are relative to A, as in barycentric.hpp.
#pragma once

#include <array>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/simd/plane.hpp"
#include "polyhit/triangle/scaled_normal.hpp"
#include "polyhit/types.hpp"

namespace polyhit::triangle {

struct Halfspace : simd::PlainRay {
  // Stored per triangle: A and n (the plane; scaled by a power of two, scaled_normal.hpp),
  // the projected b - a and c - a, and the
  // edges e0 = b-a, e1 = c-b, e2 = a-c (negated when the projection is clockwise).
  // The dropped axis is the primitive's key, uniform in every packet and SoA block.
  enum Field { ax, ay, az, nx, ny, nz, b0, b1, c0, c1, e00, e01, e10, e11, e20, e21, field_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = true;
  static constexpr bool reports_fan = false;

  static int pack(const std::array<Vec3, 3>& p, float* out) {
    const simd::V3<float> a = simd::v3(p[0]), e1 = simd::v3(p[1]) - a, e2 = simd::v3(p[2]) - a;
    const simd::V3<float> n = scaled_normal(e1, e2).n;  // (the plane's t needs no more)
    const int d = polyhit::dominant_axis(n[0], n[1], n[2]);
    const int i = (d + 1) % 3, j = (d + 2) % 3;  // keeps (i, j, d) right-handed
    // the projected vertices relative to A: (0, 0), b, c
    const float q[3][2] = {{0.f, 0.f}, {e1[i], e1[j]}, {e2[i], e2[j]}};
    float e[3][2];
    for (int v = 0; v < 3; ++v) e[v][0] = q[(v + 1) % 3][0] - q[v][0], e[v][1] = q[(v + 1) % 3][1] - q[v][1];
    // n[d] is the projected area's sign: orient the edges counter-clockwise (negation is exact)
    if (n[d] < 0.f)
      for (auto& ev : e) ev[0] = -ev[0], ev[1] = -ev[1];
    const float values[field_count] = {p[0].x,  p[0].y,  p[0].z,  n[0],    n[1],    n[2],
                                       e1[i],   e1[j],   e2[i],   e2[j],   e[0][0], e[0][1],
                                       e[1][0], e[1][1], e[2][0], e[2][1]};
    for (int f = 0; f < field_count; ++f) out[f] = values[f];
    return d;
  }


  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int axis, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    const auto& r = rd.ray;
    const F zero(0.f);
    const simd::V3<F> n = simd::fields3(prim, nx);
    const simd::V3<F> oa = r.o - simd::fields3(prim, ax);
    const F t = simd::intersect_plane<Cull, Arch>(valid, r, n, oa);

    // project the hit point, relative to A: only the two kept components are needed
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    const F pi = oa[i] + t * r.d[i];
    const F pj = oa[j] + t * r.d[j];

    // evaluate the edge functions (a = 0 relative to A)
    const F E0 = edge<Arch>(prim(e00), prim(e01), pi, pj);
    const F E1 = edge<Arch>(prim(e10), prim(e11), pi - prim(b0), pj - prim(b1));
    const F E2 = edge<Arch>(prim(e20), prim(e21), pi - prim(c0), pj - prim(c1));
    const F sum = E0 + E1 + E2;
    valid = valid & (E0 >= zero) & (E1 >= zero) & (E2 >= zero) & (sum > zero) & (sum <= F(simd::max_float));

    hit.t = t;
    hit.U = E2;  // weight of v1: the sub-triangle (C, A, P)
    hit.V = E0;  // weight of v2: the sub-triangle (A, B, P)
    hit.den = sum;
    return valid;
  }

  // e x q, the 2D cross product
  template <class Arch>
  static typename simd::lanes<Arch>::F edge(typename simd::lanes<Arch>::F ex, typename simd::lanes<Arch>::F ey,
                                             typename simd::lanes<Arch>::F qx, typename simd::lanes<Arch>::F qy) {
    return ex * qy - ey * qx;
  }
};

}  // namespace polyhit::triangle
