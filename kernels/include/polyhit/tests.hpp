// polyhit/tests.hpp: the names of the intersection tests, and their CLI spellings.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace polyhit {

enum class TriangleTest {
  barycentric,      // lecture method 4: lambda_i = signed area ratios after the ray-plane step
  halfspace,        // lecture method 3: 2D edge functions on the plane of the normal's two largest axes
  moller_trumbore,  // Moller & Trumbore 1997, in the triple-product form with a precomputed normal
  watertight,       // Woop, Benthin & Wald 2013, with an exact tie rule on edges and vertices
};

enum class PolygonTest {
  winding_angle,    // lecture method 1: sum of signed angles, nonzero rule
  winding,          // signed crossing count in the ray's sheared space, nonzero rule, watertight
  crossing,         // lecture method 2: +x ray crossings after dropping the dominant axis, even-odd
  halfspace,        // lecture method 3 on every edge; convex polygons only
  fan_barycentric,  // lecture method 4 on the fan from vertex 0; convex polygons only
};

inline constexpr std::array all_triangle_tests{TriangleTest::barycentric, TriangleTest::halfspace,
                                               TriangleTest::moller_trumbore, TriangleTest::watertight};
inline constexpr std::array all_polygon_tests{PolygonTest::winding_angle, PolygonTest::winding,
                                              PolygonTest::crossing, PolygonTest::halfspace,
                                              PolygonTest::fan_barycentric};

std::string_view to_string(TriangleTest test);
std::string_view to_string(PolygonTest test);

// parse_test<TriangleTest>("watertight"); std::nullopt for an unknown name.
template <class Test>
std::optional<Test> parse_test(std::string_view name);
template <>
std::optional<TriangleTest> parse_test<TriangleTest>(std::string_view name);
template <>
std::optional<PolygonTest> parse_test<PolygonTest>(std::string_view name);

// True for the tests that refuse non-convex polygons when the soup is prepared.
constexpr bool needs_convex(PolygonTest test) {
  return test == PolygonTest::halfspace || test == PolygonTest::fan_barycentric;
}
// True for the tests that report a barycentric combination (u, v, fan); the others
// say only whether the ray hits, and report u = v = 0.
constexpr bool reports_barycentrics(PolygonTest test) { return needs_convex(test); }

}  // namespace polyhit
