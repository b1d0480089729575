// Several threads may query one soup at once, including its lazy first preparation,
// and get the single-threaded results. Run under the sanitizer build too.
#include <gtest/gtest.h>

#include <thread>

#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

TEST(Threads, ConcurrentQueriesOnOneSoupMatchTheSerialResult) {
  scenes::Rng rng(31);
  const scenes::Mesh tm = scenes::random_triangles(64, rng);
  const scenes::Mesh pm = scenes::random_convex_polygons(32, 3, 8, rng);
  const scenes::RaySet rays = scenes::random_rays(tm, 20000, rng);
  const Rays r{rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz, rays.tnear, rays.tfar};
  // reference results, on their own soups, prepared serially
  std::vector<Hits> tri_ref, poly_ref;
  for (TriangleTest t : all_triangle_tests) tri_ref.push_back(trace(TriangleSoup(tm.positions, tm.indices), r, t));
  for (PolygonTest t : all_polygon_tests)
    poly_ref.push_back(trace(PolygonSoup(pm.positions, pm.offsets, pm.indices), r, t));

  // fresh soups: the threads race to prepare them, in both layouts
  const TriangleSoup tris(tm.positions, tm.indices);
  const PolygonSoup polys(pm.positions, pm.offsets, pm.indices);
  std::vector<std::thread> threads;
  std::vector<int> failures(8, 0);
  for (int k = 0; k < 8; ++k)
    threads.emplace_back([&, k] {
      const Layout layout = k % 2 ? Layout::primitive_lanes : Layout::ray_packets;
      // each thread starts at another test, so that every test is prepared in a race
      const std::size_t nt = all_triangle_tests.size(), np = all_polygon_tests.size();
      for (std::size_t i = 0; i < nt; ++i) {
        const std::size_t t = (i + std::size_t(k)) % nt;
        const Hits h = trace(tris, r, all_triangle_tests[t], Isa::best, false, layout);
        failures[k] += h.prim != tri_ref[t].prim || h.t != tri_ref[t].t || h.u != tri_ref[t].u;
      }
      for (std::size_t i = 0; i < np; ++i) {
        const std::size_t t = (i + std::size_t(k)) % np;
        const Hits h = trace(polys, r, all_polygon_tests[t], Isa::best, false, layout);
        failures[k] += h.prim != poly_ref[t].prim || h.t != poly_ref[t].t || h.u != poly_ref[t].u;
      }
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 8; ++k) EXPECT_EQ(failures[k], 0) << "thread " << k;
}

// `threads` threads race to the first use of the blocks and Embree models of `soup`
// (fresh), each over every test from its own start; every answer must be the soup model's
// on an already prepared copy, `serial`.
template <class Soup, class Test, std::size_t N>
void race_scene_models(const Soup& soup, const Soup& serial, const std::array<Test, N>& tests, const Rays& r,
                       int threads) {
  std::vector<Hits> ref;
  for (Test t : tests) {
    Hits h(r.size());
    Options<Test> o;
    o.test = t, o.model = Model::soup;
    intersect(serial, r.view(), h.view(), o);
    ref.push_back(h);
  }
  std::vector<std::thread> pool;
  std::vector<int> failures(std::size_t(threads), 0);
  for (int k = 0; k < threads; ++k)
    pool.emplace_back([&, k] {
      for (std::size_t i = 0; i < N; ++i) {
        const std::size_t t = (i + std::size_t(k)) % N;
        Hits h(r.size());
        Options<Test> o;
        o.test = tests[t], o.model = k % 2 ? Model::embree : Model::blocks;
        intersect(soup, r.view(), h.view(), o);
        failures[std::size_t(k)] += h.prim != ref[t].prim || h.t != ref[t].t || h.u != ref[t].u;
      }
    });
  for (auto& t : pool) t.join();
  for (int k = 0; k < threads; ++k) EXPECT_EQ(failures[std::size_t(k)], 0) << "thread " << k;
}

TEST(Threads, ConcurrentFirstUseOfEverySceneModelMatchesTheSerialSoup) {
  const scenes::Mesh m = scenes::sphere(3, {0.f, 0.f, 0.f}, 1.f);
  scenes::Rng rng(32);
  const scenes::RaySet rays = scenes::random_rays(m, 5000, rng);
  const Rays r{rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz, rays.tnear, rays.tfar};
  race_scene_models(TriangleSoup(m.positions, m.indices), TriangleSoup(m.positions, m.indices), all_triangle_tests, r,
                    6);
}

TEST(Threads, ConcurrentFirstUseOfEverySceneModelOnPolygonsMatchesTheSerialSoup) {
  scenes::Rng rng(33);
  const scenes::Mesh m = scenes::random_convex_polygons(300, 3, 8, rng);
  const scenes::RaySet rays = scenes::random_rays(m, 3000, rng);
  const Rays r{rays.ox, rays.oy, rays.oz, rays.dx, rays.dy, rays.dz, rays.tnear, rays.tfar};
  race_scene_models(PolygonSoup(m.positions, m.offsets, m.indices), PolygonSoup(m.positions, m.offsets, m.indices),
                    all_polygon_tests, r, 4);
}

// The first large point-in-mesh query builds the closedness check and the winding grid
// once, whichever thread gets there first; all-hits queries run beside it.
TEST(Threads, ConcurrentPointInMeshAndAllHitsMatchTheSerialResult) {
  const scenes::Mesh m = scenes::sphere(3, {0.1f, 0.f, 0.f}, 1.f);
  scenes::Rng rng(37);
  std::uniform_real_distribution<float> in(-1.3f, 1.3f);
  std::vector<float> x(40000), y(40000), z(40000);  // enough to build the winding grid
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = in(rng), y[i] = in(rng), z[i] = in(rng);
  const PointView points{x.data(), y.data(), z.data(), x.size()};
  const scenes::RaySet rays = scenes::random_rays(m, 4000, rng);
  std::vector<std::int32_t> ref(x.size());
  winding_numbers(TriangleSoup(m.positions, m.indices), points, {ref.data(), nullptr, ref.size()});
  AllHits ref_hits;
  all_hits(TriangleSoup(m.positions, m.indices), rays.view(), ref_hits);

  const TriangleSoup soup(m.positions, m.indices);
  std::vector<int> failures(4, 0);
  std::vector<std::thread> threads;
  for (int k = 0; k < 4; ++k)
    threads.emplace_back([&, k] {
      InsideOptions<TriangleTest> o;
      o.model = k % 2 ? Model::embree : Model::blocks;
      std::vector<std::int32_t> w(x.size());
      winding_numbers(soup, points, {w.data(), nullptr, w.size()}, o);
      failures[k] += w != ref;
      AllHits h;
      TriangleOptions t;
      t.model = o.model;
      all_hits(soup, rays.view(), h, t);
      failures[k] += h.offsets != ref_hits.offsets || h.hits.size() != ref_hits.hits.size();
    });
  for (auto& t : threads) t.join();
  for (int k = 0; k < 4; ++k) EXPECT_EQ(failures[k], 0) << "thread " << k;
}

}  // namespace
}  // namespace polyhit::testing
