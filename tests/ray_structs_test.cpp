// The ray-struct queries give what the SoA queries give, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <vector>

#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

TEST(RayStructs, OneRayAndArraysOfRaysAnswerAsTheViewsDo) {
  scenes::Rng rng(7);
  const scenes::Mesh m = scenes::random_triangles(64, rng, 0.5f, true);
  const TriangleSoup soup(m.positions, m.indices);
  const auto uniform = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
  Rays rays;
  std::vector<Ray> structs;
  for (int i = 0; i < 600; ++i) {  // more than one 256-ray chunk, and a partial one
    const Vec3 o{uniform(0, 1), uniform(0, 1), -3};  // under the unit cube the triangles fill
    const Vec3 d{uniform(-0.3f, 0.3f), uniform(-0.3f, 0.3f), 1};
    rays.add(o, d, 0.f, i % 7 == 0 ? 2.f : inf);
    structs.push_back({o, d, 0.f, i % 7 == 0 ? 2.f : inf});
  }
  for (TriangleTest test : all_triangle_tests) {
    SCOPED_TRACE(std::string(to_string(test)));
    TriangleOptions o;
    o.test = test;
    const Hits want = trace(soup, rays, test);
    std::vector<Hit> got(structs.size());
    intersect(soup, structs, got, o);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < structs.size(); ++i) {
      const Hit one = intersect(soup, structs[i], o);
      for (const Hit& h : {got[i], one}) {
        EXPECT_EQ(h.prim, want.prim[i]) << "ray " << i;
        EXPECT_EQ(bits(h.t), bits(want.t[i])) << "ray " << i;
        EXPECT_EQ(bits(h.u), bits(want.u[i])) << "ray " << i;
        EXPECT_EQ(bits(h.v), bits(want.v[i])) << "ray " << i;
      }
      EXPECT_EQ(occluded(soup, structs[i], o), one.hit()) << "ray " << i;
      hits += one.hit();
    }
    EXPECT_GT(hits, 50u);  // the rays are aimed at the scene
    EXPECT_LT(hits, structs.size());
  }
}

TEST(RayStructs, MismatchedSpansAreRefusedBeforeAnythingIsWritten) {
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const std::vector<Ray> rays(3, Ray{{0.25f, 0.25f, 1}, {0, 0, -1}});
  std::vector<Hit> hits(2);
  hits[0].t = 42.f;
  EXPECT_THROW(intersect(soup, rays, hits), Error);
  EXPECT_EQ(hits[0].t, 42.f);
}

}  // namespace
}  // namespace polyhit::testing
