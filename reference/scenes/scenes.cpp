#include "scenes.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>

namespace polyhit::scenes {

namespace {
constexpr float pi = std::numbers::pi_v<float>;
float uniform(Rng& rng, float lo = 0.f, float hi = 1.f) { return std::uniform_real_distribution<float>(lo, hi)(rng); }
Vec3 add(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 sub(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 scale(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
Vec3 lerp(Vec3 a, Vec3 b, float s) { return add(a, scale(sub(b, a), s)); }
Vec3 unit(Vec3 a) {
  const float l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return scale(a, 1.f / l);
}
Vec3 random_direction(Rng& rng) {
  for (;;) {
    const Vec3 d{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const float l2 = d.x * d.x + d.y * d.y + d.z * d.z;
    if (l2 > 1e-4f && l2 <= 1.f) return unit(d);
  }
}
// An orthonormal frame (e1, e2) of a random plane.
void random_frame(Rng& rng, Vec3& e1, Vec3& e2) {
  const Vec3 n = random_direction(rng);
  const Vec3 a = std::abs(n.x) < 0.9f ? Vec3{1, 0, 0} : Vec3{0, 1, 0};
  const float d = a.x * n.x + a.y * n.y + a.z * n.z;
  e1 = unit(sub(a, scale(n, d)));
  e2 = {n.y * e1.z - n.z * e1.y, n.z * e1.x - n.x * e1.z, n.x * e1.y - n.y * e1.x};
}
}  // namespace

void Mesh::add_face(std::initializer_list<std::uint32_t> f) { add_face(std::vector<std::uint32_t>(f)); }
void Mesh::add_face(const std::vector<std::uint32_t>& f) {
  indices.insert(indices.end(), f.begin(), f.end());
  offsets.push_back(static_cast<std::uint32_t>(indices.size()));
}
void Mesh::append(const Mesh& o) {
  const auto base = static_cast<std::uint32_t>(positions.size());
  positions.insert(positions.end(), o.positions.begin(), o.positions.end());
  for (std::size_t f = 0; f < o.faces(); ++f) {
    std::vector<std::uint32_t> face;
    for (std::uint32_t i = o.offsets[f]; i < o.offsets[f + 1]; ++i) face.push_back(base + o.indices[i]);
    add_face(face);
  }
}
std::vector<Vec3> Mesh::face(std::size_t f) const {
  std::vector<Vec3> out;
  for (std::uint32_t i = offsets[f]; i < offsets[f + 1]; ++i) out.push_back(positions[indices[i]]);
  return out;
}

void RaySet::add(Vec3 o, Vec3 d, float tn, float tf) {
  ox.push_back(o.x), oy.push_back(o.y), oz.push_back(o.z);
  dx.push_back(d.x), dy.push_back(d.y), dz.push_back(d.z);
  tnear.push_back(tn), tfar.push_back(tf);
}
RayView RaySet::view() const {
  return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data(), size()};
}
void RaySet::append(const RaySet& o) {
  for (std::size_t i = 0; i < o.size(); ++i) add(o.origin(i), o.direction(i), o.tnear[i], o.tfar[i]);
}

Mesh random_triangles(std::size_t n, Rng& rng, float size, bool well_shaped) {
  Mesh m;
  while (m.faces() < n) {
    const Vec3 c{uniform(rng, -size, size), uniform(rng, -size, size), uniform(rng, -size, size)};
    Vec3 p[3];
    for (Vec3& v : p) v = add(c, scale(random_direction(rng), size * uniform(rng, 0.1f, 0.5f)));
    if (well_shaped) {
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const Vec3 a = unit(sub(p[(k + 1) % 3], p[k])), b = unit(sub(p[(k + 2) % 3], p[k]));
        ok = ok && a.x * b.x + a.y * b.y + a.z * b.z < 0.866f;  // angle > 30 degrees
      }
      if (!ok) continue;
    }
    const auto base = static_cast<std::uint32_t>(m.positions.size());
    for (const Vec3& v : p) m.positions.push_back(v);
    m.add_face({base, base + 1, base + 2});
  }
  return m;
}

Mesh grid(int nx, int ny, Vec3 offset, float jitter, Rng& rng) {
  Mesh m;
  const float h = 1.f / static_cast<float>(std::max(nx, ny));
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool border = i == 0 || j == 0 || i == nx || j == ny;
      const float jx = border ? 0.f : uniform(rng, -jitter, jitter) * h, jy = border ? 0.f : uniform(rng, -jitter, jitter) * h;
      m.positions.push_back(add(offset, {i * h + jx, j * h + jy, 0.f}));
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.add_face({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

Mesh fan(int n, Vec3 offset, float radius) {
  Mesh m;
  m.positions.push_back(offset);
  for (int k = 0; k < n; ++k) {
    const float a = 2 * pi * static_cast<float>(k) / static_cast<float>(n);
    m.positions.push_back(add(offset, {radius * std::cos(a), radius * std::sin(a), 0.f}));
  }
  for (int k = 0; k < n; ++k)
    m.add_face({0u, static_cast<std::uint32_t>(1 + k), static_cast<std::uint32_t>(1 + (k + 1) % n)});
  return m;
}

Mesh sphere(int level, Vec3 centre, float radius) {
  const float t = (1.f + std::sqrt(5.f)) / 2.f;
  std::vector<Vec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<std::uint32_t, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : v) p = unit(p);
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(unit(lerp(v[a], v[b], 0.5f)));
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (auto [a, b, c] : f) {
      const std::uint32_t ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.push_back({a, ab, ca}), g.push_back({b, bc, ab}), g.push_back({c, ca, bc}), g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  Mesh m;
  for (const Vec3& p : v) m.positions.push_back(add(centre, scale(p, radius)));
  for (auto [a, b, c] : f) m.add_face({a, b, c});
  return m;
}

Mesh torus(int nu, int nv, Vec3 centre, float major, float minor) {
  Mesh m;
  const float two_pi = 6.28318531f;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const float u = two_pi * static_cast<float>(i) / static_cast<float>(nu);
      const float v = two_pi * static_cast<float>(j) / static_cast<float>(nv);
      const float ring = major + minor * std::cos(v);
      m.positions.push_back(add(centre, {ring * std::cos(u), ring * std::sin(u), minor * std::sin(v)}));
    }
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>((i % nu) * nv + (j % nv)); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      // counter-clockwise seen from outside: u then v
      m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      m.add_face({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return m;
}

Mesh box(Vec3 lo, Vec3 hi) {
  Mesh m;
  for (int k = 0; k < 8; ++k) m.positions.push_back({k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z});
  // corner k has x = bit 0, y = bit 1, z = bit 2; each face counter-clockwise from outside
  m.add_face({0, 2, 3, 1});  // z = lo
  m.add_face({4, 5, 7, 6});  // z = hi
  m.add_face({0, 1, 5, 4});  // y = lo
  m.add_face({2, 6, 7, 3});  // y = hi
  m.add_face({0, 4, 6, 2});  // x = lo
  m.add_face({1, 3, 7, 5});  // x = hi
  return m;
}

Mesh random_convex_polygons(std::size_t n, int min_vertices, int max_vertices, Rng& rng, bool well_shaped) {
  Mesh m;
  for (std::size_t p = 0; p < n; ++p) {
    const int k = std::uniform_int_distribution<int>(min_vertices, max_vertices)(rng);
    Vec3 e1, e2;
    random_frame(rng, e1, e2);
    const Vec3 c{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
    const float rx = uniform(rng, 0.2f, 0.6f), ry = rx * uniform(rng, well_shaped ? 0.7f : 0.3f, 1.f);
    // sorted angles on an ellipse: a convex polygon
    std::vector<float> angles(static_cast<std::size_t>(k));
    const float step = 2 * pi / static_cast<float>(k);
    for (std::size_t i = 0; i < angles.size(); ++i)
      angles[i] = well_shaped ? step * (static_cast<float>(i) + uniform(rng, -0.33f, 0.33f)) : uniform(rng, 0, 2 * pi);
    std::sort(angles.begin(), angles.end());
    std::vector<std::uint32_t> f;
    for (float a : angles) {
      f.push_back(static_cast<std::uint32_t>(m.positions.size()));
      m.positions.push_back(add(c, add(scale(e1, rx * std::cos(a)), scale(e2, ry * std::sin(a)))));
    }
    m.add_face(f);
  }
  return m;
}

// A polygon through 2D points (x, y) in a random plane around a random centre.
static void add_planar_polygon(Mesh& m, const std::vector<std::pair<float, float>>& points, Rng& rng) {
  Vec3 e1, e2;
  random_frame(rng, e1, e2);
  const Vec3 c{uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)};
  std::vector<std::uint32_t> f;
  for (auto [x, y] : points) {
    f.push_back(static_cast<std::uint32_t>(m.positions.size()));
    m.positions.push_back(add(c, add(scale(e1, x), scale(e2, y))));
  }
  m.add_face(f);
}

Mesh star_polygons(std::size_t n, int points, Rng& rng) {
  Mesh m;
  for (std::size_t p = 0; p < n; ++p) {
    const float outer = uniform(rng, 0.3f, 0.6f), inner = outer * uniform(rng, 0.2f, 0.6f);
    std::vector<std::pair<float, float>> xy;
    for (int k = 0; k < 2 * points; ++k) {
      const float a = pi * static_cast<float>(k) / static_cast<float>(points), r = k % 2 ? inner : outer;
      xy.push_back({r * std::cos(a), r * std::sin(a)});
    }
    add_planar_polygon(m, xy, rng);
  }
  return m;
}

Mesh self_intersecting_polygons(std::size_t n, int vertices, Rng& rng) {
  Mesh m;
  for (std::size_t p = 0; p < n; ++p) {
    // random points in a disc, in random order: almost always self-intersecting
    std::vector<std::pair<float, float>> xy;
    for (int k = 0; k < vertices; ++k) {
      const float a = uniform(rng, 0, 2 * pi), r = 0.5f * std::sqrt(uniform(rng));
      xy.push_back({r * std::cos(a), r * std::sin(a)});
    }
    add_planar_polygon(m, xy, rng);
  }
  return m;
}

Mesh quad_grid(int nx, int ny, Vec3 offset, float jitter, Rng& rng) {
  // a grid in z = 0 stays exactly planar under jitter in x and y
  Mesh tri = grid(nx, ny, offset, jitter, rng);
  Mesh m;
  m.positions = tri.positions;
  const auto at = [&](int i, int j) { return static_cast<std::uint32_t>(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) m.add_face({at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)});
  return m;
}

Mesh polygon_fan(int wedges, int arc_vertices, Vec3 offset) {
  Mesh m;
  m.positions.push_back(offset);
  const int arc = wedges * (arc_vertices - 1);
  for (int k = 0; k < arc; ++k) {
    const float a = 2 * pi * static_cast<float>(k) / static_cast<float>(arc);
    m.positions.push_back(add(offset, {std::cos(a), std::sin(a), 0.f}));
  }
  for (int w = 0; w < wedges; ++w) {
    std::vector<std::uint32_t> f{0};
    for (int k = 0; k < arc_vertices; ++k)
      f.push_back(static_cast<std::uint32_t>(1 + (w * (arc_vertices - 1) + k) % arc));
    m.add_face(f);
  }
  return m;
}

void bounds(const Mesh& m, Vec3& lo, Vec3& hi) {
  const float big = std::numeric_limits<float>::max();
  lo = {big, big, big}, hi = {-big, -big, -big};
  for (const Vec3& p : m.positions) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
}

RaySet random_rays(const Mesh& m, std::size_t n, Rng& rng) {
  Vec3 lo, hi;
  bounds(m, lo, hi);
  const Vec3 c = scale(add(lo, hi), 0.5f), e = sub(hi, lo);
  const float r = std::max({e.x, e.y, e.z, 1e-3f});
  RaySet rays;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 target{uniform(rng, lo.x, hi.x), uniform(rng, lo.y, hi.y), uniform(rng, lo.z, hi.z)};
    const Vec3 o = add(c, scale(random_direction(rng), 2 * r));
    rays.add(o, sub(target, o));
  }
  return rays;
}

RaySet rays_at(const std::vector<Vec3>& targets, Rng& rng, float distance, Vec3 normal, float min_cos) {
  RaySet rays;
  for (const Vec3& t : targets) {
    Vec3 d = random_direction(rng);
    while (std::abs(d.x * normal.x + d.y * normal.y + d.z * normal.z) < min_cos) d = random_direction(rng);
    rays.add(sub(t, scale(d, distance)), d);
  }
  return rays;
}

std::vector<Vec3> interior_points(const Mesh& m, std::size_t n, Rng& rng) {
  std::vector<Vec3> out;
  std::uniform_int_distribution<std::size_t> pick(0, m.faces() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = m.face(pick(rng));
    // a point of a fan triangle, kept off its edges
    const std::size_t k = std::uniform_int_distribution<std::size_t>(1, f.size() - 2)(rng);
    float a = uniform(rng), b = uniform(rng);
    if (a + b > 1.f) a = 1.f - a, b = 1.f - b;
    // shrink towards the centroid to keep clear of the edges
    a = 1.f / 3 + 0.9f * (a - 1.f / 3), b = 1.f / 3 + 0.9f * (b - 1.f / 3);
    out.push_back(add(f[0], add(scale(sub(f[k], f[0]), a), scale(sub(f[k + 1], f[0]), b))));
  }
  return out;
}

std::vector<Vec3> edge_points(const Mesh& m, std::size_t n, Rng& rng) {
  std::vector<Vec3> out;
  std::uniform_int_distribution<std::size_t> pick(0, m.faces() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = m.face(pick(rng));
    const std::size_t k = std::uniform_int_distribution<std::size_t>(0, f.size() - 1)(rng);
    out.push_back(lerp(f[k], f[(k + 1) % f.size()], uniform(rng)));
  }
  return out;
}

std::vector<Vec3> vertex_points(const Mesh& m, std::size_t n, Rng& rng) {
  std::vector<Vec3> out;
  std::uniform_int_distribution<std::size_t> pick(0, m.indices.size() - 1);
  for (std::size_t i = 0; i < n; ++i) out.push_back(m.positions[m.indices[pick(rng)]]);
  return out;
}

RaySet invalid_rays(std::size_t n, Rng& rng) {
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  RaySet rays;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 o{uniform(rng, -1, 1), uniform(rng, -1, 1), 3.f};
    const Vec3 d = random_direction(rng);
    switch (i % 8) {
      case 0: rays.add({nan, o.y, o.z}, d); break;
      case 1: rays.add(o, {d.x, nan, d.z}); break;
      case 2: rays.add({o.x, o.y, inf}, d); break;
      case 3: rays.add(o, {-inf, d.y, d.z}); break;
      case 4: rays.add(o, {0, 0, 0}); break;
      case 5: rays.add(o, d, 2.f, 1.f); break;
      case 6: rays.add(o, d, nan, inf); break;
      default: rays.add(o, d, 0.f, nan); break;
    }
  }
  return rays;
}

}  // namespace polyhit::scenes

// FNV-1a's published test vectors: the seeds of named workloads are these on every platform
static_assert(polyhit::scenes::stable_hash("") == 0xcbf29ce484222325u);
static_assert(polyhit::scenes::stable_hash("a") == 0xaf63dc4c8601ec8cu);
static_assert(polyhit::scenes::stable_hash("foobar") == 0x85944171f73967e8u);
