#include "points.hpp"

#include <cmath>
#include <functional>
#include <numbers>

#include "embree/embree_scene.hpp"
#include "exact/oracle.hpp"
#include "polyhit/simd/vec3.hpp"
#include "polyhit/triangulate.hpp"

namespace polyhit::sweep {

namespace {

using fuzz::Case;
using scenes::Mesh;
using scenes::RaySet;
using scenes::Rng;

constexpr double pi = std::numbers::pi;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
int integer(Rng& rng, int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }

using D3 = simd::V3<double>;
D3 unit(D3 a) { return (1 / std::sqrt(dot(a, a))) * a; }
D3 d3(Vec3 v) { return {{v.x, v.y, v.z}}; }
Vec3 f3(D3 v) { return {float(v[0]), float(v[1]), float(v[2])}; }
D3 random_unit(Rng& rng) {
  for (;;) {
    const D3 v{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const double l = dot(v, v);
    if (l > 1e-4 && l <= 1) return unit(v);
  }
}
// An orthonormal frame (e1, e2, n) with a random n.
void random_frame(Rng& rng, D3& e1, D3& e2, D3& n) {
  n = random_unit(rng);
  e1 = unit(cross(n, std::abs(n[0]) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0}));
  e2 = cross(n, e1);
}
// A fixed rotation, so that the sweeps' planes are not axis-aligned.
D3 rotate(D3 v) {
  static const D3 a = unit({1, 2, 3});
  const double c = std::cos(0.7), s = std::sin(0.7);
  return c * v + s * cross(a, v) + (1 - c) * dot(a, v) * a;
}

Point point(std::string param, double value, std::string label, bool polygons) {
  Point p;
  p.param = std::move(param), p.value = value, p.label = std::move(label), p.polygons = polygons;
  return p;
}
std::string format(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
void add_triangle(Mesh& m, Vec3 a, Vec3 b, Vec3 c) {
  const auto base = static_cast<std::uint32_t>(m.positions.size());
  m.positions.insert(m.positions.end(), {a, b, c});
  m.add_face({base, base + 1, base + 2});
}
void add_polygon(Mesh& m, const std::vector<Vec3>& vs) {
  std::vector<std::uint32_t> f;
  for (const Vec3& v : vs) f.push_back(static_cast<std::uint32_t>(m.positions.size())), m.positions.push_back(v);
  m.add_face(f);
}

// ---- triangle sweeps ----

// edge-distance: 64 well-shaped triangles, one per 20-unit cell of the box [300, 400)^3,
// and rays aimed k ulps inside (k < 0) or outside (k > 0) one of their edges. In
// [256, 512) a float's ulp is 2^-15; the directions are multiples of 1/8 and the origin
// is target - 2d, exact on that grid, so every ray's line passes exactly through its
// target. The target is the float point nearest the edge, moved k ulps along the
// coordinate closest to the edge's outward normal; the oracle decides each ray.
std::vector<Point> edge_distance(std::size_t rays, Rng& rng) {
  Mesh mesh;
  std::vector<D3> normals;
  for (int cell = 0; cell < 64; ++cell) {
    const D3 centre{316.0 + 20 * (cell % 4), 316.0 + 20 * (cell / 4 % 4), 316.0 + 20 * (cell / 16)};
    D3 e1, e2, n;
    random_frame(rng, e1, e2, n);
    const double a0 = uniform(rng, 0, 2 * pi);
    Vec3 v[3];
    for (int k = 0; k < 3; ++k) {
      const double a = a0 + 2 * pi * k / 3 + uniform(rng, -0.3, 0.3), r = uniform(rng, 1.5, 2.5);
      v[k] = f3(centre + r * std::cos(a) * e1 + r * std::sin(a) * e2);
    }
    add_triangle(mesh, v[0], v[1], v[2]);
    normals.push_back(unit(cross(d3(v[1]) - d3(v[0]), d3(v[2]) - d3(v[0]))));
  }
  // the same targets and directions for every k, so that the curve varies k alone
  struct Aim {
    int tri, edge, axis;
    Vec3 q;
    double outward;  // sign of the outward normal's component along axis
    Vec3 d;
  };
  std::vector<Aim> aims;
  while (aims.size() < rays) {
    Aim a;
    a.tri = integer(rng, 0, 63), a.edge = integer(rng, 0, 2);
    const auto f = mesh.face(std::size_t(a.tri));
    const D3 A = d3(f[std::size_t(a.edge)]), B = d3(f[std::size_t(a.edge + 1) % 3]), C = d3(f[std::size_t(a.edge + 2) % 3]);
    const D3 q = A + uniform(rng, 0.1, 0.9) * (B - A);
    D3 m = cross(B - A, normals[std::size_t(a.tri)]);
    if (dot(m, C - A) > 0) m = -1.0 * m;
    a.axis = std::abs(m[0]) >= std::abs(m[1]) && std::abs(m[0]) >= std::abs(m[2]) ? 0 : std::abs(m[1]) >= std::abs(m[2]) ? 1 : 2;
    a.outward = m[a.axis] > 0 ? 1 : -1;
    a.q = f3(q);
    const D3 d{integer(rng, -16, 16) / 8.0, integer(rng, -16, 16) / 8.0, integer(rng, -16, 16) / 8.0};
    if (d[0] == 0 || d[1] == 0 || d[2] == 0 || std::abs(dot(unit(d), normals[std::size_t(a.tri)])) < 0.3) continue;
    a.d = f3(d);
    aims.push_back(a);
  }
  std::vector<Point> out;
  for (int k : {-64, -32, -16, -8, -7, -6, -5, -4, -3, -2, -1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 16, 32, 64}) {
    Point p = point("k_ulps", k, std::to_string(k), false);
    Case c{"edge-distance", mesh};
    for (const Aim& a : aims) {
      Vec3 t = a.q;
      float& x = a.axis == 0 ? t.x : a.axis == 1 ? t.y : t.z;
      const float toward = float(a.outward * (k > 0 ? 1 : -1)) * std::numeric_limits<float>::infinity();
      for (int s = 0; s < std::abs(k); ++s) x = std::nextafter(x, toward);
      c.rays.add({t.x - 2 * a.d.x, t.y - 2 * a.d.y, t.z - 2 * a.d.z}, a.d, 0.f, 3.f);
    }
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// Points on the spokes and at the centre of a fan in z = offset.
std::vector<Vec3> fan_targets(const Mesh& fan, std::size_t n, Rng& rng) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (i % 4 == 0) {
      out.push_back(fan.positions[0]);
      continue;
    }
    const Vec3 rim = fan.positions[std::size_t(integer(rng, 1, int(fan.positions.size()) - 1))];
    out.push_back(f3(d3(fan.positions[0]) + uniform(rng, 0.05, 0.9) * (d3(rim) - d3(fan.positions[0]))));
  }
  return out;
}

// shared-edges: rays through the shared edges and vertices of a closed sphere (from
// inside), of a grid of triangle pairs and of a fan around one vertex (from either side
// of the plane), all moved to 10^k.
std::vector<Point> shared_edges(bool polygons, std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  const fuzz::Prims prims = polygons ? fuzz::Prims::polygons : fuzz::Prims::triangles;
  for (int e = 0; e <= 6; ++e) {
    const float off = std::pow(10.f, float(e));
    const Vec3 offset{off, off, off};
    Point p = point("offset", off, "1e" + std::to_string(e), polygons);
    p.count_claims = true;
    const std::size_t share = rays / 4;
    // the fuzz's edge and vertex surfaces: a sphere (triangles) or a quad grid (polygons)
    p.cases.push_back(fuzz::boundary_case(prims, "edges", false, offset, share, rng));
    p.cases.push_back(fuzz::boundary_case(prims, "vertices", true, offset, share, rng));
    if (!polygons) {
      Case g{"grid"};
      g.single_crossing = true;
      g.mesh = scenes::grid(8, 8, offset, 0.3f, rng);
      std::vector<Vec3> pts;
      while (pts.size() < share) {
        auto more = fuzz::inner(pts.size() % 2 ? scenes::vertex_points(g.mesh, share, rng) : scenes::edge_points(g.mesh, share, rng),
                                offset, 0.1f);
        pts.insert(pts.end(), more.begin(), more.end());
      }
      pts.resize(share);
      g.rays = fuzz::through_plane(pts, rng);
      p.cases.push_back(std::move(g));
    }
    Case f{"fan"};
    f.single_crossing = true;
    f.mesh = polygons ? scenes::polygon_fan(7, 5, offset) : scenes::fan(12, offset);
    f.rays = fuzz::through_plane(fan_targets(f.mesh, rays - share * p.cases.size(), rng), rng);
    p.cases.push_back(std::move(f));
    out.push_back(std::move(p));
  }
  return out;
}

// grazing: rays at interior points of a jittered 8 x 8 grid of triangle pairs (or 6 x 6
// quads) turned off the axes, at an elevation of theta over its plane, theta = 90 degrees
// down to 10^-6 degrees.
std::vector<Point> grazing(bool polygons, std::size_t rays, Rng& rng) {
  Rng shape(7);
  const Vec3 lo{-0.5f, -0.5f, 0.f};
  const Mesh flat = polygons ? scenes::quad_grid(6, 6, lo, 0.3f, shape) : scenes::grid(8, 8, lo, 0.3f, shape);
  Mesh grid = flat;
  for (Vec3& v : grid.positions) v = f3(rotate(d3(v)));
  // targets on the flat grid, kept 0.05 inside its square, rotated with it below
  std::vector<D3> targets;
  for (const Vec3& t : fuzz::inner(scenes::interior_points(flat, rays * 2, rng), lo, 0.05f))
    if (targets.size() < rays) targets.push_back(d3(t));
  std::vector<double> az;
  std::vector<int> side;
  for (std::size_t i = 0; i < targets.size(); ++i) az.push_back(uniform(rng, 0, 2 * pi)), side.push_back(integer(rng, 0, 1) ? 1 : -1);
  std::vector<Point> out;
  for (double deg : {90.0, 30.0, 10.0, 1.0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6}) {
    Point p = point("angle_deg", deg, format(deg), polygons);
    Case c{"grazing", grid};
    const double e = deg * pi / 180;
    for (std::size_t i = 0; i < targets.size(); ++i) {
      const D3 d = rotate({std::cos(az[i]) * std::cos(e), std::sin(az[i]) * std::cos(e), side[i] * std::sin(e)});
      const D3 t = rotate(targets[i]);
      c.rays.add(f3(t - 2.0 * d), f3(d));
    }
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// magnitude: the same 32 triangles and rays (half at interior points, half at edges),
// translated to 10^0 ... 10^7 on every axis.
std::vector<Point> magnitude(std::size_t rays, Rng& rng) {
  Mesh base = scenes::random_triangles(32, rng, 1.f, true);
  std::vector<Vec3> pts = scenes::interior_points(base, rays / 2, rng);
  const auto edges = scenes::edge_points(base, rays - rays / 2, rng);
  pts.insert(pts.end(), edges.begin(), edges.end());
  const RaySet base_rays = scenes::rays_at(pts, rng, 2.f);
  std::vector<Point> out;
  for (int e = 0; e <= 7; ++e) {
    const float off = std::pow(10.f, float(e));
    Point p = point("offset", off, "1e" + std::to_string(e), false);
    Case c{"magnitude", base};
    for (Vec3& v : c.mesh.positions) v = {v.x + off, v.y + off, v.z + off};
    for (std::size_t i = 0; i < base_rays.size(); ++i) {
      const Vec3 o = base_rays.origin(i);
      c.rays.add({o.x + off, o.y + off, o.z + off}, base_rays.direction(i));
    }
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// sliver: 32 triangles of length 1 and height 1/aspect, aspect 1 ... 10^8, then exactly
// collinear ones (a midpoint, a point beyond the end, a repeated vertex: all zero area).
// Half the rays aim inside, half just beside the sliver (up to one height away).
std::vector<Point> sliver(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  for (int e = 0; e <= 9; ++e) {
    const bool collinear = e == 9;
    const double aspect = std::pow(10.0, e), h = 1 / aspect;
    Point p = point("aspect", collinear ? 0 : aspect, collinear ? "collinear" : "1e" + std::to_string(e), false);
    Case c{"sliver"};
    std::vector<D3> normal;
    for (int k = 0; k < 32; ++k) {
      if (collinear) {
        // exact: a multiple of 2^-10 plus multiples of 2^-6
        const D3 a{integer(rng, -8192, 8192) / 1024.0, integer(rng, -8192, 8192) / 1024.0, integer(rng, -8192, 8192) / 1024.0};
        const D3 s{integer(rng, -32, 32) / 64.0, integer(rng, -32, 32) / 64.0, integer(rng, 1, 32) / 64.0};
        const D3 third = k % 3 == 0 ? a + 8.0 * s : k % 3 == 1 ? a + 24.0 * s : a;
        add_triangle(c.mesh, f3(a), f3(a + 16.0 * s), f3(third));
        normal.push_back(random_unit(rng));
        continue;
      }
      D3 e1, e2, n;
      random_frame(rng, e1, e2, n);
      const D3 a{uniform(rng, -8, 8), uniform(rng, -8, 8), uniform(rng, -8, 8)};
      add_triangle(c.mesh, f3(a), f3(a + e1), f3(a + 0.5 * e1 + h * e2));
      normal.push_back(n);
    }
    for (std::size_t i = 0; i < rays; ++i) {
      const std::size_t f = i % 32;
      const auto v = c.mesh.face(f);
      const D3 a = d3(v[0]), b = d3(v[1]), cc = d3(v[2]);
      double s = uniform(rng, 0, 1), t = uniform(rng, 0, 1);
      if (s + t > 1) s = 1 - s, t = 1 - t;
      D3 target = a + s * (b - a) + t * (cc - a);
      if (i % 2) target = target + uniform(rng, -1, 1) * std::max(h, 1e-7) * cross(normal[f], unit(b - a));
      D3 d = random_unit(rng);
      while (std::abs(dot(d, normal[f])) < 0.2) d = random_unit(rng);
      c.rays.add(f3(target - 2.0 * d), f3(d));
    }
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// ---- polygon sweeps ----

// Rays straight down (-z) onto polygons in z = 0: the hit point's projected (x, y) is the
// origin's exactly, so P.y can be set level with a vertex.
RaySet rays_down(const std::vector<Vec3>& targets) {
  RaySet r;
  for (const Vec3& t : targets) r.add({t.x, t.y, 2.f}, {0.f, 0.f, -1.f});
  return r;
}

// poly-vertex-on-ray: polygons with vertices on a 1/8 grid in z = 0, and rays whose hit
// point lies level (same y) with a vertex, so the crossing test's +x ray passes through
// it. Points by the vertex's kind: its neighbours on both sides of the ray (through),
// both below (peak), both above (valley), or one level with it (flat).
std::vector<Point> vertex_on_ray(std::size_t rays, Rng& rng) {
  Mesh mesh;
  for (int k = 0; k < 24; ++k) {
    const double cx = 4.0 * (k % 6), cy = 4.0 * (k / 6);
    const int m = integer(rng, 5, 12);
    std::vector<Vec3> vs;
    for (int i = 0; i < m; ++i) {
      const double a = 2 * pi * i / m, r = uniform(rng, 0.6, 1.6);
      vs.push_back({float(std::round((cx + r * std::cos(a)) * 8) / 8), float(std::round((cy + r * std::sin(a)) * 8) / 8), 0.f});
    }
    // drop repeats that the rounding made
    std::vector<Vec3> clean;
    for (const Vec3& v : vs)
      if (clean.empty() || v.x != clean.back().x || v.y != clean.back().y) clean.push_back(v);
    while (clean.size() > 1 && clean.back().x == clean.front().x && clean.back().y == clean.front().y) clean.pop_back();
    if (clean.size() >= 3 && is_simple(clean)) add_polygon(mesh, clean);
  }
  const char* kinds[] = {"through", "peak", "valley", "flat"};
  std::vector<std::vector<Vec3>> targets(4);
  for (std::size_t tries = 0; tries < rays * 400 && std::any_of(targets.begin(), targets.end(), [&](auto& t) { return t.size() < rays; }); ++tries) {
    const auto f = mesh.face(std::size_t(integer(rng, 0, int(mesh.faces()) - 1)));
    const std::size_t n = f.size(), i = std::size_t(integer(rng, 0, int(n) - 1));
    const float y = f[i].y, prev = f[(i + n - 1) % n].y, next = f[(i + 1) % n].y;
    const int kind = prev == y || next == y ? 3 : (prev < y) != (next < y) ? 0 : prev < y ? 1 : 2;
    if (targets[std::size_t(kind)].size() >= rays) continue;
    // a point level with the vertex, left of it (the +x ray meets the vertex) or on it
    float xmin = f[0].x;
    for (const Vec3& v : f) xmin = std::min(xmin, v.x);
    const float x = integer(rng, 0, 9) == 0 ? f[i].x : float(uniform(rng, xmin - 0.25, f[i].x));
    targets[std::size_t(kind)].push_back({x, y, 0.f});
  }
  std::vector<Point> out;
  for (int k = 0; k < 4; ++k) {
    Point p = point("vertex_kind", k, kinds[k], true);
    Case c{"vertex-on-ray", mesh};
    c.rays = rays_down(targets[std::size_t(k)]);
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// Rays from random directions at interior points (of the fan triangles) and at edges.
RaySet mixed_rays(const Mesh& m, std::size_t rays, Rng& rng, float edge_share = 0.5f) {
  const std::size_t ne = std::size_t(float(rays) * edge_share);
  std::vector<Vec3> pts = scenes::interior_points(m, rays - ne, rng);
  const auto e = scenes::edge_points(m, ne, rng);
  pts.insert(pts.end(), e.begin(), e.end());
  return scenes::rays_at(pts, rng, 3.f);
}

// poly-concave: hexagons in z = 0 with one vertex pushed inwards by a depth of 10^-1 ...
// 10^-7 of their radius (and a star), judged by the oracle; the convex-only tests must
// refuse every polygon that is concave by exact orientation.
std::vector<Point> concave(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  for (int e = 0; e <= 7; ++e) {
    const bool star = e == 0;
    const double depth = star ? 0 : std::pow(10.0, -e);
    Point p = point("notch_depth", depth, star ? "star" : "1e-" + std::to_string(e), true);
    Case c{"concave"};
    if (star) c.mesh = scenes::star_polygons(8, 5, rng);
    else
      for (int k = 0; k < 8; ++k) {
        std::vector<Vec3> vs;
        const double cx = 3.0 * k, a0 = uniform(rng, 0, 2 * pi);
        for (int i = 0; i < 6; ++i) {
          // vertex 0 moves from the hexagon's corner to depth below the chord of its neighbours
          const double r = i == 0 ? std::cos(pi / 6 * 2) * (1 - depth) : 1.0;
          vs.push_back({float(cx + r * std::cos(a0 + pi / 3 * i)), float(r * std::sin(a0 + pi / 3 * i)), 0.f});
        }
        add_polygon(c.mesh, vs);
      }
    // concave in the projection the soup itself uses
    const PolygonSoup soup(c.mesh.positions, c.mesh.offsets, c.mesh.indices);
    for (std::size_t f = 0; f < c.mesh.faces(); ++f)
      p.exactly_concave |= !exact::turns_one_way(c.mesh.face(f), dominant_axis(soup.normal(f).x, soup.normal(f).y, soup.normal(f).z));
    c.rays = mixed_rays(c.mesh, rays, rng);
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// A star polygon {n/k}: n points on a circle, joining every k-th one.
std::vector<Vec3> star(int n, int k, double cx, double radius) {
  std::vector<Vec3> vs;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * pi * (i * k % n) / n + 0.1;
    vs.push_back({float(cx + radius * std::cos(a)), float(radius * std::sin(a)), 0.f});
  }
  return vs;
}

// poly-self-intersecting: a bowtie, stars {5/2}, {7/2}, {7/3}, {9/4} (winding 1 ... 4 at
// the centre) and random self-intersecting 9-gons; even-odd and nonzero differ here.
std::vector<Point> self_intersecting(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  const std::pair<int, int> stars[] = {{4, 0}, {5, 2}, {7, 2}, {7, 3}, {9, 4}, {0, 0}};
  int index = 0;
  for (auto [n, k] : stars) {
    const std::string label = n == 4 ? "bowtie" : n == 0 ? "random-9" : "{" + std::to_string(n) + "/" + std::to_string(k) + "}";
    Point p = point("shape", index++, label, true);
    Case c{"self-intersecting"};
    if (n == 0) c.mesh = scenes::self_intersecting_polygons(8, 9, rng);
    else
      for (int j = 0; j < 4; ++j) {
        const double cx = 3.0 * j;
        if (n == 4) add_polygon(c.mesh, {{float(cx - 1), -1, 0}, {float(cx + 1), 1, 0}, {float(cx + 1), -1, 0}, {float(cx - 1), 1, 0}});
        else add_polygon(c.mesh, star(n, k, cx, 1.0 + 0.1 * j));
      }
    c.rays = mixed_rays(c.mesh, rays, rng, 0.2f);
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// poly-nonplanar: convex octagons whose vertices move off their plane by a random
// fraction (up to delta) of the polygon's size, delta = 0 ... 10^-2. The soups are built
// with a planarity tolerance of 0.05, so that the results can be seen past the default
// (10^-3), which would refuse the larger displacements.
std::vector<Point> nonplanar(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  for (double delta : {0.0, 1e-6, 1e-5, 1e-4, 1e-3, 3e-3, 1e-2}) {
    Point p = point("displacement", delta, format(delta), true);
    p.planarity_tolerance = 0.05f;
    Case c{"nonplanar"};
    for (int k = 0; k < 16; ++k) {
      D3 e1, e2, n;
      random_frame(rng, e1, e2, n);
      const D3 centre{uniform(rng, -4, 4), uniform(rng, -4, 4), uniform(rng, -4, 4)};
      std::vector<Vec3> vs;
      for (int i = 0; i < 8; ++i) {
        const double a = 2 * pi * (i + uniform(rng, -0.3, 0.3)) / 8;
        vs.push_back(f3(centre + std::cos(a) * e1 + std::sin(a) * e2 + uniform(rng, -delta, delta) * 2.0 * n));
      }
      add_polygon(c.mesh, vs);
    }
    try {
      PolygonSoup(c.mesh.positions, c.mesh.offsets, c.mesh.indices);
    } catch (const Error&) {
      p.default_refuses = true;
    }
    c.rays = mixed_rays(c.mesh, rays, rng, 0.3f);
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// Regular n-gons (angles jittered by a third of the spacing) of radius 1 in random planes.
Mesh ngons(int n, int count, Rng& rng) {
  Mesh m;
  for (int k = 0; k < count; ++k) {
    D3 e1, e2, nn;
    random_frame(rng, e1, e2, nn);
    const D3 centre{3.0 * k, uniform(rng, -1, 1), uniform(rng, -1, 1)};
    std::vector<Vec3> vs;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * pi * (i + uniform(rng, -0.3, 0.3)) / n;
      vs.push_back(f3(centre + std::cos(a) * e1 + std::sin(a) * e2));
    }
    add_polygon(m, vs);
  }
  return m;
}

// poly-size: n = 3 ... 1024 vertices, four n-gons, half the rays at edges; error and time.
std::vector<Point> size(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  for (int n : {3, 4, 8, 16, 64, 256, 1024}) {
    Point p = point("vertices", n, std::to_string(n), true);
    p.timed = true;
    Case c{"size", ngons(n, 4, rng)};
    c.rays = mixed_rays(c.mesh, rays, rng);
    p.cases.push_back(std::move(c));
    out.push_back(std::move(p));
  }
  return out;
}

// winding-angle-error: n-gons, n = 4 ... 1024, and hit points at a distance of 10^-1 ...
// 10^-7 of the radius from an edge, inside or outside.
std::vector<Point> winding_angle_error(std::size_t rays, Rng& rng) {
  std::vector<Point> out;
  for (int n : {4, 16, 64, 256, 1024})
    for (int e : {1, 3, 5, 6, 7}) {
      const double dist = std::pow(10.0, -e);
      Point p = point("vertices", n, std::to_string(n) + " @ 1e-" + std::to_string(e), true);
      p.distance = dist;
      Case c{"winding-angle", ngons(n, 2, rng)};
      for (std::size_t i = 0; i < rays; ++i) {
        const auto f = c.mesh.face(i % 2);
        const std::size_t j = std::size_t(integer(rng, 0, n - 1));
        const D3 a = d3(f[j]), b = d3(f[(j + 1) % std::size_t(n)]);
        D3 mid = a + uniform(rng, 0.2, 0.8) * (b - a);
        D3 cen{0, 0, 0};
        for (const Vec3& v : f) cen = cen + d3(v);
        cen = (1.0 / double(n)) * cen;
        const D3 in = unit(cen - mid);  // towards the centroid: inside
        mid = mid + (i % 4 < 2 ? 1.0 : -1.0) * dist * in;
        const D3 nn = unit(cross(b - a, cen - a));
        D3 d = random_unit(rng);
        while (std::abs(dot(d, nn)) < 0.3) d = random_unit(rng);
        c.rays.add(f3(mid - 2.0 * d), f3(d));
        p.aimed_face.push_back(std::uint32_t(i % 2));
      }
      p.cases.push_back(std::move(c));
      out.push_back(std::move(p));
    }
  return out;
}

}  // namespace

const std::vector<std::string>& sweep_names() {
  static const std::vector<std::string> names = {
      "edge-distance",      "shared-edges",           "grazing",        "magnitude", "sliver",
      "poly-shared-edges",  "poly-vertex-on-ray",     "poly-concave",   "poly-self-intersecting",
      "poly-nonplanar",     "poly-size",              "winding-angle-error"};
  return names;
}

bool is_polygon_sweep(const std::string& name) { return name.rfind("poly-", 0) == 0 || name == "winding-angle-error"; }

std::vector<Point> make_sweep(const std::string& name, std::size_t rays, std::uint64_t seed) {
  Rng rng(seed * 1000003u + scenes::stable_hash(name));
  if (name == "edge-distance") return edge_distance(rays, rng);
  if (name == "shared-edges") return shared_edges(false, rays, rng);
  if (name == "grazing") return grazing(false, rays, rng);
  if (name == "magnitude") return magnitude(rays, rng);
  if (name == "sliver") return sliver(rays, rng);
  if (name == "poly-shared-edges") return shared_edges(true, rays, rng);
  if (name == "poly-vertex-on-ray") return vertex_on_ray(rays, rng);
  if (name == "poly-concave") return concave(rays, rng);
  if (name == "poly-self-intersecting") return self_intersecting(rays, rng);
  if (name == "poly-nonplanar") return nonplanar(rays, rng);
  if (name == "poly-size") return size(rays, rng);
  if (name == "winding-angle-error") return winding_angle_error(rays, rng);
  throw Error("--sweep: unknown sweep '" + name + "' (one of edge-distance, shared-edges, grazing, magnitude, sliver, "
              "poly-shared-edges, poly-vertex-on-ray, poly-concave, poly-self-intersecting, poly-nonplanar, poly-size, "
              "winding-angle-error, or all)");
}

}  // namespace polyhit::sweep
