// Every scene model gives the soup's answers bit for bit: hit, prim, fan and the bits of
// t, u and v, for every test, closest and any hit, with and without culling. The scenes
// are the ones where culling could go wrong: closed meshes (rays cross shared edges and
// vertices, and a ray meets several sheets, so depth pruning decides), grids far from the
// origin, overlapping soups, grazing rays, and rays whose segment ends at or starts
// behind a surface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "support/grazing.hpp"
#include "support/identity.hpp"

namespace polyhit::testing {
namespace {

scenes::Mesh join(scenes::Mesh a, const scenes::Mesh& b) {
  a.append(b);
  return a;
}

// Random rays, rays at edges and vertices, invalid rays, and copies of the first ones
// with short segments and negative tnear.
scenes::RaySet workload(const scenes::Mesh& m, std::size_t n, std::uint64_t seed) {
  scenes::RaySet rays = aimed_workload(m, n, seed, 100);
  scenes::Rng rng(seed + 1);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  for (std::size_t i = 0; i < n / 2; ++i)
    rays.add(rays.origin(i), rays.direction(i), -4.f * unit(rng), 4.f * unit(rng));
  return rays;
}

// Rays at `grazing` radians to the plane z = offset.z, aimed at points of a grid there.
scenes::RaySet grazing_rays(const scenes::Mesh& m, float grazing, std::size_t n, std::uint64_t seed) {
  scenes::Rng rng(seed);
  const std::vector<Vec3> targets = scenes::interior_points(m, n, rng);
  std::uniform_real_distribution<float> angle(0.f, 6.2831853f);
  scenes::RaySet rays;
  for (const Vec3& p : targets) {
    const float a = angle(rng);
    const Vec3 d{std::cos(a) * std::cos(grazing), std::sin(a) * std::cos(grazing), -std::sin(grazing)};
    rays.add({p.x - 3.f * d.x, p.y - 3.f * d.y, p.z - 3.f * d.z}, d);
  }
  return rays;
}

template <class Soup, class Test>
void expect_models_match_soup(const Soup& soup, const scenes::RaySet& rays, Test test, Isa isa = Isa::best) {
  SCOPED_TRACE(std::string(to_string(test)));
  for (bool cull : {false, true}) {
    SCOPED_TRACE(cull ? "culling" : "no culling");
    const Result ref = run(soup, rays, test, isa, cull, Layout::ray_packets, Model::soup);
    for (Model model : {Model::blocks, Model::embree}) {
      SCOPED_TRACE(std::string(to_string(model)));
      EXPECT_EQ(mismatches(ref, run(soup, rays, test, isa, cull, Layout::automatic, model), rays), 0u);
    }
  }
}

TEST(Models, ClosedSphereMatchesTheSoupForEveryTriangleTest) {
  const scenes::Mesh m = scenes::sphere(3, {0.3f, -0.2f, 0.1f}, 1.f);  // 1,280 triangles
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(40000), 1);
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, NestedSpheresFarFromTheOriginMatchTheSoup) {
  // two shells, so that a ray meets up to four sheets; at 10^4, where rounding is coarse
  const scenes::Mesh m = join(scenes::sphere(3, {1e4f, 1e4f, -1e4f}, 2.f), scenes::sphere(2, {1e4f, 1e4f, -1e4f}, 1.f));
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(20000), 2);
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, ASceneBeyondEmbreesCoordinateRangeMatchesTheSoup) {
  // Embree drops a primitive whose bounds reach past 1.844e18 (its FLT_LARGE): a sphere at
  // the origin beside one triangle out at 10^24 must still be hit in the embree model
  // (libFuzzer found it: tests/libfuzzer/corpus/winding_soup_vs_embree_model.bin)
  scenes::Mesh m = scenes::sphere(2, {0.f, 0.f, 0.f}, 1.f);
  scenes::Mesh far;
  far.positions = {{1e24f, 0, 0}, {1e24f, 1, 0}, {1e24f, 0, 1}};
  far.add_face({0, 1, 2});
  m.append(far);
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(scenes::sphere(2, {0.f, 0.f, 0.f}, 1.f), scaled(5000), 9);
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
  // and the original reproducer's point, through point-in-mesh (allow_open)
  const std::vector<Vec3> pos = {{0x1.40404p-63f, 0x1.629c4p-31f, 0x1.0bep-138f},
                                 {0x1.404ep-63f, 0x1.40404p-63f, 0x1.40404p-63f},
                                 {0x1.40404p-63f, 0x1.40404p-63f, 0x1.c6406cp+76f},
                                 {0x1.dcd2bep+81f, 0, 0},
                                 {0x1.018p-127f, 0x1.21a29ep-63f, 0x1.40404p-19f},
                                 {0x1.c64p-134f, 0, 0x1.4ep-63f}};
  const std::vector<std::uint32_t> idx = {0, 1, 2, 3, 4, 5};
  const TriangleSoup fuzzed(pos, idx);
  const float p = 0x1.40404p-63f;
  std::int32_t w[3];
  for (int k = 0; k < 3; ++k) {
    InsideOptions<TriangleTest> o;
    o.allow_open = true, o.model = std::array{Model::soup, Model::blocks, Model::embree}[k];
    winding_numbers(fuzzed, {&p, &p, &p, 1}, {&w[k], nullptr, 1}, o);
  }
  EXPECT_EQ(w[0], -1);  // the line leaves through triangle 0's front face ahead of p
  EXPECT_EQ(w[1], w[0]);
  EXPECT_EQ(w[2], w[0]);
}

