// polyhit/tests.hpp: the names of the intersection tests, and their CLI spellings.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace polyhit {

// The registry: every test, once. X(name, Method) is its enum value and CLI spelling, and
// its method type in polyhit::triangle or polyhit::polygon (kernels/src/methods.hpp maps one
// to the other, and includes the method's header). Adding a test is its header, one line
// here and its #include there; the enum, the names, the lists and every dispatch follow.
#define POLYHIT_TRIANGLE_TESTS(X)                                                                      \
  X(barycentric, Barycentric)         /* lecture method 4: signed area ratios after the ray-plane step */ \
  X(halfspace, Halfspace)             /* lecture method 3: 2D edge functions on the normal's best plane */ \
  X(moller_trumbore, MollerTrumbore)  /* Moller & Trumbore 1997, triple products, precomputed normal */    \
  X(watertight, Watertight)           /* Woop, Benthin & Wald 2013, exact tie rule on edges and vertices */ \
  X(exact, Exact)                     /* the decisions of real arithmetic: float filter, then GMP */

#define POLYHIT_POLYGON_TESTS(X)                                                                        \
  X(winding_angle, WindingAngle)      /* lecture method 1: sum of signed angles, nonzero rule */            \
  X(winding, Winding)                 /* signed crossings in the ray's sheared space, nonzero, watertight */ \
  X(crossing, Crossing)               /* lecture method 2: +x crossings without the dominant axis, even-odd */ \
  X(halfspace, Halfspace)             /* lecture method 3 on every edge; convex polygons only */            \
  X(fan_barycentric, FanBarycentric)  /* lecture method 4 on the fan from vertex 0; convex polygons only */ \
  X(exact, Exact)                     /* real arithmetic's winding number, by PolygonOptions::fill */

#define POLYHIT_TEST_ENUM_VALUE(name, Method) name,
#define POLYHIT_TEST_LIST_ITEM(name, Method) Test::name,
enum class TriangleTest { POLYHIT_TRIANGLE_TESTS(POLYHIT_TEST_ENUM_VALUE) };
enum class PolygonTest { POLYHIT_POLYGON_TESTS(POLYHIT_TEST_ENUM_VALUE) };

inline constexpr auto all_triangle_tests = [] {
  using Test = TriangleTest;
  return std::array{POLYHIT_TRIANGLE_TESTS(POLYHIT_TEST_LIST_ITEM)};
}();
inline constexpr auto all_polygon_tests = [] {
  using Test = PolygonTest;
  return std::array{POLYHIT_POLYGON_TESTS(POLYHIT_TEST_LIST_ITEM)};
}();
#undef POLYHIT_TEST_ENUM_VALUE
#undef POLYHIT_TEST_LIST_ITEM

std::string_view to_string(TriangleTest test);
std::string_view to_string(PolygonTest test);

// parse_test<TriangleTest>("watertight"); std::nullopt for an unknown name.
template <class Test>
std::optional<Test> parse_test(std::string_view name);
template <>
std::optional<TriangleTest> parse_test<TriangleTest>(std::string_view name);
template <>
std::optional<PolygonTest> parse_test<PolygonTest>(std::string_view name);

// What a test guarantees, as its method declares it (polyhit/triangle/*.hpp,
// polyhit/polygon/*.hpp).
struct TestTraits {
  bool reports_barycentrics = false;     // u, v (and for polygons fan) are the hit's barycentric
                                         // combination; the others report u = v = 0
  bool convex_only = false;              // refuses non-convex polygons when the soup is prepared
  bool partitions_shared_edges = false;  // a line through a shared edge or vertex of a closed mesh
                                         // is claimed by exactly one primitive (no crack, no double hit)
  bool exact = false;                    // every decision that of exact arithmetic on the inputs
  bool even_odd_fill = false;            // polygons: inside by an odd crossing count, whatever
                                         // PolygonOptions::fill says (else the fill rule's)
};
TestTraits traits(TriangleTest test);
TestTraits traits(PolygonTest test);

// True for the tests that refuse non-convex polygons when the soup is prepared.
inline bool needs_convex(PolygonTest test) { return traits(test).convex_only; }
// True for the tests that report a barycentric combination (u, v, fan); the others
// say only whether the ray hits, and report u = v = 0.
inline bool reports_barycentrics(PolygonTest test) { return traits(test).reports_barycentrics; }

}  // namespace polyhit
