// polyhit/simd/ray_axis.hpp: the bucket of a ray for the tests that shear into ray space.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

namespace {
// 2 * kz + (d[kz] < 0), with kz the dominant axis of d (ties go to the later axis: the
// comparisons are strict; types.hpp's dominant_axis gives ties to the earlier one).
// Rays of one bucket share the axis permutation of the shear, so a packet of them
// permutes with a uniform index instead of per-lane selects.
[[maybe_unused]] inline int ray_axis_key(float dx, float dy, float dz) {
  const float a[3] = {abs(dx), abs(dy), abs(dz)};
  const int kz = a[0] > a[1] ? (a[0] > a[2] ? 0 : 2) : (a[1] > a[2] ? 1 : 2);
  const float dk = kz == 0 ? dx : (kz == 1 ? dy : dz);
  return 2 * kz + (dk < 0.f ? 1 : 0);
}
}  // namespace

}  // namespace polyhit::simd
