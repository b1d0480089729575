// all_hits() gives every primitive a ray meets, ordered by t then prim. Its records are
// the closest-hit query's answers, bit for bit, one primitive at a time; they are the
// same in every model and on every ISA; facing follows the culling rule; and on closed
// meshes the watertight and winding tests count each crossing of the surface once, as
// CGAL's exact Side_of_triangle_mesh judges the winding between consecutive hits.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

#include "exact/side_of_mesh.hpp"
#include "support/identity.hpp"
#include "support/meshes.hpp"

namespace polyhit::testing {
namespace {

template <class Soup, class Test>
AllHits every_hit(const Soup& soup, const scenes::RaySet& rays, Test test, Model model = Model::soup,
                  Isa isa = Isa::best, bool cull = false) {
  Options<Test> o;
  o.test = test, o.model = model, o.isa = isa, o.cull_backfaces = cull;
  AllHits out;
  all_hits(soup, rays.view(), out, o);
  return out;
}

bool same_bits(const HitRecord& a, const HitRecord& b) {
  return a.prim == b.prim && a.fan == b.fan && a.facing == b.facing &&
         std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
         std::bit_cast<std::uint32_t>(a.u) == std::bit_cast<std::uint32_t>(b.u) &&
         std::bit_cast<std::uint32_t>(a.v) == std::bit_cast<std::uint32_t>(b.v);
}

// Rays whose records differ between a and b in any bit.
std::size_t differing_rays(const AllHits& a, const AllHits& b) {
  EXPECT_EQ(a.ray_count(), b.ray_count());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < a.ray_count(); ++i) {
    const auto x = a.of(i), y = b.of(i);
    bad += !(x.size() == y.size() && std::equal(x.begin(), x.end(), y.begin(), same_bits));
  }
  return bad;
}

scenes::RaySet workload(const scenes::Mesh& m, std::size_t n, std::uint64_t seed) {
  return aimed_workload(m, n, seed, 50);
}

// The first record of every ray is intersect()'s answer, and a ray without records misses.
template <class Soup, class Test>
void expect_first_is_closest(const Soup& soup, const scenes::RaySet& rays, Test test, Model model) {
  SCOPED_TRACE(std::string(to_string(test)) + " in " + std::string(to_string(model)));
  const AllHits all = every_hit(soup, rays, test, model);
  Hits closest(rays.size());
  Options<Test> o;
  o.test = test, o.model = model;
  intersect(soup, rays.view(), closest.view(), o);
  ASSERT_EQ(all.ray_count(), rays.size());
  std::size_t bad = 0, hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const auto r = all.of(i);
    if (r.empty()) {
      bad += closest.hit(i);
      continue;
    }
    ++hits;
    const HitRecord c{closest.t[i], closest.u[i], closest.v[i], closest.prim[i], closest.fan[i], r[0].facing};
    bad += !same_bits(r[0], c);
  }
  EXPECT_EQ(bad, 0u);
  EXPECT_GT(hits, rays.size() / 4);  // the workload does hit
}

TEST(AllHits, TheFirstRecordIsTheClosestHitForEveryTriangleTestAndModel) {
  scenes::Mesh m = scenes::sphere(3, {0.3f, -0.2f, 0.1f}, 1.f);
  scenes::Rng rng(3);
  m.append(scenes::random_triangles(300, rng));
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(6000), 1);
  for (TriangleTest t : all_triangle_tests)
    for (Model model : {Model::soup, Model::blocks, Model::embree}) expect_first_is_closest(soup, rays, t, model);
}

TEST(AllHits, TheFirstRecordIsTheClosestHitForEveryPolygonTestAndModel) {
  scenes::Rng rng(4);
  scenes::Mesh m = scenes::quad_grid(12, 12, {0, 0, 0.2f}, 0.f, rng);
  m.append(scenes::random_convex_polygons(300, 3, 9, rng));
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = workload(m, scaled(6000), 2);
  for (PolygonTest t : all_polygon_tests)
    for (Model model : {Model::soup, Model::blocks, Model::embree}) expect_first_is_closest(soup, rays, t, model);
}

