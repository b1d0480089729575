// support/grazing.hpp: rays that graze a triangle, for the tests of what a hit's t does
// at grazing incidence (triangle_cases_test's GrazingDepth, models_test's near-grazing
// band), with the double-precision vectors they need.
#pragma once

#include <array>
#include <cmath>

#include "polyhit/types.hpp"

namespace polyhit::testing {

using D3 = std::array<double, 3>;

inline D3 sub3(D3 a, D3 b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot3(D3 a, D3 b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
inline D3 cross3(D3 a, D3 b) { return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}; }
inline D3 unit3(D3 v) {
  const double l = std::sqrt(dot3(v, v));
  return {v[0] / l, v[1] / l, v[2] / l};
}
inline D3 d3(Vec3 p) { return {p.x, p.y, p.z}; }

struct GrazingRay {
  Vec3 o, d;
};

// The ray at theta radians to the plane of triangle v, from its front (side = 1) or back
// (side = -1), at azimuth phi in the plane (from v1 - v0), aimed at the point
// v0 + r1 (v1 - v0) + r2 (v2 - v0) from `back` away; computed in double, rounded once.
inline GrazingRay grazing_ray(const D3 (&v)[3], double r1, double r2, double theta, double phi, double side,
                              double back) {
  const D3 e1 = sub3(v[1], v[0]), e2 = sub3(v[2], v[0]), n = unit3(cross3(e1, e2)), x = unit3(e1), y = cross3(n, x);
  double o[3], d[3];
  for (int k = 0; k < 3; ++k) {
    d[k] = std::cos(theta) * (std::cos(phi) * x[k] + std::sin(phi) * y[k]) + side * std::sin(theta) * n[k];
    o[k] = v[0][k] + r1 * e1[k] + r2 * e2[k] - back * d[k];
  }
  const auto f = [](double x) { return static_cast<float>(x); };
  return {{f(o[0]), f(o[1]), f(o[2])}, {f(d[0]), f(d[1]), f(d[2])}};
}

}  // namespace polyhit::testing