TEST(Models, OverlappingRandomTrianglesMatchTheSoup) {
  scenes::Rng rng(3);
  const scenes::Mesh m = scenes::random_triangles(700, rng);
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(20000), 4);
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, GrazingRaysOverAGridMatchTheSoup) {
  scenes::Rng rng(5);
  const scenes::Mesh m = scenes::grid(24, 24, {-0.5f, -0.5f, 0.25f}, 0.3f, rng);
  const TriangleSoup soup(m.positions, m.indices);
  scenes::RaySet rays;
  for (float grazing : {1e-2f, 1e-4f, 1e-6f, 1e-8f}) rays.append(grazing_rays(m, grazing, scaled(4000), 6));
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

// Moller-Trumbore's near-grazing band (2^-16 to 2^-10 rad), where its t errs most:
// clusters of 16 small triangles (a block each), and rays that graze one of them and
// whose segment starts just past its cluster, or ends just before it, by 1.2 to 3 times
// the models' depth margin, so the models cull that block by depth. (The margin's bound
// is checked directly by triangle_cases_test's GrazingDepth; here the answers are.)
TEST(Models, RaysGrazingTrianglesInMollerTrumboresBandMatchTheSoup) {
  scenes::Rng rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto jitter = [&](double r) { return r * (2.0 * unit(rng) - 1.0); };
  scenes::Mesh m;
  constexpr int clusters_per_axis = 5, per_cluster = 16;
  for (int cx = 0; cx < clusters_per_axis; ++cx)
    for (int cy = 0; cy < clusters_per_axis; ++cy)
      for (int cz = 0; cz < clusters_per_axis; ++cz) {
        const D3 c{{-0.8 + 0.4 * cx + jitter(0.1), -0.8 + 0.4 * cy + jitter(0.1), -0.8 + 0.4 * cz + jitter(0.1)}};
        for (int f = 0; f < per_cluster; ++f) {
          const auto base = static_cast<std::uint32_t>(m.positions.size());
          for (int v = 0; v < 3; ++v)
            m.positions.push_back({static_cast<float>(c[0] + jitter(5e-3)), static_cast<float>(c[1] + jitter(5e-3)),
                                   static_cast<float>(c[2] + jitter(5e-3))});
          m.add_face({base, base + 1, base + 2});
        }
      }
  const TriangleSoup soup(m.positions, m.indices);
  const auto at = [&](std::uint32_t i) { return simd::v3d(m.positions[i]); };
  // each cluster's box
  std::vector<D3> lo(m.positions.size() / 3 / per_cluster, D3{{HUGE_VAL, HUGE_VAL, HUGE_VAL}}),
      hi(lo.size(), D3{{-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}});
  for (std::size_t v = 0; v < m.indices.size(); ++v)
    for (int k = 0; k < 3; ++k) {
      const std::size_t cluster = v / 3 / per_cluster;
      lo[cluster][k] = std::min(lo[cluster][k], at(m.indices[v])[k]);
      hi[cluster][k] = std::max(hi[cluster][k], at(m.indices[v])[k]);
    }
  scenes::RaySet rays;
  const std::size_t n = scaled(40000), tris = m.indices.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t f = static_cast<std::size_t>(unit(rng) * static_cast<double>(tris)) % tris;
    const D3 v[3] = {at(m.indices[3 * f]), at(m.indices[3 * f + 1]), at(m.indices[3 * f + 2])};
    double r1 = unit(rng), r2 = unit(rng);
    if (r1 + r2 > 1) r1 = 1 - r1, r2 = 1 - r2;
    // mostly near the guard, where the error is largest
    const double theta = std::exp2(-16.0 + (i % 2 ? 2.0 : 9.0) * unit(rng)), phi = 6.283185307179586 * unit(rng);
    const double side = unit(rng) < 0.5 ? -1.0 : 1.0, back = 1.0 + 2.0 * unit(rng);
    const auto [o, d] = grazing_ray(v, r1, r2, theta, phi, side, back);
    const float oc[3] = {o.x, o.y, o.z}, dc[3] = {d.x, d.y, d.z};
    // where the line crosses the cluster's box
    double enter = -HUGE_VAL, leave = HUGE_VAL;
    const std::size_t cluster = f / per_cluster;
    for (int k = 0; k < 3; ++k) {
      const double t0 = (lo[cluster][k] - oc[k]) / dc[k], t1 = (hi[cluster][k] - oc[k]) / dc[k];
      enter = std::max(enter, std::min(t0, t1)), leave = std::min(leave, std::max(t0, t1));
    }
    const double margin = 0x1p-8 * (back + std::max({std::fabs(o.x), std::fabs(o.y), std::fabs(o.z)}) + 1.0) /
                          std::max({std::fabs(d.x), std::fabs(d.y), std::fabs(d.z)});
    const double beyond = (1.2 + 1.8 * unit(rng)) * margin;
    if (i % 4 < 2) rays.add(o, d, static_cast<float>(leave + beyond));
    else rays.add(o, d, 0.f, static_cast<float>(enter - beyond));
  }
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, ScalarAndBestIsaAgreeInEveryModel) {
  const scenes::Mesh m = scenes::sphere(2, {0.f, 0.f, 0.f}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  const scenes::RaySet rays = workload(m, scaled(8000), 7);
  for (Model model : {Model::blocks, Model::embree})
    for (TriangleTest t : all_triangle_tests) {
      SCOPED_TRACE(std::string(to_string(model)) + " " + std::string(to_string(t)));
      const Result scalar = run(soup, rays, t, Isa::scalar, false, Layout::automatic, model);
      EXPECT_EQ(mismatches(scalar, run(soup, rays, t, Isa::best, false, Layout::automatic, model), rays), 0u);
    }
}

TEST(Models, QuadGridAndConvexPolygonsMatchTheSoupForEveryPolygonTest) {
  scenes::Rng rng(8);
  const scenes::Mesh m =
      join(scenes::quad_grid(16, 16, {-0.5f, -0.5f, 0.f}, 0.2f, rng), scenes::random_convex_polygons(200, 3, 9, rng));
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = workload(m, scaled(20000), 9);
  for (PolygonTest t : all_polygon_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, ConcaveAndSelfIntersectingPolygonsMatchTheSoup) {
  scenes::Rng rng(10);
  const scenes::Mesh m = join(scenes::star_polygons(60, 5, rng), scenes::self_intersecting_polygons(60, 7, rng));
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const scenes::RaySet rays = workload(m, scaled(20000), 11);
  for (PolygonTest t : {PolygonTest::winding_angle, PolygonTest::winding, PolygonTest::crossing})
    expect_models_match_soup(soup, rays, t);
}

// Rays at the unit sphere, one from add(i, d, noise, rays) for each random direction d,
// in every model and triangle test; most of them meet it.
template <class Add>
void expect_sphere_rays_match_soup(std::uint64_t seed, std::size_t n, Add&& add) {
  const scenes::Mesh m = scenes::sphere(3, {0.f, 0.f, 0.f}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  scenes::Rng rng(seed);
  scenes::RaySet rays;
  std::normal_distribution<float> g;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d{g(rng), g(rng), g(rng)};
    add(i, d, [&] { return g(rng); }, rays);
  }
  const Result hits = run(soup, rays, TriangleTest::watertight, Isa::best, false, Layout::automatic);
  EXPECT_GT(std::count_if(hits.any.begin(), hits.any.end(), [](std::uint8_t a) { return a != 0; }),
            static_cast<std::ptrdiff_t>(rays.size() / 2));
  for (TriangleTest t : all_triangle_tests) expect_models_match_soup(soup, rays, t);
}

TEST(Models, RaysFromFarAwayAndFromInsideMatchTheSoup) {
  // origins beyond 64 times the scene's size take the blocks path in the embree model;
  // origins inside the sphere start between its sheets
  expect_sphere_rays_match_soup(12, scaled(4000), [](std::size_t i, Vec3 d, auto&& noise, scenes::RaySet& rays) {
    const float far = i % 2 ? 1e3f : 0.2f;
    rays.add({-far * d.x + 0.01f * noise(), -far * d.y + 0.01f * noise(), -far * d.z + 0.01f * noise()}, d,
             i % 3 ? 0.f : -5.f);
  });
}

TEST(Models, DirectionsOfAnyLengthMatchTheSoup) {
  // Embree refuses (and asserts on) a direction component past its FLT_LARGE, 1.8e18,
  // and takes one below 1e-18 as +1e-18 whatever its sign; the embree model hands it
  // each direction scaled to a largest component in [1, 2) (libFuzzer found the abort)
  expect_sphere_rays_match_soup(21, scaled(3000), [](std::size_t i, Vec3 d, auto&& noise, scenes::RaySet& rays) {
    const float length = i % 3 == 0 ? 1e20f : i % 3 == 1 ? 1e30f : 1e-30f;  // t about 1 / length
    rays.add({-2 * d.x + 0.1f * noise(), -2 * d.y + 0.1f * noise(), -2 * d.z + 0.1f * noise()},
             {length * d.x, length * d.y, length * d.z});
  });
}

// Model::automatic's soup tests each ray packet against the soup's padded box before the
// kernel (kernels/src/soup_box.hpp). On a cube the box is tight, so rays at its faces,
// edges and corners, segments that end or start on its surface, rays running in its face
// planes, rays that pass a few ulps outside it, tiny direction components and rays from
// far away decide whether that test is conservative: automatic must give the brute-force
// soup's answers bit for bit, for every test.
scenes::RaySet rays_at_the_box(Vec3 lo, Vec3 hi, std::size_t n, std::uint64_t seed) {
  scenes::Rng rng(seed);
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  std::normal_distribution<float> g;
  const auto pick = [&](float a, float b) {
    const float r = unit(rng);  // an end exactly, or a point between
    return r < 0.2f ? a : r < 0.4f ? b : a + (b - a) * unit(rng);
  };
  scenes::RaySet rays;
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 p{pick(lo.x, hi.x), pick(lo.y, hi.y), pick(lo.z, hi.z)};
    const int axis = static_cast<int>(i % 3);
    float& on = axis == 0 ? p.x : axis == 1 ? p.y : p.z;
    on = (i / 3) % 2 ? (axis == 0 ? hi.x : axis == 1 ? hi.y : hi.z) : (axis == 0 ? lo.x : axis == 1 ? lo.y : lo.z);
    if (i % 7 == 0) on = std::nextafter(on, on > 0.f ? 2 * on + 1 : 2 * on - 1);  // just outside
    Vec3 d{g(rng), g(rng), g(rng)};
    float& along = axis == 0 ? d.x : axis == 1 ? d.y : d.z;
    if (i % 5 == 0) along = 0.f;                      // in the face's plane
    else if (i % 5 == 1) along = along > 0.f ? 0x1p-110f : -0x1p-110f;  // below 2^-100
    const float s = i % 4 == 0 ? 1e3f : 1.f + unit(rng);
    const Vec3 o{p.x - s * d.x, p.y - s * d.y, p.z - s * d.z};
    switch (i % 4) {
      case 0: rays.add(o, d); break;
      case 1: rays.add(o, d, 0.f, s); break;  // ends at the surface
      case 2: rays.add(o, d, s); break;       // starts there
      default: rays.add(o, d, -s, std::nextafter(s, 0.f));
    }
  }
  return rays;
}

// The box lo..hi with each face cut into n x n quads (so that the soup is large enough
// for automatic's box test), counter-clockwise from outside.
scenes::Mesh tiled_box(Vec3 lo, Vec3 hi, int n) {
  scenes::Mesh m;
  const float l[3] = {lo.x, lo.y, lo.z}, h[3] = {hi.x, hi.y, hi.z};
  const auto at = [&](int a, float s) { return l[a] + (h[a] - l[a]) * s; };
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side) {
      // (u, v, axis) is a right-handed frame; the lo side's quads turn the other way
      const int u = (axis + 1) % 3, v = (axis + 2) % 3;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
          std::vector<std::uint32_t> face;
          for (const auto [di, dj] : {std::pair{0, 0}, {1, 0}, {1, 1}, {0, 1}}) {
            float p[3];
            p[axis] = side ? h[axis] : l[axis];
            p[u] = at(u, float(i + di) / float(n));
            p[v] = at(v, float(j + dj) / float(n));
            face.push_back(static_cast<std::uint32_t>(m.positions.size()));
            m.positions.push_back({p[0], p[1], p[2]});
          }
          if (!side) std::reverse(face.begin(), face.end());
          m.add_face(face);
        }
    }
  return m;
}

