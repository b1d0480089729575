#include "oracle.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <optional>
#include <bit>
#include <cmath>
#include <limits>
#include <span>
#include <sstream>

namespace polyhit::exact {

namespace {

using K = CGAL::Exact_predicates_exact_constructions_kernel;
using FT = K::FT;
using V3 = K::Vector_3;

V3 vec(const Vec3& v) { return V3(double(v.x), double(v.y), double(v.z)); }  // floats are exact doubles

// x == 0, exactly. Not CGAL::is_zero: in CGAL 5.5 that takes Lazy_exact_nt's exact value
// every time (Algebraic_structure_traits' Is_zero, unfiltered), where CGAL::sign asks the
// interval first. It was half of the polygon fuzz's time.
bool is_zero(const FT& x) { return CGAL::sign(x) == CGAL::ZERO; }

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

// How far the ray is from the face's boundary, over the face's size, in the two frames the
// tests work in; inf when the plane is not met in range.
// - On the plane: the distance from the point where the ray meets the plane to the
//   boundary, less the blur of the face's nonplanarity. The oracle decides by the line
//   against the vertices themselves, the plane tests by the plane point against the
//   vertices dropped onto the plane; a vertex h off the plane moves between the two by
//   up to h/cos + 2h (along the ray, then along the dropped axis), cos = |n.d|/(|n||d|).
//   Vertices rounded to float are ~10^-7 of the size off the plane, which at grazing
//   incidence is no longer small.
// - In the ray's view (the sheared tests, and the oracle itself): the distance from the
//   line to the boundary across the ray, which is the plane distance shrunk by up to cos.
// A point is clear only when both are large.
double margin_of(const std::vector<Vec3>& face, const Vec3& normal, const Vec3& c, const Ray& r) {
  const double nd = double(normal.x) * r.d.x + double(normal.y) * r.d.y + double(normal.z) * r.d.z;
  if (nd == 0) return std::numeric_limits<double>::infinity();
  const double t = (double(normal.x) * (double(c.x) - r.o.x) + double(normal.y) * (double(c.y) - r.o.y) +
                    double(normal.z) * (double(c.z) - r.o.z)) / nd;
  if (!(t >= r.tnear && t <= r.tfar)) return std::numeric_limits<double>::infinity();
  const double p[3] = {r.o.x + t * r.d.x, r.o.y + t * r.d.y, r.o.z + t * r.d.z};
  const auto length = [](double x, double y, double z) { return std::sqrt(x * x + y * y + z * z); };
  // distance from the point x to the segment a-b
  const auto to_segment = [&](const double (&x)[3], const double (&a)[3], const double (&b)[3]) {
    const double e[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, q[3] = {x[0] - a[0], x[1] - a[1], x[2] - a[2]};
    const double ee = e[0] * e[0] + e[1] * e[1] + e[2] * e[2];
    const double s = ee > 0 ? std::clamp((q[0] * e[0] + q[1] * e[1] + q[2] * e[2]) / ee, 0.0, 1.0) : 0.0;
    return length(q[0] - s * e[0], q[1] - s * e[1], q[2] - s * e[2]);
  };
  // a vertex relative to the origin, with its component along d removed: the ray's view
  const double d2 = double(r.d.x) * r.d.x + double(r.d.y) * r.d.y + double(r.d.z) * r.d.z;
  const auto across = [&](const Vec3& v, double (&out)[3]) {
    const double q[3] = {double(v.x) - r.o.x, double(v.y) - r.o.y, double(v.z) - r.o.z};
    const double s = (q[0] * r.d.x + q[1] * r.d.y + q[2] * r.d.z) / d2;
    out[0] = q[0] - s * r.d.x, out[1] = q[1] - s * r.d.y, out[2] = q[2] - s * r.d.z;
  };
  const double nn = length(normal.x, normal.y, normal.z), zero[3] = {0, 0, 0};
  double best = std::numeric_limits<double>::infinity(), view = best, size = 0;
  double off = 0;  // the farthest vertex from the plane
  for (std::size_t i = 0; i < face.size(); ++i) {
    const Vec3 &a = face[i], &b = face[(i + 1) % face.size()];
    const double a3[3] = {a.x, a.y, a.z}, b3[3] = {b.x, b.y, b.z};
    best = std::min(best, to_segment(p, a3, b3));
    double av[3], bv[3];
    across(a, av), across(b, bv);
    view = std::min(view, to_segment(zero, av, bv));
    size = std::max(size, length(b3[0] - a3[0], b3[1] - a3[1], b3[2] - a3[2]));
    off = std::max(off, std::abs(normal.x * (a3[0] - c.x) + normal.y * (a3[1] - c.y) + normal.z * (a3[2] - c.z)) / nn);
  }
  const double blur = off * (nn * std::sqrt(d2) / std::abs(nd) + 2);
  return size > 0 ? std::min(std::max(0.0, best - blur), view) / size : 0.0;
}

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
    if (c.size() > 1) {
      const double a = c[0].hit.t, b = c[1].hit.t;
      r.t_gap = std::abs(b - a) / std::max({std::abs(a), std::abs(b), 1e-30});
    }
  }
  return r;
}

// sign of det(a, b, d): the orientation of the ray's line about the edge a -> b (a, b relative to o)
int side(const V3& a, const V3& b, const V3& d) { return static_cast<int>(CGAL::orientation(a, b, d)); }

// The fast paths of the oracles: the same signs from CGAL's exact (statically filtered)
// orientation predicate on double points, with no constructions. They need o + d (and,
// for polygons, o + e1) to be exact in double (checked); the polygon path gives up
// (nullopt) on any zero sign, where the exact path decides the boundary.
using EP = CGAL::Exact_predicates_inexact_constructions_kernel;
using P3 = EP::Point_3;

bool exact_sum(double a, double b, double& s) {
  s = a + b;
  return s - a == b && s - b == a;
}

P3 point(const Vec3& v) { return P3(v.x, v.y, v.z); }

// The points o and o + d of the line, when o + d is exact in double.
struct FastLine {
  bool ok = false;
  P3 o, od;
  // det(A - o, B - o, d) = orient3d(o, A, B, o + d): the sign of side(A - o, B - o, d)
  int side(const P3& A, const P3& B) const { return static_cast<int>(CGAL::orientation(o, A, B, od)); }
};

FastLine fast_line(const Ray& r) {
  FastLine f;
  const double o[3] = {r.o.x, r.o.y, r.o.z}, d[3] = {r.d.x, r.d.y, r.d.z};
  double a[3];
  for (int k = 0; k < 3; ++k)
    if (!exact_sum(o[k], d[k], a[k])) return f;
  f.o = P3(o[0], o[1], o[2]), f.od = P3(a[0], a[1], a[2]);
  f.ok = true;
  return f;
}

struct FastFrame : FastLine {
  P3 oe1;
};

FastFrame fast_frame(const Ray& r, const V3& axis) {
  FastFrame f;
  static_cast<FastLine&>(f) = fast_line(r);
  if (!f.ok) return f;
  // e1 = d x axis: with a unit axis its components are +-d components or 0, exact in double
  const double ax = CGAL::to_double(axis.x()), ay = CGAL::to_double(axis.y()), az = CGAL::to_double(axis.z());
  const double e1[3] = {r.d.y * az - r.d.z * ay, r.d.z * ax - r.d.x * az, r.d.x * ay - r.d.y * ax};
  const double o[3] = {r.o.x, r.o.y, r.o.z};
  double b[3];
  for (int k = 0; k < 3; ++k)
    if (!exact_sum(o[k], e1[k], b[k])) {
      f.ok = false;
      return f;
    }
  f.oe1 = P3(b[0], b[1], b[2]);
  return f;
}

// Winding number of the polygon about the ray's line, or nullopt where a sign is 0.
std::optional<int> fast_winding(const std::vector<Vec3>& poly, const FastFrame& f) {
  const std::size_t m = poly.size();
  std::vector<P3> v(m);
  std::vector<int> ys(m);
  for (std::size_t i = 0; i < m; ++i) {
    v[i] = point(poly[i]);
    // y_i = (v_i - o) . (d x e1) = det(v_i - o, d, e1), with e1 = d x axis
    ys[i] = static_cast<int>(CGAL::orientation(f.o, v[i], f.od, f.oe1));
    if (ys[i] == 0) return std::nullopt;
  }
  int w = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m;
    if ((ys[i] > 0) == (ys[j] > 0)) continue;  // no crossing of the line y = 0
    // the 2D cross x_i y_j - y_i x_j has the sign of det(v_i - o, v_j - o, d)
    const int c = f.side(v[i], v[j]);
    if (c == 0) return std::nullopt;
    if (ys[j] > 0 && c > 0) ++w;
    if (ys[j] < 0 && c < 0) --w;
  }
  return w;
}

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

