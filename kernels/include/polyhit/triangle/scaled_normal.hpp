// polyhit/triangle/scaled_normal.hpp: a triangle's normal (B-A) x (C-A) for a test that
// stores it, times a power of two 2^s that brings its largest component into [1, 2).
//
// |(B-A) x (C-A)| is twice the area: the square of a triangle's size. So a triangle
// 10^-10 across has a normal near 10^-20, whose products with a ray's coordinates leave
// float (n.(o - A) underflowed, and t came out 0 for a ray 10^-11 off a sliver's plane:
// a hit far from the triangle); one 10^10 across squares it past float. The tests that
// take n use it homogeneously (t = -n.(o-A) / n.d, and ratios of n-weighted areas), so
// the scale changes none of their bits, and within [2^-100, 2^100] the float cross
// product is kept as it was. Outside, it is formed in double, where those products are
// exact, and rounded once after the scaling.
#pragma once

#include <algorithm>
#include <cmath>

#include "polyhit/simd/vec3.hpp"

namespace polyhit::triangle {

struct ScaledNormal {
  simd::V3<float> n;  // 2^s (B-A) x (C-A), rounded to float
  int s = 0;          // 0 for a zero (or non-finite) normal
};

inline ScaledNormal scaled_normal(const simd::V3<float>& e1, const simd::V3<float>& e2) {
  ScaledNormal out;
  out.n = simd::cross(e1, e2);
  const float largest = std::max({std::abs(out.n[0]), std::abs(out.n[1]), std::abs(out.n[2])});
  if (largest >= 0x1p-100f && largest <= 0x1p100f) {
    out.s = -std::ilogb(largest);
    for (int a = 0; a < 3; ++a) out.n[a] = std::ldexp(out.n[a], out.s);
    return out;
  }
  const simd::V3<double> d = simd::cross(simd::V3<double>{{e1[0], e1[1], e1[2]}}, simd::V3<double>{{e2[0], e2[1], e2[2]}});
  const double big = std::max({std::abs(d[0]), std::abs(d[1]), std::abs(d[2])});
  if (!(big > 0) || !std::isfinite(big)) return out;  // zero area: the tests miss it
  out.s = -std::ilogb(big);
  for (int a = 0; a < 3; ++a) out.n[a] = static_cast<float>(std::ldexp(d[a], out.s));
  return out;
}

}  // namespace polyhit::triangle
