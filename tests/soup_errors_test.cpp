// Bad input gets a clear error that names the bad item, and a query with a bad argument
// leaves its output untouched.
#include <gtest/gtest.h>

#include <string>

#include "support/rays.hpp"

namespace polyhit::testing {
namespace {

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

const std::vector<Vec3> square = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};

// The drivers index rays in 32 bits: a larger batch is refused, before anything is read
// (the arrays here hold one float).
TEST(SoupErrors, MoreThan2To32RaysInOneCallAreRefused) {
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  float f = 0;
  std::uint32_t p = 0;
  const std::size_t n = std::size_t(1) << 32;
  const RayView rays{&f, &f, &f, &f, &f, &f, &f, &f, n};
  try {
    intersect(soup, rays, HitView{&f, &f, &f, &p, n});
    ADD_FAILURE() << "2^32 rays were accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("at most 2^32 - 1"), std::string::npos) << e.what();
  }
  AllHits all;
  EXPECT_THROW(all_hits(soup, rays, all), Error);
  std::uint8_t o = 0;
  EXPECT_THROW(occluded(soup, rays, std::span<std::uint8_t>(&o, n)), Error);
}

TEST(SoupErrors, ViewsFromSpansRefuseArraysOfDifferentSizes) {
  std::vector<float> a(8), b(8), short_one(7);
  const RayView r = ray_view(a, a, a, b, b, b, a, b);
  EXPECT_EQ(r.count, 8u);
  EXPECT_EQ(r.dir_x, b.data());
  try {
    (void)ray_view(a, a, a, b, b, b, short_one, b);
    FAIL() << "a short tnear was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("tnear has 7 elements, org_x 8"), std::string::npos) << e.what();
  }
  std::vector<std::uint32_t> prim(8), short_prim(3);
  const HitView h = hit_view(a, a, b, prim);
  EXPECT_EQ(h.count, 8u);
  EXPECT_EQ(h.fan, nullptr);
  EXPECT_THROW((void)hit_view(a, a, b, short_prim), Error);
  EXPECT_THROW((void)hit_view(a, a, short_one, prim), Error);
  EXPECT_THROW((void)hit_view(a, a, b, prim, short_prim), Error);
}

TEST(SoupErrors, TriangleIndexCountMustBeAMultipleOfThree) {
  const std::vector<std::uint32_t> idx = {0, 1, 2, 3};
  EXPECT_EQ(error_of([&] { TriangleSoup(square, idx); }), "index count 4 is not a multiple of 3");
}

TEST(SoupErrors, TriangleIndexOutOfRangeNamesTheTriangle) {
  const std::vector<std::uint32_t> idx = {0, 1, 2, 0, 2, 9};
  EXPECT_EQ(error_of([&] { TriangleSoup(square, idx); }),
            "triangle 1: vertex index 9 is out of range (the soup has 4 positions)");
}

TEST(SoupErrors, NonFiniteCoordinateNamesTheVertex) {
  std::vector<Vec3> bad = square;
  bad[2].y = nan;
  const std::vector<std::uint32_t> idx = {0, 1, 2};
  EXPECT_EQ(error_of([&] { TriangleSoup(bad, idx); }), "vertex 2: coordinate is not finite");
  const std::vector<std::uint32_t> off = {0, 3};
  EXPECT_EQ(error_of([&] { PolygonSoup(bad, off, idx); }), "vertex 2: coordinate is not finite");
}

TEST(SoupErrors, PolygonWithTooFewVerticesNamesTheFace) {
  const std::vector<std::uint32_t> off = {0, 3, 5}, idx = {0, 1, 2, 2, 3};
  EXPECT_EQ(error_of([&] { PolygonSoup(square, off, idx); }), "face 1: has 2 vertices; a polygon needs at least 3");
}

TEST(SoupErrors, PolygonIndexOutOfRangeNamesTheFace) {
  const std::vector<std::uint32_t> off = {0, 4}, idx = {0, 1, 7, 3};
  EXPECT_EQ(error_of([&] { PolygonSoup(square, off, idx); }),
            "face 0: vertex index 7 is out of range (the soup has 4 positions)");
}

TEST(SoupErrors, OffsetsMustStartAtZeroIncreaseAndCoverTheIndices) {
  const std::vector<std::uint32_t> idx = {0, 1, 2, 3};
  EXPECT_EQ(error_of([&] { PolygonSoup(square, std::vector<std::uint32_t>{1, 4}, idx); }), "offsets must start with 0");
  EXPECT_EQ(error_of([&] { PolygonSoup(square, std::vector<std::uint32_t>{0, 3}, idx); }),
            "offsets end at 3 but there are 4 indices");
  EXPECT_EQ(error_of([&] { PolygonSoup(square, std::vector<std::uint32_t>{0, 4, 3, 4}, idx); }),
            "face 1: offsets decrease");
}

TEST(SoupErrors, NonPlanarPolygonBeyondTheToleranceNamesTheFaceAndVertex) {
  std::vector<Vec3> bent = square;
  bent[2].z = 0.05f;  // 0.0125 off the best plane, for a diagonal of ~1.4
  const std::vector<std::uint32_t> off = {0, 4}, idx = {0, 1, 2, 3};
  const std::string e = error_of([&] { PolygonSoup(bent, off, idx); });
  EXPECT_EQ(e.rfind("face 0: not planar: vertex ", 0), 0u) << e;
  // within a looser tolerance it is accepted
  EXPECT_EQ(error_of([&] { PolygonSoup(bent, off, idx, 0.02f); }), "(no error)");
}

TEST(SoupErrors, NonPlanarSplitTracesTheFaceAsItsTriangles) {
  // the bent square of the test above, and a flat triangle beside it: with split, face 0
  // becomes its fan (0,1,2), (0,2,3), and prim still names the face
  std::vector<Vec3> pos = square;
  pos[2].z = 0.05f;
  pos.insert(pos.end(), {{2, 0, 0}, {3, 0, 0}, {2, 1, 0}});
  const std::vector<std::uint32_t> off = {0, 4, 7}, idx = {0, 1, 2, 3, 4, 5, 6};
  const PolygonSoup soup(pos, off, idx, default_planarity_tolerance, NonPlanar::split);
  EXPECT_EQ(soup.size(), 3u);
  EXPECT_TRUE(soup.split());
  Rays rays;
  rays.add({0.75f, 0.25f, 1}, {0, 0, -1});  // below the diagonal: triangle (0,1,2)
  rays.add({0.25f, 0.75f, 1}, {0, 0, -1});  // above it: triangle (0,2,3)
  rays.add({2.25f, 0.25f, 1}, {0, 0, -1});  // the triangle face
  for (PolygonTest t : all_polygon_tests) {
    PolygonOptions o;
    o.test = t;
    Hits h(rays.size());
    intersect(soup, rays.view(), h.view(), o);
    EXPECT_EQ(h.prim[0], 0u) << to_string(t);
    EXPECT_EQ(h.prim[1], 0u) << to_string(t);
    EXPECT_EQ(h.prim[2], 1u) << to_string(t);
    EXPECT_EQ(h.fan[0], 0u) << to_string(t);
    EXPECT_EQ(h.fan[1], 1u) << to_string(t);
    EXPECT_EQ(h.fan[2], 0u) << to_string(t);
  }
  // a convex-only test's refusal names the face, not the part
  std::vector<Vec3> star = {{0, 0, 0}, {2, 0, 0}, {1, 0.2f, 0}, {2, 2, 0.3f}, {0, 2, 0}};
  const PolygonSoup bent_star(star, std::vector<std::uint32_t>{0, 5}, std::vector<std::uint32_t>{0, 1, 2, 3, 4},
                              default_planarity_tolerance, NonPlanar::split);
  EXPECT_EQ(error_of([&] { bent_star.prepare(PolygonTest::halfspace); }), "(no error)");  // its parts are triangles
}

TEST(SoupErrors, MismatchedCountsAndNullArraysAreRefusedBeforeAnyOutput) {
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  Rays rays;
  rays.add({0.2f, 0.2f, 1}, {0, 0, -1});
  rays.add({0.2f, 0.2f, 1}, {0, 0, -1});
  Hits short_hits(1);
  EXPECT_EQ(error_of([&] { intersect(soup, rays.view(), short_hits.view()); }), "HitView has 1 elements for 2 rays");
  EXPECT_EQ(short_hits.prim[0], 12345u);
  std::vector<std::uint8_t> out(1);
  EXPECT_EQ(error_of([&] { occluded(soup, rays.view(), out); }), "occlusion output has 1 elements for 2 rays");
  RayView view = rays.view();
  view.dir_y = nullptr;
  Hits hits(2);
  EXPECT_EQ(error_of([&] { intersect(soup, view, hits.view()); }),
            "RayView: every array must be non-null when count > 0");
}

TEST(SoupErrors, NamesRoundTripAndUnknownNamesAreRefused) {
  for (TriangleTest t : all_triangle_tests) EXPECT_EQ(parse_test<TriangleTest>(to_string(t)), t);
  for (PolygonTest t : all_polygon_tests) EXPECT_EQ(parse_test<PolygonTest>(to_string(t)), t);
  EXPECT_FALSE(parse_test<TriangleTest>("winding").has_value());
  EXPECT_FALSE(parse_test<PolygonTest>("moller_trumbore").has_value());
  EXPECT_EQ(to_string(TriangleTest::moller_trumbore), "moller_trumbore");
  EXPECT_EQ(to_string(PolygonTest::fan_barycentric), "fan_barycentric");
  for (Isa i : {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512, Isa::best}) EXPECT_EQ(parse_isa(to_string(i)), i);
  EXPECT_FALSE(parse_isa("avx1024").has_value());
}

// POLYHIT_TEST_KERNEL_ISAS: the list CMake compiled the kernels for (cmake/Isas.cmake).
TEST(SoupErrors, AnIsaLeftOutOfTheBuildIsNeverPickedAndIsRefusedByName) {
  const std::string built = "|" + std::string(POLYHIT_TEST_KERNEL_ISAS) + "|";
  const TriangleSoup soup = make_triangles({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  Rays rays;
  rays.add({0.2f, 0.2f, 1}, {0, 0, -1});
  for (Isa isa : all_isas) {
    const bool in_build = built.find("|" + std::string(to_string(isa)) + "|") != std::string::npos;
    EXPECT_EQ(is_compiled(isa), in_build) << to_string(isa);
    if (!in_build) {
      EXPECT_FALSE(is_supported(isa)) << to_string(isa);
      TriangleOptions options;
      options.isa = isa;
      Hits hits(1);
      EXPECT_EQ(error_of([&] { intersect(soup, rays.view(), hits.view(), options); }),
                "ISA " + std::string(to_string(isa)) + ": this build of polyhit has no " + std::string(to_string(isa)) +
                    " kernels (POLYHIT_ISAS) (best: " + std::string(to_string(best_isa())) + ")");
    }
  }
  EXPECT_TRUE(is_compiled(Isa::scalar));
  EXPECT_TRUE(is_compiled(best_isa())) << to_string(best_isa());
  for (Isa isa : supported_isas()) EXPECT_TRUE(is_compiled(isa)) << to_string(isa);
}

TEST(SoupErrors, BytesPerPrimitiveCountWhatEachTestStores) {
  EXPECT_EQ(bytes_per_primitive(TriangleTest::watertight), 36u);       // three vertices
  EXPECT_EQ(bytes_per_primitive(TriangleTest::moller_trumbore), 52u);  // v0, two edges, the normal, its L1 norm
  EXPECT_EQ(bytes_per_primitive(TriangleTest::barycentric), 52u);      // A, two edges, n, 1/n.n
  EXPECT_EQ(bytes_per_primitive(TriangleTest::halfspace), 65u);        // A, n, 2D vertices and edges, axis
  const PolygonSoup soup = make_polygons({square});
  for (PolygonTest t : all_polygon_tests) EXPECT_GT(bytes_per_primitive(soup, t), 0u) << to_string(t);
}

}  // namespace
}  // namespace polyhit::testing
