// polyhit/polygon/plane_step.hpp: the start every polygon test shares. Each one's head
// begins with n (nx, ny, nz) and the plane's point c (cx, cy, cz).
#pragma once

#include "polyhit/simd/plane.hpp"

namespace polyhit::polygon {

// The ray-plane step: narrows `valid`, sets hit.t and zero barycentrics, and fills
// n and oc = o - c for the test's body. Returns false when no lane is left.
template <bool Cull, class Arch, class Fetch>
inline bool plane_step(typename simd::lanes<Arch>::M& valid, const simd::RayLanes<Arch>& r, const Fetch& prim,
                       typename simd::lanes<Arch>::F (&n)[3], typename simd::lanes<Arch>::F (&oc)[3],
                       simd::Candidate<Arch>& hit) {
  using F = typename simd::lanes<Arch>::F;
  using I = typename simd::lanes<Arch>::I;
  for (int a = 0; a < 3; ++a) n[a] = prim(a), oc[a] = r.o[a] - prim(3 + a);
  hit.t = simd::intersect_plane<Cull, Arch>(valid, r, n, oc);
  hit.U = hit.V = F(0.f);
  hit.den = F(1.f);
  hit.fan = I(0);
  return simd::any(valid);
}

}  // namespace polyhit::polygon
