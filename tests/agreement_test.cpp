// Away from the edges every test gives the same answer: the same primitive, t within a
// few ulps, and (for the tests that report them) the same u and v.
//
// "Away from the edges" is decided in double: a ray is kept only when, for every
// primitive, its hit point is at least 10^-3 (relative) inside or outside, it meets the
// plane at more than 0.1 in cos from grazing, and no two primitives are hit within 10^-3
// in t. The primitives are well shaped (angles >= 30 degrees; evenly spread polygon
// vertices), so float errors stay near the ulp and 10^-4 bounds u and v.
#include <gtest/gtest.h>

#include <cmath>

#include "polyhit/simd/vec3.hpp"
#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

using D3 = simd::V3<double>;
using simd::v3d;
double len(D3 a) { return std::sqrt(dot(a, a)); }

// Is the ray clear of every face's boundary? Faces are convex, as vertex lists.
bool clear_of_edges(const std::vector<std::vector<Vec3>>& faces, Vec3 o, Vec3 d) {
  const D3 O = v3d(o), D = v3d(d);
  std::vector<double> ts;
  for (const auto& f : faces) {
    const D3 n = cross(v3d(f[1]) - v3d(f[0]), v3d(f[2]) - v3d(f[0]));
    const double nd = dot(n, D);
    if (std::abs(nd) < 0.1 * len(n) * len(D)) return false;  // near grazing magnifies every error
    const double t = dot(n, v3d(f[0]) - O) / nd;
    const D3 p = O + t * D;
    // signed distance to each edge line, over the face's size
    double size = 0;
    for (std::size_t k = 0; k < f.size(); ++k) size = std::max(size, len(v3d(f[k]) - v3d(f[0])));
    bool inside = true;
    for (std::size_t k = 0; k < f.size(); ++k) {
      const D3 a = v3d(f[k]), b = v3d(f[(k + 1) % f.size()]);
      const double dist = dot(cross(b - a, p - a), n) / (len(b - a) * len(n));
      if (std::abs(dist) < 1e-3 * size) return false;
      inside = inside && dist > 0;
    }
    if (inside && t >= 0) ts.push_back(t);
  }
  std::sort(ts.begin(), ts.end());
  for (std::size_t k = 1; k < ts.size(); ++k)
    if (ts[k] - ts[k - 1] < 1e-3 * std::max(1.0, ts[k])) return false;
  return true;
}

scenes::RaySet clear_rays(const scenes::Mesh& m, std::size_t n, scenes::Rng& rng) {
  std::vector<std::vector<Vec3>> faces;
  for (std::size_t f = 0; f < m.faces(); ++f) faces.push_back(m.face(f));
  scenes::RaySet out;
  while (out.size() < n) {
    const scenes::RaySet batch = scenes::rays_at(scenes::interior_points(m, 1000, rng), rng, 3.f);
    for (std::size_t i = 0; i < batch.size() && out.size() < n; ++i)
      if (clear_of_edges(faces, batch.origin(i), batch.direction(i))) out.add(batch.origin(i), batch.direction(i));
  }
  return out;
}

Rays as_rays(const scenes::RaySet& r) { return {r.ox, r.oy, r.oz, r.dx, r.dy, r.dz, r.tnear, r.tfar}; }

template <class Test, class Soup>
void expect_agreement(const Soup& soup, const scenes::RaySet& rays, std::span<const Test> tests, bool uv) {
  std::vector<Hits> results;
  for (Test t : tests) results.push_back(trace(soup, as_rays(rays), t));
  std::size_t hits = 0;
  const Hits& ref = results[0];
  for (std::size_t i = 0; i < rays.size(); ++i) {
    hits += ref.hit(i);
    for (std::size_t k = 1; k < tests.size(); ++k) {
      const Hits& h = results[k];
      ASSERT_EQ(h.prim[i], ref.prim[i]) << to_string(tests[k]) << " vs " << to_string(tests[0]) << " on ray " << i;
      if (!ref.hit(i)) continue;
      ASSERT_NEAR(h.t[i], ref.t[i], 1e-5f * ref.t[i]) << to_string(tests[k]) << " ray " << i;
      if (!uv) continue;
      ASSERT_NEAR(h.u[i], ref.u[i], 1e-4f) << to_string(tests[k]) << " ray " << i;
      ASSERT_NEAR(h.v[i], ref.v[i], 1e-4f) << to_string(tests[k]) << " ray " << i;
    }
  }
  EXPECT_GT(hits, rays.size() * 9 / 10) << "the workload should be hit-heavy";
}

