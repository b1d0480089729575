// Rays through the shared edges and vertices of a fan and of a grid are claimed by exactly
// one primitive, at offsets 1, 10^3 and 10^5: no cracks, no double hits. Claims are
// counted with one query per primitive, so a second claimant cannot hide behind the first.
#include <gtest/gtest.h>

#include "scenes/scenes.hpp"
#include "support/identity.hpp"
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

// An edge function is the difference of two products; where both overflow float with
// one sign it is inf - inf, NaN, and only its exact sign (in double, where float's range
// squared fits) can say whether the edge crosses. Every ISA and scene model agrees.
template <class Soup, class Test>
void expect_in_every_model(const Soup& soup, Vec3 o, Vec3 d, Test test, bool hit, float t) {
  scenes::RaySet rays;
  rays.add(o, d);
  for (Model model : {Model::soup, Model::blocks, Model::embree})
    for (Isa isa : supported_isas())
      for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes}) {
        const Result r = run(soup, rays, test, isa, false, layout, model);
        SCOPED_TRACE(std::string(to_string(model)) + " " + std::string(to_string(isa)) +
                     (layout == Layout::ray_packets ? " ray packets" : " primitive lanes"));
        ASSERT_EQ(r.hits.hit(0), hit);
        EXPECT_EQ(r.any[0] != 0, hit);
        if (hit) EXPECT_EQ(r.hits.t[0], t);
      }
}

TEST(EdgeFunctions, ThatOverflowFloatTakeTheirExactSign) {
  // A thin triangle 2.8 * 10^20 long around the ray: its edge from (-1, 1) to (1, -1)
  // (times 10^20) crosses the +x half-line with both products of its edge function at
  // +inf. (Its Newell normal, twice its area, stays within float.)
  const PolygonSoup thin = make_polygons({{{-1e20f, 1.0000001e20f, 0}, {1e20f, -1e20f, 0}, {-1e17f, -1e17f, 0}}});
  expect_in_every_model(thin, {0, 0, -1}, {0, 0, 1}, PolygonTest::winding, true, 1.f);
  // A sliver 7 * 10^29 long on the x axis and a ray 7.7 * 10^26 above it (a libFuzzer
  // find): in sheared space one edge is NaN, and the crossings left standing made a
  // winding of -1, a hit where the ray passes far from the sliver, which the blocks'
  // boxes then culled.
  const PolygonSoup sliver = make_polygons({{{-6.835387476683075e+29f, 6.64690700980552e-33f, 2.993264219597458e-17f},
                                              {1.4144929353854849e-19f, 1.183676812815173e-41f, 6.65050034909919e-33f},
                                              {3.0227529474386997e+24f, 8.725100810210614e-39f, 1.800388266964525e-41f}}});
  expect_in_every_model(sliver, {1.3563156426940112e-19f, 1.3563156426940112e-19f, 7.743193486464114e+26f}, point_ray,
                        PolygonTest::winding, false, 0.f);
}

}  // namespace
}  // namespace polyhit::testing
