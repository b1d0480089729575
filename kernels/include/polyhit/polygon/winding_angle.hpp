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
  static typename simd::lanes<Arch>::F angle_sum(const simd::V3<typename simd::lanes<Arch>::F>& n,
                                                 typename simd::lanes<Arch>::F len,
                                                 const simd::V3<typename simd::lanes<Arch>::F>& p, int count,
                                                 const Vertex& vertex, const Live& live) {
    using F = typename simd::lanes<Arch>::F;
    using V = simd::V3<F>;
    const auto vertex_rel = [&](int i) { return V{{vertex(i, 0), vertex(i, 1), vertex(i, 2)}} - p; };
    V a = vertex_rel(0);
    F sum(0.f);
    for (int i = 0; i < count; ++i) {
      const V b = vertex_rel(i + 1);
      const F sine = simd::dot(n, simd::cross(a, b));
      const F cosine = len * simd::dot(a, b);
      sum = sum + simd::select(live(i), simd::atan2<Arch>(sine, cosine), F(0.f));
      a = b;
    }
    return sum;
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    const auto& r = rd.ray;
    simd::V3<F> n, oc;
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    const F t = hit.t;

    const simd::V3<F> p = oc + t * r.d;  // relative to c
    const F sum = angle_sum<Arch>(
        n, prim(nlen), p, prim.max_count(), [&](int i, int k) { return prim.slot(i, vx + k); },
        [&](int i) { return prim.live(i); });
    return valid & (simd::abs(sum) >= F(3.14159265f));
  }
};

}  // namespace polyhit::polygon
