// Hand-computed cases for every triangle test, on every ISA this CPU has.
//
// The triangle is A = (0,0,0), B = (1,0,0), C = (0,1,0), with n = (B-A) x (C-A) = +z.
// A ray from (x, y, 1) along -z meets it at t = 1 with u = x, v = y (front face).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <string>

#include "support/grazing.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

const std::vector<Vec3> unit_triangle = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

struct Param {
  TriangleTest test;
  Isa isa;
};

class TriangleCases : public ::testing::TestWithParam<Param> {
 protected:
  void SetUp() override {
    if (!is_supported(GetParam().isa)) GTEST_SKIP() << "this CPU or this build lacks " << to_string(GetParam().isa);
  }
  // Traces one ray against the unit triangle, with both layouts, and checks they agree.
  Hits one(Vec3 o, Vec3 d, float tn = 0.f, float tf = inf, bool cull = false,
           const std::vector<Vec3>& tri = unit_triangle) {
    const TriangleSoup soup = make_triangles(tri);
    Rays rays;
    rays.add(o, d, tn, tf);
    Hits a = trace(soup, rays, GetParam().test, GetParam().isa, cull, Layout::ray_packets);
    Hits b = trace(soup, rays, GetParam().test, GetParam().isa, cull, Layout::primitive_lanes);
    EXPECT_EQ(a.prim[0], b.prim[0]);
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.t[0]), std::bit_cast<std::uint32_t>(b.t[0]));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.u[0]), std::bit_cast<std::uint32_t>(b.u[0]));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(a.v[0]), std::bit_cast<std::uint32_t>(b.v[0]));
    return a;
  }
  void expect_hit(const Hits& h, float t, float u, float v, float tol = 1e-6f) {
    ASSERT_EQ(h.prim[0], 0u);
    EXPECT_NEAR(h.t[0], t, tol);
    EXPECT_NEAR(h.u[0], u, tol);
    EXPECT_NEAR(h.v[0], v, tol);
    EXPECT_EQ(h.fan[0], 0u);
  }
  void expect_miss(const Hits& h) {
    EXPECT_EQ(h.prim[0], no_hit);
    EXPECT_EQ(h.t[0], inf);
    EXPECT_EQ(h.u[0], 0.f);
    EXPECT_EQ(h.v[0], 0.f);
  }
};

TEST_P(TriangleCases, CentreIsHitAtTheBarycentre) {
  expect_hit(one({1.f / 3, 1.f / 3, 1}, {0, 0, -1}), 1.f, 1.f / 3, 1.f / 3);
}

TEST_P(TriangleCases, BackFaceIsHitWithoutCulling) {
  expect_hit(one({0.25f, 0.5f, -2}, {0, 0, 1}), 2.f, 0.25f, 0.5f);
}

TEST_P(TriangleCases, CullingDropsOnlyTheBackFace) {
  expect_hit(one({0.25f, 0.5f, 2}, {0, 0, -1}, 0.f, inf, true), 2.f, 0.25f, 0.5f);
  expect_miss(one({0.25f, 0.5f, -2}, {0, 0, 1}, 0.f, inf, true));
}

// Points exactly on an edge or a vertex. The inclusive tests (U, V >= 0; E >= 0;
// lambda >= 0) hit them all. watertight gives each point to exactly one side: its tie
// rule shifts the point by -eps along the sheared x axis and -delta along y. For a ray
// along -z the shear swaps x and y, so the point moves to y - eps, then x - delta:
// only the hypotenuse BC keeps such points inside. exact moves the line by +eps along
// axis k+1 and +delta along k+2, k = z the ray's dominant axis: the point moves to
// x + eps, then y + delta, which keeps it inside on AB, CA and at A only.
struct Boundary {
  const char* name;
  float x, y;
  bool watertight_hits, exact_hits;
};
const Boundary boundary_points[] = {
    {"edge AB", 0.5f, 0.f, false, true},  {"edge BC", 0.5f, 0.5f, true, false}, {"edge CA", 0.f, 0.5f, false, true},
    {"vertex A", 0.f, 0.f, false, true},  {"vertex B", 1.f, 0.f, false, false}, {"vertex C", 0.f, 1.f, false, false},
};

