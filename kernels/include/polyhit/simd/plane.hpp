// polyhit/simd/plane.hpp: the lecture's ray-plane step, shared by every test that
// finds the hit point first: t = (k - n.p0) / (n.d), rejecting n.d = 0.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

// Returns t and narrows `valid` to lanes with n.d != 0 and tnear <= t <= tfar
// (false for NaN). With Cull, also to front faces, n.d < 0.
template <bool Cull, class Arch>
inline typename lanes<Arch>::F intersect_plane(typename lanes<Arch>::M& valid, const RayLanes<Arch>& r,
                                               const typename lanes<Arch>::F (&n)[3], typename lanes<Arch>::F k) {
  using F = typename lanes<Arch>::F;
  const F nd = n[0] * r.d[0] + n[1] * r.d[1] + n[2] * r.d[2];
  const F t = (k - (n[0] * r.o[0] + n[1] * r.o[1] + n[2] * r.o[2])) / nd;
  valid = valid & (nd != F(0.f)) & (t >= r.tnear) & (t <= r.tfar);
  if constexpr (Cull) valid = valid & (nd < F(0.f));
  return t;
}

}  // namespace polyhit::simd
