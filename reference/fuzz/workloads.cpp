#include "workloads.hpp"

#include <cmath>

#include "polyhit/types.hpp"

namespace polyhit::fuzz {

namespace {

using scenes::Mesh;
using scenes::RaySet;
using scenes::Rng;

float uniform(Rng& rng, float lo, float hi) { return std::uniform_real_distribution<float>(lo, hi)(rng); }

Mesh soup(Prims prims, Rng& rng) {
  return prims == Prims::triangles ? scenes::random_triangles(48, rng) : scenes::random_convex_polygons(24, 3, 64, rng);
}

// Rays from a sphere of radius 4 whose lines pass the scene's bounding sphere: misses,
// with `hits` of every 100 aimed at the scene instead.
RaySet mostly_misses(const Mesh& m, std::size_t n, int hits, Rng& rng) {
  Vec3 lo, hi;
  scenes::bounds(m, lo, hi);
  const Vec3 c{(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
  const float r = 0.5f * std::sqrt((hi.x - lo.x) * (hi.x - lo.x) + (hi.y - lo.y) * (hi.y - lo.y) +
                                   (hi.z - lo.z) * (hi.z - lo.z));
  RaySet out;
  const RaySet aimed = scenes::rays_at(scenes::interior_points(m, n, rng), rng, 3.f);
  for (std::size_t i = 0; i < n; ++i) {
    if (static_cast<int>(i % 100) < hits) {
      out.add(aimed.origin(i), aimed.direction(i));
      continue;
    }
    // a point 1.5 r to the side of the centre, seen from 4 r away: the line stays outside the bounding sphere
    const RaySet one = scenes::rays_at({c}, rng, 4 * r);
    Vec3 o = one.origin(0), d = one.direction(0);
    const Vec3 side{d.y - d.z, d.z - d.x, d.x - d.y};
    const float sl = std::sqrt(side.x * side.x + side.y * side.y + side.z * side.z);
    o = {o.x + side.x / sl * 1.5f * r, o.y + side.y / sl * 1.5f * r, o.z + side.z / sl * 1.5f * r};
    out.add(o, d);
  }
  return out;
}

}  // namespace

RaySet from_inside(const std::vector<Vec3>& targets, Vec3 centre, float jitter, Rng& rng) {
  RaySet out;
  for (const Vec3& t : targets) {
    const Vec3 o{centre.x + uniform(rng, -jitter, jitter), centre.y + uniform(rng, -jitter, jitter),
                 centre.z + uniform(rng, -jitter, jitter)};
    out.add(o, {t.x - o.x, t.y - o.y, t.z - o.z});
  }
  return out;
}

// Points of the targets that keep `margin` inside the grid's square [lo, lo + 1]^2.
std::vector<Vec3> inner(const std::vector<Vec3>& pts, Vec3 lo, float margin) {
  std::vector<Vec3> out;
  for (const Vec3& p : pts)
    if (p.x - lo.x > margin && p.x - lo.x < 1 - margin && p.y - lo.y > margin && p.y - lo.y < 1 - margin)
      out.push_back(p);
  return out;
}

// Rays at the targets from 2 away, on either side of their plane (normal z), at least
// 0.2 in cos from grazing.
RaySet through_plane(const std::vector<Vec3>& targets, Rng& rng) {
  return scenes::rays_at(targets, rng, 2.f, {0, 0, 1}, 0.2f);
}

// The surface for edge/vertex/far: a closed sphere of triangles, or a grid of quads
// (and a fan of wedges) for polygons.
Case boundary_case(Prims prims, const std::string& name, bool vertices, Vec3 offset, std::size_t n, Rng& rng) {
  Case c{name};
  c.single_crossing = true;
  if (prims == Prims::triangles) {
    c.mesh = scenes::sphere(1, offset, 1.f);
    const auto pts = vertices ? scenes::vertex_points(c.mesh, n, rng) : scenes::edge_points(c.mesh, n, rng);
    c.rays = from_inside(pts, offset, 0.05f, rng);
  } else {
    c.mesh = scenes::quad_grid(6, 6, offset, 0.3f, rng);
    std::vector<Vec3> pts;
    while (pts.size() < n) {
      const auto more = inner(vertices ? scenes::vertex_points(c.mesh, n, rng) : scenes::edge_points(c.mesh, n, rng),
                              offset, 0.1f);
      pts.insert(pts.end(), more.begin(), more.end());
    }
    pts.resize(n);
    c.rays = through_plane(pts, rng);
  }
  return c;
}

const std::vector<std::string>& workload_names(Prims prims) {
  static const std::vector<std::string> tri = {"uniform", "hit-heavy", "miss-heavy", "edge",   "vertex",
                                               "grazing", "far",       "degenerate", "invalid"};
  static const std::vector<std::string> poly = {"uniform", "hit-heavy", "miss-heavy", "edge",   "vertex",
                                                "grazing", "far",       "degenerate", "invalid", "concave",
                                                "self-intersecting"};
  return prims == Prims::triangles ? tri : poly;
}

std::vector<Case> make_workload(Prims prims, const std::string& name, std::size_t n, std::uint64_t seed,
                                const scenes::Mesh* scene) {
  Rng rng(seed * 1000003u + scenes::stable_hash(name));
  std::vector<Case> out;
  if (scene && (name == "uniform" || name == "hit-heavy" || name == "miss-heavy" || name == "edge" ||
                name == "vertex" || name == "invalid")) {
    Case c{name, *scene};
    if (name == "uniform") c.rays = scenes::random_rays(c.mesh, n, rng);
    else if (name == "hit-heavy") c.rays = scenes::rays_at(scenes::interior_points(c.mesh, n, rng), rng, 3.f);
    else if (name == "miss-heavy") c.rays = mostly_misses(c.mesh, n, 2, rng);
    else if (name == "edge") c.rays = scenes::rays_at(scenes::edge_points(c.mesh, n, rng), rng, 3.f);
    else if (name == "vertex") c.rays = scenes::rays_at(scenes::vertex_points(c.mesh, n, rng), rng, 3.f);
    else c.rays = scenes::invalid_rays(n, rng);
    out.push_back(std::move(c));
    return out;
  }
  if (name == "uniform") {
    Case c{name, soup(prims, rng)};
    c.rays = scenes::random_rays(c.mesh, n, rng);
    out.push_back(std::move(c));
  } else if (name == "hit-heavy") {
    Case c{name, soup(prims, rng)};
    c.rays = scenes::rays_at(scenes::interior_points(c.mesh, n, rng), rng, 3.f);
    out.push_back(std::move(c));
  } else if (name == "miss-heavy") {
    Case c{name, soup(prims, rng)};
    c.rays = mostly_misses(c.mesh, n, 2, rng);
    out.push_back(std::move(c));
  } else if (name == "edge" || name == "vertex") {
    out.push_back(boundary_case(prims, name, name == "vertex", {0, 0, 0}, n, rng));
  } else if (name == "far") {
    // the same surfaces moved to 10^3 ... 10^6
    for (float off : {1e3f, 1e4f, 1e5f, 1e6f})
      out.push_back(boundary_case(prims, name, (out.size() % 2) == 1, {off, off, off}, n / 4, rng));
  } else if (name == "grazing") {
    // directions within 10^-3 rad of a grid's plane
    Case c{name};
    c.mesh = prims == Prims::triangles ? scenes::grid(8, 8, {0, 0, 0}, 0.3f, rng) : scenes::quad_grid(6, 6, {0, 0, 0}, 0.3f, rng);
    for (const Vec3& p : inner(scenes::interior_points(c.mesh, n + n / 4, rng), {0, 0, 0}, 0.05f)) {
      if (c.rays.size() == n) break;
      const float a = uniform(rng, 0, 6.2831853f), e = uniform(rng, -1e-3f, 1e-3f);
      const Vec3 d{std::cos(a) * std::cos(e), std::sin(a) * std::cos(e), std::sin(e)};
      c.rays.add({p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z}, d);
    }
    out.push_back(std::move(c));
  } else if (name == "degenerate") {
    // slivers (aspect up to 10^7) and zero-area primitives: repeated and collinear vertices
    Case c{name};
    for (int k = 0; k < 32; ++k) {
      const float x = uniform(rng, -1, 1), y = uniform(rng, -1, 1), z = uniform(rng, -1, 1);
      const float w = std::pow(10.f, -uniform(rng, 1, 7));
      const auto base = static_cast<std::uint32_t>(c.mesh.positions.size());
      // a sliver of height ~w (convex, planar, in z = const), or zero area: collinear points
      const float h = k % 4 == 3 ? 0.f : w;
      c.mesh.positions.insert(c.mesh.positions.end(),
                              {{x, y, z}, {x + 1, y + h, z}, {x + 0.5f, y + 2 * h, z}, {x + 0.25f, y + 1.5f * h, z}});
      if (prims == Prims::triangles) c.mesh.add_face({base, base + 1, base + 2});
      else c.mesh.add_face({base, base + 1, base + 2, base + 3});
    }
    std::vector<Vec3> pts = scenes::edge_points(c.mesh, n / 2, rng);
    const auto more = scenes::interior_points(c.mesh, n - n / 2, rng);
    pts.insert(pts.end(), more.begin(), more.end());
    c.rays = scenes::rays_at(pts, rng, 3.f);
    out.push_back(std::move(c));
  } else if (name == "invalid") {
    Case c{name, soup(prims, rng)};
    c.rays = scenes::invalid_rays(n, rng);
    out.push_back(std::move(c));
  } else if (name == "concave" || name == "self-intersecting") {
    Case c{name};
    c.mesh = name == "concave" ? scenes::star_polygons(16, 6, rng) : scenes::self_intersecting_polygons(16, 7, rng);
    std::vector<Vec3> pts = scenes::interior_points(c.mesh, n / 2, rng);
    const auto e = scenes::edge_points(c.mesh, n - n / 2, rng);
    pts.insert(pts.end(), e.begin(), e.end());
    c.rays = scenes::rays_at(pts, rng, 3.f);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace polyhit::fuzz
