// polyhit/options.hpp: how a query runs.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>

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

// How a query finds the primitives a ray may hit. Every model gives bit-identical
// answers (hit, prim, fan and the bits of t, u, v); they differ only in speed and memory.
//   soup:      every ray against every primitive (brute force; the layouts above apply).
//   blocks:    primitives in Morton-ordered blocks of 16 with one padded box each; a ray
//              tests the boxes in SIMD and runs the kernel only on the blocks it may hit.
//              Up to 16 blocks, with Layout::ray_packets (automatic's choice for 16 rays
//              or more), packets of rays that reach few blocks in common run each such
//              block's primitives across the packet's lanes.
//   embree:    Embree 3 builds and traverses a BVH over the same blocks (user geometry),
//              and polyhit's kernel runs in its leaves.
//   With Layout::ray_packets, blocks and embree first test each packet of rays against
//   the scene's padded box: a packet none of whose rays can reach it stores its misses.
//   automatic: by primitive count, from measured crossovers (see choose_model); its soup
//              first tests each packet of rays against the soup's padded box, and sends
//              the few rays of a packet that reach it alone through the soup's blocks
//              (from 8 blocks on, through the blocks model's box list); past the
//              soup, its embree model sends coherent packets through the blocks'
//              packet path over its leaves (up to 128 of them).
enum class Model { automatic, soup, blocks, embree };

// When a polygon's winding number about the ray's line counts as inside. Only
// PolygonTest::exact reads it; the other polygon tests have a rule of their own (winding
// and winding_angle: nonzero; crossing: even_odd; halfspace and fan_barycentric take
// convex polygons, where both agree), and they refuse even_odd where theirs is nonzero.
// Triangles have winding 0 or +-1, so both rules agree.
enum class Fill { nonzero, even_odd };

template <class Test>
struct Options {
  Test test = default_test<Test>;
  Isa isa = Isa::best;
  bool cull_backfaces = false;  // when on, only front faces (d . n < 0) are hit
  Layout layout = Layout::automatic;  // for Model::soup, and Model::blocks up to 16 blocks
  Model model = Model::automatic;
  Fill fill = Fill::nonzero;  // polygons: PolygonTest::exact's fill rule (see Fill)
};

using TriangleOptions = Options<TriangleTest>;
using PolygonOptions = Options<PolygonTest>;

std::string_view to_string(Model model);
std::string_view to_string(Fill fill);
std::optional<Fill> parse_fill(std::string_view name);  // "nonzero", "even_odd"
std::optional<Model> parse_model(std::string_view name);  // "auto", "soup", "blocks", "embree"

// The documented rule behind Model::automatic: soup up to soup_max_prims primitives,
// blocks up to blocks_max_prims, embree beyond. automatic's soup tests each ray packet
// against the soup's padded box first (and traces a packet's few reaching rays alone),
// which Model::soup, asked for by name, does not; from soup_box_min_prims on it also
// holds the blocks model's blocks, and a coherent packet (its rays entering by the same
// planes on two axes) goes through them and their primitives' boxes.
// From polyhit-bench's model/ family (README, "Scene models"): automatic's soup was
// 0.83-1.0x the fastest model at K = 16 to 256 on every workload, once its coherent
// packets took the blocks' path and, from 8 blocks on, its lone rays the blocks' box list
// (at 256 the blocks model was 0.57x the soup on hit-heavy incoherent rays); from 1,024
// embree was the fastest. So automatic never takes blocks: its range is the soup's.
inline constexpr std::size_t soup_max_prims = 256;
inline constexpr std::size_t blocks_max_prims = 256;
// automatic's soup tests the box from this many primitives on: below, the test costs a
// ray packet more than the kernel it can save (0.46-0.6x at one triangle).
inline constexpr std::size_t soup_box_min_prims = 16;
Model choose_model(Model requested, std::size_t prim_count);

// The documented rule behind Layout::automatic.
Layout choose_layout(Layout requested, std::size_t ray_count, std::size_t prim_count, int lanes);

}  // namespace polyhit
