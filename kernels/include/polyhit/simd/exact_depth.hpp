// polyhit/simd/exact_depth.hpp: the float filter's depth test of the exact tests
// (triangle/exact.hpp, polygon/exact.hpp): t = T / den against tnear and tfar, from
// float T~ and den~ within T_bound and den_bound of the exact values.
//
// t~ = T~ / |den~| (with den's sign) is within 2 (T_bound + |t~| den_bound) / |den~| +
// 2^-23 |t~| of t when 2 den_bound < |den~|; a 2.02 and doubling the last term cover the
// roundings of the bound and of the comparisons t~ +- err against tnear, tfar and other
// hits. An infinite or NaN term fails every comparison, so the lane is not sure.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
struct ExactDepth {
  typename lanes<Arch>::F t, err;  // t~, and the bound on |t~ - t|
  typename lanes<Arch>::F inv;     // 1 / |den~|
  typename lanes<Arch>::M sure;    // den's sign is den~'s, and the bound holds
  typename lanes<Arch>::M inside;  // certainly tnear <= t <= tfar (with sure)
  typename lanes<Arch>::M outside; // certainly not (with sure)
};

template <class Arch>
ExactDepth<Arch> exact_depth(typename lanes<Arch>::F T, typename lanes<Arch>::F den, typename lanes<Arch>::F T_bound,
                             typename lanes<Arch>::F den_bound, const RayLanes<Arch>& r) {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  const F aden = abs(den);
  const F inv = F(1.f) / aden;
  const F t = xorsign(T, den) * inv;
  const F at = abs(t);
  const F err = (T_bound + at * den_bound) * inv * F(2.02f) + at * F(0x1p-21f);
  const M sure = den_bound * F(2.f) < aden;
  const M inside = (t - err >= r.tnear) & (t + err <= r.tfar);
  const M outside = (t + err < r.tnear) | (t - err > r.tfar);
  return {t, err, inv, sure, inside, outside};
}

}  // namespace polyhit::simd