// The exact test's tie rule, from its definition in the README: the sign of det(a, b, d)
// (a, b relative to o) with the origin moved to o + e1 w1 + e2 w2, e2 << e1 -> 0, w1 and w2
// the unit vectors of axes k+1 and k+2, k the first axis of largest |d_k|. The sign is
// affine in the origin, so its e1 and e2 terms are the changes under o -> o + w1, o + w2.
int perturbed_side(const V3& a, const V3& b, const V3& d, const Ray& ray) {
  if (const int s = side(a, b, d)) return s;
  const float dk[3] = {std::abs(ray.d.x), std::abs(ray.d.y), std::abs(ray.d.z)};
  const int k = dk[1] > dk[0] ? (dk[2] > dk[1] ? 2 : 1) : (dk[2] > dk[0] ? 2 : 0);
  const FT base = CGAL::determinant(a, b, d);
  for (const int axis : {(k + 1) % 3, (k + 2) % 3}) {
    const V3 w(axis == 0, axis == 1, axis == 2);
    // moving o by w moves a and b (relative to o) by -w
    const FT moved = CGAL::determinant(a - w, b - w, d);
    if (const int s = CGAL::sign(moved - base)) return s;
  }
  return 0;
}

RayResult trace_triangles(const std::vector<std::array<Vec3, 3>>& tris, const Ray& ray, bool cull, Ties ties) {
  if (!ray_valid(ray)) return RayResult{false, {}, -1, false};
  const V3 o = vec(ray.o), d = vec(ray.d);
  const FastLine line = fast_line(ray);
  std::vector<Candidate> found;
  double margin = std::numeric_limits<double>::infinity();
  for (std::uint32_t p = 0; p < tris.size(); ++p) {
    const auto& T = tris[p];
    {
      const Vec3 &A = T[0], &B = T[1], &C = T[2];
      const double e1[3] = {double(B.x) - A.x, double(B.y) - A.y, double(B.z) - A.z};
      const double e2[3] = {double(C.x) - A.x, double(C.y) - A.y, double(C.z) - A.z};
      const double nn[3] = {e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]};
      const Vec3 nf{float(nn[0]), float(nn[1]), float(nn[2])};
      margin = std::min(margin, margin_of({A, B, C}, nf, A, ray));
    }
    // the line's orientation about each edge, without constructions where the line
    // allows: most triangles are missed
    const auto edge_side = [&](const Vec3& A, const Vec3& B) {
      return line.ok ? line.side(point(A), point(B)) : side(vec(A) - o, vec(B) - o, d);
    };
    const int s[3] = {edge_side(T[0], T[1]), edge_side(T[1], T[2]), edge_side(T[2], T[0])};
    const int pos = (s[0] > 0) + (s[1] > 0) + (s[2] > 0), neg = (s[0] < 0) + (s[1] < 0) + (s[2] < 0);
    if (pos && neg) continue;  // outside
    const int zeros = 3 - pos - neg;
    if (zeros == 3) continue;  // the line lies in the plane, or the triangle is degenerate
    const V3 a = vec(T[0]) - o, b = vec(T[1]) - o, c = vec(T[2]) - o;
    const V3 n = CGAL::cross_product(b - a, c - a);
    const FT nd = n * d;
    if (is_zero(nd)) continue;  // parallel (and not in the plane): never met
    if (ties == Ties::perturb && zeros > 0) {
      const int p0 = perturbed_side(a, b, d, ray);
      if (p0 == 0 || perturbed_side(b, c, d, ray) != p0 || perturbed_side(c, a, d, ray) != p0) continue;
    }
    if (cull && CGAL::is_positive(nd)) continue;
    const FT t = (n * a) / nd;
    bool at_end = false;
    if (!in_range(t, ray, at_end)) continue;
    // barycentrics from the triple products: lambda_B ~ det(c, a, d), lambda_C ~ det(a, b, d)
    const FT U = CGAL::determinant(b, c, d), V = CGAL::determinant(c, a, d), W = CGAL::determinant(a, b, d);
    const FT sum = U + V + W;
    Hit h{p, zeros == 0 ? Where::inside : (zeros == 1 ? Where::edge : Where::vertex), 0, to_float(t),
          // correctly rounded, not CGAL::to_double: its lazy interval can be many float ulps
          // off a u near 0, where V is a cancellation of much larger terms
          to_float(V / sum), to_float(W / sum), at_end, CGAL::is_negative(nd)};
    found.push_back({h, t});
  }
  RayResult result = finish(found);
  result.margin = margin;
  // the tie rule decides boundary points; equal t goes to the lower prim and the range
  // is inclusive, as for every test
  if (ties == Ties::perturb) result.closest_is_tie = false;
  return result;
}

