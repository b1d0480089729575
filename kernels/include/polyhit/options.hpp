// polyhit/options.hpp: how a query runs.
#pragma once

#include <cstddef>

#include "polyhit/isa.hpp"
#include "polyhit/tests.hpp"

namespace polyhit {

// How rays and primitives are laid out across SIMD lanes.
//   ray_packets:     W rays in the lanes, each primitive broadcast in turn.
//   primitive_lanes: one ray broadcast, W primitives in the lanes (from an SoA copy).
//   automatic:       ray_packets when there are at least W rays per call, else primitive_lanes
//                    (see choose_layout); both give bit-identical results.
enum class Layout { automatic, ray_packets, primitive_lanes };

// The default test: the watertight one of each kind.
template <class Test>
inline constexpr Test default_test{};
template <>
inline constexpr TriangleTest default_test<TriangleTest> = TriangleTest::watertight;
template <>
inline constexpr PolygonTest default_test<PolygonTest> = PolygonTest::winding;

template <class Test>
struct Options {
  Test test = default_test<Test>;
  Isa isa = Isa::best;
  bool cull_backfaces = false;  // when on, only front faces (d . n < 0) are hit
  Layout layout = Layout::automatic;
};

using TriangleOptions = Options<TriangleTest>;
using PolygonOptions = Options<PolygonTest>;

// The documented rule behind Layout::automatic.
Layout choose_layout(Layout requested, std::size_t ray_count, std::size_t prim_count, int lanes);

}  // namespace polyhit