TEST(AllHits, RecordsAreOrderedByTThenPrimWithEachPrimitiveOnce) {
  scenes::Rng rng(5);
  const scenes::Mesh m = scenes::random_triangles(500, rng);  // overlapping: many hits per ray
  const TriangleSoup soup(m.positions, m.indices);
  const AllHits all = every_hit(soup, workload(m, scaled(4000), 5), TriangleTest::moller_trumbore, Model::embree);
  std::size_t most = 0;
  for (std::size_t i = 0; i < all.ray_count(); ++i) {
    const auto r = all.of(i);
    most = std::max(most, r.size());
    for (std::size_t k = 1; k < r.size(); ++k) {
      EXPECT_TRUE(r[k - 1].t < r[k].t || (r[k - 1].t == r[k].t && r[k - 1].prim < r[k].prim)) << "ray " << i;
      EXPECT_LE(r[k].t, INFINITY);
    }
    std::vector<std::uint32_t> prims;
    for (const HitRecord& h : r) prims.push_back(h.prim);
    std::sort(prims.begin(), prims.end());
    EXPECT_EQ(std::adjacent_find(prims.begin(), prims.end()), prims.end()) << "ray " << i;
  }
  EXPECT_GE(most, 5u);
}

TEST(AllHits, EveryModelAndIsaGivesTheSameRecords) {
  const scenes::Mesh m = spot();
  const TriangleSoup tris(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(3000), 6);
  for (TriangleTest t : {TriangleTest::watertight, TriangleTest::moller_trumbore}) {
    SCOPED_TRACE(std::string(to_string(t)));
    const AllHits ref = every_hit(tris, rays, t, Model::soup, Isa::scalar);
    for (Model model : {Model::soup, Model::blocks, Model::embree})
      for (Isa isa : {Isa::scalar, Isa::best}) {
        SCOPED_TRACE(std::string(to_string(model)) + " on " + std::string(to_string(isa)));
        EXPECT_EQ(differing_rays(ref, every_hit(tris, rays, t, model, isa)), 0u);
      }
  }
  const scenes::Mesh boxes = [] {
    scenes::Mesh b = scenes::box({-1, -1, -1}, {1, 1, 1});
    b.append(scenes::box({-0.5f, -0.25f, -2.f}, {0.5f, 0.25f, 2.f}));
    return b;
  }();
  const PolygonSoup polys(boxes.positions, boxes.offsets, boxes.indices);
  const scenes::RaySet box_rays = workload(boxes, scaled(3000), 7);
  const AllHits ref = every_hit(polys, box_rays, PolygonTest::winding, Model::soup, Isa::scalar);
  for (Model model : {Model::blocks, Model::embree}) EXPECT_EQ(differing_rays(ref, every_hit(polys, box_rays, PolygonTest::winding, model)), 0u);
}

TEST(AllHits, FacingIsWhatCullingKeeps) {
  const scenes::Mesh m = scenes::sphere(2, {0, 0, 0}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(4000), 8);
  for (TriangleTest t : all_triangle_tests) {
    SCOPED_TRACE(std::string(to_string(t)));
    const AllHits all = every_hit(soup, rays, t), culled = every_hit(soup, rays, t, Model::soup, Isa::best, true);
    std::size_t bad = 0, fronts = 0, backs = 0;
    for (std::size_t i = 0; i < rays.size(); ++i) {
      std::vector<HitRecord> front;
      for (const HitRecord& h : all.of(i)) {
        if (h.facing == 1) front.push_back(h), ++fronts;
        else ++backs, bad += h.facing != -1;
      }
      const auto c = culled.of(i);
      bad += !(c.size() == front.size() && std::equal(c.begin(), c.end(), front.begin(), same_bits));
    }
    EXPECT_EQ(bad, 0u);
    EXPECT_GT(fronts, 0u);
    EXPECT_GT(backs, 0u);
  }
}

