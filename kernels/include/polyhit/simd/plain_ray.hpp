// polyhit/simd/plain_ray.hpp: the per-ray data of the tests that need nothing but the ray.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

// Tests derive from this when they precompute nothing per ray (watertight and winding
// precompute their shear instead).
struct PlainRay {
  template <class Arch>
  struct RayData {
    RayLanes<Arch> ray;
  };
  template <class Arch>
  static RayData<Arch> prepare(const RayLanes<Arch>& ray, int /*ray_axis*/) {
    return {ray};
  }
};

}  // namespace polyhit::simd
