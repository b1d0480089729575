// polyhit/polygon/exact_refine.hpp: exact_lane::refine's double level for a packet of
// final polygon hits at once, in SIMD doubles (xsimd::batch<double, Arch>). The formulas
// and bounds are refine's (kernels/src/exact_polygon.cpp: Plane, PlaneBounds, FanSigns),
// in its order of operations, and the walk over the fan is its walk; a lane whose walk
// meets a sign the bounds leave open, or whose t, u or v they do not certify, goes to
// exact_lane::refine itself (GMP where it must). Every lane ends with the correctly
// rounded t, u, v and the first fan triangle the perturbed line crosses, which are unique:
// the same bits on every ISA.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "polyhit/polygon/exact_lane.hpp"
#include "polyhit/simd/double_lanes.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/prim_record.hpp"
#include "polyhit/triangle/exact_refine.hpp"

// (GCC leaves these lambdas out of line in a function this long; each runs per lane group)
#define POLYHIT_REFINE_INLINE __attribute__((always_inline))

namespace polyhit::polygon {

// Lane j's vertex min(i, count_j - 1), its coordinates in the order of lane j's axes.
template <class Arch>
struct VertexLanes {
  using D = xsimd::batch<double, Arch>;
  static constexpr std::size_t L = D::size;
  alignas(64) std::int64_t address[3][L];  // of coordinate axes[c] of vertex 0, in bytes
  alignas(64) std::int64_t last[L];        // count - 1
  std::int64_t stride;                     // bytes from one vertex to the next

  VertexLanes(const float* const (&slots)[L], const int (&count)[L], const int (&k)[L], const int (&x)[L],
              const int (&y)[L], int slot_floats)
      : stride(std::int64_t(slot_floats) * 4) {
    for (std::size_t j = 0; j < L; ++j) {
      const auto base = std::int64_t(reinterpret_cast<std::uintptr_t>(slots[j]));
      address[0][j] = base + 4 * k[j], address[1][j] = base + 4 * x[j], address[2][j] = base + 4 * y[j];
      last[j] = count[j] - 1;
    }
  }

  void get(int i, D (&out)[3]) const {
    if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) {
      const __m512i v = _mm512_maskz_min_epi64(0xff, _mm512_set1_epi64(i), _mm512_load_si512(last));
      const __m512i at = _mm512_maskz_mullo_epi64(0xff, v, _mm512_set1_epi64(stride));
      for (int c = 0; c < 3; ++c)
        out[c] = simd::gather_addresses<Arch>(_mm512_maskz_add_epi64(0xff, at, _mm512_load_si512(address[c])));
    } else if constexpr (std::is_base_of_v<xsimd::avx2, Arch>) {
      const __m256i n = _mm256_load_si256(reinterpret_cast<const __m256i*>(last)), iv = _mm256_set1_epi64x(i);
      const __m256i v = _mm256_blendv_epi8(iv, n, _mm256_cmpgt_epi64(iv, n));  // min(i, last)
      const __m256i at = _mm256_mul_epu32(v, _mm256_set1_epi64x(stride));     // both below 2^32
      for (int c = 0; c < 3; ++c)
        out[c] = simd::gather_addresses<Arch>(
            _mm256_add_epi64(at, _mm256_load_si256(reinterpret_cast<const __m256i*>(address[c]))));
    } else {
      for (int c = 0; c < 3; ++c) {
        alignas(64) std::int64_t at[L];
        for (std::size_t j = 0; j < L; ++j) at[j] = address[c][j] + std::min<std::int64_t>(i, last[j]) * stride;
        out[c] = simd::floats_at<Arch>(at, 0);
      }
    }
  }
};