// `model` in ray packets gives the brute-force soup's answers, with and without culling,
// on rays aimed at the surface (so that most of them hit it, which is checked too).
template <class Soup, class Test>
void expect_packets_match_soup(const Soup& soup, const scenes::RaySet& rays, Test test, Model model) {
  SCOPED_TRACE(std::string(to_string(test)));
  for (bool cull : {false, true}) {
    const Result ref = run(soup, rays, test, Isa::best, cull, Layout::ray_packets, Model::soup);
    EXPECT_EQ(mismatches(ref, run(soup, rays, test, Isa::best, cull, Layout::ray_packets, model), rays), 0u);
    EXPECT_GT(std::count_if(ref.hits.prim.begin(), ref.hits.prim.end(), [](std::uint32_t p) { return p != no_hit; }),
              static_cast<std::ptrdiff_t>(rays.size() / 5));
  }
}

// Boxes where a box test's rounding could go wrong: at the origin, tiny, and far out.
struct Cube {
  Vec3 lo, hi;
};
const Cube test_cubes[] = {{{-1.f, -1.f, -1.f}, {1.f, 1.f, 1.f}},
                           {{0.f, 0.f, 0.f}, {1e-3f, 2e-3f, 3e-3f}},
                           {{1e4f, -1e4f, 3e4f}, {1e4f + 0.5f, -1e4f + 0.25f, 3e4f + 1.f}}};

