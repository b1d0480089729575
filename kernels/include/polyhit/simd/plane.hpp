// polyhit/simd/plane.hpp: the lecture's ray-plane step, shared by every test that
// finds the hit point first: t = (k - n.p0) / (n.d), rejecting n.d = 0.
//
// The plane is stored as n and a point c on it (k = n.c), and k - n.p0 is evaluated as
// n.(c - p0): the same value, but without the cancellation of two large products when
// the scene is far from the origin (at 10^6, k - n.p0 in float loses ~0.06 absolute).
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

// Returns t and narrows `valid` to lanes with n.d != 0 and tnear <= t <= tfar
// (false for NaN). With Cull, also to front faces, n.d < 0. `oc` is o - c, which the
// caller keeps: the hit point relative to c is then oc + t d.
template <bool Cull, class Arch>
inline typename lanes<Arch>::F intersect_plane(typename lanes<Arch>::M& valid, const RayLanes<Arch>& r,
                                               const V3<typename lanes<Arch>::F>& n,
                                               const V3<typename lanes<Arch>::F>& oc) {
  using F = typename lanes<Arch>::F;
  const F nd = dot(n, r.d);
  const F t = dot(n, oc) / simd::negate(nd);
  valid = valid & (nd != F(0.f)) & (t >= r.tnear) & (t <= r.tfar);
  if constexpr (Cull) valid = valid & (nd < F(0.f));
  return t;
}

}  // namespace polyhit::simd
