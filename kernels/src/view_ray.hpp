// view_ray.hpp (internal): ray i of a RayView as one simd::ScalarRay, with tnear and tfar
// clamped to finite values as the lanes clamp them (t = +-inf can never be hit). Serves the
// per-ISA drivers' exact hooks and the all-hits collector's exact ordering alike.
#pragma once

#include <limits>

#include "polyhit/simd/scalar_ray.hpp"
#include "polyhit/types.hpp"

namespace polyhit::detail {

// (non-template helpers have internal linkage: see simd/lanes.hpp)
namespace {
inline float clamp_tnear(float t) {
  constexpr float big = std::numeric_limits<float>::max();
  return t < -big ? -big : t;
}
inline float clamp_tfar(float t) {
  constexpr float big = std::numeric_limits<float>::max();
  return t > big ? big : t;
}

inline simd::ScalarRay scalar_ray(const RayView& r, std::size_t i) {
  return {{r.org_x[i], r.org_y[i], r.org_z[i]}, {r.dir_x[i], r.dir_y[i], r.dir_z[i]}, clamp_tnear(r.tnear[i]),
          clamp_tfar(r.tfar[i])};
}
}  // namespace

}  // namespace polyhit::detail
