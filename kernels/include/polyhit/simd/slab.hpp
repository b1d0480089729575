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

template <class Arch>
SlabSpan<Arch> widened_slab(typename lanes<Arch>::F t0, typename lanes<Arch>::F t1) {
  using F = typename lanes<Arch>::F;
  const auto ascending = t0 < t1;
  const F near = select(ascending, t0, t1), far = select(ascending, t1, t0), zero(0.f);
  const F down(1.f - 0x1p-20f), up(1.f + 0x1p-20f);
  return {near * select(near > zero, down, up), far * select(far > zero, up, down)};
}

}  // namespace polyhit::simd
