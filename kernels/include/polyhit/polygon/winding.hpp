// polyhit/polygon/winding.hpp: the winding number as a signed crossing count, with no
// trigonometry, computed in the ray's sheared space (simd/sheared_space.hpp).
//
// Each vertex is translated by -o and sheared so that the ray is the +z axis; the
// query point is the 2D origin. An edge p1 -> p2 straddles the +x half-line when
// exactly one end has y > 0 (the half-open rule: y = 0 counts as below), and crosses
// it right of the origin when the origin lies left of the edge directed upward.
// Upward crossings add 1, downward ones subtract 1; inside when the sum is nonzero.
//
// E = p2.x p1.y - p2.y p1.x has an exact sign (simd/exact_edge.hpp: float, or double
// where the float is 0 or NaN), is an exact negation for the reversed edge, and sees
// shared vertices as the same float points;
// an exact zero (the origin on the edge) counts as a crossing, the symbolic shift of
// the origin to -x. So adjacent polygons sharing an edge or vertex partition the rays:
// no cracks, no double hits. The plane (polygon/geometry.hpp) gives t only.
#pragma once

#include <cstddef>

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/exact_edge.hpp"
#include "polyhit/polygon/plane_step.hpp"
#include "polyhit/simd/sheared_space.hpp"

namespace polyhit::polygon {

struct Winding {
  enum Head { nx, ny, nz, cx, cy, cz, head_count };
  enum Slot { vx, vy, vz, slot_count };  // vertex i; slot n repeats vertex 0
  static constexpr bool buckets_rays_by_axis = false;  // the sheared space permutes per lane
  static constexpr std::size_t buckets_rays_from = 64;  // (as triangle::Watertight)
  static constexpr bool groups_prims_by_axis = false;
  static constexpr bool reports_fan = false;
  // a line through a shared edge or vertex of a closed mesh is claimed exactly once
  static constexpr bool partitions_shared_edges = true;

  static int pack(const Geometry& g, float* head, float* slots) {
    const float h[head_count] = {g.normal[0], g.normal[1], g.normal[2], g.centre[0], g.centre[1], g.centre[2]};
    for (int f = 0; f < head_count; ++f) head[f] = h[f];
    const std::size_t n = g.vertices.size();
    for (std::size_t i = 0; i <= n; ++i) {
      const Vec3& v = g.vertices[i % n];
      slots[i * slot_count + vx] = v.x, slots[i * slot_count + vy] = v.y, slots[i * slot_count + vz] = v.z;
    }
    return 0;
  }

  template <class Arch>
  using RayData = simd::ShearedSpace<Arch>;
  template <class Arch>
  static RayData<Arch> prepare(const simd::RayLanes<Arch>& ray, int key) {
    return simd::ShearedSpace<Arch>::make(ray, key);
  }

  template <bool Cull, class Arch, class Fetch>
  static typename simd::lanes<Arch>::M test(typename simd::lanes<Arch>::M valid, const RayData<Arch>& rd,
                                             const Fetch& prim, int, simd::Candidate<Arch>& hit) {
    using F = typename simd::lanes<Arch>::F;
    using M = typename simd::lanes<Arch>::M;
    const auto& r = rd.ray;
    simd::V3<F> n, oc;
    if (!plane_step<Cull, Arch>(valid, r, prim, n, oc, hit)) return valid;

    const F zero(0.f), one(1.f);
    F x1, y1;
    sheared<Arch>(rd, prim, 0, x1, y1);
    F winding(0.f);
    for (int i = 0; i < prim.max_count(); ++i) {
      F x2, y2;
      sheared<Arch>(rd, prim, i + 1, x2, y2);
      const M up = y2 > zero;
      const M straddles = prim.live(i) & simd::mask_xor(y1 > zero, up);
      const F e = x2 * y1 - y2 * x1;
      // crosses right of the origin: e < 0 going up, e > 0 going down; e = 0 is a crossing
      M crosses = straddles & (simd::select(up, F(-1.f), one) * e >= zero);
      const M exact_needed = valid & straddles & simd::zero_or_nan(e);
      if (simd::any(exact_needed)) crosses = exact_crossings<Arch>(exact_needed, crosses, x1, y1, x2, y2);
      winding = winding + simd::select(crosses, simd::select(up, one, F(-1.f)), zero);
      x1 = x2, y1 = y2;
    }
    return valid & (winding != zero);
  }

  template <class Arch, class Fetch>
  static void sheared(const RayData<Arch>& rd, const Fetch& prim, int i, typename simd::lanes<Arch>::F& x,
                      typename simd::lanes<Arch>::F& y) {
    typename simd::lanes<Arch>::F z;
    rd.slot_vertex(prim, i, vx, x, y, z);
  }

  // Lane by lane, for straddling edges whose float e is 0 or NaN: the exact sign decides,
  // and an exact 0 is a crossing.
  template <class Arch>
  static typename simd::lanes<Arch>::M exact_crossings(typename simd::lanes<Arch>::M which,
                                                       typename simd::lanes<Arch>::M crosses,
                                                       typename simd::lanes<Arch>::F x1, typename simd::lanes<Arch>::F y1,
                                                       typename simd::lanes<Arch>::F x2, typename simd::lanes<Arch>::F y2) {
    constexpr std::size_t W = simd::lanes<Arch>::width;
    bool lane[W], out[W];
    simd::store_mask_lanes<Arch>(lane, which);
    simd::store_mask_lanes<Arch>(out, crosses);
    const simd::LaneArray<Arch> X1(x1), Y1(y1), X2(x2), Y2(y2);
    for (std::size_t i = 0; i < W; ++i) {
      if (!lane[i]) continue;
      float ignored;
      const int s = simd::exact_edge_sign(X1[i], Y1[i], X2[i], Y2[i], ignored);
      out[i] = Y2[i] > 0.f ? s <= 0 : s >= 0;
    }
    return simd::load_mask_lanes<Arch>(out);
  }
};

}  // namespace polyhit::polygon
