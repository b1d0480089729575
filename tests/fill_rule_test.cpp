// winding and crossing on concave and self-intersecting polygons: nonzero against even-odd.
#include <gtest/gtest.h>

#include <cmath>

#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

// A regular pentagram {5/2} of radius 1 in z = 0: its centre pentagon is wound twice.
std::vector<Vec3> pentagram() {
  std::vector<Vec3> p;
  for (int k = 0; k < 5; ++k) {
    const float a = 1.5707963f + 2.5132741f * k;  // steps of 4 pi / 5: every second vertex of a pentagon
    p.push_back({std::cos(a), std::sin(a), 0});
  }
  return p;
}

bool hits(const PolygonSoup& soup, PolygonTest test, Vec3 at) {
  Rays rays;
  rays.add({at.x, at.y, 1}, {0, 0, -1});
  return trace(soup, rays, test).hit(0);
}

TEST(FillRules, PentagramCentreIsInsideForNonzeroAndOutsideForEvenOdd) {
  const PolygonSoup soup = make_polygons({pentagram()});
  EXPECT_TRUE(hits(soup, PolygonTest::winding, {0, 0, 0}));
  EXPECT_TRUE(hits(soup, PolygonTest::winding_angle, {0, 0, 0}));
  EXPECT_FALSE(hits(soup, PolygonTest::crossing, {0, 0, 0}));
}

TEST(FillRules, PentagramPointsAreInsideForBothRules) {
  const PolygonSoup soup = make_polygons({pentagram()});
  const Vec3 tip{0, 0.8f, 0};  // inside the top point, wound once
  for (PolygonTest t : {PolygonTest::winding, PolygonTest::winding_angle, PolygonTest::crossing})
    EXPECT_TRUE(hits(soup, t, tip)) << to_string(t);
  const Vec3 between{0.5f, 0.6f, 0};  // between two points: outside
  for (PolygonTest t : {PolygonTest::winding, PolygonTest::winding_angle, PolygonTest::crossing})
    EXPECT_FALSE(hits(soup, t, between)) << to_string(t);
}

TEST(FillRules, ConcaveNotchIsOutsideForEveryRule) {
  // a U shape: the notch (0.5, 0.75) is outside, the arms and base inside
  const PolygonSoup soup = make_polygons({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.7f, 1, 0}, {0.7f, 0.5f, 0},
                                           {0.3f, 0.5f, 0}, {0.3f, 1, 0}, {0, 1, 0}}});
  EXPECT_FALSE(soup.is_convex(0));
  for (PolygonTest t : {PolygonTest::winding, PolygonTest::winding_angle, PolygonTest::crossing}) {
    EXPECT_FALSE(hits(soup, t, {0.5f, 0.75f, 0})) << to_string(t);
    EXPECT_TRUE(hits(soup, t, {0.15f, 0.8f, 0})) << to_string(t);
    EXPECT_TRUE(hits(soup, t, {0.85f, 0.8f, 0})) << to_string(t);
    EXPECT_TRUE(hits(soup, t, {0.5f, 0.25f, 0})) << to_string(t);
  }
}

TEST(FillRules, BowtieLobesWindOppositeWaysAndAreBothInside) {
  const PolygonSoup soup = make_polygons({{{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}}});
  for (PolygonTest t : {PolygonTest::winding, PolygonTest::winding_angle, PolygonTest::crossing}) {
    EXPECT_TRUE(hits(soup, t, {0.2f, 0.5f, 0})) << to_string(t);   // left lobe
    EXPECT_TRUE(hits(soup, t, {0.8f, 0.5f, 0})) << to_string(t);   // right lobe
    EXPECT_FALSE(hits(soup, t, {0.5f, 0.8f, 0})) << to_string(t);  // above the crossing
  }
}

TEST(FillRules, DoublyWoundSquareIsInsideForNonzeroOnly) {
  // the unit square traversed twice: winding number 2 everywhere inside
  const std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  std::vector<Vec3> twice = sq;
  twice.insert(twice.end(), sq.begin(), sq.end());
  const PolygonSoup soup = make_polygons({twice});
  EXPECT_TRUE(hits(soup, PolygonTest::winding, {0.4f, 0.3f, 0}));
  EXPECT_TRUE(hits(soup, PolygonTest::winding_angle, {0.4f, 0.3f, 0}));
  EXPECT_FALSE(hits(soup, PolygonTest::crossing, {0.4f, 0.3f, 0}));
}

TEST(FillRules, ConvexOnlyTestsRefuseConcavePolygonsNamingTheFace) {
  const PolygonSoup soup = make_polygons({{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}},  // convex
                                          pentagram()});                      // face 1: not convex
  for (PolygonTest t : {PolygonTest::halfspace, PolygonTest::fan_barycentric}) {
    Rays rays;
    rays.add({0, 0, 1}, {0, 0, -1});
    Hits h(1);
    PolygonOptions o;
    o.test = t;
    try {
      intersect(soup, rays.view(), h.view(), o);
      ADD_FAILURE() << to_string(t) << " accepted a pentagram";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("face 1: not convex"), std::string::npos) << e.what();
    }
    EXPECT_EQ(h.prim[0], 12345u) << "the output must be untouched";
  }
}

}  // namespace
}  // namespace polyhit::testing
