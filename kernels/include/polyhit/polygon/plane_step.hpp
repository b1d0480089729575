// polyhit/polygon/plane_step.hpp: the start every polygon test shares. Each one's head
// begins with n (nx, ny, nz) and the plane's point c (cx, cy, cz).
#pragma once

#include "polyhit/simd/plane.hpp"

namespace polyhit::polygon {

// The ray-plane step: narrows `valid`, sets hit.t and zero barycentrics, and fills
// n and oc = o - c for the test's body. Returns false when no lane is left.
template <bool Cull, class Arch, class Fetch>
inline bool plane_step(typename simd::lanes<Arch>::M& valid, const simd::RayLanes<Arch>& r, const Fetch& prim,
                       simd::V3<typename simd::lanes<Arch>::F>& n, simd::V3<typename simd::lanes<Arch>::F>& oc,
                       simd::Candidate<Arch>& hit) {
  using F = typename simd::lanes<Arch>::F;
  using I = typename simd::lanes<Arch>::I;
  n = simd::fields3(prim, 0), oc = r.o - simd::fields3(prim, 3);
  hit.t = simd::intersect_plane<Cull, Arch>(valid, r, n, oc);
  hit.U = hit.V = F(0.f);
  hit.den = F(1.f);
  hit.fan = I(0);
  return simd::any(valid);
}

// The hit point o + t d relative to c, projected by dropping `axis`.
template <class Arch>
inline void project_hit(const simd::RayLanes<Arch>& r, const simd::V3<typename simd::lanes<Arch>::F>& oc,
                        typename simd::lanes<Arch>::F t, int axis, typename simd::lanes<Arch>::F& px,
                        typename simd::lanes<Arch>::F& py) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  px = oc[i] + t * r.d[i];
  py = oc[j] + t * r.d[j];
}

// Narrows `valid` to the lanes whose projected P is in the polygon's projected bounding
// box (head fields box..box+3, from projected_box), and says whether any is left. The
// box is closed, so a point it drops is outside the polygon exactly: every edge is on one
// side of it. For coherent rays that miss, this skips the edge loop.
template <class Arch, class Fetch>
inline bool clip_to_box(typename simd::lanes<Arch>::M& valid, const Fetch& prim, int box,
                        typename simd::lanes<Arch>::F px, typename simd::lanes<Arch>::F py) {
  valid = valid & (px >= prim(box)) & (py >= prim(box + 1)) & (px <= prim(box + 2)) & (py <= prim(box + 3));
  return simd::any(valid);
}

}  // namespace polyhit::polygon
