// Hand-computed cases for every polygon test, on every ISA this CPU has.
//
// The polygon is the unit square V0 = (0,0,0), V1 = (1,0,0), V2 = (1,1,0), V3 = (0,1,0):
// its Newell normal is +z, so a ray from (x, y, 1) along -z is a front-face hit at t = 1.
// The convex-only tests report the fan triangle (V0, V[f+1], V[f+2]) and its u, v.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

const std::vector<Vec3> unit_square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

struct Param {
  PolygonTest test;
  Isa isa;
};

class PolygonCases : public ::testing::TestWithParam<Param> {
 protected:
  void SetUp() override {
    if (!is_supported(GetParam().isa)) GTEST_SKIP() << "this CPU or this build lacks " << to_string(GetParam().isa);
  }
  PolygonTest test() const { return GetParam().test; }
  Hits one(Vec3 o, Vec3 d, float tn = 0.f, float tf = inf, bool cull = false,
           const std::vector<Vec3>& poly = unit_square) {
    const PolygonSoup soup = make_polygons({poly});
    Rays rays;
    rays.add(o, d, tn, tf);
    Hits a = trace(soup, rays, test(), GetParam().isa, cull, Layout::ray_packets);
    Hits b = trace(soup, rays, test(), GetParam().isa, cull, Layout::primitive_lanes);
    EXPECT_EQ(a.prim[0], b.prim[0]);
    EXPECT_EQ(a.fan[0], b.fan[0]);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.t[0]), std::bit_cast<std::uint32_t>(b.t[0]));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.u[0]), std::bit_cast<std::uint32_t>(b.u[0]));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.v[0]), std::bit_cast<std::uint32_t>(b.v[0]));
    return a;
  }
  // A hit at t; the convex-only tests must also report fan triangle `fan` and (u, v).
  void expect_hit(const Hits& h, float t, std::uint32_t fan = 0, float u = 0, float v = 0) {
    ASSERT_EQ(h.prim[0], 0u);
    EXPECT_NEAR(h.t[0], t, 1e-6f);
    if (reports_barycentrics(test())) {
      EXPECT_EQ(h.fan[0], fan);
      EXPECT_NEAR(h.u[0], u, 1e-6f);
      EXPECT_NEAR(h.v[0], v, 1e-6f);
    } else {
      EXPECT_EQ(h.u[0], 0.f);
      EXPECT_EQ(h.v[0], 0.f);
    }
  }
  void expect_miss(const Hits& h) {
    EXPECT_EQ(h.prim[0], no_hit);
    EXPECT_EQ(h.t[0], inf);
  }
};

TEST_P(PolygonCases, InteriorPointsAreHitWithTheirFanTriangle) {
  // below the diagonal V0-V2: fan triangle 0 = (V0, V1, V2), p = u V1 + v V2
  expect_hit(one({0.6f, 0.3f, 1}, {0, 0, -1}), 1.f, 0, 0.3f, 0.3f);
  // above it: fan triangle 1 = (V0, V2, V3)
  expect_hit(one({0.3f, 0.6f, 1}, {0, 0, -1}), 1.f, 1, 0.3f, 0.3f);
}

TEST_P(PolygonCases, BackFaceIsHitWithoutCullingAndDroppedWithIt) {
  expect_hit(one({0.6f, 0.3f, -2}, {0, 0, 1}), 2.f, 0, 0.3f, 0.3f);
  expect_miss(one({0.6f, 0.3f, -2}, {0, 0, 1}, 0.f, inf, true));
  expect_hit(one({0.6f, 0.3f, 2}, {0, 0, -1}, 0.f, inf, true), 2.f, 0, 0.3f, 0.3f);
}

// Points exactly on the boundary, and who owns them:
//  - halfspace and fan_barycentric are inclusive: every edge and vertex.
//  - crossing shifts P to (x - eps, y + delta) (E = 0 counts; a vertex level with P is
//    below it): it owns the bottom and right edges and vertex V1.
//  - winding works in the ray's sheared space, which for a ray along -z swaps x and y;
//    its shift moves P to (x + delta, y - eps): it owns the left and top edges and V3.
//  - winding_angle sums to exactly +-pi on an edge, so its answer there is unspecified;
//    at a vertex the sum is the interior angle, pi/2: outside.
struct Boundary {
  const char* name;
  float x, y;
  bool crossing, winding;
  std::uint32_t fan_halfspace, fan_barycentric;
};
const Boundary boundary_points[] = {
    {"bottom edge", 0.5f, 0.f, true, false, 0, 0}, {"right edge", 1.f, 0.5f, true, false, 0, 0},
    {"top edge", 0.5f, 1.f, false, true, 1, 1},    {"left edge", 0.f, 0.5f, false, true, 1, 1},
    {"V0", 0.f, 0.f, false, false, 1, 0},          {"V1", 1.f, 0.f, true, false, 0, 0},
    {"V2", 1.f, 1.f, false, false, 1, 0},          {"V3", 0.f, 1.f, false, true, 1, 1},
};

