// polyhit/simd/exact_edge.hpp: exact signs of 2D edge functions, with a symbolic tie rule.
//
// For points p1, p2 in the ray's sheared 2D space (the ray is the origin), the edge
// function E = p2.x * p1.y - p2.y * p1.x is twice the signed area of (origin, p2, p1).
// In float its sign is either right or zero: rounding is monotonic, so
// fl(a) - fl(b) never has the opposite sign of a - b (Woop et al. 2013, section 3),
// an overflow included (one product inf: the sign of the other's excess), except where
// both products overflow with one sign: inf - inf is NaN (simd::zero_or_nan). When it
// is zero or NaN we recompute in double, where both products are exact (24+24 < 53
// bits, and float's range squared is within double's) and the sign of their difference
// is therefore exact.
//
// When even the exact value is zero the origin lies on the edge's line, and a tie rule
// decides. We perturb the origin symbolically by (-eps, -delta) with 0 < delta << eps:
//   E(perturbed) = E + eps * (p1.y - p2.y) + delta * (p2.x - p1.x).
// This is a real perturbation of one point, so every edge shared by two primitives
// and every vertex shared by a fan is decided consistently: a point on a shared edge
// or vertex belongs to exactly one primitive (on the exact arithmetic of the sheared
// float coordinates).
#pragma once

#include <cstdint>

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

namespace {
// The exact sign (+1, -1; 0 only when p1 == p2) of E(p1, p2) under the tie rule,
// and its value rounded to float (0 where the exact value is 0).
[[maybe_unused]] inline int exact_edge_sign(float p1x, float p1y, float p2x, float p2y, float& value) {
  const double e = static_cast<double>(p2x) * static_cast<double>(p1y) -
                   static_cast<double>(p2y) * static_cast<double>(p1x);
  value = static_cast<float>(e);
  if (e > 0) return 1;
  if (e < 0) return -1;
  if (p1y != p2y) return p1y > p2y ? 1 : -1;
  if (p1x != p2x) return p2x > p1x ? 1 : -1;
  return 0;
}
}  // namespace

}  // namespace polyhit::simd
