// The oracle's "clear" margin: how far a ray is from a face's boundary, over the face's
// size, in both frames the tests work in. The fuzz and the sweeps hold a test to the
// oracle's answer only where the margin is at least 10^-4.
#include <gtest/gtest.h>

#include <cmath>

#include "exact/oracle.hpp"

namespace polyhit::testing {
namespace {

// The unit square in z = 0, normal +z, centre (0.5, 0.5, 0).
exact::Polygon square(float lift = 0.f) {
  return {{{0, 0, 0}, {1, 0, 0}, {1, 1, lift}, {0, 1, 0}}, {0, 0, 1}, {0.5f, 0.5f, 0}};
}

// A ray through (x, y, 0) from above, tilted towards +x (or +y) so that it meets the
// plane at `degrees` from grazing.
exact::Ray towards(float x, float y, double degrees, bool along_y = false) {
  const double a = degrees * std::acos(-1.0) / 180;
  const float c = float(std::cos(a)), s = float(-std::sin(a));
  const Vec3 d = along_y ? Vec3{0.f, c, s} : Vec3{c, 0.f, s};
  return {{x - 2 * d.x, y - 2 * d.y, -2 * d.z}, d, 0.f, 10.f};
}

double margin(const exact::Polygon& p, const exact::Ray& r) {
  return exact::trace_polygons({p}, r, exact::FillRule::nonzero).margin;
}

TEST(OracleMargin, IsTheDistanceToTheBoundaryOverTheSizeAtNormalIncidence) {
  EXPECT_NEAR(margin(square(), towards(0.5f, 0.5f, 90)), 0.5, 1e-6);
  EXPECT_NEAR(margin(square(), towards(0.5f, 0.25f, 90)), 0.25, 1e-6);
}

TEST(OracleMargin, ShrinksWithTheRaysViewAtGrazingIncidence) {
  // 0.25 from the edge y = 0 on the plane; seen along a ray at 0.01 degrees that crosses
  // the edges x = 0 and x = 1 in its view, the point is within sin(0.01 deg) * 0.5 of them
  const double m = margin(square(), towards(0.5f, 0.25f, 0.01));
  EXPECT_LT(m, 1e-4);
  EXPECT_NEAR(m, 0.5 * std::sin(0.01 * std::acos(-1.0) / 180), 1e-6);
}

TEST(OracleMargin, LosesTheBlurOfAVertexOffThePlane) {
  // the vertex (1, 1) lifted 10^-6 off the plane; at normal incidence that hardly matters
  EXPECT_NEAR(margin(square(1e-6f), towards(0.5f, 0.5f, 90)), 0.5, 1e-5);
  // 10^-4 inside the edge x = 1, by a ray along that edge at 0.1 degrees from grazing: in
  // the ray's view the point is still 10^-4 from that edge, and 0.5 sin(0.1 deg) = 8.7e-4
  // from the others, so on a planar square it is (just) clear ...
  const exact::Ray r = towards(1.f - 1e-4f, 0.5f, 0.1, true);
  EXPECT_GT(margin(square(), r), 0.9e-4);
  // ... but the lift moves the vertex by 10^-6 / sin(0.1 deg) = 5.7e-4 between the plane's
  // view and the line's, more than the point's distance to the edge: not clear
  EXPECT_EQ(margin(square(1e-6f), r), 0.0);
}

}  // namespace
}  // namespace polyhit::testing