TEST_P(TriangleCases, EdgesAndVerticesFollowTheTestsRule) {
  for (const Boundary& b : boundary_points) {
    SCOPED_TRACE(b.name);
    const Hits h = one({b.x, b.y, 1}, {0, 0, -1});
    const TriangleTest test = GetParam().test;
    const bool hits = test == TriangleTest::watertight ? b.watertight_hits
                      : test == TriangleTest::exact    ? b.exact_hits
                                                       : true;
    if (hits) expect_hit(h, 1.f, b.x, b.y);
    else expect_miss(h);
  }
}

TEST_P(TriangleCases, JustOutsideEachEdgeMisses) {
  expect_miss(one({0.5f, -1e-4f, 1}, {0, 0, -1}));         // below AB
  expect_miss(one({0.5f + 1e-4f, 0.5f, 1}, {0, 0, -1}));   // beyond BC
  expect_miss(one({-1e-4f, 0.5f, 1}, {0, 0, -1}));         // left of CA
  expect_miss(one({1.f + 1e-4f, 0.f, 1}, {0, 0, -1}));     // past vertex B
}

TEST_P(TriangleCases, DepthRangeIsInclusiveAtBothEnds) {
  expect_miss(one({0.25f, 0.25f, -1}, {0, 0, -1}));              // behind the origin: t = -1
  expect_miss(one({0.25f, 0.25f, 1}, {0, 0, -1}, 0.f, 0.5f));    // beyond tfar
  expect_hit(one({0.25f, 0.25f, 1}, {0, 0, -1}, 0.f, 1.f), 1.f, 0.25f, 0.25f);  // t == tfar
  expect_hit(one({0.25f, 0.25f, 1}, {0, 0, -1}, 1.f, 2.f), 1.f, 0.25f, 0.25f);  // t == tnear
  expect_miss(one({0.25f, 0.25f, 1}, {0, 0, -1}, 1.5f, 2.f));   // before tnear
}

TEST_P(TriangleCases, RaysParallelToThePlaneMiss) {
  expect_miss(one({-1, 0.25f, 0}, {1, 0, 0}));   // in the plane
  expect_miss(one({-1, 0.25f, 1}, {1, 0, 0}));   // above it
}

TEST_P(TriangleCases, DegenerateTrianglesMiss) {
  expect_miss(one({0.5f, 0, 1}, {0, 0, -1}, 0.f, inf, false, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));  // collinear
  expect_miss(one({0, 0, 1}, {0, 0, -1}, 0.f, inf, false, {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}));     // a point
  expect_miss(one({0.5f, 0, 1}, {0, 0, -1}, 0.f, inf, false, {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}}));  // repeated vertex
}

TEST_P(TriangleCases, InvalidRaysMissWithoutNaN) {
  const Vec3 o{0.25f, 0.25f, 1}, d{0, 0, -1};
  expect_miss(one({nan, o.y, o.z}, d));
  expect_miss(one({o.x, inf, o.z}, d));
  expect_miss(one(o, {0, nan, -1}));
  expect_miss(one(o, {0, 0, -inf}));
  expect_miss(one(o, {0, 0, 0}));                 // zero direction
  expect_miss(one(o, d, nan, inf));
  expect_miss(one(o, d, 0.f, nan));
  expect_miss(one(o, d, 2.f, 1.f));               // tnear > tfar
}

TEST_P(TriangleCases, ClosestOfSeveralWinsAndTiesGoToTheLowerIndex) {
  // three copies of the triangle at z = 0, z = -1 and z = 0 again, in that order
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, -1}, {1, 0, -1}, {0, 1, -1},
                                            {0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  Rays rays;
  rays.add({0.25f, 0.25f, 1}, {0, 0, -1});   // sees z = 0 first: prims 0 and 2 tie
  rays.add({0.25f, 0.25f, -2}, {0, 0, 1});   // from below: z = -1 is closest
  for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes}) {
    const Hits h = trace(soup, rays, GetParam().test, GetParam().isa, false, layout);
    EXPECT_EQ(h.prim[0], 0u);
    EXPECT_EQ(h.prim[1], 1u);
    EXPECT_EQ(h.t[1], 1.f);
  }
}

