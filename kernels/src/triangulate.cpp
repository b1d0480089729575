#include "polyhit/triangulate.hpp"
#include "polyhit/simd/vec3.hpp"

#include <cmath>

namespace polyhit {

namespace {

// 2D coordinates after dropping the dominant axis of the plane's normal, and the sign
// that makes the polygon counter-clockwise in them.
struct Projected {
  std::vector<double> x, y;
  double orientation = 1;
};

Projected project(std::span<const Vec3> p) {
  double n[3] = {0, 0, 0}, fallback[3] = {0, 0, 1};
  const std::size_t m = p.size();
  for (std::size_t i = 0; i < m; ++i) {
    const Vec3 &a = p[i], &b = p[(i + 1) % m];
    n[0] += (double(a.y) - b.y) * (double(a.z) + b.z);
    n[1] += (double(a.z) - b.z) * (double(a.x) + b.x);
    n[2] += (double(a.x) - b.x) * (double(a.y) + b.y);
  }
  // a bowtie's lobes cancel in the Newell sum: then its largest fan term gives the plane
  double largest = 0, sum = 0;
  for (std::size_t i = 1; i + 1 < m; ++i) {
    const simd::V3<double> c = simd::cross(simd::v3d(p[i]) - simd::v3d(p[0]), simd::v3d(p[i + 1]) - simd::v3d(p[0]));
    const double len = std::sqrt(simd::dot(c, c));
    sum += len;
    if (len > largest) largest = len, fallback[0] = c[0], fallback[1] = c[1], fallback[2] = c[2];
  }
  if (std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]) < 1e-3 * sum)
    for (int a = 0; a < 3; ++a) n[a] = fallback[a];
  const int axis = dominant_axis(float(n[0]), float(n[1]), float(n[2]));
  Projected out;
  out.orientation = n[axis] >= 0 ? 1 : -1;
  for (const Vec3& v : p) out.x.push_back(component(v, (axis + 1) % 3)), out.y.push_back(component(v, (axis + 2) % 3));
  return out;
}

// Twice the signed area of (a, b, c), times the orientation: > 0 for a left turn.
double turn(const Projected& P, std::size_t a, std::size_t b, std::size_t c) {
  return P.orientation * ((P.x[b] - P.x[a]) * (P.y[c] - P.y[a]) - (P.y[b] - P.y[a]) * (P.x[c] - P.x[a]));
}

bool simple(const Projected& P) {
  const std::size_t m = P.x.size();
  const auto cross = [&](std::size_t i, std::size_t j, std::size_t k, std::size_t l) {
    const double d1 = turn(P, i, j, k), d2 = turn(P, i, j, l), d3 = turn(P, k, l, i), d4 = turn(P, k, l, j);
    return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0)) && d1 != 0 && d2 != 0 && d3 != 0 && d4 != 0;
  };
  for (std::size_t i = 0; i < m; ++i)
    for (std::size_t k = i + 2; k < m; ++k) {
      if (i == 0 && k == m - 1) continue;  // adjacent through the closing edge
      if (cross(i, (i + 1) % m, k, (k + 1) % m)) return false;
    }
  return true;
}

}  // namespace

bool is_simple(std::span<const Vec3> polygon) { return polygon.size() >= 3 && simple(project(polygon)); }

std::vector<std::array<std::uint32_t, 3>> triangulate(std::span<const Vec3> polygon) {
  const std::size_t m = polygon.size();
  if (m < 3) return {};
  const Projected P = project(polygon);
  if (!simple(P)) return {};
  std::vector<std::array<std::uint32_t, 3>> out;
  bool convex = true;
  for (std::size_t i = 0; i < m && convex; ++i) convex = turn(P, i, (i + 1) % m, (i + 2) % m) >= 0;
  if (convex) {
    for (std::uint32_t k = 1; k + 1 < m; ++k) out.push_back({0, k, k + 1});
    return out;
  }
  std::vector<std::uint32_t> left(m);
  for (std::uint32_t i = 0; i < m; ++i) left[i] = i;
  while (left.size() > 3) {
    bool clipped = false;
    for (std::size_t i = 0; i < left.size() && !clipped; ++i) {
      const std::uint32_t a = left[(i + left.size() - 1) % left.size()], b = left[i], c = left[(i + 1) % left.size()];
      if (turn(P, a, b, c) <= 0) continue;  // reflex or flat corner
      bool empty = true;
      for (std::uint32_t q : left)
        if (q != a && q != b && q != c && turn(P, a, b, q) >= 0 && turn(P, b, c, q) >= 0 && turn(P, c, a, q) >= 0) {
          empty = false;
          break;
        }
      if (!empty) continue;
      out.push_back({a, b, c});
      left.erase(left.begin() + static_cast<std::ptrdiff_t>(i));
      clipped = true;
    }
    if (!clipped) return {};  // only flat or reflex corners left: degenerate
  }
  out.push_back({left[0], left[1], left[2]});
  return out;
}

}  // namespace polyhit
