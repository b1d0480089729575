// bench/roofline.hpp: the `roofline/` family's loops (roofline.cpp, AVX-512 only): the FP
// pipes' throughput, and a plain FMA Moller-Trumbore packet loop, so that every bench
// run shows polyhit beside the hardware's pace.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "polyhit/polyhit.hpp"

namespace polyhit::bench::roofline {

// Independent chains of one kind of 16-lane op, or of two kinds alternating (which says
// whether they share pipes: two kinds on disjoint pipes add up).
enum class Pipe { add, mul, fma, add_mul, cmp_blend, permute, mul_cmp, add_cmp };
inline constexpr Pipe all_pipes[] = {Pipe::add,       Pipe::mul,     Pipe::fma,     Pipe::add_mul,
                                     Pipe::cmp_blend, Pipe::permute, Pipe::mul_cmp, Pipe::add_cmp};
const char* to_string(Pipe p);

struct PipeRun {
  std::uint64_t ops;  // 16-lane ops executed
  float checksum;     // keeps the chains live
};
PipeRun pipe_ops(Pipe p, std::uint64_t rounds);

// Triangles as the plain loop reads them: v0, e1 = v1 - v0, e2 = v2 - v0.
struct PlainTriangles {
  std::vector<float> data;
  explicit PlainTriangles(const std::vector<std::array<Vec3, 3>>& tris);
};
// The closest hit (t > 0) of each full packet of 16 rays; returns the hits.
std::size_t plain_mt(const PlainTriangles& tris, const RayView& rays, float* t, std::uint32_t* prim);

}  // namespace polyhit::bench::roofline
