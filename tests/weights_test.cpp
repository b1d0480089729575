// vertex_weights: Wachspress on convex polygons, mean-value otherwise; both reproduce p.
#include <gtest/gtest.h>

#include <cmath>

#include "polyhit/polyhit.hpp"

namespace polyhit {
namespace {

Vec3 combine(std::span<const Vec3> poly, const std::vector<double>& w) {
  double x = 0, y = 0, z = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) x += w[i] * poly[i].x, y += w[i] * poly[i].y, z += w[i] * poly[i].z;
  return {float(x), float(y), float(z)};
}

void expect_reproduces(std::span<const Vec3> poly, Vec3 p, const std::vector<double>& w) {
  ASSERT_EQ(w.size(), poly.size());
  double sum = 0;
  for (double x : w) sum += x;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  const Vec3 q = combine(poly, w);
  EXPECT_NEAR(q.x, p.x, 1e-6);
  EXPECT_NEAR(q.y, p.y, 1e-6);
  EXPECT_NEAR(q.z, p.z, 1e-6);
}

// a regular hexagon in a tilted plane
std::vector<Vec3> hexagon() {
  std::vector<Vec3> h;
  for (int k = 0; k < 6; ++k) {
    const float a = 1.0471976f * k;
    h.push_back({std::cos(a), std::sin(a), 0.5f * std::cos(a) + 0.25f * std::sin(a) + 2});
  }
  return h;
}

TEST(Weights, WachspressReproducesPointsOfAConvexPolygonWithPositiveWeights) {
  const auto h = hexagon();
  for (Vec3 p : {Vec3{0, 0, 2}, Vec3{0.3f, -0.2f, 2.1f}}) {
    p.z = 0.5f * p.x + 0.25f * p.y + 2;
    const auto w = wachspress_weights(h, p);
    expect_reproduces(h, p, w);
    for (double x : w) EXPECT_GT(x, 0);
    const auto v = vertex_weights(h, p);
    for (std::size_t i = 0; i < w.size(); ++i) EXPECT_DOUBLE_EQ(v[i], w[i]);  // convex: Wachspress
  }
}

TEST(Weights, CentreOfARegularPolygonWeighsEveryVertexEqually) {
  // Wachspress coordinates are affine invariant, so the tilted hexagon still gives 1/6 each;
  // mean-value coordinates are not, so they are checked on the untilted one.
  // (the float vertices are regular to ~1e-7)
  for (double x : wachspress_weights(hexagon(), {0, 0, 2})) EXPECT_NEAR(x, 1.0 / 6, 1e-6);
  std::vector<Vec3> flat = hexagon();
  for (Vec3& v : flat) v.z = 0;
  for (double x : mean_value_weights(flat, {0, 0, 0})) EXPECT_NEAR(x, 1.0 / 6, 1e-6);
}

TEST(Weights, MeanValueReproducesPointsOfAConcavePolygon) {
  const std::vector<Vec3> u = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.7f, 1, 0}, {0.7f, 0.5f, 0}, {0.3f, 0.5f, 0},
                               {0.3f, 1, 0}, {0, 1, 0}};
  for (Vec3 p : {Vec3{0.15f, 0.8f, 0}, Vec3{0.5f, 0.25f, 0}, Vec3{0.85f, 0.9f, 0}}) {
    expect_reproduces(u, p, vertex_weights(u, p));
    expect_reproduces(u, p, mean_value_weights(u, p));
  }
}

TEST(Weights, OnTheBoundaryTheWeightsInterpolateTheEdge) {
  const std::vector<Vec3> sq = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto w = vertex_weights(sq, {1, 0.25f, 0});
  EXPECT_DOUBLE_EQ(w[1], 0.75);
  EXPECT_DOUBLE_EQ(w[2], 0.25);
  EXPECT_EQ(w[0], 0.0);
  const auto at_vertex = mean_value_weights(sq, {0, 1, 0});
  EXPECT_EQ(at_vertex, (std::vector<double>{0, 0, 0, 1}));
}

TEST(Weights, ZeroAreaPolygonIsAnError) {
  const std::vector<Vec3> line = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  EXPECT_THROW(vertex_weights(line, {0.5f, 0, 0}), Error);
}

}  // namespace
}  // namespace polyhit