TEST_P(TriangleCases, OccludedIsTheAnyHitOfIntersect) {
  const TriangleSoup soup = make_triangles(unit_triangle);
  Rays rays;
  rays.add({0.25f, 0.25f, 1}, {0, 0, -1});
  rays.add({2, 2, 1}, {0, 0, -1});
  rays.add({0.25f, 0.25f, 1}, {0, 0, -1}, 0.f, 0.5f);
  rays.add({0.25f, 0.25f, -1}, {0, 0, 1});
  for (bool cull : {false, true}) {
    TriangleOptions options;
    options.test = GetParam().test;
    options.isa = GetParam().isa;
    options.cull_backfaces = cull;
    std::vector<std::uint8_t> out(rays.size(), 7);
    occluded(soup, rays.view(), out, options);
    EXPECT_EQ(out, (std::vector<std::uint8_t>{1, 0, 0, std::uint8_t(cull ? 0 : 1)}));
  }
}

// The unit case scaled by powers of two from 2^-45 to 2^40, the triangle and the ray's
// origin alike, is the unit case exactly: t scales with it, u and v do not. (Beyond that
// range the products of three coordinates leave float: README, "Semantics".)
TEST_P(TriangleCases, TheUnitCaseHoldsAtEveryScaleFrom2ToTheMinus45To2ToThe40) {
  for (int e = -45; e <= 40; e += 5) {
    const float s = std::ldexp(1.f, e);
    SCOPED_TRACE("scale 2^" + std::to_string(e));
    const std::vector<Vec3> tri = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}};
    const Hits h = one({0.25f * s, 0.5f * s, s}, {0, 0, -1}, 0.f, inf, false, tri);
    ASSERT_EQ(h.prim[0], 0u);
    EXPECT_NEAR(h.t[0] / s, 1.f, 1e-6f);
    EXPECT_NEAR(h.u[0], 0.25f, 1e-6f);
    EXPECT_NEAR(h.v[0], 0.5f, 1e-6f);
    expect_miss(one({0.75f * s, 0.5f * s, s}, {0, 0, -1}, 0.f, inf, false, tri));
  }
}

// A triangle 2^-30 across, seen along directions of every length from 2^-60 to 2^60: t
// is the distance over the length, and nothing else changes. (watertight once scaled its
// depths by 1/d before summing them, and on the longest rays they underflowed to t = 0.)
TEST_P(TriangleCases, TheSmallCaseHoldsForDirectionsOfEveryLengthFrom2ToTheMinus60To2ToThe60) {
  const float s = 0x1p-30f;
  const std::vector<Vec3> tri = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}};
  for (int e = -60; e <= 60; e += 10) {
    const float length = std::ldexp(1.f, e);
    SCOPED_TRACE("direction 2^" + std::to_string(e));
    const Hits h = one({0.25f * s, 0.5f * s, s}, {0, 0, -length}, 0.f, inf, false, tri);
    ASSERT_EQ(h.prim[0], 0u);
    EXPECT_NEAR(h.t[0] * length / s, 1.f, 1e-6f);
    EXPECT_NEAR(h.u[0], 0.25f, 1e-6f);
    EXPECT_NEAR(h.v[0], 0.5f, 1e-6f);
    // a segment ending short of the triangle misses it
    expect_miss(one({0.25f * s, 0.5f * s, s}, {0, 0, -length}, 0.f, 0.5f * s / length, false, tri));
  }
}

std::vector<Param> all_params() {
  std::vector<Param> out;
  for (TriangleTest t : all_triangle_tests)
    for (Isa isa : all_isas) out.push_back({t, isa});
  return out;
}

INSTANTIATE_TEST_SUITE_P(EveryTestAndIsa, TriangleCases, ::testing::ValuesIn(all_params()),
                         [](const auto& info) {
                           return std::string(to_string(info.param.test)) + "_" + std::string(to_string(info.param.isa));
                         });