TEST_P(PolygonCases, BoundaryPointsFollowTheTestsRule) {
  for (const Boundary& b : boundary_points) {
    SCOPED_TRACE(b.name);
    const Hits h = one({b.x, b.y, 1}, {0, 0, -1});
    const bool vertex = b.name[0] == 'V';
    switch (test()) {
      case PolygonTest::crossing: b.crossing ? expect_hit(h, 1.f) : expect_miss(h); break;
      case PolygonTest::winding: b.winding ? expect_hit(h, 1.f) : expect_miss(h); break;
      case PolygonTest::winding_angle:
        if (vertex) expect_miss(h);
        break;
      case PolygonTest::exact:
        // the tie rule: d = -z, so the line moves by +eps1 x and +eps2 y (eps2 << eps1), and
        // a boundary point of the unit square is claimed where that moved point is inside;
        // its fan triangle is the one the moved point lies in (below the diagonal y = x:
        // fan 0, the first to be crossed)
        if (b.x < 1 && b.y < 1) {
          const std::uint32_t fan = b.y <= b.x ? 0 : 1;
          // p = u V[fan+1] + v V[fan+2], solved in the plane
          const Vec3 p1 = unit_square[fan + 1], p2 = unit_square[fan + 2];
          const float det = p1.x * p2.y - p1.y * p2.x;
          expect_hit(h, 1.f, fan, (b.x * p2.y - b.y * p2.x) / det, (p1.x * b.y - p1.y * b.x) / det);
        } else {
          expect_miss(h);
        }
        break;
      case PolygonTest::halfspace:
      case PolygonTest::fan_barycentric: {
        ASSERT_EQ(h.prim[0], 0u);
        const std::uint32_t fan = test() == PolygonTest::halfspace ? b.fan_halfspace : b.fan_barycentric;
        EXPECT_EQ(h.fan[0], fan);
        // p = (1-u-v) V0 + u V[fan+1] + v V[fan+2] must give back the point
        const Vec3 p1 = unit_square[fan + 1], p2 = unit_square[fan + 2];
        EXPECT_NEAR(h.u[0] * p1.x + h.v[0] * p2.x, b.x, 1e-6f);
        EXPECT_NEAR(h.u[0] * p1.y + h.v[0] * p2.y, b.y, 1e-6f);
        break;
      }
    }
  }
}

TEST_P(PolygonCases, JustOutsideEachEdgeMisses) {
  for (Vec3 o : {Vec3{0.5f, -1e-4f, 1}, Vec3{1 + 1e-4f, 0.5f, 1}, Vec3{0.5f, 1 + 1e-4f, 1}, Vec3{-1e-4f, 0.5f, 1}})
    expect_miss(one(o, {0, 0, -1}));
}

TEST_P(PolygonCases, DepthRangeIsInclusiveAtBothEnds) {
  expect_miss(one({0.6f, 0.3f, -1}, {0, 0, -1}));
  expect_miss(one({0.6f, 0.3f, 1}, {0, 0, -1}, 0.f, 0.5f));
  expect_hit(one({0.6f, 0.3f, 1}, {0, 0, -1}, 0.f, 1.f), 1.f, 0, 0.3f, 0.3f);
  expect_hit(one({0.6f, 0.3f, 1}, {0, 0, -1}, 1.f, 1.f), 1.f, 0, 0.3f, 0.3f);
}

TEST_P(PolygonCases, RaysParallelToThePlaneMiss) {
  expect_miss(one({-1, 0.5f, 0}, {1, 0, 0}));
  expect_miss(one({-1, 0.5f, 1}, {1, 0, 0}));
}

TEST_P(PolygonCases, ZeroAreaPolygonsMiss) {
  expect_miss(one({0.5f, 0, 1}, {0, 0, -1}, 0.f, inf, false, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));
  expect_miss(one({0.f, 0, 1}, {0, 0, -1}, 0.f, inf, false, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}, {0, 0, 0}}));
}

