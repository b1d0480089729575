// polyhit/simd/atan2.hpp: atan2 written once over lanes<Arch>, so that the winding-angle
// sum is bit-identical on every ISA (std::atan2 and xsimd::atan2 differ in the last bits).
// Octant reduction to a = min/max in [0, 1], then an odd degree-15 polynomial fitted
// (weighted least squares, our own fit) to atan on [0, 1]. The polynomial alone is within
// 1.5e-7 rad; the reconstruction (pi/2 - r, pi - r, rounded in float) adds up to a few
// ulps of pi, so the whole is within atan2_max_error (tests/atan2_test.cpp, every octant).
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

inline constexpr double atan2_max_error = 4e-7;  // rad, against the exact atan2 of the float inputs

template <class Arch>
inline typename lanes<Arch>::F atan2(typename lanes<Arch>::F y, typename lanes<Arch>::F x) {
  using F = typename lanes<Arch>::F;
  const F ax = abs(x), ay = abs(y);
  const auto y_major = ay > ax;
  const F mx = select(y_major, ay, ax), mn = select(y_major, ax, ay);
  // 0/0 at the origin gives 0, like std::atan2(0, 0)
  const F a = select(mx > F(0.f), mn / mx, F(0.f));
  const F s = a * a;
  F p(-0.004055917263031006f);
  p = p * s + F(0.021867699921131134f);
  p = p * s + F(-0.055918946862220764f);
  p = p * s + F(0.09642663598060608f);
  p = p * s + F(-0.13908803462982178f);
  p = p * s + F(0.19946599006652832f);
  p = p * s + F(-0.33329862356185913f);
  p = p * s + F(0.9999993443489075f);
  F r = p * a;
  r = select(y_major, F(1.57079637f) - r, r);
  r = select(x < F(0.f), F(3.14159274f) - r, r);
  return xorsign(r, y);
}

}  // namespace polyhit::simd