// body(cube, triangles, quads) for each of test_cubes, its faces cut into n x n quads
// (tiled_box), as a triangle soup and as a polygon soup.
template <class Body>
void for_each_tiled_cube(int n, Body&& body) {
  for (const Cube& c : test_cubes) {
    SCOPED_TRACE(::testing::PrintToString(std::vector<float>{c.lo.x, c.lo.y, c.lo.z}));
    const scenes::Mesh m = tiled_box(c.lo, c.hi, n);
    body(c, TriangleSoup(m.positions, m.offsets, m.indices), PolygonSoup(m.positions, m.offsets, m.indices));
  }
}

TEST(Models, AutomaticsSoupBoxTestLosesNoHit) {
  for_each_tiled_cube(2, [](const Cube& c, const TriangleSoup& tris, const PolygonSoup& quads) {
    // both soups take automatic's soup, with its box test
    for (std::size_t size : {tris.size(), quads.size()}) {
      ASSERT_EQ(choose_model(Model::automatic, size), Model::soup);
      ASSERT_GE(size, soup_box_min_prims);
    }
    const scenes::RaySet rays = rays_at_the_box(c.lo, c.hi, scaled(6000), 21);
    for (TriangleTest t : all_triangle_tests) expect_packets_match_soup(tris, rays, t, Model::automatic);
    for (PolygonTest t : all_polygon_tests) expect_packets_match_soup(quads, rays, t, Model::automatic);
  });
}

