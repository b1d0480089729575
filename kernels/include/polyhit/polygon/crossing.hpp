// polyhit/polygon/crossing.hpp: the lecture's method 2. After the ray-plane step, drop
// the dominant axis of n and count the polygon edges that cross the +x ray from the
// projected hit point P; odd is inside (even-odd rule).
//
// Half-open rule: a vertex with y == P.y counts as below, so an edge straddles the ray
// when lo.y <= P.y < hi.y, and a vertex on the ray is counted once. Each edge is stored
// with its endpoints ordered by y (lo, hi), so both polygons that share an edge store
// and evaluate it identically; P on the edge itself (E = 0) counts as a crossing.
#pragma once

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/polygon/plane_step.hpp"

namespace polyhit::polygon {

struct Crossing : simd::PlainRay {
  enum Head { nx, ny, nz, cx, cy, cz, box, head_count = box + 4 };  // box: projected_box
  enum Slot { lo_x, lo_y, hi_y, ex, ey, slot_count };  // edge i, from vertex i to i+1, relative to c
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = true;
  static constexpr bool reports_fan = false;
  static constexpr bool even_odd_fill = true;  // inside by an odd crossing count

  static int pack(const Geometry& g, float* head, float* slots) {
    const float h[box] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2]};
    for (int f = 0; f < box; ++f) head[f] = h[f];
    projected_box(g, head + box);
    const std::size_t n = g.vertices.size();
    for (std::size_t i = 0; i <= n; ++i) {
      float ax, ay, bx, by;
      project(relative(g.vertices[i % n], g), g.axis, ax, ay);
      project(relative(g.vertices[(i + 1) % n], g), g.axis, bx, by);
      if (by < ay || (by == ay && bx < ax)) std::swap(ax, bx), std::swap(ay, by);
      float* s = slots + i * slot_count;
      s[lo_x] = ax, s[lo_y] = ay, s[hi_y] = by, s[ex] = bx - ax, s[ey] = by - ay;
    }
    return g.axis;
  }


  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int axis, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    const auto& r = rd.ray;
    simd::V3<F> n, oc;
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    F px, py;
    project_hit<Arch>(r, oc, hit.t, axis, px, py);
    if (!clip_to_box<Arch>(valid, prim, box, px, py)) return valid;

    M odd = M(false);
    for (int e = 0; e < prim.max_count(); ++e) {
      const F ly = prim.slot(e, lo_y);
      const M straddles = prim.live(e) & (ly <= py) & (py < prim.slot(e, hi_y));
      // P left of the upward edge (or on it): the crossing is at or right of P
      const F side = prim.slot(e, ex) * (py - ly) - prim.slot(e, ey) * (px - prim.slot(e, lo_x));
      odd = simd::mask_xor(odd, straddles & (side >= F(0.f)));
    }
    return valid & odd;
  }
};

}  // namespace polyhit::polygon