// Moller-Trumbore's grazing guard: at an incidence below ~2^-16 rad its U, V and den are
// rounding noise, so it misses rather than guess; just above, it hits as usual.
TEST(MollerTrumboreGrazing, MissesBelowTheGuardAndHitsAboveIt) {
  const TriangleSoup soup = make_triangles(unit_triangle);
  for (float angle : {1e-6f, 1e-3f}) {
    Rays rays;
    // aimed at (0.25, 0.25, 0) from 1 away, at `angle` to the plane
    const Vec3 d{std::cos(angle), 0.f, -std::sin(angle)};
    rays.add({0.25f - d.x, 0.25f, -d.z}, d);
    const Hits h = trace(soup, rays, TriangleTest::moller_trumbore);
    EXPECT_EQ(h.hit(0), angle > 1e-4f) << "angle " << angle;
  }
}

// What the scene models' depth pruning rests on (kernels/src/scene_drivers.hpp): however
// grazing the ray, the point o + t d of a hit lies in the triangle's box (padded by 2^-16
// of the coordinates' size), or, for moller_trumbore above its near-grazing band, t is
// within 2^-12 (|t| + (|o| + R)/|d|) of the exact meeting point. Tiny triangles, so that
// t's error at grazing incidence (up to ~1% of t for Moller-Trumbore near its guard) would
// carry the point far out of the box.
TEST(GrazingDepth, AHitsPointStaysInTheTrianglesBox) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const auto max_abs = [](D3 v) { return std::max({std::fabs(v[0]), std::fabs(v[1]), std::fabs(v[2])}); };
  for (TriangleTest test : {TriangleTest::watertight, TriangleTest::moller_trumbore})
    for (Isa isa : {Isa::scalar, Isa::best}) {
      SCOPED_TRACE(std::string(to_string(test)) + " " + std::string(to_string(isa)));
      std::size_t hits = 0, failures = 0;
      for (int i = 0; i < 4000; ++i) {
        const D3 c{{2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1}};
        std::vector<Vec3> tri(3);
        D3 v[3];
        for (int k = 0; k < 3; ++k) {
          tri[k] = {static_cast<float>(c[0] + 1e-4 * (2 * unit(rng) - 1)), static_cast<float>(c[1] + 1e-4 * (2 * unit(rng) - 1)),
                    static_cast<float>(c[2] + 1e-4 * (2 * unit(rng) - 1))};
          v[k] = simd::v3d(tri[k]);
        }
        // log-uniform from below the guard to well above the band
        const double theta = std::exp2(-17.0 + 12.0 * unit(rng)), phi = 6.283185307179586 * unit(rng);
        const double side = unit(rng) < 0.5 ? -1.0 : 1.0, back = 1.0 + 2.0 * unit(rng);
        const auto [o, d] = grazing_ray(v, 0.3, 0.3, theta, phi, side, back);
        Rays rays;
        rays.add(o, d);
        const Hits h = trace(make_triangles(tri), rays, test, isa);
        if (!h.hit(0)) continue;
        ++hits;
        const D3 od = simd::v3d(o), dd = simd::v3d(d), g = cross(v[1] - v[0], v[2] - v[0]);
        const double t = h.t[0], size = std::max({max_abs(v[0]), max_abs(v[1]), max_abs(v[2]), max_abs(od)});
        bool in_box = true;
        for (int k = 0; k < 3; ++k) {
          const double p = od[k] + t * dd[k], pad = 0x1p-16 * (size + std::fabs(t) * max_abs(dd));
          in_box = in_box && p >= std::min({v[0][k], v[1][k], v[2][k]}) - pad &&
                   p <= std::max({v[0][k], v[1][k], v[2][k]}) + pad;
        }
        const double exact_t = dot(g, v[0] - od) / dot(g, dd);
        const bool near_exact = test == TriangleTest::moller_trumbore &&
                                std::fabs(t - exact_t) <= 0x1p-12 * (std::fabs(t) + (max_abs(od) + size) / max_abs(dd));
        if (!in_box && !near_exact && ++failures <= 5)
          ADD_FAILURE() << "theta 2^" << std::log2(theta) << ": t " << t << ", exact " << exact_t;
      }
      EXPECT_GT(hits, 1000u);
    }
}

}  // namespace
}  // namespace polyhit::testing
