// TriangleTest::exact: what real arithmetic decides, where the float tests cannot.
// Each case runs on every ISA this CPU has, in both layouts and every scene model.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "polyhit/triangle/exact_lane.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

// The closest hit of every ray, checked identical over ISAs, layouts and models.
Hits exact_hits(const TriangleSoup& soup, const Rays& rays) {
  std::optional<Hits> first;
  for (Isa isa : supported_isas())
    for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes})
      for (Model model : {Model::soup, Model::blocks, Model::embree}) {
        Hits h(rays.size());
        TriangleOptions o;
        o.test = TriangleTest::exact, o.isa = isa, o.layout = layout, o.model = model;
        intersect(soup, rays.view(), h.view(), o);
        if (!first) {
          first = h;
          continue;
        }
        for (std::size_t i = 0; i < rays.size(); ++i) {
          SCOPED_TRACE(std::string(to_string(isa)) + " ray " + std::to_string(i));
          EXPECT_EQ(h.prim[i], first->prim[i]);
          EXPECT_EQ(bits(h.t[i]), bits(first->t[i]));
          EXPECT_EQ(bits(h.u[i]), bits(first->u[i]));
          EXPECT_EQ(bits(h.v[i]), bits(first->v[i]));
        }
      }
  return *first;
}

// How many of the triangles, each alone, the ray hits.
int claims(const std::vector<Vec3>& corners, const Rays& rays, std::size_t i) {
  int n = 0;
  for (std::size_t f = 0; f < corners.size(); f += 3) {
    Rays one;
    one.add(rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]);
    n += exact_hits(make_triangles({corners[f], corners[f + 1], corners[f + 2]}), one).hit(0);
  }
  return n;
}

// Rays exactly through p from a few directions, none parallel to the z = 0 plane.
Rays through(Vec3 p) {
  Rays r;
  for (const Vec3 d : {Vec3{0, 0, -1}, Vec3{0.5f, 0.25f, -1}, Vec3{-0.75f, 0.5f, -1}, Vec3{0.25f, -1, -0.5f},
                       Vec3{1, 1, -0.125f}, Vec3{0, 0, 1}})
    r.add({p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z}, d);  // o + 2 d = p, exactly (powers of two)
  return r;
}

TEST(ExactTest, ALineThroughASharedEdgeIsClaimedByExactlyOneTriangle) {
  // the unit square, split along its diagonal (0,0)-(1,1); both triangles counterclockwise
  const std::vector<Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const Vec3 p : {Vec3{0.5f, 0.5f, 0}, Vec3{0.25f, 0.25f, 0}, Vec3{0.75f, 0.75f, 0}}) {
    const Rays rays = through(p);
    for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(claims(square, rays, i), 1) << "ray " << i;
  }
}

TEST(ExactTest, ALineThroughASharedVertexIsClaimedByExactlyOneTriangleOfTheFan) {
  // six triangles around the origin, a flat hexagon
  std::vector<Vec3> fan;
  const Vec3 ring[6] = {{1, 0, 0}, {0.5f, 1, 0}, {-0.5f, 1, 0}, {-1, 0, 0}, {-0.5f, -1, 0}, {0.5f, -1, 0}};
  for (int k = 0; k < 6; ++k) fan.insert(fan.end(), {Vec3{0, 0, 0}, ring[k], ring[(k + 1) % 6]});
  const Rays rays = through({0, 0, 0});
  for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(claims(fan, rays, i), 1) << "ray " << i;
  // through a vertex of the rim, the moved line may pass just outside the hexagon: one
  // claim or none, never two
  const Rays rim = through(ring[1]);
  for (std::size_t i = 0; i < rim.size(); ++i) EXPECT_LE(claims(fan, rim, i), 1) << "rim ray " << i;
}

TEST(ExactTest, TheCloserHitWinsEvenWhenBothRoundToTheSameT) {
  // triangle 0 lies in z = 1; triangle 1 rises with x, to z = 1 + 2^-30 at x = 2^-10. From
  // z = 2 straight down the hits are at t = 1 and t = 1 - 2^-30: both round to 1.0f, and
  // only exact arithmetic sees that triangle 1, the higher index, is closer.
  const float x = 0x1p-10f;
  const std::vector<Vec3> tris = {{-1, -1, 1}, {1, -1, 1}, {0, 1, 1}, {0, -1, 1}, {1, 0, 1 + 0x1p-20f}, {0, 1, 1}};
  Rays rays;
  rays.add({x, 0, 2}, {0, 0, -1});
  rays.add({x, 0, 0}, {0, 0, 1});  // from below, triangle 0 is the closer one
  const TriangleSoup soup = make_triangles(tris);
  const Hits h = exact_hits(soup, rays);
  EXPECT_EQ(h.prim[0], 1u);
  EXPECT_EQ(h.t[0], 1.f);
  EXPECT_EQ(h.prim[1], 0u);
  EXPECT_EQ(h.t[1], 1.f);
  // and all_hits lists the two in exact order, so its first record is the closest hit
  AllHits all;
  TriangleOptions o;
  o.test = TriangleTest::exact;
  all_hits(soup, rays.view(), all, o);
  ASSERT_EQ(all.of(0).size(), 2u);
  EXPECT_EQ(all.of(0)[0].prim, 1u);
  EXPECT_EQ(all.of(0)[1].prim, 0u);
  ASSERT_EQ(all.of(1).size(), 2u);
  EXPECT_EQ(all.of(1)[0].prim, 0u);
  EXPECT_EQ(all.of(1)[1].prim, 1u);
}

TEST(ExactTest, TUAndVAreCorrectlyRounded) {
  // t = 1/3, u = 1/3 and v = 1/6 exactly: the floats nearest to them
  // the triangle (0,0,0), (3,0,0), (0,6,0): a ray from (1, 1, 1) along (0, 0, -3) hits at
  // t = 1/3 with u = 1/3 and v = 1/6
  Rays rays;
  rays.add({1, 1, 1}, {0, 0, -3});
  const Hits h = exact_hits(make_triangles({{0, 0, 0}, {3, 0, 0}, {0, 6, 0}}), rays);
  ASSERT_EQ(h.prim[0], 0u);
  EXPECT_EQ(bits(h.t[0]), bits(0x1.555556p-2f));  // 1/3 to nearest
  EXPECT_EQ(bits(h.u[0]), bits(0x1.555556p-2f));
  EXPECT_EQ(bits(h.v[0]), bits(0x1.555556p-3f));  // 1/6
}

TEST(ExactTest, TheSlowLevelsRunOnlyWhereTheFilterCannotDecide) {
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  TriangleOptions o;
  o.test = TriangleTest::exact;
  const auto run = [&](Vec3 p) {
    Rays rays;
    for (int k = 0; k < 64; ++k) rays.add({p.x, p.y, 1}, {0, 0, -1});
    Hits h(rays.size());
    triangle::exact_lane::reset_fallbacks();
    intersect(soup, rays.view(), h.view(), o);
    return triangle::exact_lane::fallbacks();
  };
  EXPECT_EQ(run({0.25f, 0.25f, 0}).decide, 0u);  // well inside: the float filter decides
  const auto edge = run({0.5f, 0.f, 0});          // exactly on edge AB: s = 0
  EXPECT_EQ(edge.decide, 64u);
  EXPECT_EQ(edge.decide_gmp, 64u);  // a zero sign is for GMP and the tie rule
}

}  // namespace
}  // namespace polyhit::testing