// Packets that few of their rays reach: automatic's soup traces those rays alone, in
// primitive lanes, and must still give the brute-force soup's answers. Each ray at the box
// (rays_at_the_box) is followed by three that start outside it and head away from its
// centre, so that they never enter it. Three tiles a side (108 triangles, 54 quads) has
// the rays alone test every block; four (192 triangles in 12 blocks) sends the triangles'
// through the blocks model's box list, which a soup of 8 blocks or more takes.
TEST(Models, AutomaticsSoupTracesTheFewRaysThatReachItAlone) {
  for (int tiles : {3, 4})
  for_each_tiled_cube(tiles, [](const Cube& c, const TriangleSoup& tris, const PolygonSoup& quads) {
    for (std::size_t size : {tris.size(), quads.size()}) ASSERT_EQ(choose_model(Model::automatic, size), Model::soup);
    const scenes::RaySet at = rays_at_the_box(c.lo, c.hi, scaled(3000), 51);
    const Vec3 mid{(c.lo.x + c.hi.x) / 2, (c.lo.y + c.hi.y) / 2, (c.lo.z + c.hi.z) / 2};
    const float size = std::max({c.hi.x - c.lo.x, c.hi.y - c.lo.y, c.hi.z - c.lo.z});
    scenes::Rng rng(52);
    std::normal_distribution<float> g;
    scenes::RaySet rays;
    for (std::size_t i = 0; i < at.size(); ++i) {
      rays.add(at.origin(i), at.direction(i), at.tnear[i], at.tfar[i]);
      for (int k = 0; k < 3; ++k) {
        const Vec3 away{g(rng), g(rng), g(rng)};
        const Vec3 o{mid.x + 2 * size * away.x, mid.y + 2 * size * away.y, mid.z + 2 * size * away.z};
        rays.add(o, {o.x - mid.x, o.y - mid.y, o.z - mid.z});
      }
    }
    const auto check = [&](const auto& soup, auto test) {
      SCOPED_TRACE(std::string(to_string(test)));
      for (bool cull : {false, true}) {
        const Result ref = run(soup, rays, test, Isa::best, cull, Layout::ray_packets, Model::soup);
        EXPECT_EQ(mismatches(ref, run(soup, rays, test, Isa::best, cull, Layout::ray_packets, Model::automatic), rays),
                  0u);
        // a good share of the rays at the box hit it
        EXPECT_GT(std::count_if(ref.hits.prim.begin(), ref.hits.prim.end(), [](std::uint32_t p) { return p != no_hit; }),
                  static_cast<std::ptrdiff_t>(at.size() / 3));
      }
    };
    for (TriangleTest t : all_triangle_tests) check(tris, t);
    for (PolygonTest t : all_polygon_tests) check(quads, t);
  });
}