TEST_P(PolygonCases, InvalidRaysMissWithoutNaN) {
  const Vec3 o{0.6f, 0.3f, 1}, d{0, 0, -1};
  expect_miss(one({nan, o.y, o.z}, d));
  expect_miss(one({o.x, -inf, o.z}, d));
  expect_miss(one(o, {nan, 0, -1}));
  expect_miss(one(o, {0, 0, 0}));
  expect_miss(one(o, d, nan, 1.f));
  expect_miss(one(o, d, 3.f, 2.f));
}

TEST_P(PolygonCases, TiltedHexagonIsHitAtItsPlane) {
  // a regular hexagon of radius 1 around (1, 2, 3) in the plane x + y + z = 6
  std::vector<Vec3> hex;
  const float s = 0.70710678f, r = 0.40824829f;  // e1 = (1,-1,0)/sqrt2, e2 = (1,1,-2)/sqrt6
  for (int i = 0; i < 6; ++i) {
    const float c = std::cos(i * 1.04719755f), n = std::sin(i * 1.04719755f);
    hex.push_back({1 + c * s + n * r, 2 - c * s + n * r, 3 - 2 * n * r});
  }
  const Hits h = one({1, 2, 3 + 5}, {0, 0, -1}, 0.f, inf, false, hex);
  ASSERT_EQ(h.prim[0], 0u);
  EXPECT_NEAR(h.t[0], 5.f, 1e-5f);
  expect_miss(one({3, 4, 8}, {0, 0, -1}, 0.f, inf, false, hex));
}

// The unit square's case scaled by powers of two from 2^-45 to 2^40, the square and the
// ray's origin alike, is the unit case exactly: t scales with it, u and v do not. (Beyond
// that range the products of three coordinates leave float: README, "Semantics".)
TEST_P(PolygonCases, TheUnitCaseHoldsAtEveryScaleFrom2ToTheMinus45To2ToThe40) {
  for (int e = -45; e <= 40; e += 5) {
    const float s = std::ldexp(1.f, e);
    SCOPED_TRACE("scale 2^" + std::to_string(e));
    std::vector<Vec3> square;
    for (const Vec3& v : unit_square) square.push_back({v.x * s, v.y * s, v.z * s});
    const Hits h = one({0.75f * s, 0.5f * s, s}, {0, 0, -1}, 0.f, inf, false, square);
    ASSERT_EQ(h.prim[0], 0u);
    EXPECT_NEAR(h.t[0] / s, 1.f, 1e-6f);
    if (reports_barycentrics(test())) {
      // the fan triangle (V0, V1, V2) holds (0.75, 0.5): u = 0.25, v = 0.5
      EXPECT_EQ(h.fan[0], 0u);
      EXPECT_NEAR(h.u[0], 0.25f, 1e-6f);
      EXPECT_NEAR(h.v[0], 0.5f, 1e-6f);
    }
    expect_miss(one({1.25f * s, 0.5f * s, s}, {0, 0, -1}, 0.f, inf, false, square));
  }
}

std::vector<Param> all_params() {
  std::vector<Param> out;
  for (PolygonTest t : all_polygon_tests)
    for (Isa isa : all_isas) out.push_back({t, isa});
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryTestAndIsa, PolygonCases, ::testing::ValuesIn(all_params()), [](const auto& info) {
  return std::string(to_string(info.param.test)) + "_" + std::string(to_string(info.param.isa));
});

// The guarantees each test declares (TestTraits, from its method), as the README states them.
TEST(TestTraits, SayWhatEachTestGuarantees) {
  for (TriangleTest t : all_triangle_tests) {
    const TestTraits k = traits(t);
    EXPECT_TRUE(k.reports_barycentrics) << to_string(t);
    EXPECT_EQ(k.partitions_shared_edges, t == TriangleTest::watertight || t == TriangleTest::exact) << to_string(t);
    EXPECT_EQ(k.exact, t == TriangleTest::exact) << to_string(t);
    EXPECT_FALSE(k.convex_only || k.even_odd_fill) << to_string(t);
  }
  for (PolygonTest t : all_polygon_tests) {
    const TestTraits k = traits(t);
    const bool convex = t == PolygonTest::halfspace || t == PolygonTest::fan_barycentric;
    EXPECT_EQ(k.convex_only, convex) << to_string(t);
    EXPECT_EQ(k.reports_barycentrics, convex || t == PolygonTest::exact) << to_string(t);
    EXPECT_EQ(k.partitions_shared_edges, t == PolygonTest::winding || t == PolygonTest::exact) << to_string(t);
    EXPECT_EQ(k.exact, t == PolygonTest::exact) << to_string(t);
    EXPECT_EQ(k.even_odd_fill, t == PolygonTest::crossing) << to_string(t);
  }
}

}  // namespace
}  // namespace polyhit::testing
