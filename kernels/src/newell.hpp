// newell.hpp (internal): Newell's normal of a polygon, in double.
#pragma once

#include <span>

#include "polyhit/types.hpp"

namespace polyhit::detail {

// Twice the polygon's vector area: n_x = sum (y_i - y_{i+1})(z_i + z_{i+1}), and cyclically.
inline void newell_normal(std::span<const Vec3> poly, double (&n)[3]) {
  n[0] = n[1] = n[2] = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec3& p = poly[i];
    const Vec3& q = poly[(i + 1) % poly.size()];
    n[0] += (double(p.y) - q.y) * (double(p.z) + q.z);
    n[1] += (double(p.z) - q.z) * (double(p.x) + q.x);
    n[2] += (double(p.x) - q.x) * (double(p.y) + q.y);
  }
}

}  // namespace polyhit::detail