// Tiles of 4 x 4 rays near the box [lo, hi], from outside it, that reach the same few
// blocks, which the blocks model broadcasts to the packet rather than trace ray by ray:
//  - parallel: a grid of origins a small fraction of the box apart, in one random
//    direction through a random point near the box;
//  - camera: one eye, the rays a few hundredths of the box apart where they meet it, aimed
//    at a random point of its surface, so that they spread in direction only, and a tile's
//    edge rays pass at the edges and corners of the scene's tiles, where a primitive's own
//    box ends.
enum class Tile { parallel, camera };
scenes::RaySet ray_tiles(Vec3 lo, Vec3 hi, std::size_t n, std::uint64_t seed, Tile kind) {
  using V = simd::V3<float>;
  scenes::Rng rng(seed);
  std::normal_distribution<float> g;
  std::uniform_real_distribution<float> unit(0.f, 1.f);
  const auto normalized = [](V x) { return (1.f / std::sqrt(simd::dot(x, x))) * x; };
  const V c = 0.5f * (simd::v3(lo) + simd::v3(hi)), extent = simd::v3(hi) - simd::v3(lo);
  const float size = std::max({extent[0], extent[1], extent[2]});
  scenes::RaySet rays;
  while (rays.size() < n) {
    V d, aim, eye;
    float spread;
    if (kind == Tile::parallel) {
      d = normalized({{g(rng), g(rng), g(rng)}});
      spread = size * 0.004f * (1.f + 4.f * unit(rng));
      aim = c + size * 0.4f * V{{g(rng), g(rng), g(rng)}};
    } else {
      // a point of the surface: a random point of the box pushed onto one face
      aim = simd::v3(lo) + V{{unit(rng) * extent[0], unit(rng) * extent[1], unit(rng) * extent[2]}};
      const int axis = static_cast<int>(unit(rng) * 3.f) % 3;
      aim[axis] = unit(rng) < 0.5f ? simd::v3(lo)[axis] : simd::v3(hi)[axis];
      eye = c + (2.f * size) * normalized({{g(rng), g(rng), g(rng)}});
      d = normalized(aim - eye);
      spread = size * 0.01f * (1.f + 4.f * unit(rng));
    }
    const V u = normalized(std::fabs(d[0]) < 0.9f ? V{{0.f, -d[2], d[1]}} : V{{-d[2], 0.f, d[0]}});
    const V v = simd::cross(d, u);
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        if (kind == Tile::parallel) {
          const V o = aim + (spread * float(i - 2)) * u + (spread * float(j - 2)) * v - (2.f * size) * d;
          rays.add({o[0], o[1], o[2]}, {d[0], d[1], d[2]});
        } else {
          const V dir = aim + (spread * (float(i) - 1.5f)) * u + (spread * (float(j) - 1.5f)) * v - eye;
          rays.add({eye[0], eye[1], eye[2]}, {dir[0], dir[1], dir[2]});
        }
      }
  }
  return rays;
}

