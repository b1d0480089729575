// The Embree adapter (reference/embree), as the benchmarks and the fuzz call it: its ray
// APIs answer alike, so a speed ratio against "Embree's fastest API" compares the same
// answers; and its requery loop for all hits finds every sheet of a stack but loses one of
// two sheets closer than its epsilon, as the README says.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "embree/embree_scene.hpp"
#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

constexpr embree::Api every_api[] = {embree::Api::one, embree::Api::four, embree::Api::eight, embree::Api::sixteen,
                                     embree::Api::stream};

// Random rays through the scene's box (they meet triangles far from their edges almost
// always), 1003 of them so that the packet APIs end on a partial packet.
struct ApiCase {
  scenes::Mesh mesh;
  scenes::RaySet rays;
};

ApiCase api_case() {
  scenes::Rng rng(11);
  ApiCase c{scenes::random_triangles(40, rng), {}};
  c.rays = scenes::random_rays(c.mesh, 1003, rng);
  return c;
}

TEST(EmbreeAdapter, EveryRayApiGivesTheSameClosestHitsAndAnyHits) {
  embree::init_device();
  const ApiCase c = api_case();
  for (embree::Mode mode : {embree::Mode::normal, embree::Mode::robust}) {
    SCOPED_TRACE(embree::to_string(mode));
    const embree::Scene scene(c.mesh, embree::Shape::triangles, mode);
    Hits ref(c.rays.size());
    scene.intersect(c.rays.view(), ref.view(), embree::Api::one);
    std::vector<std::uint8_t> ref_any(c.rays.size());
    scene.occluded(c.rays.view(), ref_any, embree::Api::one);
    std::size_t hits = 0;
    for (std::size_t i = 0; i < c.rays.size(); ++i) hits += ref.hit(i) ? 1 : 0;
    ASSERT_GT(hits, c.rays.size() / 8);  // the rays do meet the scene (about a fifth)
    for (embree::Api api : every_api) {
      SCOPED_TRACE(embree::to_string(api));
      Hits h(c.rays.size());
      scene.intersect(c.rays.view(), h.view(), api);
      std::vector<std::uint8_t> any(c.rays.size());
      scene.occluded(c.rays.view(), any, api);
      std::size_t differ = 0;
      for (std::size_t i = 0; i < c.rays.size(); ++i) {
        const bool same = h.prim[i] == ref.prim[i] && any[i] == ref_any[i] &&
                          (!ref.hit(i) || std::abs(h.t[i] - ref.t[i]) <= 1e-5f * std::abs(ref.t[i]));
        if (!same && differ++ < 3)
          ADD_FAILURE() << "ray " << i << ": prim " << h.prim[i] << " vs " << ref.prim[i] << ", t " << h.t[i]
                        << " vs " << ref.t[i] << ", any " << int(any[i]) << " vs " << int(ref_any[i]);
      }
      EXPECT_EQ(differ, 0u);
    }
  }
}

// Unit squares (two triangles each) stacked along z at the given heights.
scenes::Mesh stack(const std::vector<float>& heights) {
  scenes::Mesh m;
  for (float z : heights) {
    const auto b = static_cast<std::uint32_t>(m.positions.size());
    m.positions.insert(m.positions.end(), {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}});
    m.indices.insert(m.indices.end(), {b, b + 1, b + 2, b, b + 2, b + 3});
  }
  return m;
}

TEST(EmbreeAdapter, RequeryFindsEverySheetOfAStackButLosesOneCloserThanItsEpsilon) {
  embree::init_device();
  scenes::RaySet up;
  up.add({0.3f, 0.4f, -1.f}, {0, 0, 1});
  std::vector<std::uint32_t> count(1);
  const embree::Scene apart(stack({0.f, 1.f, 2.f, 3.f, 4.f}), embree::Shape::triangles, embree::Mode::robust);
  apart.hits_by_requery(up.view(), count);
  EXPECT_EQ(count[0], 5u);
  // sheets 2^-22 apart at t ~ 2: inside the loop's step of 2^-20 (1 + t)
  const embree::Scene close(stack({1.f, 1.f + 0x1p-22f}), embree::Shape::triangles, embree::Mode::robust);
  close.hits_by_requery(up.view(), count);
  EXPECT_EQ(count[0], 1u);
  // and the limit caps the count
  apart.hits_by_requery(up.view(), count, 3);
  EXPECT_EQ(count[0], 3u);
}

}  // namespace
}  // namespace polyhit::testing
