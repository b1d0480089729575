// polyhit/triangle/exact_refine.hpp: exact_lane::refine's double level for a packet of
// final hits at once, in SIMD doubles (xsimd::batch<double, Arch>). The formulas are
// refine's, in its order of operations, so each lane gets the same doubles and the same
// certificate; a lane without one goes to exact_lane::refine itself (GMP). Every lane ends
// with the correctly rounded t, u, v, which is unique: the same bits on every ISA.
#pragma once

#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <type_traits>

#include "polyhit/simd/double_lanes.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/prim_record.hpp"
#include "polyhit/triangle/exact_lane.hpp"

namespace polyhit::triangle {

// exact_lane::round_certified's answer, inline for a nonzero finite rounding (its
// neighbours are the magnitude's bits -+ 1, so the midpoints need no call); 0, inf and
// NaN go to it. For the lanes certain_lanes (below) leaves to it. (Internal linkage, as
// simd/lanes.hpp explains: each ISA's translation unit keeps its own copy.)
namespace {
[[maybe_unused]] inline bool round_certified(double x, double err, float& out) {
  const float f = static_cast<float>(x);
  const std::uint32_t b = std::bit_cast<std::uint32_t>(std::fabs(f));
  if (b - 1u >= 0x7f7fffffu) [[unlikely]]
    return exact_lane::round_certified(x, err, out);
  // |f|'s midpoints with its neighbours; x has f's sign, so compare magnitudes
  const double a = std::fabs(double(f)), ax = std::fabs(x);
  const double below = (a + double(std::bit_cast<float>(b - 1))) / 2, above = (a + double(std::bit_cast<float>(b + 1))) / 2;
  out = f;
  return (ax - err > below) & (ax + err < above);
}

// round_certified for a batch, the common case only: bit j set where every real within
// err[j] of x[j] rounds to one normal float (so to static_cast<float>(x[j])). That holds
// when x - err and x + err have one sign, magnitudes in [FLT_MIN, FLT_MAX], and lie
// between the same two float midpoints. A midpoint is a double whose magnitude has low
// 29 bits 2^28, so the bits of (bits + 2^28) above the low 29 number the gaps between
// midpoints. Rounding to double is monotone and every midpoint is a double, so the
// rounded ends x -+ err fall in the gaps of the real ones unless they land on a
// midpoint, which is left to round_certified. So is every lane without its bit (zeros,
// subnormals, infinities, NaN, a midpoint within reach): a set bit changes no answer,
// only its cost.
//
// Each condition is a sign bit or a high bit of one integer word, so the lanes take one
// test at the end: compares joined by & become a chain of masked compares on AVX-512,
// which was a third of the polygon refinement's time.
template <class Arch>
std::uint32_t certain_lanes(xsimd::batch<double, Arch> x, xsimd::batch<double, Arch> err) {
  using D = xsimd::batch<double, Arch>;
  using U = xsimd::batch<std::uint64_t, Arch>;
  const D lo = x - err, hi = x + err;
  const U slo = xsimd::bitwise_cast<U>(lo), shi = xsimd::bitwise_cast<U>(hi);
  const U sign(std::uint64_t{1} << 63), half(std::uint64_t{1} << 28), below_float(std::uint64_t{0x1fffffff});
  const U blo = slo & ~sign, bhi = shi & ~sign;  // |lo|, |hi| (below 2^63, so differences do not overflow)
  const U low(std::bit_cast<std::uint64_t>(0x1p-126)),
      high(std::bit_cast<std::uint64_t>(static_cast<double>(std::numeric_limits<float>::max())));
  // sign bits: the ends' signs differ; |lo| or |hi| outside [low, high] (NaN too); an end
  // on a midpoint (its (bits + 2^28) has low 29 bits 0, so their value - 1 is negative)
  const U glo = blo + half, ghi = bhi + half;
  const U wrong = (slo ^ shi) | (blo - low) | (high - blo) | (bhi - low) | (high - bhi) |
                  ((glo & below_float) - U(std::uint64_t{1})) | ((ghi & below_float) - U(std::uint64_t{1}));
  // the same gap: equal bits above the low 29 (a mask, not a shift: GCC 12 warns on
  // xsimd's AVX-512 shift); below 2^63 where no sign bit above is set
  const U apart = (glo ^ ghi) & ~below_float;
  return simd::lane_bits64<Arch>(((wrong & sign) | apart) == U(std::uint64_t{0}));
}

// exact_arith's Divisor and certified_quotient for a batch: one reciprocal of den~ (within
// den_err) for every quotient by it; (num, num_err) gives the double quotient and the
// bound on its error that certified_quotient rounds with. ok: bit j where 2 den_err < |den~|.
template <class Arch>
struct DivisorLanes {
  using D = xsimd::batch<double, Arch>;
  struct Quotient {
    D x, err;
  };
  D inv, ainv, rel;
  std::uint32_t ok;
  DivisorLanes(D den, D den_err)
      : inv(D(1.0) / den), ainv(xsimd::abs(inv)), rel(den_err * ainv),
        ok(simd::lane_bits64<Arch>(D(2.0) * den_err < xsimd::abs(den))) {}
  Quotient operator()(D num, D num_err) const {
    const D x = num * inv;
    return {x, D(2.01) * (num_err * ainv + xsimd::abs(x) * rel) + D(3 * 0x1p-53) * xsimd::abs(x)};
  }
};
}  // namespace

// The final hits of a packet of rays at once (r's o and d: refinement reads the line only,
// never tnear or tfar): lane j with prim[j] >= 0 hit the triangle
// whose fields (Exact::Field, the vertices first) start at head + prim[j] * stride, and its
// t, u, v become the correctly rounded ones; the other lanes keep theirs. The vertices are
// loaded record by record and transposed, and the lanes widened to doubles, in SIMD.
// (head_floats: the floats at head; the gather of v2's z takes 32-bit indices, which must
// reach them all, else it goes lane by lane.)
template <class Arch>
void refine_packet(const simd::RayLanes<Arch>& r, typename simd::lanes<Arch>::I prim, const float* head,
                   std::size_t head_floats, std::size_t stride, typename simd::lanes<Arch>::F& t,
                   typename simd::lanes<Arch>::F& u, typename simd::lanes<Arch>::F& v) {
  if constexpr (std::is_same_v<Arch, simd::scalar_arch>) {
    if (prim >= 0)
      exact_lane::refine({{r.o[0], r.o[1], r.o[2]}, {r.d[0], r.d[1], r.d[2]}, r.tnear, r.tfar},
                         head + std::size_t(prim) * stride, t, u, v);
  } else {
    using I = typename simd::lanes<Arch>::I;
    using D = xsimd::batch<double, Arch>;
    constexpr std::size_t W = simd::lanes<Arch>::width, L = D::size;
    const auto hit_prim = prim >= I(0);
    const auto has = xsimd::bool_cast(hit_prim);
    const std::uint32_t has_bits = simd::lane_bits<Arch>(has);
    if (!has_bits) return;
    // rows: o (0..2), d (3..5) and v2's z (6), lane by lane; a lane without a hit reads
    // triangle 0, and is never taken. The other vertex coordinates, the record's first 8
    // floats, are read record by record (simd::load_transposed8).
    alignas(64) float rows[7][W];
    alignas(64) std::int32_t at[W];
    simd::store_int_lanes<Arch>(at, prim);
    for (int k = 0; k < 3; ++k) r.o[k].store_aligned(rows[k]), r.d[k].store_aligned(rows[3 + k]);
    const float* record[W];
    for (std::size_t j = 0; j < W; ++j) record[j] = head + (has_bits >> j & 1u ? std::size_t(at[j]) : 0) * stride;
    if (head_floats <= std::size_t(std::numeric_limits<std::int32_t>::max())) {
      const I index = xsimd::select(hit_prim, prim, I(0)) * I(static_cast<std::int32_t>(stride));
      simd::gather_lanes<Arch>(head + 8, index).store_aligned(rows[6]);
    } else {
      for (std::size_t j = 0; j < W; ++j) rows[6][j] = record[j][8];
    }
    alignas(64) float out[3][W] = {};  // (a half without a hit is never written)
    constexpr double eps = 0x1p-53, det_bound = (7 + 56 * eps) * eps;
    const auto det3 = [](const D (&x)[3], const D (&y)[3], const D (&z)[3]) {
      return x[0] * (y[1] * z[2] - y[2] * z[1]) + x[1] * (y[2] * z[0] - y[0] * z[2]) + x[2] * (y[0] * z[1] - y[1] * z[0]);
    };
    const auto permanent3 = [](const D (&x)[3], const D (&y)[3], const D (&z)[3]) {
      using xsimd::abs;
      return abs(x[0]) * (abs(y[1] * z[2]) + abs(y[2] * z[1])) + abs(x[1]) * (abs(y[2] * z[0]) + abs(y[0] * z[2])) +
             abs(x[2]) * (abs(y[0] * z[1]) + abs(y[1] * z[0]));
    };
    for (std::size_t h = 0; h < W; h += L) {
      const std::uint32_t lanes_here = has_bits >> h & ((1u << L) - 1u);
      if (!lanes_here) continue;
      // lanes h .. h + L - 1 of a row, widened (exactly) to doubles
      const auto row = [&](int f) { return simd::widen_floats<Arch>(rows[f] + h); };
      D first8[8];  // v0, v1 and v2's x, y
      simd::load_transposed8<Arch>(record + h, first8);
      const D vertex[3][3] = {{first8[0], first8[1], first8[2]}, {first8[3], first8[4], first8[5]},
                              {first8[6], first8[7], row(6)}};
      D o[3], d[3], a[3][3], e1[3], e2[3];
      for (int k = 0; k < 3; ++k) {
        o[k] = row(k), d[k] = row(3 + k);
        const D v0 = vertex[0][k], v1 = vertex[1][k], v2 = vertex[2][k];
        a[0][k] = v0 - o[k], a[1][k] = v1 - o[k], a[2][k] = v2 - o[k];
        e1[k] = v1 - v0, e2[k] = v2 - v0;
      }
      // refine's Frame (s[0], s[2], T, den) and Bounds, in its order of operations
      const D s0 = det3(a[0], a[1], d), s2 = det3(a[2], a[0], d), T = det3(e1, e2, a[0]), den = det3(e1, e2, d);
      const D s0_err = D(det_bound) * permanent3(a[0], a[1], d), s2_err = D(det_bound) * permanent3(a[2], a[0], d);
      const D T_err = D(det_bound) * permanent3(e1, e2, a[0]), den_err = D(det_bound) * permanent3(e1, e2, d);
      // each quotient and its bound; `sure` gathers the lanes certain in SIMD
      const DivisorLanes<Arch> by(den, den_err);
      std::uint32_t sure = by.ok;
      alignas(64) double q[3][L], err[3][L];
      const D nums[3] = {T, s2, s0}, errs[3] = {T_err, s2_err, s0_err};
      for (int c = 0; c < 3; ++c) {
        const auto [x, e] = by(nums[c], errs[c]);
        x.store_aligned(q[c]), e.store_aligned(err[c]);
        sure &= certain_lanes<Arch>(x, e);
        simd::store_narrowed<Arch>(x, out[c] + h);  // every lane (those without a hit are restored below)
      }
      // the rest: the scalar certificate, else refine itself (GMP where it must)
      for (std::uint32_t rest = lanes_here & ~sure; rest; rest &= rest - 1) {
        const std::size_t j = std::size_t(std::countr_zero(rest)), i = h + j;
        if ((by.ok >> j & 1u) && round_certified(q[0][j], err[0][j], out[0][i]) &&
            round_certified(q[1][j], err[1][j], out[1][i]) && round_certified(q[2][j], err[2][j], out[2][i]))
          continue;
        const simd::ScalarRay ray{{rows[0][i], rows[1][i], rows[2][i]}, {rows[3][i], rows[4][i], rows[5][i]}, 0.f,
                                    0.f};
        exact_lane::refine(ray, record[i], out[0][i], out[1][i], out[2][i]);
      }
    }
    t = xsimd::select(has, simd::load_lanes<Arch>(out[0]), t);
    u = xsimd::select(has, simd::load_lanes<Arch>(out[1]), u);
    v = xsimd::select(has, simd::load_lanes<Arch>(out[2]), v);
  }
}

}  // namespace polyhit::triangle