// Lanes i < n with prims[i] non-null: the polygon prims[i] hit by rays[i], with the head
// and slot layout of Rule (ExactRule), whose refine is the scalar fallback.
template <class Rule, class Arch>
void refine_lanes(std::size_t n, const exact_lane::Ray* rays, const simd::PrimRecord* const* prims, float* t,
                  float* u, float* v, std::int32_t* fan) {
  const auto scalar = [&](std::size_t i) {
    std::uint32_t f = 0;
    Rule::refine(rays[i], *prims[i], t[i], u[i], v[i], f);
    fan[i] = static_cast<std::int32_t>(f);
  };
  if constexpr (std::is_same_v<Arch, simd::scalar_arch>) {
    for (std::size_t i = 0; i < n; ++i)
      if (prims[i]) scalar(i);
  } else {
    using D = xsimd::batch<double, Arch>;
    using DM = typename D::batch_bool_type;
    constexpr std::size_t L = D::size;
    constexpr double eps = 0x1p-53;
    const D zero(0.0);
    for (std::size_t b = 0; b < n; b += L) {
      std::uint32_t hit_bits = 0;
      for (std::size_t j = 0; j < L && b + j < n; ++j) hit_bits |= (prims[b + j] ? 1u : 0u) << j;
      // a sparse group (miss-heavy rays) costs less lane by lane, with the same answers
      if (std::popcount(hit_bits) * 2 <= int(L)) {
        for (std::uint32_t bits = hit_bits; bits; bits &= bits - 1) scalar(b + std::size_t(std::countr_zero(bits)));
        continue;
      }
      // lane j: prims[b + j]'s head, slots and vertex count, its ray's o and d, and the
      // ray's axes (k the first of largest |d_k|, then k+1, k+2); a lane without a hit
      // reads zeros and is never taken
      const float blank[16] = {};
      static_assert(Rule::head_count <= 16 && Rule::slot_count <= 16);
      const float *head[L], *slots[L], *o[L], *d[L];
      int count[L], ak[L], ax[L], ay[L];
      int most = 0;
      for (std::size_t j = 0; j < L; ++j) {
        const simd::PrimRecord* p = hit_bits >> j & 1u ? prims[b + j] : nullptr;
        head[j] = p ? p->head : blank, slots[j] = p ? p->slots : blank, count[j] = p ? p->count : 1;
        o[j] = p ? rays[b + j].o : blank, d[j] = p ? rays[b + j].d : blank;
        most = std::max(most, count[j]);
        int k = 0;
        for (int c = 1; c < 3; ++c)
          if (std::fabs(d[j][c]) > std::fabs(d[j][k])) k = c;
        ak[j] = k, ax[j] = (k + 1) % 3, ay[j] = (k + 2) % 3;
      }
      // the lanes' addresses: the head, the ray, and the ray's o and d on its axes k, k+1, k+2
      alignas(64) std::int64_t head_at[L], ray_at[L], axis_at[3][L];
      for (std::size_t j = 0; j < L; ++j) {
        head_at[j] = std::int64_t(reinterpret_cast<std::uintptr_t>(head[j]));
        ray_at[j] = std::int64_t(reinterpret_cast<std::uintptr_t>(o[j]));
        axis_at[0][j] = ray_at[j] + 4 * ak[j], axis_at[1][j] = ray_at[j] + 4 * ax[j], axis_at[2][j] = ray_at[j] + 4 * ay[j];
      }
      const auto head_field = [&](int f) POLYHIT_REFINE_INLINE { return simd::floats_at<Arch>(head_at, 4 * f); };
      constexpr auto to_d = std::int64_t(offsetof(simd::ScalarRay, d) - offsetof(simd::ScalarRay, o));

      // t: Plane<double> and PlaneBounds, then certified_quotient
      D T = zero, den = zero, T_err = zero, den_err = zero;
      for (int k = 0; k < 3; ++k) {
        const D nk = head_field(Rule::nx + k), ck = head_field(Rule::cx + k);
        const D ok = simd::floats_at<Arch>(ray_at, 4 * k), dk = simd::floats_at<Arch>(ray_at, to_d + 4 * k);
        T = T + nk * (ck - ok), den = den + nk * dk;
        T_err = T_err + xsimd::abs(nk) * xsimd::abs(ck - ok), den_err = den_err + xsimd::abs(nk * dk);
      }
      T_err = T_err * D(5 * eps), den_err = den_err * D(3 * eps);
      // the lanes where num / by is certainly rounded as q (the double quotient) rounds
      const auto certified = [&](const triangle::DivisorLanes<Arch>& by, D num, D num_err,
                                 double(&q)[L]) POLYHIT_REFINE_INLINE {
        const auto [x, e] = by(num, num_err);
        x.store_aligned(q);
        return by.ok & triangle::certain_lanes<Arch>(x, e);
      };
      alignas(64) double qt[L];
      const std::uint32_t sure = hit_bits & certified(triangle::DivisorLanes<Arch>(den, den_err), T, T_err, qt);

      // FanSigns: each vertex projected along d, X = A_{k+1} d_k - A_k d_{k+1}, Y likewise,
      // with bounds ex, ey; D(a, b) = X_a Y_b - Y_a X_b and its bound
      const D dk = simd::floats_at<Arch>(axis_at[0], to_d), dx = simd::floats_at<Arch>(axis_at[1], to_d),
              dy = simd::floats_at<Arch>(axis_at[2], to_d);
      const D o_k = simd::floats_at<Arch>(axis_at[0], 0), o_x = simd::floats_at<Arch>(axis_at[1], 0),
              o_y = simd::floats_at<Arch>(axis_at[2], 0);
      const VertexLanes<Arch> vertices(slots, count, ak, ax, ay, Rule::slot_count);
      struct Point {
        D x, y, ex, ey;
      };
      const auto project = [&](int i) POLYHIT_REFINE_INLINE {
        D v[3];
        vertices.get(i, v);
        const D a0 = v[0] - o_k, a1 = v[1] - o_x, a2 = v[2] - o_y;
        return Point{a1 * dk - a0 * dx, a2 * dk - a0 * dy, D(4 * eps) * (xsimd::abs(a1 * dk) + xsimd::abs(a0 * dx)),
                     D(4 * eps) * (xsimd::abs(a2 * dk) + xsimd::abs(a0 * dy))};
      };
      struct Det {
        D value, err;
      };
      const auto det = [&](const Point& p, const Point& q) POLYHIT_REFINE_INLINE {
        using xsimd::abs;
        const D err = (abs(p.x) + p.ex) * q.ey + abs(q.y) * p.ex + (abs(p.y) + p.ey) * q.ex + abs(q.x) * p.ey +
                      D(3 * eps) * (abs(p.x * q.y) + abs(p.y * q.x));
        return Det{p.x * q.y - p.y * q.x, err * D(1 + 8 * eps)};
      };
      const auto positive = [](const Det& d) { return d.value > d.err; };
      const auto negative = [](const Det& d) { return d.value < -d.err; };

      // the walk (FanSigns::for_each_crossed): fan triangle f = (v0, v[f+1], v[f+2]), the
      // first whose three D certainly have one sign; a triangle outside the wedge of its
      // two diagonals, or with two certain signs that differ, is certainly missed; any
      // other sends the lane to the scalar refine
      const Point p0 = project(0);
      Point prev = project(1);
      Det d01 = det(p0, prev);
      std::uint32_t open = hit_bits, found = 0;
      alignas(64) double qu[L], qv[L];
      for (int f = 0; f + 2 < most && open; ++f) {
        const Point next_point = project(f + 2);
        const Det next = det(p0, next_point), edge = det(prev, next_point);
        const Det c{zero - next.value, next.err};
        const DM pos1 = positive(d01), neg1 = negative(d01), pos2 = positive(edge), neg2 = negative(edge),
                 pos3 = positive(c), neg3 = negative(c);
        const DM crossed = (pos1 & pos2 & pos3) | (neg1 & neg2 & neg3);
        // (outside the wedge, pos1 & neg3 or neg1 & pos3, is a case of two certain signs that differ)
        const DM missed = (pos1 | pos2 | pos3) & (neg1 | neg2 | neg3);
        std::uint32_t live = 0;
        for (std::size_t j = 0; j < L; ++j) live |= (f + 2 < count[j] ? 1u : 0u) << j;
        live &= open;
        const std::uint32_t here = live & simd::lane_bits64<Arch>(crossed);
        const std::uint32_t stuck = live & ~here & ~simd::lane_bits64<Arch>(missed);
        if (here) {
          // FanSigns::barycentrics: u = D(f+2, 0) / S, v = D(0, f+1) / S, S the three D's sum
          const D S = d01.value + edge.value + c.value;
          const D S_err = d01.err + edge.err + c.err +
                          D(2 * eps) * (xsimd::abs(d01.value) + xsimd::abs(edge.value) + xsimd::abs(c.value));
          const triangle::DivisorLanes<Arch> by(S, S_err);
          alignas(64) double fu[L], fv[L];
          const std::uint32_t good = certified(by, c.value, c.err, fu) & certified(by, d01.value, d01.err, fv);
          for (std::uint32_t bits = here; bits; bits &= bits - 1) {
            const int j = std::countr_zero(bits);
            qu[j] = fu[j], qv[j] = fv[j];
            fan[b + j] = f;
          }
          found |= here & good;
        }
        open &= ~(here | stuck);
        prev = next_point, d01 = next;
      }
      for (std::uint32_t bits = hit_bits; bits; bits &= bits - 1) {
        const std::size_t j = std::size_t(std::countr_zero(bits)), i = b + j;
        if ((sure & found) >> j & 1u) {
          t[i] = static_cast<float>(qt[j]), u[i] = static_cast<float>(qu[j]), v[i] = static_cast<float>(qv[j]);
        } else {
          scalar(i);
        }
      }
    }
  }
}

}  // namespace polyhit::polygon

#undef POLYHIT_REFINE_INLINE