TEST(AllHits, AQuadMeshReportsFacesAndTheirTriangles) {
  const scenes::Mesh b = scenes::box({-1, -1, -1}, {1, 1, 1});
  const TriangleSoup soup(b.positions, b.offsets, b.indices);  // 6 quads, 12 triangles
  scenes::RaySet rays;
  rays.add({0.25f, 0.5f, -5.f}, {0, 0, 1}, -INFINITY, INFINITY);  // in through z = -1, out through z = 1
  const AllHits all = every_hit(soup, rays, TriangleTest::watertight);
  ASSERT_EQ(all.of(0).size(), 2u);
  const HitRecord in = all.of(0)[0], out = all.of(0)[1];
  EXPECT_EQ(in.prim, 0u);  // face z = lo
  EXPECT_EQ(out.prim, 1u);  // face z = hi
  EXPECT_EQ(in.t, 4.f);
  EXPECT_EQ(out.t, 6.f);
  EXPECT_EQ(in.facing, 1);
  EXPECT_EQ(out.facing, -1);
  EXPECT_LT(in.fan, 2u);
  EXPECT_LT(out.fan, 2u);
}

TEST(AllHits, InvalidRaysHaveNoRecordsAndTheOutputIsReplaced) {
  const scenes::Mesh m = scenes::sphere(1, {0, 0, 0}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  scenes::Rng rng(9);
  AllHits out;
  all_hits(soup, scenes::rays_at(scenes::interior_points(m, 50, rng), rng).view(), out);
  EXPECT_EQ(out.ray_count(), 50u);
  EXPECT_GT(out.hits.size(), 0u);
  const scenes::RaySet bad = scenes::invalid_rays(40, rng);
  all_hits(soup, bad.view(), out);
  EXPECT_EQ(out.ray_count(), 40u);
  EXPECT_EQ(out.hits.size(), 0u);
  all_hits(soup, RayView{nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, 0}, out);
  EXPECT_EQ(out.ray_count(), 0u);
  EXPECT_THROW(all_hits(soup, RayView{nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, 3}, out),
               Error);
  EXPECT_EQ(out.ray_count(), 0u);  // a refused query leaves the output as it was
}

// Along each whole line, the winding after each record (+facing: in through a front
// face) must be what CGAL finds between it and the next record, and 0 at both ends: a
// lost or doubled crossing at a shared edge or vertex breaks the final winding, and
// shows in the gaps. (Where the line passes within rounding of a silhouette, the float
// test may see a sliver of surface the exact one does not, or the reverse: two records
// more or fewer, which is not a crossing lost or doubled.)
// Returns the number of lines found wrong.
template <class Soup, class Test>
std::size_t crossing_errors(const Soup& soup, const scenes::Mesh& m, Test test, std::size_t n, std::uint64_t seed,
                            bool report = true) {
  SCOPED_TRACE(std::string(to_string(test)));
  const exact::SideOfMesh judge(triangles_of(m));
  scenes::Rng rng(seed);
  scenes::RaySet aimed = scenes::rays_at(scenes::edge_points(m, n, rng), rng);
  aimed.append(scenes::rays_at(scenes::vertex_points(m, n, rng), rng));
  // axis-aligned lines through vertices: the classic failure of offset-and-retry loops
  for (std::size_t k = 0; k < n; ++k) {
    const Vec3 v = m.positions[k * 7919 % m.positions.size()];
    const Vec3 axis[3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    aimed.add({v.x - 3.f * axis[k % 3].x, v.y - 3.f * axis[k % 3].y, v.z - 3.f * axis[k % 3].z}, axis[k % 3]);
  }
  scenes::RaySet lines;
  for (std::size_t i = 0; i < aimed.size(); ++i) lines.add(aimed.origin(i), aimed.direction(i), -INFINITY, INFINITY);
  const AllHits all = every_hit(soup, lines, test, Model::embree);
  std::size_t wrong = 0, crossings = 0, judged = 0, gaps = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto r = all.of(i);
    int w = 0;
    for (std::size_t k = 0; k < r.size(); ++k) {
      w += r[k].facing;
      ++crossings;
      if (k + 1 == r.size()) break;
      ++gaps;
      // Only clear gaps are judged: the records of a touch at an edge, or of a grazing
      // line (whose t is ill-conditioned), may be nearer than their rounding. A doubled
      // or lost crossing still shows, in the next clear gap and in the final winding.
      if (r[k + 1].t - r[k].t <= 0x1p-8f * (1.f + std::abs(r[k].t) + std::abs(r[k + 1].t))) continue;
      const double tm = 0.5 * (double(r[k].t) + double(r[k + 1].t));
      const Vec3 o = lines.origin(i), d = lines.direction(i);
      const exact::Side s = judge.side(o.x + tm * d.x, o.y + tm * d.y, o.z + tm * d.z);
      if (s == exact::Side::boundary) continue;
      ++judged;
      if (w != (s == exact::Side::inside ? 1 : 0) && wrong++ < 3 && report) {
        std::string recs;
        for (const HitRecord& h : r) recs += " (prim " + std::to_string(h.prim) + ", t " + std::to_string(h.t) + ", facing " + std::to_string(h.facing) + ")";
        ADD_FAILURE() << "line " << i << ": winding " << w << " after record " << k << " of " << r.size() << ":" << recs
                      << " o " << lines.origin(i).x << "," << lines.origin(i).y << "," << lines.origin(i).z << " d " << lines.direction(i).x << "," << lines.direction(i).y << "," << lines.direction(i).z;
      }
    }
    if (w != 0 && wrong++ < 3 && report) ADD_FAILURE() << "line " << i << " ends at winding " << w;
  }
  if (report) {  // the lines do cross the surface, and most gaps are clear
    EXPECT_GT(judged, gaps / 4);
    EXPECT_GT(crossings, lines.size() / 2);
  }
  return wrong;
}

TEST(AllHits, WatertightCountsEachCrossingOnceOnClosedMeshes) {
  const scenes::Mesh s = spot();
  const TriangleSoup spot_soup(s.positions, s.indices);
  EXPECT_EQ(crossing_errors(spot_soup, s, TriangleTest::watertight, scaled(1500), 10), 0u);
  const scenes::Mesh t = scenes::torus(48, 24, {0.1f, 0.2f, 0.3f}, 1.f, 0.35f);
  EXPECT_EQ(crossing_errors(TriangleSoup(t.positions, t.indices), t, TriangleTest::watertight, scaled(1500), 11), 0u);
  const scenes::Mesh b = scenes::box({-1, -1, -1}, {1, 1, 1});
  EXPECT_EQ(crossing_errors(TriangleSoup(b.positions, b.offsets, b.indices), b, TriangleTest::watertight, 300, 12), 0u);
  // the check can fail: an inclusive test counts a line through a vertex once per triangle there
  EXPECT_GT(crossing_errors(spot_soup, s, TriangleTest::moller_trumbore, scaled(1500), 10, false), 0u);
}

TEST(AllHits, WindingCountsEachCrossingOnceOnClosedPolygonMeshes) {
  const scenes::Mesh b = scenes::box({-1, -1, -1}, {1, 1, 1});
  EXPECT_EQ(crossing_errors(PolygonSoup(b.positions, b.offsets, b.indices), b, PolygonTest::winding, 300, 13), 0u);
  const scenes::Mesh slab = scenes::box({-3.f, -0.5f, 0.f}, {2.f, 0.75f, 0.125f});
  EXPECT_EQ(crossing_errors(PolygonSoup(slab.positions, slab.offsets, slab.indices), slab, PolygonTest::winding, 300, 14),
            0u);
  const scenes::Mesh t = scenes::torus(32, 16, {0, 0, 0}, 1.f, 0.4f);  // planar triangles as polygons
  EXPECT_EQ(crossing_errors(PolygonSoup(t.positions, t.offsets, t.indices), t, PolygonTest::winding, 600, 15), 0u);
}

}  // namespace
}  // namespace polyhit::testing
