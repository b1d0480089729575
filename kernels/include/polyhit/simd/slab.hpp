// polyhit/simd/slab.hpp: the t interval over which a line crosses one slab of a box,
// from its two plane crossings t0 and t1, widened by 2^-20 relatively at each end: more
// than the rounding of a crossing computed by one subtraction and one multiplication or
// division (2 ulps), so the interval holds the exact one. The box tests of the scene
// models (scene_drivers.hpp) and moller_trumbore's near-grazing clamp share it.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
struct SlabSpan {
  typename lanes<Arch>::F enter, leave;
};

// The widening of one end, t (1 - 2^-20) for t > 0 and t (1 + 2^-20) below: the smaller
// of the two products (the larger, for a leave), the same floats as a select on t's
// sign but without its compare on the way. Monotone in t, so the widened maximum of
// several entries is the maximum of the widened ones.
template <class Arch>
typename lanes<Arch>::F widened_enter(typename lanes<Arch>::F t) {
  using F = typename lanes<Arch>::F;
  return min(t * F(1.f - 0x1p-20f), t * F(1.f + 0x1p-20f));
}
template <class Arch>
typename lanes<Arch>::F widened_leave(typename lanes<Arch>::F t) {
  using F = typename lanes<Arch>::F;
  return max(t * F(1.f + 0x1p-20f), t * F(1.f - 0x1p-20f));
}

// A box's span along the line: the largest of its slabs' entries and the smallest of their
// exits, each widened once, and held to [tlo, thi] (the box is met where enter <= leave).
// The same floats as widening each slab first, the widening being monotone; a slab the
// line does not cross enters at -inf and leaves at +inf. (max and min take the second
// operand unless the first is greater (smaller), as the selects above do; the box tests'
// crossings are never NaN.)
template <class Arch>
SlabSpan<Arch> joined_span(const typename lanes<Arch>::F (&enter)[3], const typename lanes<Arch>::F (&leave)[3],
                           typename lanes<Arch>::F tlo, typename lanes<Arch>::F thi) {
  return {max(widened_enter<Arch>(max(max(enter[0], enter[1]), enter[2])), tlo),
          min(widened_leave<Arch>(min(min(leave[0], leave[1]), leave[2])), thi)};
}

template <class Arch>
SlabSpan<Arch> widened_slab(typename lanes<Arch>::F t0, typename lanes<Arch>::F t1) {
  const auto ascending = t0 < t1;
  return {widened_enter<Arch>(select(ascending, t0, t1)), widened_leave<Arch>(select(ascending, t1, t0))};
}

}  // namespace polyhit::simd