namespace {
// Under the tie rule, the polygon's winding number about the line is the sum over the fan
// triangles (v0, v[f+1], v[f+2]) of each one's: +-1 when the line crosses it (its three
// perturbed sides agree), else 0, since the diagonals' sides cancel. `fan` is the first
// fan triangle crossed, with its barycentrics u, v of v[f+1], v[f+2] (as for triangles).
struct PerturbedWinding {
  int winding = 0;
  int fan = -1;
  double u = 0, v = 0;
};
PerturbedWinding perturbed_winding(const Polygon& poly, const V3& o, const V3& d, const Ray& ray) {
  PerturbedWinding out;
  const V3 a = vec(poly.vertices[0]) - o;
  for (std::size_t f = 0; f + 2 < poly.vertices.size(); ++f) {
    const V3 b = vec(poly.vertices[f + 1]) - o, c = vec(poly.vertices[f + 2]) - o;
    const int s = perturbed_side(a, b, d, ray);
    if (s == 0 || perturbed_side(b, c, d, ray) != s || perturbed_side(c, a, d, ray) != s) continue;
    out.winding += s;
    if (out.fan < 0) {
      const FT U = CGAL::determinant(b, c, d), V = CGAL::determinant(c, a, d), W = CGAL::determinant(a, b, d);
      out.fan = int(f), out.u = to_float(V / (U + V + W)), out.v = to_float(W / (U + V + W));
    }
  }
  return out;
}

// The results under each rule of `rules` (out[i] for rules[i]): the windings, t and the
// margin do not depend on the rule, so one pass serves every rule (the fuzz judges both).
void trace_polygons_under(const std::vector<Polygon>& polys, const Ray& ray, std::span<const FillRule> rules,
                          bool cull, Ties ties, std::span<RayResult> out) {
  if (!ray_valid(ray)) {
    for (RayResult& r : out) r = RayResult{false, {}, -1, false};
    return;
  }
  const V3 o = vec(ray.o), d = vec(ray.d);
  // a 2D frame orthogonal to d (exact, not normalised): e1 = d x axis, e2 = d x e1
  const V3 axis = std::abs(ray.d.x) <= std::abs(ray.d.y) && std::abs(ray.d.x) <= std::abs(ray.d.z)
                      ? V3(1, 0, 0)
                      : (std::abs(ray.d.y) <= std::abs(ray.d.z) ? V3(0, 1, 0) : V3(0, 0, 1));
  const V3 e1 = CGAL::cross_product(d, axis), e2 = CGAL::cross_product(d, e1);
  const FastFrame frame = fast_frame(ray, axis);
  std::vector<std::vector<Candidate>> found(rules.size());
  const auto counts = [](FillRule rule, int winding) {
    return rule == FillRule::nonzero ? winding != 0 : (winding % 2) != 0;
  };
  // a polygon's record, made once (make()), in the list of every rule that counts it
  const auto add = [&](int winding, bool boundary, auto&& make) {
    std::optional<Candidate> c;
    for (std::size_t k = 0; k < rules.size(); ++k) {
      if (!boundary && !counts(rules[k], winding)) continue;
      if (!c) c = make();
      found[k].push_back(*c);
    }
  };
  double margin = std::numeric_limits<double>::infinity();
  for (std::uint32_t p = 0; p < polys.size(); ++p) {
    const Polygon& poly = polys[p];
    margin = std::min(margin, margin_of(poly.vertices, poly.normal, poly.centre, ray));
    const V3 n = vec(poly.normal);
    const FT nd = n * d;
    if (is_zero(nd)) continue;
    if (cull && CGAL::is_positive(nd)) continue;
    const FT t = (n * (vec(poly.centre) - o)) / nd;
    bool at_end = false;
    if (!in_range(t, ray, at_end)) continue;
    if (ties == Ties::perturb) {
      const PerturbedWinding w = perturbed_winding(poly, o, d, ray);
      add(w.winding, false, [&] {
        Hit h{p, Where::inside, w.winding, to_float(t), w.u, w.v, at_end, CGAL::is_negative(nd)};
        h.fan = std::uint32_t(w.fan);
        return Candidate{h, t};
      });
      continue;
    }
    int winding = 0;
    bool boundary = false;
    const std::optional<int> fast = frame.ok ? fast_winding(poly.vertices, frame) : std::nullopt;
    if (fast) {
      winding = *fast;
    } else {
      // winding number of the projected polygon about the origin (Sunday's crossing rule)
      const std::size_t m = poly.vertices.size();
      std::vector<FT> x(m), y(m);
      for (std::size_t i = 0; i < m; ++i) {
        const V3 q = vec(poly.vertices[i]) - o;
        x[i] = q * e1, y[i] = q * e2;
      }
      for (std::size_t i = 0; i < m && !boundary; ++i) {
        const std::size_t j = (i + 1) % m;
        const FT cross = x[i] * y[j] - y[i] * x[j];  // > 0: the origin is left of i -> j
        // the origin on the closed segment i -> j
        if (is_zero(cross) && CGAL::compare(CGAL::min(x[i], x[j]), FT(0)) != CGAL::LARGER &&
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
    }
    add(winding, boundary, [&] {
      return Candidate{Hit{p, boundary ? Where::edge : Where::inside, boundary ? 0 : winding, to_float(t), 0, 0,
                           at_end, CGAL::is_negative(nd)},
                       t};
    });
  }
  for (std::size_t k = 0; k < rules.size(); ++k) {
    out[k] = finish(found[k]);
    out[k].margin = margin;
    if (ties == Ties::perturb) out[k].closest_is_tie = false;
  }
}
}  // namespace

RayResult trace_polygons(const std::vector<Polygon>& polys, const Ray& ray, FillRule rule, bool cull, Ties ties) {
  RayResult r;
  trace_polygons_under(polys, ray, {&rule, 1}, cull, ties, {&r, 1});
  return r;
}

std::array<RayResult, 2> trace_polygons_both_rules(const std::vector<Polygon>& polys, const Ray& ray, bool cull) {
  constexpr FillRule rules[2] = {FillRule::nonzero, FillRule::even_odd};
  std::array<RayResult, 2> r;
  trace_polygons_under(polys, ray, rules, cull, Ties::flag, r);
  return r;
}

std::string describe_triangle(const std::array<Vec3, 3>& tri, const Ray& ray) {
  std::ostringstream s;
  const V3 o = vec(ray.o), d = vec(ray.d);
  const V3 a = vec(tri[0]) - o, b = vec(tri[1]) - o, c = vec(tri[2]) - o;
  s << "exact: det(A,B,d) " << side(a, b, d) << ", det(B,C,d) " << side(b, c, d) << ", det(C,A,d) " << side(c, a, d);
  const V3 n = CGAL::cross_product(b - a, c - a);
  const FT nd = n * d;
  if (is_zero(nd)) {
    s << "; parallel";
  } else {
    const FT t = (n * a) / nd;
    s << "; t = " << to_float(t) << " (" << std::hexfloat << to_float(t) << std::defaultfloat << ")";
    const FT U = CGAL::determinant(b, c, d), V = CGAL::determinant(c, a, d), W = CGAL::determinant(a, b, d);
    if (!is_zero(U + V + W))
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

namespace polyhit::exact {

bool turns_one_way(const std::vector<Vec3>& poly, int axis) {
  const std::size_t m = poly.size();
  using P2 = CGAL::Exact_predicates_inexact_constructions_kernel::Point_2;
  const auto project = [&](const Vec3& v) {
    return P2(component(v, (axis + 1) % 3), component(v, (axis + 2) % 3));
  };
  int sign = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const int s = static_cast<int>(CGAL::orientation(project(poly[i]), project(poly[(i + 1) % m]), project(poly[(i + 2) % m])));
    if (s != 0 && sign != 0 && s != sign) return false;
    if (s != 0) sign = s;
  }
  return true;
}

}  // namespace polyhit::exact
