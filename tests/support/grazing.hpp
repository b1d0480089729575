// support/grazing.hpp: rays that graze a triangle, for the tests of what a hit's t does
// at grazing incidence (triangle_cases_test's GrazingDepth, models_test's near-grazing
// band). Vectors in double are polyhit's own (simd/vec3.hpp).
#pragma once

#include <cmath>

#include "polyhit/simd/vec3.hpp"
#include "polyhit/types.hpp"

namespace polyhit::testing {

using D3 = simd::V3<double>;

struct GrazingRay {
  Vec3 o, d;
};

// The ray at theta radians to the plane of triangle v, from its front (side = 1) or back
// (side = -1), at azimuth phi in the plane (from v1 - v0), aimed at the point
// v0 + r1 (v1 - v0) + r2 (v2 - v0) from `back` away; computed in double, rounded once.
inline GrazingRay grazing_ray(const D3 (&v)[3], double r1, double r2, double theta, double phi, double side,
                              double back) {
  const auto unit = [](D3 a) { return (1 / std::sqrt(dot(a, a))) * a; };
  const D3 e1 = v[1] - v[0], e2 = v[2] - v[0], n = unit(cross(e1, e2)), x = unit(e1), y = cross(n, x);
  const auto f = [](double c) { return static_cast<float>(c); };
  GrazingRay r;
  float* o[3] = {&r.o.x, &r.o.y, &r.o.z};
  float* d[3] = {&r.d.x, &r.d.y, &r.d.z};
  for (int k = 0; k < 3; ++k) {
    const double dk = std::cos(theta) * (std::cos(phi) * x[k] + std::sin(phi) * y[k]) + side * std::sin(theta) * n[k];
    *d[k] = f(dk);
    *o[k] = f(v[0][k] + r1 * e1[k] + r2 * e2[k] - back * dk);
  }
  return r;
}

}  // namespace polyhit::testing
