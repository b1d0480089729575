// PolygonTest::exact: the winding number of real arithmetic, its tie rule, fill rules and
// fan barycentrics. Each case runs on every ISA this CPU has, in both layouts and every
// scene model, and checks that they agree bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

// The closest hit of every ray, checked identical over ISAs, layouts and models.
Hits exact_hits(const PolygonSoup& soup, const Rays& rays, Fill fill = Fill::nonzero, bool cull = false) {
  std::optional<Hits> first;
  for (Isa isa : supported_isas())
    for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes})
      for (Model model : {Model::soup, Model::blocks, Model::embree}) {
        Hits h(rays.size());
        PolygonOptions o;
        o.test = PolygonTest::exact, o.isa = isa, o.layout = layout, o.model = model, o.fill = fill;
        o.cull_backfaces = cull;
        intersect(soup, rays.view(), h.view(), o);
        if (!first) {
          first = h;
          continue;
        }
        for (std::size_t i = 0; i < rays.size(); ++i) {
          SCOPED_TRACE(std::string(to_string(isa)) + " " + std::string(to_string(model)) + " ray " + std::to_string(i));
          EXPECT_EQ(h.prim[i], first->prim[i]);
          EXPECT_EQ(h.fan[i], first->fan[i]);
          EXPECT_EQ(bits(h.t[i]), bits(first->t[i]));
          EXPECT_EQ(bits(h.u[i]), bits(first->u[i]));
          EXPECT_EQ(bits(h.v[i]), bits(first->v[i]));
        }
      }
  return *first;
}

// How many of the polygons, each alone, the ray hits.
int claims(const std::vector<std::vector<Vec3>>& faces, const Rays& rays, std::size_t i) {
  int n = 0;
  for (const auto& f : faces) {
    Rays one;
    one.add(rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]);
    n += exact_hits(make_polygons({f}), one).hit(0);
  }
  return n;
}

// Rays exactly through p from a few directions, none parallel to the z = 0 plane,
// including ties of |d| between axes.
Rays through(Vec3 p) {
  Rays r;
  for (const Vec3 d : {Vec3{0, 0, -1}, Vec3{0.5f, 0.25f, -1}, Vec3{-0.75f, 0.5f, -1}, Vec3{0.25f, -1, -0.5f},
                       Vec3{1, 1, -0.125f}, Vec3{1, 0, -1}, Vec3{0, 0, 1}})
    r.add({p.x - 2 * d.x, p.y - 2 * d.y, p.z - 2 * d.z}, d);  // o + 2 d = p, exactly (powers of two)
  return r;
}

// Four unit squares around the origin, counterclockwise, in the z = 0 plane.
const std::vector<std::vector<Vec3>> quads = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}},
                                              {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {-1, 1, 0}},
                                              {{-1, -1, 0}, {0, -1, 0}, {0, 0, 0}, {-1, 0, 0}},
                                              {{0, -1, 0}, {1, -1, 0}, {1, 0, 0}, {0, 0, 0}}};

// Each ray's exact polygon hit is the exact triangle test's on the faces' fans from vertex
// 0: hit, prim and fan triangle, u and v, and t when `same_t` (planar faces, whose plane
// is their triangles'). Returns the number of hits.
int expect_fans_agree(const std::vector<std::vector<Vec3>>& faces, const Rays& rays, bool same_t) {
  std::vector<Vec3> corners;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> face_fan;
  for (std::uint32_t f = 0; f < faces.size(); ++f)
    for (std::uint32_t k = 0; k + 2 < faces[f].size(); ++k) {
      corners.insert(corners.end(), {faces[f][0], faces[f][k + 1], faces[f][k + 2]});
      face_fan.push_back({f, k});
    }
  const Hits poly = exact_hits(make_polygons(faces), rays);
  Hits tri(rays.size());
  TriangleOptions o;
  o.test = TriangleTest::exact;
  intersect(make_triangles(corners), rays.view(), tri.view(), o);
  int hits = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    SCOPED_TRACE("ray " + std::to_string(i));
    EXPECT_EQ(poly.hit(i), tri.hit(i));
    if (!poly.hit(i) || !tri.hit(i)) continue;
    ++hits;
    EXPECT_EQ(poly.prim[i], face_fan[tri.prim[i]].first);
    EXPECT_EQ(poly.fan[i], face_fan[tri.prim[i]].second);
    if (same_t) EXPECT_EQ(bits(poly.t[i]), bits(tri.t[i]));
    EXPECT_EQ(bits(poly.u[i]), bits(tri.u[i]));
    EXPECT_EQ(bits(poly.v[i]), bits(tri.v[i]));
  }
  return hits;
}