TEST(Agreement, AllTriangleTestsAgreeAwayFromEdges) {
  scenes::Rng rng(11);
  const scenes::Mesh m = scenes::random_triangles(20, rng, 1.f, true);
  const TriangleSoup soup(m.positions, m.indices);
  expect_agreement<TriangleTest>(soup, clear_rays(m, 100000, rng), all_triangle_tests, true);
}

TEST(Agreement, AllPolygonTestsAgreeOnConvexPolygons) {
  scenes::Rng rng(12);
  const scenes::Mesh m = scenes::random_convex_polygons(20, 3, 16, rng, true);
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = clear_rays(m, 100000, rng);
  expect_agreement<PolygonTest>(soup, rays, all_polygon_tests, false);
  // the two that report barycentrics agree on them too
  const PolygonTest convex[] = {PolygonTest::halfspace, PolygonTest::fan_barycentric};
  const Hits a = trace(soup, as_rays(rays), convex[0]), b = trace(soup, as_rays(rays), convex[1]);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_EQ(a.fan[i], b.fan[i]) << "ray " << i;
    ASSERT_NEAR(a.u[i], b.u[i], 1e-4f) << "ray " << i;
    ASSERT_NEAR(a.v[i], b.v[i], 1e-4f) << "ray " << i;
  }
}

TEST(Agreement, ConvexPolygonTestsAgreeWithTriangleTestsOnTheFan) {
  scenes::Rng rng(13);
  const scenes::Mesh m = scenes::random_convex_polygons(10, 3, 10, rng, true);
  const PolygonSoup polys(m.positions, m.offsets, m.indices);
  std::vector<std::uint32_t> tri, fan_of, face_of;
  for (std::size_t f = 0; f < m.faces(); ++f)
    for (std::uint32_t k = 1; k + 1 < m.offsets[f + 1] - m.offsets[f]; ++k) {
      tri.insert(tri.end(), {m.indices[m.offsets[f]], m.indices[m.offsets[f] + k], m.indices[m.offsets[f] + k + 1]});
      fan_of.push_back(k - 1), face_of.push_back(static_cast<std::uint32_t>(f));
    }
  const TriangleSoup tris(m.positions, tri);
  // clear of the fan's diagonals as well as the polygons' edges
  scenes::Mesh fans;
  fans.positions = m.positions;
  for (std::size_t k = 0; k < tri.size(); k += 3) fans.add_face({tri[k], tri[k + 1], tri[k + 2]});
  const scenes::RaySet rays = clear_rays(fans, 50000, rng);
  const Hits t = trace(tris, as_rays(rays), TriangleTest::watertight);
  for (PolygonTest test : {PolygonTest::halfspace, PolygonTest::fan_barycentric}) {
    const Hits p = trace(polys, as_rays(rays), test);
    for (std::size_t i = 0; i < rays.size(); ++i) {
      ASSERT_EQ(p.hit(i), t.hit(i)) << to_string(test) << " ray " << i;
      if (!t.hit(i)) continue;
      ASSERT_EQ(p.prim[i], face_of[t.prim[i]]) << to_string(test) << " ray " << i;
      ASSERT_EQ(p.fan[i], fan_of[t.prim[i]]) << to_string(test) << " ray " << i;
      ASSERT_NEAR(p.u[i], t.u[i], 1e-4f) << to_string(test) << " ray " << i;
      ASSERT_NEAR(p.v[i], t.v[i], 1e-4f) << to_string(test) << " ray " << i;
    }
  }
}

}  // namespace
}  // namespace polyhit::testing
