// polyhit/polygon/halfspace.hpp: the lecture's method 3 on a convex polygon. After the
// ray-plane step, project onto the plane of the normal's two largest axes; P is inside
// when it is on the inner side of every edge, E_i(P) = (V_{i+1} - V_i) x (P - V_i) >= 0
// with the edges oriented counter-clockwise.
//
// The barycentric combination comes from the fan from V_0: with the diagonals
// D_i(P) = (V_i - V_0) x (P - V_0), P lies in fan triangle f = (V_0, V_{f+1}, V_{f+2}) at
// the first f with D_{f+2} < 0 (or the last one), and there
//   u = -D_{f+2} / s,  v = D_{f+1} / s,  s = E_{f+1} + D_{f+1} - D_{f+2}.
// Convex polygons only: the soup refuses others when this test is prepared.
#pragma once

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/plain_ray.hpp"
#include "polyhit/polygon/plane_step.hpp"

namespace polyhit::polygon {

struct Halfspace : simd::PlainRay {
  // v0: vertex 0 - c, projected; box: projected_box
  enum Head { nx, ny, nz, cx, cy, cz, v0x, v0y, box, head_count = box + 4 };
  // vertex i, edge i (V_{i+1} - V_i) and diagonal i (V_i - V_0); edges and diagonals
  // are negated for clockwise polygons (exact), so that inside is E >= 0 either way
  enum Slot { vx, vy, ex, ey, dx, dy, slot_count };
  static constexpr bool buckets_rays_by_axis = false;
  static constexpr bool groups_prims_by_axis = true;
  static constexpr bool reports_fan = true;
  static constexpr bool convex_only = true;  // the soup refuses others when this test is prepared

  static int pack(const Geometry& g, float* head, float* slots) {
    const std::size_t n = g.vertices.size();
    float x0, y0;
    project(relative(g.vertices[0], g), g.axis, x0, y0);
    const float h[box] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2], x0, y0};
    for (int f = 0; f < box; ++f) head[f] = h[f];
    projected_box(g, head + box);
    const float sign = g.counter_clockwise ? 1.f : -1.f;
    for (std::size_t i = 0; i <= n; ++i) {
      float ax, ay, bx, by;
      project(relative(g.vertices[i % n], g), g.axis, ax, ay);
      project(relative(g.vertices[(i + 1) % n], g), g.axis, bx, by);
      float* s = slots + i * slot_count;
      s[vx] = ax, s[vy] = ay;
      s[ex] = sign * (bx - ax), s[ey] = sign * (by - ay);
      s[dx] = sign * (ax - x0), s[dy] = sign * (ay - y0);
    }
    return g.axis;
  }


  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int axis, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    using I = typename simd::lanes<Arch>::I;
    const auto& r = rd.ray;
    const F zero(0.f);
    simd::V3<F> n, oc;
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;
    F px, py;
    project_hit<Arch>(r, oc, hit.t, axis, px, py);
    if (!clip_to_box<Arch>(valid, prim, box, px, py)) return valid;
    const F qx = px - prim(v0x), qy = py - prim(v0y);

    // edge e runs from vertex e to e+1; the fan triangle e-1 is (V_0, V_e, V_{e+1})
    M inside = valid;
    M found = M(false);
    F d_prev = zero;  // D_e
    for (int e = 0; e < prim.max_count(); ++e) {
      const M live = prim.live(e);
      const F E = prim.slot(e, ex) * (py - prim.slot(e, vy)) - prim.slot(e, ey) * (px - prim.slot(e, vx));
      inside = inside & ((E >= zero) | simd::mask_not(live));
      if (simd::none(inside)) return inside;  // convex: one edge with P outside settles it
      const F d_next = prim.slot(e + 1, dx) * qy - prim.slot(e + 1, dy) * qx;  // D_{e+1}
      if (e >= 1) {
        // fan triangle e-1 exists while e+1 < n; P is in it when D_{e+1} < 0, or when it is the last
        const M here = simd::and_not(prim.live(e + 1), found) & ((d_next < zero) | simd::mask_not(prim.live(e + 2)));
        hit.U = simd::select(here, simd::negate(d_next), hit.U);
        hit.V = simd::select(here, d_prev, hit.V);
        hit.den = simd::select(here, E + d_prev - d_next, hit.den);
        hit.fan = simd::select_int(here, I(e - 1), hit.fan);
        found = found | here;
      }
      d_prev = d_next;
    }
    return inside & (hit.den > zero) & (hit.den <= F(simd::max_float));
  }
};

}  // namespace polyhit::polygon
