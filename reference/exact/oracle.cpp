#include "oracle.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <sstream>

namespace polyhit::exact {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using V3 = K::Vector_3;

V3 vec(const Vec3& v) { return V3(double(v.x), double(v.y), double(v.z)); }  // floats are exact doubles

// Correct rounding of an exact value to float (see the header).
float to_float(const FT& x) {
  std::pair<double, double> iv = CGAL::to_interval(x);
  if (float(iv.first) != float(iv.second)) {
    x.exact();
    iv = CGAL::to_interval(x);
  }
  const float lo = float(iv.first), hi = float(iv.second);
  if (lo == hi) return lo;
  // the exact value lies between two adjacent floats' rounding ranges: compare with their midpoint
  const float a = float(iv.first), b = std::nextafter(a, std::numeric_limits<float>::infinity());
  const double mid = (double(a) + double(b)) / 2;  // exact in double
  const auto c = CGAL::compare(x, FT(mid));
  if (c == CGAL::SMALLER) return a;
  if (c == CGAL::LARGER) return b;
  return (std::bit_cast<std::uint32_t>(a) & 1u) ? b : a;  // ties to even
}

bool finite(float x) { return std::isfinite(x); }

bool ray_valid(const Ray& r) {
  return finite(r.o.x) && finite(r.o.y) && finite(r.o.z) && finite(r.d.x) && finite(r.d.y) && finite(r.d.z) &&
         (r.d.x != 0 || r.d.y != 0 || r.d.z != 0) && !std::isnan(r.tnear) && !std::isnan(r.tfar) &&
         r.tnear <= r.tfar;
}

// t within [tnear, tfar], exactly; infinite ends are open.
bool in_range(const FT& t, const Ray& r, bool& at_end) {
  at_end = false;
  if (std::isfinite(r.tnear)) {
    const auto c = CGAL::compare(t, FT(double(r.tnear)));
    if (c == CGAL::SMALLER) return false;
    at_end = at_end || c == CGAL::EQUAL;
  } else if (r.tnear > 0) {
    return false;
  }
  if (std::isfinite(r.tfar)) {
    const auto c = CGAL::compare(t, FT(double(r.tfar)));
    if (c == CGAL::LARGER) return false;
    at_end = at_end || c == CGAL::EQUAL;
  } else if (r.tfar < 0) {
    return false;
  }
  return true;
}

struct Candidate {
  Hit hit;
  FT t;
};

RayResult finish(std::vector<Candidate>& c) {
  std::sort(c.begin(), c.end(), [](const Candidate& a, const Candidate& b) {
    const auto cmp = CGAL::compare(a.t, b.t);
    return cmp == CGAL::SMALLER || (cmp == CGAL::EQUAL && a.hit.prim < b.hit.prim);
  });
  RayResult r;
  for (const Candidate& x : c) r.hits.push_back(x.hit);
  if (!c.empty()) {
    r.closest = 0;
    const Hit& h = c[0].hit;
    r.closest_is_tie = h.where != Where::inside || h.t_at_range_end ||
                       (c.size() > 1 && CGAL::compare(c[0].t, c[1].t) == CGAL::EQUAL);
  }
  return r;
}

// sign of det(a, b, d): the orientation of the ray's line about the edge a -> b (a, b relative to o)
int side(const V3& a, const V3& b, const V3& d) { return static_cast<int>(CGAL::orientation(a, b, d)); }

}  // namespace

const char* to_string(Where w) {
  switch (w) {
    case Where::outside: return "outside";
    case Where::inside: return "inside";
    case Where::edge: return "edge";
    case Where::vertex: return "vertex";
    case Where::degenerate: return "degenerate";
  }
  return "?";
}

std::uint32_t ulp_distance(float a, float b) {
  if (a == b) return 0;
  if (!std::isfinite(a) || !std::isfinite(b)) return std::numeric_limits<std::uint32_t>::max();
  const auto key = [](float x) {
    const auto i = static_cast<std::int64_t>(std::bit_cast<std::int32_t>(x));
    return i < 0 ? -(i & 0x7fffffff) : i;
  };
  const std::int64_t d = key(a) - key(b);
  return static_cast<std::uint32_t>(std::min<std::int64_t>(d < 0 ? -d : d, std::numeric_limits<std::uint32_t>::max()));
}

RayResult trace_triangles(const std::vector<std::array<Vec3, 3>>& tris, const Ray& ray, bool cull) {
  if (!ray_valid(ray)) return RayResult{false, {}, -1, false};
  const V3 o = vec(ray.o), d = vec(ray.d);
  std::vector<Candidate> found;
  for (std::uint32_t p = 0; p < tris.size(); ++p) {
    const V3 a = vec(tris[p][0]) - o, b = vec(tris[p][1]) - o, c = vec(tris[p][2]) - o;
    // the line's orientation about each edge
    const int sab = side(a, b, d), sbc = side(b, c, d), sca = side(c, a, d);
    const int pos = (sab > 0) + (sbc > 0) + (sca > 0), neg = (sab < 0) + (sbc < 0) + (sca < 0);
    if (pos && neg) continue;  // outside
    const int zeros = 3 - pos - neg;
    if (zeros == 3) continue;  // the line lies in the plane, or the triangle is degenerate
    const V3 n = CGAL::cross_product(b - a, c - a);
    const FT nd = n * d;
    if (CGAL::is_zero(nd)) continue;  // parallel (and not in the plane): never met
    if (cull && CGAL::is_positive(nd)) continue;
    const FT t = (n * a) / nd;
    bool at_end = false;
    if (!in_range(t, ray, at_end)) continue;
    // barycentrics from the triple products: lambda_B ~ det(c, a, d), lambda_C ~ det(a, b, d)
    const FT U = CGAL::determinant(b, c, d), V = CGAL::determinant(c, a, d), W = CGAL::determinant(a, b, d);
    const FT sum = U + V + W;
    Hit h{p, zeros == 0 ? Where::inside : (zeros == 1 ? Where::edge : Where::vertex), 0, to_float(t),
          CGAL::to_double(V / sum), CGAL::to_double(W / sum), at_end, CGAL::is_negative(nd)};
    found.push_back({h, t});
  }
  return finish(found);
}

