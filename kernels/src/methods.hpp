// methods.hpp (internal): the registry of polyhit/tests.hpp, from enum value to method type.
// with_method(test, f) calls f.template operator()<Method>() for the test's method; every
// dispatch on a test (the kernels per ISA, packing, bytes per primitive) goes through it.
#pragma once

#include "polyhit/method.hpp"
#include "polyhit/polygon/crossing.hpp"
#include "polyhit/polygon/exact.hpp"
#include "polyhit/polygon/fan_barycentric.hpp"
#include "polyhit/polygon/halfspace.hpp"
#include "polyhit/polygon/winding.hpp"
#include "polyhit/polygon/winding_angle.hpp"
#include "polyhit/tests.hpp"
#include "polyhit/triangle/barycentric.hpp"
#include "polyhit/triangle/exact.hpp"
#include "polyhit/triangle/halfspace.hpp"
#include "polyhit/triangle/moller_trumbore.hpp"
#include "polyhit/triangle/watertight.hpp"

namespace polyhit::detail {

#define POLYHIT_TRIANGLE_CASE(name, Method)                            \
  case TriangleTest::name:                                             \
    static_assert(TriangleMethod<triangle::Method>, #Method " is not a TriangleMethod"); \
    static_assert(!exact_order<triangle::Method> || ExactOrderMethod<triangle::Method>); \
    return f.template operator()<triangle::Method>();
#define POLYHIT_POLYGON_CASE(name, Method)                             \
  case PolygonTest::name:                                              \
    static_assert(PolygonMethod<polygon::Method>, #Method " is not a PolygonMethod"); \
    static_assert(!exact_order<polygon::Method> || ExactOrderMethod<polygon::Method>); \
    return f.template operator()<polygon::Method>();

// Throws naming a value outside the enum. Defined in tests.cpp: the per-ISA translation
// units must not own Error's inline symbols (tests/isa_symbols.cmake).
[[noreturn]] void unknown_test(const char* kind, int value);

template <class F>
decltype(auto) with_method(TriangleTest test, F&& f) {
  switch (test) { POLYHIT_TRIANGLE_TESTS(POLYHIT_TRIANGLE_CASE) }
  unknown_test("triangle", static_cast<int>(test));
}
template <class F>
decltype(auto) with_method(PolygonTest test, F&& f) {
  switch (test) { POLYHIT_POLYGON_TESTS(POLYHIT_POLYGON_CASE) }
  unknown_test("polygon", static_cast<int>(test));
}

#undef POLYHIT_TRIANGLE_CASE
#undef POLYHIT_POLYGON_CASE

}  // namespace polyhit::detail
