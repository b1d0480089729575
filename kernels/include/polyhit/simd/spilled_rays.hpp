// polyhit/simd/spilled_rays.hpp: a packet's rays spilled from the lanes, one ScalarRay
// per lane, for the rare lanes that leave SIMD (exact fallbacks, exact ordering, refinement).
#pragma once

#include <cstddef>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/scalar_ray.hpp"

namespace polyhit::simd {

template <class Arch>
struct SpilledRays {
  static constexpr std::size_t W = lanes<Arch>::width;
  ScalarRay ray[W];

  explicit SpilledRays(const RayLanes<Arch>& r) {
    LaneArray<Arch> o[3], d[3];
    for (int k = 0; k < 3; ++k) o[k] = LaneArray<Arch>(r.o[k]), d[k] = LaneArray<Arch>(r.d[k]);
    const LaneArray<Arch> tnear(r.tnear), tfar(r.tfar);
    for (std::size_t j = 0; j < W; ++j)
      ray[j] = {{o[0][j], o[1][j], o[2][j]}, {d[0][j], d[1][j], d[2][j]}, tnear[j], tfar[j]};
  }
  const ScalarRay& operator[](std::size_t j) const { return ray[j]; }
};

}  // namespace polyhit::simd
