#include "polyhit/weights.hpp"

#include <algorithm>
#include <cmath>

#include "convexity.hpp"
#include "newell.hpp"
#include "polyhit/simd/vec3.hpp"

namespace polyhit {

namespace {

// The polygon and p in an orthonormal frame of the polygon's (Newell) plane, in double.
struct Planar {
  std::vector<double> x, y;
  double px = 0, py = 0;
};

Planar to_plane(std::span<const Vec3> poly, const Vec3& p) {
  double nrm[3];
  detail::newell_normal(poly, nrm);
  const double len = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
  if (len == 0) throw Error("vertex_weights: the polygon has zero area");
  for (double& c : nrm) c /= len;
  // e1: any unit vector orthogonal to n; e2 = n x e1
  double e1[3] = {std::abs(nrm[0]) < 0.9 ? 1.0 : 0.0, std::abs(nrm[0]) < 0.9 ? 0.0 : 1.0, 0};
  const double dn = e1[0] * nrm[0] + e1[1] * nrm[1] + e1[2] * nrm[2];
  for (int c = 0; c < 3; ++c) e1[c] -= dn * nrm[c];
  const double l1 = std::sqrt(e1[0] * e1[0] + e1[1] * e1[1] + e1[2] * e1[2]);
  for (double& c : e1) c /= l1;
  const simd::V3<double> e2 = simd::cross(simd::V3<double>{{nrm[0], nrm[1], nrm[2]}}, simd::V3<double>{{e1[0], e1[1], e1[2]}});
  Planar out;
  const auto u = [&](const Vec3& v) { return v.x * e1[0] + v.y * e1[1] + double(v.z) * e1[2]; };
  const auto w = [&](const Vec3& v) { return v.x * e2[0] + v.y * e2[1] + double(v.z) * e2[2]; };
  for (const Vec3& v : poly) out.x.push_back(u(v)), out.y.push_back(w(v));
  out.px = u(p), out.py = w(p);
  return out;
}

// On the boundary both formulas divide by zero; there the weights are the linear
// interpolation along the edge (1 at a vertex). Returns true when it filled `w`.
bool boundary_weights(const Planar& q, std::vector<double>& w) {
  const std::size_t n = q.x.size();
  double scale = 0;
  for (std::size_t i = 0; i < n; ++i) scale = std::max({scale, std::abs(q.x[i] - q.px), std::abs(q.y[i] - q.py)});
  const double eps = 1e-12 * scale;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double ax = q.x[i] - q.px, ay = q.y[i] - q.py, bx = q.x[j] - q.px, by = q.y[j] - q.py;
    if (std::hypot(ax, ay) <= eps) {
      w.assign(n, 0.0), w[i] = 1.0;
      return true;
    }
    const double ex = q.x[j] - q.x[i], ey = q.y[j] - q.y[i], elen = std::hypot(ex, ey);
    const double cross = ax * by - ay * bx, dot = ax * bx + ay * by;
    if (elen > 0 && std::abs(cross) <= eps * elen && dot <= 0) {
      const double s = std::hypot(ax, ay) / elen;
      w.assign(n, 0.0), w[i] = 1 - s, w[j] = s;
      return true;
    }
  }
  return false;
}

std::vector<double> normalised(std::vector<double> w) {
  double sum = 0;
  for (double x : w) sum += x;
  for (double& x : w) x /= sum;
  return w;
}

std::vector<double> wachspress(const Planar& q) {
  std::vector<double> w;
  if (boundary_weights(q, w)) return w;
  const std::size_t n = q.x.size();
  // A(a, b, c): twice the signed area
  const auto area = [](double ax, double ay, double bx, double by, double cx, double cy) {
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  };
  w.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t h = (i + n - 1) % n, j = (i + 1) % n;
    const double corner = area(q.x[h], q.y[h], q.x[i], q.y[i], q.x[j], q.y[j]);
    const double before = area(q.px, q.py, q.x[h], q.y[h], q.x[i], q.y[i]);
    const double after = area(q.px, q.py, q.x[i], q.y[i], q.x[j], q.y[j]);
    w[i] = corner / (before * after);
  }
  return normalised(std::move(w));
}

std::vector<double> mean_value(const Planar& q) {
  std::vector<double> w;
  if (boundary_weights(q, w)) return w;
  const std::size_t n = q.x.size();
  std::vector<double> tan_half(n), dist(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    const double ax = q.x[i] - q.px, ay = q.y[i] - q.py, bx = q.x[j] - q.px, by = q.y[j] - q.py;
    const double la = std::hypot(ax, ay), lb = std::hypot(bx, by);
    dist[i] = la;
    // tan(alpha/2) = sin(alpha) / (1 + cos(alpha)), alpha the signed angle at p from v_i to v_{i+1}
    tan_half[i] = (ax * by - ay * bx) / (la * lb + ax * bx + ay * by);
  }
  w.resize(n);
  for (std::size_t i = 0; i < n; ++i) w[i] = (tan_half[(i + n - 1) % n] + tan_half[i]) / dist[i];
  return normalised(std::move(w));
}

}  // namespace

std::vector<double> wachspress_weights(std::span<const Vec3> polygon, const Vec3& p) {
  return wachspress(to_plane(polygon, p));
}

std::vector<double> mean_value_weights(std::span<const Vec3> polygon, const Vec3& p) {
  return mean_value(to_plane(polygon, p));
}

std::vector<double> vertex_weights(std::span<const Vec3> polygon, const Vec3& p) {
  if (polygon.size() < 3) throw Error("vertex_weights: a polygon needs at least 3 vertices");
  const Planar q = to_plane(polygon, p);
  return detail::is_convex_2d(q.x, q.y) ? wachspress(q) : mean_value(q);
}

}  // namespace polyhit