RayResult trace_polygons(const std::vector<Polygon>& polys, const Ray& ray, FillRule rule, bool cull) {
  if (!ray_valid(ray)) return RayResult{false, {}, -1, false};
  const V3 o = vec(ray.o), d = vec(ray.d);
  // a 2D frame orthogonal to d (exact, not normalised): e1 = d x axis, e2 = d x e1
  const V3 axis = std::abs(ray.d.x) <= std::abs(ray.d.y) && std::abs(ray.d.x) <= std::abs(ray.d.z)
                      ? V3(1, 0, 0)
                      : (std::abs(ray.d.y) <= std::abs(ray.d.z) ? V3(0, 1, 0) : V3(0, 0, 1));
  const V3 e1 = CGAL::cross_product(d, axis), e2 = CGAL::cross_product(d, e1);
  std::vector<Candidate> found;
  for (std::uint32_t p = 0; p < polys.size(); ++p) {
    const Polygon& poly = polys[p];
    const V3 n = vec(poly.normal);
    const FT nd = n * d;
    if (CGAL::is_zero(nd)) continue;
    if (cull && CGAL::is_positive(nd)) continue;
    const FT t = (FT(double(poly.k)) - n * o) / nd;
    bool at_end = false;
    if (!in_range(t, ray, at_end)) continue;
    // winding number of the projected polygon about the origin (Sunday's crossing rule)
    const std::size_t m = poly.vertices.size();
    std::vector<FT> x(m), y(m);
    for (std::size_t i = 0; i < m; ++i) {
      const V3 q = vec(poly.vertices[i]) - o;
      x[i] = q * e1, y[i] = q * e2;
    }
    int winding = 0;
    bool boundary = false;
    for (std::size_t i = 0; i < m && !boundary; ++i) {
      const std::size_t j = (i + 1) % m;
      const FT cross = x[i] * y[j] - y[i] * x[j];  // > 0: the origin is left of i -> j
      // the origin on the closed segment i -> j
      if (CGAL::is_zero(cross) && CGAL::compare(CGAL::min(x[i], x[j]), FT(0)) != CGAL::LARGER &&
          CGAL::compare(CGAL::max(x[i], x[j]), FT(0)) != CGAL::SMALLER &&
          CGAL::compare(CGAL::min(y[i], y[j]), FT(0)) != CGAL::LARGER &&
          CGAL::compare(CGAL::max(y[i], y[j]), FT(0)) != CGAL::SMALLER) {
        boundary = true;
        break;
      }
      if (!CGAL::is_positive(y[i])) {
        if (CGAL::is_positive(y[j]) && CGAL::is_positive(cross)) ++winding;  // upward, origin left
      } else if (!CGAL::is_positive(y[j]) && CGAL::is_negative(cross)) {
        --winding;  // downward, origin right
      }
    }
    const bool inside = rule == FillRule::nonzero ? winding != 0 : (winding % 2) != 0;
    if (!boundary && !inside) continue;
    Hit h{p, boundary ? Where::edge : Where::inside, boundary ? 0 : winding, to_float(t), 0, 0, at_end,
          CGAL::is_negative(nd)};
    found.push_back({h, t});
  }
  return finish(found);
}

std::string describe_triangle(const std::array<Vec3, 3>& tri, const Ray& ray) {
  std::ostringstream s;
  const V3 o = vec(ray.o), d = vec(ray.d);
  const V3 a = vec(tri[0]) - o, b = vec(tri[1]) - o, c = vec(tri[2]) - o;
  s << "exact: det(A,B,d) " << side(a, b, d) << ", det(B,C,d) " << side(b, c, d) << ", det(C,A,d) " << side(c, a, d);
  const V3 n = CGAL::cross_product(b - a, c - a);
  const FT nd = n * d;
  if (CGAL::is_zero(nd)) {
    s << "; parallel";
  } else {
    const FT t = (n * a) / nd;
    s << "; t = " << to_float(t) << " (" << std::hexfloat << to_float(t) << std::defaultfloat << ")";
    const FT U = CGAL::determinant(b, c, d), V = CGAL::determinant(c, a, d), W = CGAL::determinant(a, b, d);
    if (!CGAL::is_zero(U + V + W))
      s << ", u = " << CGAL::to_double(V / (U + V + W)) << ", v = " << CGAL::to_double(W / (U + V + W));
  }
  const auto r = trace_triangles({tri}, ray);
  s << "; verdict: " << (r.hits.empty() ? "miss" : to_string(r.hits[0].where));
  return s.str();
}

std::string describe_polygon(const Polygon& poly, const Ray& ray) {
  std::ostringstream s;
  const auto nz = trace_polygons({poly}, ray, FillRule::nonzero);
  const auto eo = trace_polygons({poly}, ray, FillRule::even_odd);
  s << "exact: nonzero " << (nz.hits.empty() ? "miss" : to_string(nz.hits[0].where)) << ", even-odd "
    << (eo.hits.empty() ? "miss" : to_string(eo.hits[0].where));
  if (!nz.hits.empty()) s << ", winding " << nz.hits[0].winding << ", t = " << std::hexfloat << nz.hits[0].t;
  return s.str();
}

}  // namespace polyhit::exact
