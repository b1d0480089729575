// Leaf calls: a query over a primitive range that keeps the closer hit, so that a caller's
// own BVH can compose its leaves into the closest hit.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "support/identity.hpp"

namespace polyhit::testing {
namespace {

// The ranges [0, 16), [16, 32), ... plus a short last one, in a shuffled order.
std::vector<PrimRange> leaves(std::size_t prims, std::size_t size, std::uint64_t seed) {
  std::vector<PrimRange> out;
  for (std::size_t first = 0; first < prims; first += size) out.push_back({first, std::min(size, prims - first)});
  std::shuffle(out.begin(), out.end(), std::mt19937_64(seed));
  return out;
}

// Every leaf for every ray; `per_ray` makes one call per ray and leaf (the primitive-lane
// path of leaf calls), else one call per leaf for all rays (ray packets).
template <class Soup, class Test>
Result compose(const Soup& soup, const scenes::RaySet& rays, Test test, std::size_t leaf_size, bool per_ray = false) {
  Result r{Hits(rays.size()), std::vector<std::uint8_t>(rays.size(), 0)};
  std::fill(r.hits.t.begin(), r.hits.t.end(), inf);
  std::fill(r.hits.prim.begin(), r.hits.prim.end(), no_hit);
  std::fill(r.hits.u.begin(), r.hits.u.end(), 0.f);
  std::fill(r.hits.v.begin(), r.hits.v.end(), 0.f);
  std::fill(r.hits.fan.begin(), r.hits.fan.end(), 0u);
  Options<Test> o;
  o.test = test;
  const RayView all = rays.view();
  for (PrimRange leaf : leaves(soup.size(), leaf_size, 7)) {
    if (!per_ray) {
      intersect(soup, leaf, all, r.hits.view(), o);
      occluded(soup, leaf, all, r.any, o);
      continue;
    }
    for (std::size_t i = 0; i < rays.size(); ++i) {
      const RayView one{all.org_x + i, all.org_y + i, all.org_z + i, all.dir_x + i, all.dir_y + i,
                        all.dir_z + i, all.tnear + i, all.tfar + i, 1};
      const HitView h = r.hits.view();
      intersect(soup, leaf, one, HitView{h.t + i, h.u + i, h.v + i, h.prim + i, 1, h.fan + i}, o);
      occluded(soup, leaf, one, std::span<std::uint8_t>(r.any.data() + i, 1), o);
    }
  }
  return r;
}

TEST(LeafCalls, LeavesComposeIntoTheWholeQueryBitForBit) {
  const scenes::Mesh m = scenes::sphere(2, {0.1f, 0.f, -0.2f}, 1.f);  // 320 triangles
  const TriangleSoup soup(m.positions, m.indices);
  scenes::Rng rng(1);
  scenes::RaySet rays = scenes::random_rays(m, scaled(20000), rng);
  rays.append(scenes::rays_at(scenes::edge_points(m, scaled(5000), rng), rng));
  rays.append(scenes::invalid_rays(50, rng));
  for (TriangleTest t : all_triangle_tests)
    for (std::size_t size : {16u, 7u}) {
      SCOPED_TRACE(std::string(to_string(t)) + ", leaves of " + std::to_string(size));
      const Result whole = run(soup, rays, t, Isa::best, false, Layout::automatic, Model::soup);
      EXPECT_EQ(mismatches(whole, compose(soup, rays, t, size), rays), 0u);
      // one ray per call, as a BVH traversal makes them, on the first 2,000 rays
      scenes::RaySet few;
      for (std::size_t i = 0; i < 2000; ++i) few.add(rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]);
      for (std::size_t i = rays.size() - 50; i < rays.size(); ++i)
        few.add(rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]);  // the invalid ones
      EXPECT_EQ(mismatches(run(soup, few, t, Isa::best, false, Layout::automatic, Model::soup),
                           compose(soup, few, t, size, true), few),
                0u);
    }
}

TEST(LeafCalls, PolygonLeavesComposeToo) {
  scenes::Rng rng(2);
  const scenes::Mesh m = scenes::quad_grid(8, 8, {-0.5f, -0.5f, 0.f}, 0.2f, rng);
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = scenes::random_rays(m, scaled(10000), rng);
  for (PolygonTest t : all_polygon_tests) {
    SCOPED_TRACE(std::string(to_string(t)));
    EXPECT_EQ(mismatches(run(soup, rays, t, Isa::best, false, Layout::automatic, Model::soup), compose(soup, rays, t, 16),
                         rays),
              0u);
  }
}

TEST(LeafCalls, ACloserHitAlreadyThereIsKeptAndTiesGoToTheLowerPrim) {
  // two copies of one triangle at z = 0 (prims 0 and 1) and one at z = 0.5 (prim 2)
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 1, 0},
                                            {0, 0, 0.5f}, {1, 0, 0.5f}, {0, 1, 0.5f}});
  Rays rays;
  rays.add({0.25f, 0.25f, 1}, {0, 0, -1});
  Hits h(1);
  h.t[0] = inf, h.prim[0] = no_hit;
  intersect(soup, {1, 1}, rays.view(), h.view());  // prim 1 at t = 1
  EXPECT_EQ(h.prim[0], 1u);
  intersect(soup, {0, 1}, rays.view(), h.view());  // prim 0 ties at t = 1: the lower index wins
  EXPECT_EQ(h.prim[0], 0u);
  intersect(soup, {2, 1}, rays.view(), h.view());  // prim 2 is closer, at t = 0.5
  EXPECT_EQ(h.prim[0], 2u);
  EXPECT_EQ(h.t[0], 0.5f);
  intersect(soup, {0, 2}, rays.view(), h.view());  // farther: kept
  EXPECT_EQ(h.prim[0], 2u);
  rays.ox[0] = 5.f;  // now a miss: writes nothing
  intersect(soup, {0, 3}, rays.view(), h.view());
  EXPECT_EQ(h.prim[0], 2u);
  std::vector<std::uint8_t> any{1};
  occluded(soup, {0, 3}, rays.view(), any);
  EXPECT_EQ(any[0], 1) << "a miss leaves the flag";
}

TEST(LeafCalls, BadRangesAndMissingArraysAreRefused) {
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  Rays rays;
  rays.add({0.25f, 0.25f, 1}, {0, 0, -1});
  Hits h(1);
  const auto error = [](auto&& f) {
    try {
      f();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(error([&] { intersect(soup, {1, 1}, rays.view(), h.view()); }),
            "PrimRange [1, +1) is outside the soup's 1 primitives");
  HitView no_t = h.view();
  no_t.t = nullptr;
  EXPECT_EQ(error([&] { intersect(soup, {0, 1}, rays.view(), no_t); }),
            "a leaf call keeps the closer hit, so HitView::t and HitView::prim must be given");
  EXPECT_EQ(error([&] { intersect(soup, {1, 0}, rays.view(), h.view()); }), "(no error)");  // empty, at the end
}

}  // namespace
}  // namespace polyhit::testing
