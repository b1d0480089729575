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
template <class Arch>
std::uint32_t certain_lanes(xsimd::batch<double, Arch> x, xsimd::batch<double, Arch> err) {
  using D = xsimd::batch<double, Arch>;
  using U = xsimd::batch<std::uint64_t, Arch>;
  const D lo = x - err, hi = x + err, alo = xsimd::abs(lo), ahi = xsimd::abs(hi);
  const D low(0x1p-126), high(static_cast<double>(std::numeric_limits<float>::max()));
  // lo <= hi, so one sign is lo > 0 or hi < 0 (false for NaN)
  const auto normal = ((lo > D(0.0)) | (hi < D(0.0))) & (alo >= low) & (alo <= high) & (ahi >= low) & (ahi <= high);
  const U blo = xsimd::bitwise_cast<U>(alo), bhi = xsimd::bitwise_cast<U>(ahi);
  const U half(std::uint64_t{1} << 28), below_float(std::uint64_t{0x1fffffff}), zero(std::uint64_t{0});
  // the same gap: equal bits above the low 29 (a mask, not a shift: GCC 12 warns on
  // xsimd's AVX-512 shift)
  const auto one_gap = (((blo + half) ^ (bhi + half)) & ~below_float) == zero;
  const auto off_midpoints = ((blo & below_float) != half) & ((bhi & below_float) != half);
  return simd::lane_bits64<Arch>(normal) & simd::lane_bits64<Arch>(one_gap & off_midpoints);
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

// Lanes i < n with prims[i] non-null: the triangle prims[i]->head[0..8] hit by rays[i].
template <class Arch>
void refine_lanes(std::size_t n, const exact_lane::Ray* rays, const simd::PrimRecord* const* prims, float* t, float* u,
                  float* v) {
  if constexpr (std::is_same_v<Arch, simd::scalar_arch>) {
    for (std::size_t i = 0; i < n; ++i)
      if (prims[i]) exact_lane::refine(rays[i], prims[i]->head, t[i], u[i], v[i]);
  } else {
    using D = xsimd::batch<double, Arch>;
    constexpr std::size_t L = D::size;
    constexpr double eps = 0x1p-53, det_bound = (7 + 56 * eps) * eps;
    const auto det3 = [](const D (&x)[3], const D (&y)[3], const D (&z)[3]) {
      return x[0] * (y[1] * z[2] - y[2] * z[1]) + x[1] * (y[2] * z[0] - y[0] * z[2]) + x[2] * (y[0] * z[1] - y[1] * z[0]);
    };
    const auto permanent3 = [](const D (&x)[3], const D (&y)[3], const D (&z)[3]) {
      using xsimd::abs;
      return abs(x[0]) * (abs(y[1] * z[2]) + abs(y[2] * z[1])) + abs(x[1]) * (abs(y[2] * z[0]) + abs(y[0] * z[2])) +
             abs(x[2]) * (abs(y[0] * z[1]) + abs(y[1] * z[0]));
    };
    // Up to 16 lanes at a time, all filled before any is loaded: the loads of a batch wait
    // for its scalar stores to reach the cache, and the later batches' stores overlap that.
    constexpr std::size_t chunk = 16, batches = (chunk + L - 1) / L;
    for (std::size_t c = 0; c < n; c += chunk) {
      // lane j of batch q: o (0..2), d (3..5), v0, v1, v2 (6..14); zeros where there is no hit
      alignas(64) double in_all[batches][15][L];
      bool some[batches] = {};
      for (std::size_t i = c; i < n && i < c + chunk; ++i) some[(i - c) / L] |= prims[i] != nullptr;
      for (std::size_t i = c; i < c + batches * L; ++i) {
        const std::size_t q = (i - c) / L, j = (i - c) % L;
        if (!some[q]) continue;
        if (i >= n || !prims[i]) {
          for (int f = 0; f < 15; ++f) in_all[q][f][j] = 0.0;
          continue;
        }
        for (int k = 0; k < 3; ++k) in_all[q][k][j] = rays[i].o[k], in_all[q][3 + k][j] = rays[i].d[k];
        for (int f = 0; f < 9; ++f) in_all[q][6 + f][j] = prims[i]->head[f];
      }
      for (std::size_t b = c; b < n && b < c + chunk; b += L) {
        if (!some[(b - c) / L]) continue;  // no hit in these lanes
        const auto& in = in_all[(b - c) / L];
        D o[3], d[3], a[3][3], e1[3], e2[3];
        for (int k = 0; k < 3; ++k) {
          o[k] = D::load_aligned(in[k]), d[k] = D::load_aligned(in[3 + k]);
          const D v0 = D::load_aligned(in[6 + k]), v1 = D::load_aligned(in[9 + k]), v2 = D::load_aligned(in[12 + k]);
          a[0][k] = v0 - o[k], a[1][k] = v1 - o[k], a[2][k] = v2 - o[k];
          e1[k] = v1 - v0, e2[k] = v2 - v0;
        }
        // refine's Frame (s[0], s[2], T, den) and Bounds
        const D s0 = det3(a[0], a[1], d), s2 = det3(a[2], a[0], d), T = det3(e1, e2, a[0]), den = det3(e1, e2, d);
        const D s0_err = D(det_bound) * permanent3(a[0], a[1], d), s2_err = D(det_bound) * permanent3(a[2], a[0], d);
        const D T_err = D(det_bound) * permanent3(e1, e2, a[0]), den_err = D(det_bound) * permanent3(e1, e2, d);
        // each quotient and its bound; `sure` gathers the lanes certain in SIMD
        const DivisorLanes<Arch> by(den, den_err);
        const std::uint32_t ok_bits = by.ok;
        std::uint32_t sure = ok_bits;
        const auto quotient = [&](D num, D num_err, double (&q)[L], double (&err)[L]) {
          const auto [x, e] = by(num, num_err);
          x.store_aligned(q), e.store_aligned(err);
          sure &= certain_lanes<Arch>(x, e);
        };
        alignas(64) double qt[L], et[L], qu[L], eu[L], qv[L], ev[L];
        quotient(T, T_err, qt, et), quotient(s2, s2_err, qu, eu), quotient(s0, s0_err, qv, ev);
        for (std::size_t j = 0; j < L && b + j < n; ++j) {
          const std::size_t i = b + j;
          if (!prims[i]) continue;
          if (sure >> j & 1u) {
            t[i] = static_cast<float>(qt[j]), u[i] = static_cast<float>(qu[j]), v[i] = static_cast<float>(qv[j]);
            continue;
          }
          if ((ok_bits >> j & 1u) && round_certified(qt[j], et[j], t[i]) && round_certified(qu[j], eu[j], u[i]) &&
              round_certified(qv[j], ev[j], v[i]))
            continue;
          exact_lane::refine(rays[i], prims[i]->head, t[i], u[i], v[i]);
        }
      }
    }
  }
}

}  // namespace polyhit::triangle