TEST(ExactPolygonTest, ALineThroughASharedEdgeOrVertexIsClaimedByExactlyOnePolygon) {
  for (const Vec3 p : {Vec3{0, 0.5f, 0}, Vec3{0.5f, 0, 0}, Vec3{0, -0.25f, 0}, Vec3{0, 0, 0}}) {
    const Rays rays = through(p);
    for (std::size_t i = 0; i < rays.size(); ++i) EXPECT_EQ(claims(quads, rays, i), 1) << "point " << p.x << "," << p.y << " ray " << i;
  }
}

TEST(ExactPolygonTest, AgreesBitForBitWithTheTriangleTestOnItsFanTriangles) {
  // Planar polygons (z = const, so the soup's plane is exact): the polygon's hit, fan, t,
  // u and v are those of the triangle test on its fan, on random rays and on rays aimed
  // at vertices and edges.
  const std::vector<std::vector<Vec3>> faces = {
      {{0, 0, 1}, {2, 0, 1}, {3, 1.5f, 1}, {1.5f, 3, 1}, {-0.5f, 1.25f, 1}},           // convex pentagon
      {{0, 0, 2}, {3, 0, 2}, {3, 1, 2}, {1, 1, 2}, {1, 3, 2}, {0, 3, 2}},                 // L, concave
      {{-2, -2, 0.5f}, {-0.5f, -2, 0.5f}, {-0.5f, -0.75f, 0.5f}, {-2, -0.75f, 0.5f}}};  // rectangle
  Rays rays;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> pos(-2.5f, 3.5f), dir(-0.5f, 0.5f);
  for (int i = 0; i < 600; ++i) rays.add({pos(rng), pos(rng), 4}, {dir(rng), dir(rng), -1});
  for (const auto& f : faces)
    for (std::size_t k = 0; k < f.size(); ++k) {
      const Vec3 a = f[k], b = f[(k + 1) % f.size()];
      for (const Vec3 p : {a, Vec3{(a.x + b.x) / 2, (a.y + b.y) / 2, a.z}}) {
        const Rays r = through(p);
        for (std::size_t i = 0; i < r.size(); ++i) rays.add(r.origin(i), r.direction(i));
      }
    }
  EXPECT_GT(expect_fans_agree(faces, rays, true), 200);
}

TEST(ExactPolygonTest, ANonPlanarPolygonIsSeenAlongTheRayAsItsFanTrianglesAre) {
  // Convex polygons with one vertex 2^-11 off the others' plane (within the soup's
  // tolerance), and lines at 2 to 9 degrees to them, aimed within 80 lifts of the boundary:
  // seen along such a line a vertex moves by up to 30 times its lift, so the line's hit,
  // fan, u and v are those of the fan triangles, and not of the plane's 2D polygon.
  const float h = 0x1p-11f;
  const std::vector<std::vector<Vec3>> faces = {
      {{0, 0, 0}, {1, 0, 0}, {1, 1, h}, {0, 1, 0}},
      {{3, 0, 0}, {4, 0, 0}, {4.5f, 0.75f, 0}, {4, 1.5f, -h}, {3, 1.5f, 0}, {2.5f, 0.75f, 0}}};
  Rays rays;
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(0.f, 1.f), side(-80.f, 80.f);
  for (int i = 0; i < 3000; ++i) {
    const auto& f = faces[i % faces.size()];
    const std::size_t e = rng() % f.size();
    const Vec3 a = f[e], b = f[(e + 1) % f.size()];
    const float s = unit(rng), ex = b.x - a.x, ey = b.y - a.y, len = std::sqrt(ex * ex + ey * ey);
    const float off = side(rng) * h / len;  // across the edge, in the plane z = 0
    const Vec3 p{a.x + s * ex + off * ey, a.y + s * ey - off * ex, s * b.z + (1 - s) * a.z};
    const float azimuth = 6.2831853f * unit(rng), slope = std::tan(0.035f + 0.12f * unit(rng));
    const Vec3 d{std::cos(azimuth), std::sin(azimuth), -slope};
    rays.add({p.x - 4 * d.x, p.y - 4 * d.y, p.z - 4 * d.z}, d);
  }
  const int hits = expect_fans_agree(faces, rays, false);
  EXPECT_GT(hits, 1000);
  EXPECT_LT(hits, 2000);
}

