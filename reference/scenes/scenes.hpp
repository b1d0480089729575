// reference/scenes/scenes.hpp: deterministic scenes and ray workloads, shared by the
// tests, the fuzz, the sweeps and the benchmarks.
#pragma once

#include <cstdint>
#include <random>
#include <string_view>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::scenes {

using Rng = std::mt19937_64;

// FNV-1a (64 bits) of a name: the seed offset of a named workload or sweep, the same on
// every standard library (std::hash is not).
constexpr std::uint64_t stable_hash(std::string_view s) {
  std::uint64_t h = 0xcbf29ce484222325u;
  for (const char c : s) h = (h ^ static_cast<unsigned char>(c)) * 0x100000001b3u;
  return h;
}

// An indexed mesh or soup; polygons use offsets (triangles: every 3).
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> indices;
  std::vector<std::uint32_t> offsets{0};  // polygons only
  std::size_t faces() const { return offsets.size() - 1; }
  void add_face(std::initializer_list<std::uint32_t> f);
  void add_face(const std::vector<std::uint32_t>& f);
  std::vector<Vec3> face(std::size_t f) const;
  void append(const Mesh& other);  // other's faces after these, with their own vertices
};

struct RaySet {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  void add(Vec3 o, Vec3 d, float tn = 0.f, float tf = std::numeric_limits<float>::infinity());
  std::size_t size() const { return ox.size(); }
  RayView view() const;
  Vec3 origin(std::size_t i) const { return {ox[i], oy[i], oz[i]}; }
  Vec3 direction(std::size_t i) const { return {dx[i], dy[i], dz[i]}; }
  void append(const RaySet& other);
};

// ---- triangle scenes ----
// With `well_shaped`, every triangle has all angles >= 30 degrees.
Mesh random_triangles(std::size_t n, Rng& rng, float size = 1.f, bool well_shaped = false);
// A jittered (nx x ny)-cell grid of triangle pairs in the plane z = 0, moved by `offset`.
Mesh grid(int nx, int ny, Vec3 offset, float jitter, Rng& rng);
// n triangles around a shared centre vertex (a closed disc), moved by `offset`.
Mesh fan(int n, Vec3 offset, float radius = 1.f);
// A subdivided icosahedron: a closed mesh of 20 * 4^level triangles.
Mesh sphere(int level, Vec3 centre, float radius);
// A closed torus about the z axis through `centre`: (nu x nv) quads, each split into two
// triangles, outward normals.
Mesh torus(int nu, int nv, Vec3 centre, float major, float minor);
// The box [lo, hi] as 6 quads with outward normals (its faces are exactly axis-aligned).
Mesh box(Vec3 lo, Vec3 hi);

// ---- polygon scenes ----
// Vertices at random angles on a random ellipse; with `well_shaped`, at evenly spaced
// angles (jittered by a third of the spacing) on an ellipse of axis ratio >= 0.7.
Mesh random_convex_polygons(std::size_t n, int min_vertices, int max_vertices, Rng& rng, bool well_shaped = false);
Mesh star_polygons(std::size_t n, int points, Rng& rng);             // star-shaped, concave
Mesh self_intersecting_polygons(std::size_t n, int vertices, Rng& rng);
Mesh quad_grid(int nx, int ny, Vec3 offset, float jitter, Rng& rng);  // planar quads sharing edges
Mesh polygon_fan(int wedges, int arc_vertices, Vec3 offset);          // convex wedges around one vertex

// ---- rays ----
// Rays from random origins around the scene's box, aimed at random points of it.
RaySet random_rays(const Mesh& m, std::size_t n, Rng& rng);
// Rays aimed at `targets` from random directions, starting `distance` away. With a
// `normal`, only directions at least `min_cos` away from grazing its plane.
RaySet rays_at(const std::vector<Vec3>& targets, Rng& rng, float distance = 2.f, Vec3 normal = {0, 0, 0},
               float min_cos = 0.f);
// Points of the faces: inside (random barycentric), on edges, on vertices.
std::vector<Vec3> interior_points(const Mesh& m, std::size_t n, Rng& rng);
std::vector<Vec3> edge_points(const Mesh& m, std::size_t n, Rng& rng);
std::vector<Vec3> vertex_points(const Mesh& m, std::size_t n, Rng& rng);
// A mix of invalid rays: NaN, inf, zero direction, tnear > tfar.
RaySet invalid_rays(std::size_t n, Rng& rng);

// The mesh's bounding box.
void bounds(const Mesh& m, Vec3& lo, Vec3& hi);

}  // namespace polyhit::scenes
