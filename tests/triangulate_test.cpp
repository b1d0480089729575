// Triangle tests on polygon meshes: each face is triangulated (a fan when convex, ear
// clipping when concave), prim stays the face index and HitView::fan names the triangle.
#include <gtest/gtest.h>

#include <cmath>

#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

double area(const std::vector<Vec3>& p, const std::array<std::uint32_t, 3>& t) {
  const Vec3 &a = p[t[0]], &b = p[t[1]], &c = p[t[2]];
  return 0.5 * ((double(b.x) - a.x) * (double(c.y) - a.y) - (double(b.y) - a.y) * (double(c.x) - a.x));
}

TEST(Triangulate, AConvexPolygonIsTheFanFromVertexZero) {
  const std::vector<Vec3> hexagon = {{2, 0, 0}, {1, 1.7f, 0}, {-1, 1.7f, 0}, {-2, 0, 0}, {-1, -1.7f, 0}, {1, -1.7f, 0}};
  const auto tris = triangulate(hexagon);
  ASSERT_EQ(tris.size(), 4u);
  for (std::uint32_t k = 0; k < 4; ++k) EXPECT_EQ(tris[k], (std::array<std::uint32_t, 3>{0, k + 1, k + 2}));
}

TEST(Triangulate, AConcavePolygonIsCoveredByEarsWithTheSameOrientation) {
  // an L shape (area 3) and an arrow whose reflex vertex is vertex 0 (the fan would fold)
  const std::vector<Vec3> ell = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  const std::vector<Vec3> arrow = {{0.5f, 0.5f, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}};
  for (const auto* poly : {&ell, &arrow}) {
    const auto tris = triangulate(*poly);
    ASSERT_EQ(tris.size(), poly->size() - 2);
    double sum = 0, exact = 0;
    for (const auto& t : tris) {
      EXPECT_GT(area(*poly, t) * area(*poly, tris[0]), 0.0) << "every ear turns the same way";
      sum += area(*poly, t);
    }
    for (std::size_t i = 0; i < poly->size(); ++i) {
      const Vec3 &a = (*poly)[i], &b = (*poly)[(i + 1) % poly->size()];
      exact += 0.5 * (double(a.x) * b.y - double(b.x) * a.y);
    }
    EXPECT_DOUBLE_EQ(std::abs(sum), std::abs(exact));
  }
}

TEST(Triangulate, ABowtieIsNotSimpleAndHasNoTriangulation) {
  const std::vector<Vec3> bowtie = {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  EXPECT_FALSE(is_simple(bowtie));
  EXPECT_TRUE(triangulate(bowtie).empty());
  EXPECT_TRUE(is_simple(std::vector<Vec3>{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}));
}

// A 4 x 4 grid of unit squares in z = 0 as quad faces, and one triangle face.
struct QuadMesh {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> offsets{0}, indices;
  QuadMesh() {
    for (int y = 0; y <= 4; ++y)
      for (int x = 0; x <= 4; ++x) positions.push_back({float(x), float(y), 0.f});
    for (int y = 0; y < 4; ++y)
      for (int x = 0; x < 4; ++x) {
        const std::uint32_t v = static_cast<std::uint32_t>(5 * y + x);
        indices.insert(indices.end(), {v, v + 1, v + 6, v + 5});
        offsets.push_back(static_cast<std::uint32_t>(indices.size()));
      }
    positions.push_back({0.f, 0.f, 1.f});
    indices.insert(indices.end(), {0, 1, 25});
    offsets.push_back(static_cast<std::uint32_t>(indices.size()));
  }
};

TEST(TriangleSoupFromFaces, PrimIsTheFaceAndFanTheTriangle) {
  const QuadMesh m;
  const TriangleSoup soup(m.positions, m.offsets, m.indices);
  EXPECT_EQ(soup.size(), 33u);  // 16 quads of 2 and a triangle
  Rays rays;
  rays.add({2.75f, 1.25f, 1}, {0, 0, -1});  // square (2, 1) = face 6, below its diagonal: triangle 0
  rays.add({2.25f, 1.75f, 1}, {0, 0, -1});  // the same square above the diagonal: triangle 1
  rays.add({0.5f, -1, 0.25f}, {0, 1, 0});   // the triangle face 16, from the side
  for (TriangleTest t : all_triangle_tests) {
    const Hits h = trace(soup, rays, t);
    EXPECT_EQ(h.prim[0], 6u) << to_string(t);
    EXPECT_EQ(h.fan[0], 0u) << to_string(t);
    EXPECT_EQ(h.prim[1], 6u) << to_string(t);
    EXPECT_EQ(h.fan[1], 1u) << to_string(t);
    // fan triangle 1 is (v0, v2, v3) = ((2,1), (3,2), (2,2)): p = (2.25, 1.75) has u = 1/4, v = 1/2
    EXPECT_FLOAT_EQ(h.u[1], 0.25f) << to_string(t);
    EXPECT_FLOAT_EQ(h.v[1], 0.5f) << to_string(t);
    EXPECT_EQ(h.prim[2], 16u) << to_string(t);
  }
}

TEST(TriangleSoupFromFaces, WatertightHasNoCrackOnADiagonalOrASharedEdge) {
  const QuadMesh m;
  const TriangleSoup soup(m.positions, m.offsets, m.indices);
  Rays rays;
  // points exactly on the diagonals and on the edges between squares, from above and below
  for (int i = 0; i <= 64; ++i) {
    const float s = float(i) / 16.f;
    rays.add({s, s, 1}, {0, 0, -1});
    rays.add({s, 2.f, -1}, {0, 0, 1});
    rays.add({1.f + s / 4, 3.f - s / 4, 1}, {0, 0, -1});
  }
  TriangleOptions o;
  std::vector<std::uint8_t> any(rays.size());
  for (Model model : {Model::soup, Model::blocks, Model::embree}) {
    o.model = model;
    Hits h(rays.size());
    intersect(soup, rays.view(), h.view(), o);
    occluded(soup, rays.view(), any, o);
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const Vec3 p = rays.origin(i);
      // the mesh's own boundary belongs to no one side: only interior points must hit
      const bool inside = p.x > 0 && p.x < 4 && p.y > 0 && p.y < 4;
      if (!inside && (p.x == 0 || p.x == 4 || p.y == 0 || p.y == 4)) continue;
      EXPECT_EQ(h.hit(i), inside) << "ray " << i << " in " << to_string(model);
      EXPECT_EQ(any[i], inside ? 1 : 0) << "ray " << i;
    }
  }
}

TEST(TriangleSoupFromFaces, ErrorsNameTheFace) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 1, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::vector<std::uint32_t> bowtie = {0, 1, 2, 3}, two = {0, 1}, bad = {0, 1, 9};
  const auto message = [&](const std::vector<std::uint32_t>& idx, std::vector<std::uint32_t> off) {
    try {
      TriangleSoup soup(p, off, idx);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(bowtie, {0, 4}).rfind("face 0: its edges cross", 0), 0u);
  EXPECT_EQ(message(two, {0, 2}).rfind("face 0: has 2 vertices", 0), 0u);
  EXPECT_EQ(message(bad, {0, 3}).rfind("face 0: vertex index 9 is out of range", 0), 0u);
}

}  // namespace
}  // namespace polyhit::testing
