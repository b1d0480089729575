// polyhit/triangle/exact_lane.hpp: the scalar, exact half of TriangleTest::exact, for the
// lanes its float filter cannot certify, and for the final hit's t, u and v. Defined in
// kernels/src/exact_triangle.cpp (a double filter with Shewchuk's bound, then GMP), in a
// translation unit without ISA flags, so every ISA's kernel gets the same answers.
//
// The definition these functions decide, and its tie rule, are in triangle/exact.hpp.
#pragma once

#include <cstdint>

#include "polyhit/simd/scalar_ray.hpp"

namespace polyhit::triangle::exact_lane {

// One ray, as floats taken exactly (tnear and tfar already clamped to finite values).
using Ray = simd::ScalarRay;

// One lane's answer: hit, and for a hit a float t with |t - exact t| <= t_err.
struct Decision {
  bool hit;
  float t, t_err;
};

// What the float filter's depth test stores per triangle v[0..8]: out[0..2] = N~, the
// normal (v1 - v0) x (v2 - v0) rounded to float; out[3] = G and out[4] = H, with
//   G >= sum_i |N~_i - N_i| + 2^-22 |N~|_1,   H >= sum_i |N~_i - N_i| + 2^-21 |N~|_1.
// (Infinite where N overflows float, which sends every lane to decide.)
void depth_terms(const float* v, float* out);

// The triangle v[0..8] = (v0, v1, v2): does the ray hit it (front faces only with cull)?
Decision decide(const Ray& ray, const float* v, bool cull);

// The sign of t_a - t_b, exactly, for two triangles the ray hits (it reads the line,
// o and d, only: not tnear or tfar).
int compare_t(const Ray& ray, const float* va, const float* vb);

// The hit's t, u and v (barycentrics of v1 and v2), each correctly rounded (to nearest,
// ties to even), which is stronger than the faithful rounding the test promises and keeps
// float order consistent with exact order: t_a < t_b exactly gives float t_a <= t_b.
void refine(const Ray& ray, const float* v, float& t, float& u, float& w);

// For the fan triangles of PolygonTest::exact: +1 or -1 when the line (under the tie rule)
// crosses the triangle v[0..8], the sign its three edge signs then share; 0 when it
// misses. `exact` is set when GMP decided.
int crossing_sign(const Ray& ray, const float* v, bool& exact);

// The barycentrics of v1 and v2 of the line's crossing, correctly rounded (as refine's u
// and v); true when GMP computed them.
bool barycentrics(const Ray& ray, const float* v, float& u, float& w);

// x~ rounded to float, when that is certainly x's correct rounding: |x~ - x| <= err, and
// no midpoint between two floats lies within err of x~ (exact_refine.hpp's certificate).
bool round_certified(double x, double err, float& out);

// How often each slow level ran, over every thread since the last reset_fallbacks(), for
// both exact tests (triangles and polygons):
// lanes the float filter left undecided (decide), and of those the ones GMP decided;
// hit pairs the filter's bounds could not order (order), and of those the ones GMP
// ordered; final hits whose double refinement was not certain (refine_gmp).
struct Fallbacks {
  std::uint64_t decide = 0, decide_gmp = 0, order = 0, order_gmp = 0, refine_gmp = 0;
};
Fallbacks fallbacks();
void reset_fallbacks();

}  // namespace polyhit::triangle::exact_lane
