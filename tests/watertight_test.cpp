// Rays through the shared edges and vertices of a fan and of a grid are claimed by exactly
// one primitive, at offsets 1, 10^3 and 10^5: no cracks, no double hits. Claims are
// counted with one query per primitive, so a second claimant cannot hide behind the first.
#include <gtest/gtest.h>

#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

struct Claims {
  std::size_t cracks = 0, doubles = 0;
};

template <class Test>
Claims count_claims(const scenes::Mesh& m, const scenes::RaySet& rays, Test test) {
  std::vector<int> claims(rays.size(), 0);
  const testing::Rays r{rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz, rays.tnear, rays.tfar};
  for (std::size_t f = 0; f < m.faces(); ++f) {
    const std::vector<Vec3> face = m.face(f);
    Hits h(0);
    if constexpr (std::is_same_v<Test, PolygonTest>) h = trace(make_polygons({face}), r, test);
    else h = trace(make_triangles(face), r, test);
    for (std::size_t i = 0; i < rays.size(); ++i) claims[i] += h.hit(i);
  }
  Claims c;
  for (int n : claims) c.cracks += n == 0, c.doubles += n > 1;
  return c;
}

// Rays at points on the interior edges and vertices, from the front and the back; the
// points are of the float geometry, so they lie exactly on shared edges' lines only
// where rounding allows, and otherwise within an ulp of them: the hardest case. The
// rays keep at least 0.2 in cos from grazing, so that the rounding of their origins far
// from 0 moves their lines by far less than the mesh's size: each line truly crosses
// the mesh, and a primitive must claim it.
scenes::RaySet boundary_rays(const scenes::Mesh& m, Vec3 centre, float keep, scenes::Rng& rng) {
  std::vector<Vec3> targets;
  for (const Vec3& p : scenes::edge_points(m, 4000, rng))
    if (std::abs(p.x - centre.x) < keep && std::abs(p.y - centre.y) < keep) targets.push_back(p);
  for (const Vec3& p : scenes::vertex_points(m, 2000, rng))
    if (std::abs(p.x - centre.x) < keep && std::abs(p.y - centre.y) < keep) targets.push_back(p);
  return scenes::rays_at(targets, rng, 2.f, {0, 0, 1}, 0.2f);
}

class Watertight : public ::testing::TestWithParam<float> {};

TEST_P(Watertight, SharedEdgesAndVerticesOfAGridHitExactlyOneTriangle) {
  scenes::Rng rng(21);
  const float offset = GetParam();
  const scenes::Mesh m = scenes::grid(8, 8, {offset, offset, offset}, 0.3f, rng);
  const scenes::RaySet rays = boundary_rays(m, {offset + 0.5f, offset + 0.5f, offset}, 0.45f, rng);
  ASSERT_GT(rays.size(), 3000u);
  const Claims c = count_claims(m, rays, TriangleTest::watertight);
  EXPECT_EQ(c.cracks, 0u);
  EXPECT_EQ(c.doubles, 0u);
}

TEST_P(Watertight, SharedCentreOfAFanHitsExactlyOneTriangle) {
  scenes::Rng rng(22);
  const float offset = GetParam();
  const scenes::Mesh m = scenes::fan(7, {offset, offset, offset});
  // every ray through the shared centre vertex, from every direction, plus the spokes
  scenes::RaySet rays = scenes::rays_at(std::vector<Vec3>(2000, m.positions[0]), rng, 2.f, {0, 0, 1}, 0.2f);
  rays.append(boundary_rays(m, m.positions[0], 0.5f, rng));
  const Claims c = count_claims(m, rays, TriangleTest::watertight);
  EXPECT_EQ(c.cracks, 0u);
  EXPECT_EQ(c.doubles, 0u);
}

TEST_P(Watertight, WindingPartitionsAGridOfQuadsAndAFanOfPolygons) {
  scenes::Rng rng(23);
  const float offset = GetParam();
  const scenes::Mesh quads = scenes::quad_grid(6, 6, {offset, offset, offset}, 0.3f, rng);
  const Claims q = count_claims(quads, boundary_rays(quads, {offset + 0.5f, offset + 0.5f, offset}, 0.4f, rng),
                                PolygonTest::winding);
  EXPECT_EQ(q.cracks, 0u);
  EXPECT_EQ(q.doubles, 0u);
  const scenes::Mesh wedges = scenes::polygon_fan(5, 4, {offset, offset, offset});
  scenes::RaySet rays = scenes::rays_at(std::vector<Vec3>(2000, wedges.positions[0]), rng, 2.f, {0, 0, 1}, 0.2f);
  rays.append(boundary_rays(wedges, wedges.positions[0], 0.5f, rng));
  const Claims w = count_claims(wedges, rays, PolygonTest::winding);
  EXPECT_EQ(w.cracks, 0u);
  EXPECT_EQ(w.doubles, 0u);
}

INSTANTIATE_TEST_SUITE_P(Offsets, Watertight, ::testing::Values(1.f, 1e3f, 1e5f), [](const auto& info) {
  return "offset_" + std::to_string(static_cast<long>(info.param));
});

}  // namespace
}  // namespace polyhit::testing
