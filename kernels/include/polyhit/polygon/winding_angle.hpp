// polyhit/polygon/winding_angle.hpp: the lecture's method 1. After the ray-plane step,
// sum the signed angles the edges subtend at the hit point P, in 3D:
//   theta_i = atan2(n.(a_i x a_{i+1}), |n| a_i.a_{i+1}),   a_i = V_i - P.
// The sum is 2 pi times the winding number (nonzero rule: inside when |sum| >= pi).
// It says only whether P is inside; u = v = 0.
#pragma once

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/simd/atan2.hpp"
#include "polyhit/polygon/plane_step.hpp"

namespace polyhit::polygon {

struct WindingAngle : simd::PlainRay {
  enum Head { nx, ny, nz, cx, cy, cz, nlen, head_count };
  enum Slot { vx, vy, vz, slot_count };  // vertex i - c; slot n repeats vertex 0
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;

  static int pack(const Geometry& g, float* head, float* slots) {
    const float h[head_count] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2], g.normal_length};
    for (int f = 0; f < head_count; ++f) head[f] = h[f];
    const std::size_t n = g.vertices.size();
    for (std::size_t i = 0; i <= n; ++i) {
      const Vec3 v = relative(g.vertices[i % n], g);
      slots[i * slot_count + vx] = v.x, slots[i * slot_count + vy] = v.y, slots[i * slot_count + vz] = v.z;
    }
    return 0;
  }


  // The sum of the signed angles the edges subtend at p (relative to c), in the order the
  // kernel adds them: `vertex(i, k)` is coordinate k of vertex i - c (i = count is vertex
  // 0 again), `live(i)` whether edge i exists in this lane. Public so that the sweeps can
  // measure its accumulated error against the exact winding number.
  template <class Arch, class Vertex, class Live>
  static typename simd::lanes<Arch>::F angle_sum(const typename simd::lanes<Arch>::F n[3],
                                                 typename simd::lanes<Arch>::F len,
                                                 const typename simd::lanes<Arch>::F p[3], int count,
                                                 const Vertex& vertex, const Live& live) {
    using F = typename simd::lanes<Arch>::F;
    F a[3] = {vertex(0, 0) - p[0], vertex(0, 1) - p[1], vertex(0, 2) - p[2]};
    F sum(0.f);
    for (int i = 0; i < count; ++i) {
      const F b[3] = {vertex(i + 1, 0) - p[0], vertex(i + 1, 1) - p[1], vertex(i + 1, 2) - p[2]};
      const F sine = n[0] * (a[1] * b[2] - a[2] * b[1]) + n[1] * (a[2] * b[0] - a[0] * b[2]) +
                     n[2] * (a[0] * b[1] - a[1] * b[0]);
      const F cosine = len * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
      sum = sum + simd::select(live(i), simd::atan2<Arch>(sine, cosine), F(0.f));
      a[0] = b[0], a[1] = b[1], a[2] = b[2];
    }
    return sum;
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    const auto& r = rd.ray;
    F n[3], oc[3];
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    const F t = hit.t;

    const F p[3] = {oc[0] + t * r.d[0], oc[1] + t * r.d[1], oc[2] + t * r.d[2]};  // relative to c
    const F sum = angle_sum<Arch>(
        n, prim(nlen), p, prim.max_count(), [&](int i, int k) { return prim.slot(i, vx + k); },
        [&](int i) { return prim.live(i); });
    return valid & (simd::abs(sum) >= F(3.14159265f));
  }
};

}  // namespace polyhit::polygon