// A broadcast packet skips the primitives whose own box none of its rays can reach, by
// bounds on its rays' origins and reciprocal directions (PacketSpan, soup_box.hpp): on
// camera tiles (ray_tiles), whose rays differ in direction only, every test must still
// give the soup's answers bit for bit, closest and any hit, in the blocks model and in
// automatic's soup, which sends such packets through the blocks too.
TEST(Models, BlocksBoundCameraPacketsByTheirRaysSpread) {
  for_each_tiled_cube(3, [](const Cube& c, const TriangleSoup& tris, const PolygonSoup& quads) {
    // within the blocks the model traces in packets, and automatic's soup with its blocks
    for (std::size_t size : {tris.size(), quads.size()}) {
      ASSERT_EQ(choose_model(Model::automatic, size), Model::soup);
      ASSERT_GE(size, soup_box_min_prims);
    }
    const scenes::RaySet rays = ray_tiles(c.lo, c.hi, scaled(6000), 61, Tile::camera);
    for (Model model : {Model::blocks, Model::automatic}) {
      SCOPED_TRACE(std::string(to_string(model)));
      for (TriangleTest t : all_triangle_tests) expect_packets_match_soup(tris, rays, t, model);
      for (PolygonTest t : all_polygon_tests) expect_packets_match_soup(quads, rays, t, model);
    }
  });
}

// automatic's embree model (more than soup_max_prims primitives) sends a packet whose rays
// enter by the same planes, as camera and parallel tiles do, through its blocks' packet
// path rather than Embree ray by ray: the soup's answers bit for bit, closest and any hit,
// for every test. (Seven tiles a side: 588 triangles and 294 quads, in a few dozen of
// Embree's SAH leaves.)
TEST(Models, AutomaticsEmbreeTakesCoherentPacketsThroughItsBlocks) {
  for_each_tiled_cube(7, [](const Cube& c, const TriangleSoup& tris, const PolygonSoup& quads) {
    for (std::size_t size : {tris.size(), quads.size()}) ASSERT_EQ(choose_model(Model::automatic, size), Model::embree);
    for (Tile kind : {Tile::camera, Tile::parallel}) {
      SCOPED_TRACE(kind == Tile::camera ? "camera" : "parallel");
      const scenes::RaySet rays = ray_tiles(c.lo, c.hi, scaled(4000), 62, kind);
      for (TriangleTest t : all_triangle_tests) expect_packets_match_soup(tris, rays, t, Model::automatic);
      for (PolygonTest t : all_polygon_tests) expect_packets_match_soup(quads, rays, t, Model::automatic);
    }
  });
}

