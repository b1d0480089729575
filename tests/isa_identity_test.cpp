// Every ISA gives the scalar path's results bit for bit: hit, prim, fan and the bits of
// t, u and v, for every test, on 10^6 random rays and 10^5 edge- and vertex-targeted
// rays, in both layouts, with and without culling, for closest and any hit.
// An ISA this CPU lacks is skipped, not failed.
#include <gtest/gtest.h>

#include <string>

#include "scenes/scenes.hpp"
#include "support/identity.hpp"

namespace polyhit::testing {
namespace {

class IsaIdentity : public ::testing::TestWithParam<Isa> {
 protected:
  void SetUp() override {
    if (!is_supported(GetParam())) GTEST_SKIP() << "this CPU or this build lacks " << to_string(GetParam());
  }
  // 10^6 random rays and 10^5 rays at edges and vertices, plus invalid ones
  static scenes::RaySet workload(const scenes::Mesh& m, std::uint64_t seed) {
    scenes::Rng rng(seed);
    scenes::RaySet rays = scenes::random_rays(m, scaled(1000000), rng);
    rays.append(scenes::rays_at(scenes::edge_points(m, scaled(50000), rng), rng));
    rays.append(scenes::rays_at(scenes::vertex_points(m, scaled(50000), rng), rng));
    rays.append(scenes::invalid_rays(1000, rng));
    return rays;
  }
  // The targeted rays only, for the slower variants (culling, primitive lanes).
  static scenes::RaySet targeted(const scenes::RaySet& all) {
    scenes::RaySet out;
    for (std::size_t i = scaled(1000000) - scaled(100000); i < all.size(); ++i)
      out.add(all.origin(i), all.direction(i), all.tnear[i], all.tfar[i]);
    return out;
  }
  template <class Soup, class Test>
  void compare(const Soup& soup, const scenes::RaySet& all, Test test) {
    SCOPED_TRACE(std::string(to_string(test)));
    const Result ref = run(soup, all, test, Isa::scalar, false, Layout::ray_packets);
    EXPECT_EQ(mismatches(ref, run(soup, all, test, GetParam(), false, Layout::ray_packets), all), 0u);
    const scenes::RaySet few = targeted(all);
    for (bool cull : {false, true}) {
      SCOPED_TRACE(cull ? "culling" : "no culling");
      const Result fref = run(soup, few, test, Isa::scalar, cull, Layout::ray_packets);
      EXPECT_EQ(mismatches(fref, run(soup, few, test, GetParam(), cull, Layout::ray_packets), few), 0u);
      EXPECT_EQ(mismatches(fref, run(soup, few, test, GetParam(), cull, Layout::primitive_lanes), few), 0u);
    }
  }
};

TEST_P(IsaIdentity, TriangleTestsMatchScalarBitForBit) {
  scenes::Rng rng(1);
  // a random soup plus a jittered grid, so that rays meet shared edges and vertices
  scenes::Mesh m = scenes::random_triangles(12, rng);
  m.append(scenes::grid(2, 2, {-0.5f, -0.5f, 0.1f}, 0.3f, rng));
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, 2);
  for (TriangleTest t : all_triangle_tests) compare(soup, rays, t);
}

TEST_P(IsaIdentity, PolygonTestsMatchScalarBitForBit) {
  scenes::Rng rng(3);
  // convex polygons of 3 to 9 vertices: every test accepts them
  const scenes::Mesh m = scenes::random_convex_polygons(6, 3, 9, rng);
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = workload(m, 4);
  for (PolygonTest t : all_polygon_tests) compare(soup, rays, t);
}

TEST_P(IsaIdentity, ConcaveAndSelfIntersectingPolygonsMatchScalarBitForBit) {
  scenes::Rng rng(5);
  scenes::Mesh m = scenes::star_polygons(3, 4, rng);
  m.append(scenes::self_intersecting_polygons(3, 6, rng));
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = workload(m, 6);
  for (PolygonTest t : {PolygonTest::winding_angle, PolygonTest::winding, PolygonTest::crossing})
    compare(soup, rays, t);
}

// A ray's answer does not depend on the rays that share its packet: in packets of mixed
// dominant axes (where the sheared tests permute each lane's components: by register
// permutes on AVX2 and AVX-512, by selects on SSE4.2) every ray gets the bits it gets in
// a packet of its own (where the permutation is packet-uniform).
template <class Soup, class Test>
void expect_packet_independent(const Soup& soup, const scenes::Mesh& m, Test test, Isa isa) {
  SCOPED_TRACE(std::string(to_string(test)));
  const scenes::RaySet rays = aimed_workload(m, 400, 8, 20);
  const Result together = run(soup, rays, test, isa, false, Layout::ray_packets);
  Result alone{Hits(rays.size()), std::vector<std::uint8_t>(rays.size())};
  for (std::size_t i = 0; i < rays.size(); ++i) {
    scenes::RaySet one;
    one.add(rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]);
    const Result r = run(soup, one, test, isa, false, Layout::ray_packets);
    alone.hits.t[i] = r.hits.t[0], alone.hits.u[i] = r.hits.u[0], alone.hits.v[i] = r.hits.v[0];
    alone.hits.prim[i] = r.hits.prim[0], alone.hits.fan[i] = r.hits.fan[0], alone.any[i] = r.any[0];
  }
  EXPECT_EQ(mismatches(alone, together, rays), 0u);
}

TEST_P(IsaIdentity, EachRayGetsInAMixedPacketWhatItGetsAlone) {
  scenes::Rng rng(7);
  scenes::Mesh tris = scenes::random_triangles(12, rng);
  tris.append(scenes::grid(2, 2, {-0.5f, -0.5f, 0.1f}, 0.3f, rng));
  const TriangleSoup triangles(tris.positions, tris.indices);
  for (TriangleTest t : all_triangle_tests) expect_packet_independent(triangles, tris, t, GetParam());
  const scenes::Mesh polys = scenes::random_convex_polygons(6, 3, 9, rng);
  const PolygonSoup polygons(polys.positions, polys.offsets, polys.indices);
  for (PolygonTest t : all_polygon_tests) expect_packet_independent(polygons, polys, t, GetParam());
}

INSTANTIATE_TEST_SUITE_P(EveryIsa, IsaIdentity, ::testing::ValuesIn(all_isas),
                         [](const auto& info) { return std::string(to_string(info.param)); });

}  // namespace
}  // namespace polyhit::testing