TEST(ExactPolygonTest, TheFillRuleDecidesWhereThePolygonWindsTwice) {
  // a pentagram: its centre pentagon has winding number 2, its points 1
  const std::vector<Vec3> star = {{0, 4, 0}, {2.5f, -3.5f, 0}, {-3.75f, 1.25f, 0}, {3.75f, 1.25f, 0}, {-2.5f, -3.5f, 0}};
  const PolygonSoup soup = make_polygons({star});
  Rays rays;
  rays.add({0, 0, 1}, {0, 0, -1});     // the centre: winding 2
  rays.add({0, 3, 1}, {0, 0, -1});     // the top point: winding 1
  rays.add({0, -3.4f, 1}, {0, 0, -1}); // between the two bottom points: outside
  const Hits nonzero = exact_hits(soup, rays, Fill::nonzero), even_odd = exact_hits(soup, rays, Fill::even_odd);
  EXPECT_TRUE(nonzero.hit(0));
  EXPECT_FALSE(even_odd.hit(0));
  EXPECT_TRUE(nonzero.hit(1));
  EXPECT_TRUE(even_odd.hit(1));
  EXPECT_FALSE(nonzero.hit(2));
  EXPECT_FALSE(even_odd.hit(2));
  // the tests with a fixed rule: crossing is even-odd, winding nonzero (and refuses even_odd)
  Hits h(rays.size());
  PolygonOptions o;
  o.test = PolygonTest::crossing;
  intersect(soup, rays.view(), h.view(), o);
  EXPECT_FALSE(h.hit(0));
  o.test = PolygonTest::winding;
  intersect(soup, rays.view(), h.view(), o);
  EXPECT_TRUE(h.hit(0));
  o.fill = Fill::even_odd;
  EXPECT_THROW(intersect(soup, rays.view(), h.view(), o), Error);
}

TEST(ExactPolygonTest, ReportsTheFirstFanTriangleTheLineCrossesWithItsBarycentrics) {
  // an L from its vertex (4,1), so that fan triangle 0, (4,1) (1,1) (1,4), lies in the notch
  // with the opposite orientation, and cancels fan 2 there
  const std::vector<Vec3> L = {{4, 1, 0}, {1, 1, 0}, {1, 4, 0}, {0, 4, 0}, {0, 0, 0}, {4, 0, 0}};
  const PolygonSoup soup = make_polygons({L});
  Rays rays;
  for (const auto& [x, y] : std::vector<std::pair<float, float>>{{3, 0.5f}, {0.5f, 3.75f}, {0.75f, 0.5f}, {2, 2}, {1.5f, 2}})
    rays.add({x, y, 1}, {0, 0, -1});
  const Hits h = exact_hits(soup, rays);
  // P - v0 = u (v[f+1] - v0) + v (v[f+2] - v0), solved by hand
  const struct {
    std::uint32_t fan;
    float u, v;
  } expect[] = {{3, 0.25f, 0.25f}, {1, 1.f / 6.f, 0.75f}, {2, 0.078125f, 0.734375f}};
  for (std::size_t i = 0; i < 3; ++i) {
    SCOPED_TRACE("ray " + std::to_string(i));
    ASSERT_TRUE(h.hit(i));
    EXPECT_EQ(h.t[i], 1.f);
    EXPECT_EQ(h.fan[i], expect[i].fan);
    EXPECT_EQ(h.u[i], expect[i].u);
    EXPECT_EQ(h.v[i], expect[i].v);
  }
  EXPECT_FALSE(h.hit(3));  // in the notch: fans 0 and 2 cancel
  EXPECT_FALSE(h.hit(4));
}

TEST(ExactPolygonTest, CullingKeepsFrontFacesByTheSoupsNormal) {
  const PolygonSoup soup = make_polygons({quads[0]});  // normal +z
  Rays rays;
  rays.add({0.5f, 0.5f, 1}, {0, 0, -1});  // d.n < 0: front
  rays.add({0.5f, 0.5f, -1}, {0, 0, 1});  // back
  const Hits all = exact_hits(soup, rays, Fill::nonzero, false), front = exact_hits(soup, rays, Fill::nonzero, true);
  EXPECT_TRUE(all.hit(0) && all.hit(1));
  EXPECT_TRUE(front.hit(0));
  EXPECT_FALSE(front.hit(1));
}

TEST(ExactPolygonTest, TheClosestOfTwoPolygonsByExactTAndTiesToTheLowerIndex) {
  // two parallel squares 2^-30 apart, and a third coinciding with the first
  const std::vector<Vec3> a = {{0, 0, 0x1p-30f}, {1, 0, 0x1p-30f}, {1, 1, 0x1p-30f}, {0, 1, 0x1p-30f}};
  const PolygonSoup soup = make_polygons({quads[0], a, quads[0]});
  Rays rays;
  rays.add({0.5f, 0.5f, 1}, {0, 0, -1});   // from above: a first
  rays.add({0.5f, 0.5f, -1}, {0, 0, 1});   // from below: quads[0] (index 0, before its copy at 2)
  const Hits h = exact_hits(soup, rays);
  EXPECT_EQ(h.prim[0], 1u);
  EXPECT_EQ(h.prim[1], 0u);
  EXPECT_EQ(h.t[0], 1.f - 0x1p-30f);
}

}  // namespace
}  // namespace polyhit::testing