// The blocks model's ray packets (scenes of up to 16 blocks): coherent bundles take the
// broadcast path, rays at the surface from every side mostly the ray-by-ray one, and both
// must give the soup's answers bit for bit, closest and any hit, for every test.
TEST(Models, BlocksInRayPacketsMatchTheSoup) {
  for (const Cube& c : test_cubes) {
    SCOPED_TRACE(::testing::PrintToString(std::vector<float>{c.lo.x, c.lo.y, c.lo.z}));
    // two nested cubes: a ray crosses up to four sheets, so depth pruning decides
    const Vec3 q{(c.hi.x - c.lo.x) / 4, (c.hi.y - c.lo.y) / 4, (c.hi.z - c.lo.z) / 4};
    const scenes::Mesh m =
        join(tiled_box(c.lo, c.hi, 3), tiled_box({c.lo.x + q.x, c.lo.y + q.y, c.lo.z + q.z},
                                                 {c.hi.x - q.x, c.hi.y - q.y, c.hi.z - q.z}, 2));
    const TriangleSoup tris(m.positions, m.offsets, m.indices);
    const PolygonSoup quads(m.positions, m.offsets, m.indices);
    // 78 quads, 156 triangles: within the 16 blocks of 16 the model traces in packets
    ASSERT_LE(tris.size(), 256u);
    scenes::RaySet rays = ray_tiles(c.lo, c.hi, scaled(4000), 31, Tile::parallel);
    rays.append(rays_at_the_box(c.lo, c.hi, scaled(3000), 32));
    for (TriangleTest t : all_triangle_tests) expect_packets_match_soup(tris, rays, t, Model::blocks);
    for (PolygonTest t : all_polygon_tests) expect_packets_match_soup(quads, rays, t, Model::blocks);
  }
}

// Scenes of more than 16 blocks in ray packets: each packet's rays are tested against the
// scene's box first, and those that may reach it go through the blocks' box list or
// Embree's BVH one by one. Rays at the surface, along its faces and just outside it must
// give the soup's answers bit for bit.
TEST(Models, ModelsTestTheScenesBoxFirstAndLoseNoHit) {
  for_each_tiled_cube(6, [](const Cube& c, const TriangleSoup& tris, const PolygonSoup& quads) {
    // 216 quads and 432 triangles: more blocks of 16 than the blocks model broadcasts
    ASSERT_GT(quads.size(), 16u * 12u);
    const scenes::RaySet rays = rays_at_the_box(c.lo, c.hi, scaled(3000), 41);
    for (Model model : {Model::blocks, Model::embree}) {
      SCOPED_TRACE(std::string(to_string(model)));
      for (TriangleTest t : all_triangle_tests) expect_packets_match_soup(tris, rays, t, model);
      for (PolygonTest t : all_polygon_tests) expect_packets_match_soup(quads, rays, t, model);
    }
  });
}

TEST(Models, BytesPerPrimitiveCountEachModel) {
  const scenes::Mesh m = scenes::sphere(3, {0.f, 0.f, 0.f}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  for (TriangleTest t : all_triangle_tests) {
    const std::size_t flat = bytes_per_primitive(soup, t, Model::soup);
    EXPECT_EQ(flat, bytes_per_primitive(t));
    // the SoA copy holds the same fields plus index, count and box rows
    EXPECT_GT(bytes_per_primitive(soup, t, Model::blocks), flat) << to_string(t);
    // ... and Embree's BVH on top
    EXPECT_GT(bytes_per_primitive(soup, t, Model::embree), flat + 4) << to_string(t);
  }
}

TEST(Models, EmptySoupMissesInEveryModel) {
  const TriangleSoup soup(std::vector<Vec3>{}, std::vector<std::uint32_t>{});
  Rays rays;
  rays.add({0, 0, -1}, {0, 0, 1});
  for (Model model : {Model::soup, Model::blocks, Model::embree}) {
    Hits hits(1);
    TriangleOptions o;
    o.model = model;
    intersect(soup, rays.view(), hits.view(), o);
    EXPECT_EQ(hits.prim[0], no_hit) << to_string(model);
  }
}

TEST(Models, AutomaticPicksByPrimitiveCount) {
  EXPECT_EQ(choose_model(Model::automatic, 1), Model::soup);
  EXPECT_EQ(choose_model(Model::automatic, soup_max_prims), Model::soup);
  EXPECT_EQ(choose_model(Model::automatic, soup_max_prims + 1),
            soup_max_prims < blocks_max_prims ? Model::blocks : Model::embree);
  EXPECT_EQ(choose_model(Model::automatic, blocks_max_prims + 1), Model::embree);
  EXPECT_EQ(choose_model(Model::blocks, 1), Model::blocks);
  EXPECT_EQ(parse_model("auto"), Model::automatic);
  EXPECT_EQ(parse_model("embree"), Model::embree);
  EXPECT_EQ(parse_model("bvh"), std::nullopt);
}

}  // namespace
}  // namespace polyhit::testing
