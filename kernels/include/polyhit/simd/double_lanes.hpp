// polyhit/simd/double_lanes.hpp: floats to and from lanes of doubles
// (xsimd::batch<double, Arch>, half the float lanes), for the exact tests' refinement,
// whose double formulas take float inputs widened exactly and give floats rounded to
// nearest. xsimd 8.1 converts only between batches of one width, so these take the
// intrinsics (AVX-512's masked forms: GCC 12 warns on the plain forms' undefined
// sources); templates, so that each ISA's translation unit has its own (simd/lanes.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include <xsimd/xsimd.hpp>

namespace polyhit::simd {

// The ISAs these take the intrinsics for (AVX2, AVX-512); each branch is compiled only
// in a translation unit built for its ISA, whose macros (__AVX__, __AVX512F__) say so.
template <class Arch>
inline constexpr bool wide_doubles = std::is_base_of_v<xsimd::avx512f, Arch> || std::is_base_of_v<xsimd::avx, Arch>;

// p[0 .. L), as doubles (exact). p: aligned to the L floats.
template <class Arch>
xsimd::batch<double, Arch> widen_floats(const float* p) {
  using D = xsimd::batch<double, Arch>;
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) return _mm512_maskz_cvtps_pd(0xff, _mm256_load_ps(p));
#endif
#if defined(__AVX__)
  if constexpr (std::is_base_of_v<xsimd::avx, Arch>) return _mm256_cvtps_pd(_mm_load_ps(p));
#endif
  if constexpr (!wide_doubles<Arch>) {
    alignas(64) double x[D::size];
    for (std::size_t j = 0; j < D::size; ++j) x[j] = double(p[j]);
    return D::load_aligned(x);
  }
}

// x rounded to the nearest floats (static_cast<float>, the default rounding), to
// out[0 .. L), aligned to the L floats.
template <class Arch>
void store_narrowed(xsimd::batch<double, Arch> x, float* out) {
  using D = xsimd::batch<double, Arch>;
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) _mm256_store_ps(out, _mm512_maskz_cvtpd_ps(0xff, x));
#endif
#if defined(__AVX__)
  if constexpr (std::is_base_of_v<xsimd::avx, Arch>) _mm_store_ps(out, _mm256_cvtpd_ps(x));
#endif
  if constexpr (!wide_doubles<Arch>) {
    alignas(64) double q[D::size];
    x.store_aligned(q);
    for (std::size_t j = 0; j < D::size; ++j) out[j] = static_cast<float>(q[j]);
  }
}

// Floats 0 .. 7 of L records: lane j of out[f] is record[j][f], as a double. Each record
// is read by one 8-float load and the loads are transposed in registers (AVX2, AVX-512),
// where a gather per field loads every lane's float apart. record[j]: 8 readable floats.
template <class Arch>
void load_transposed8(const float* const* record, xsimd::batch<double, Arch> (&out)[8]) {
  using D = xsimd::batch<double, Arch>;
  constexpr std::size_t L = D::size;
#if defined(__AVX__)
  if constexpr (wide_doubles<Arch>) {
    // r[j] = record j; after the unpacks and shuffles, s[f] (f < 4) holds field f of
    // records 0..3 in its low half and field f + 4 in its high half, and s[4 + f] the same
    // of records 4..7 (AVX-512)
    static_assert(L == 4 || L == 8);
    __m256 r[L], s[L];
    for (std::size_t j = 0; j < L; ++j) r[j] = _mm256_loadu_ps(record[j]);
    for (std::size_t q = 0; q < L; q += 4) {
      const __m256 t0 = _mm256_unpacklo_ps(r[q], r[q + 1]), t1 = _mm256_unpackhi_ps(r[q], r[q + 1]);
      const __m256 t2 = _mm256_unpacklo_ps(r[q + 2], r[q + 3]), t3 = _mm256_unpackhi_ps(r[q + 2], r[q + 3]);
      s[q] = _mm256_shuffle_ps(t0, t2, 0x44), s[q + 1] = _mm256_shuffle_ps(t0, t2, 0xee);
      s[q + 2] = _mm256_shuffle_ps(t1, t3, 0x44), s[q + 3] = _mm256_shuffle_ps(t1, t3, 0xee);
    }
    for (std::size_t f = 0; f < 4; ++f) {
#if defined(__AVX512F__)
      if constexpr (L == 8) {
        out[f] = _mm512_maskz_cvtps_pd(0xff, _mm256_permute2f128_ps(s[f], s[4 + f], 0x20));
        out[4 + f] = _mm512_maskz_cvtps_pd(0xff, _mm256_permute2f128_ps(s[f], s[4 + f], 0x31));
        continue;
      }
#endif
      if constexpr (L == 4) {
        out[f] = _mm256_cvtps_pd(_mm256_castps256_ps128(s[f]));
        out[4 + f] = _mm256_cvtps_pd(_mm256_extractf128_ps(s[f], 1));
      }
    }
  }
#endif
  if constexpr (!wide_doubles<Arch>) {
    for (std::size_t f = 0; f < 8; ++f) {
      alignas(64) double x[L];
      for (std::size_t j = 0; j < L; ++j) x[j] = double(record[j][f]);
      out[f] = D::load_aligned(x);
    }
  }
}

// The floats at the lanes' byte addresses, as doubles, by one gather (AVX2, AVX-512 only).
template <class Arch, class Addresses>
xsimd::batch<double, Arch> gather_addresses([[maybe_unused]] Addresses a) {  // (unused where no branch is compiled)
  static_assert(std::is_base_of_v<xsimd::avx512f, Arch> || std::is_base_of_v<xsimd::avx2, Arch>);
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)  // (masked: GCC 12 warns on the plain forms' undefined sources)
    return _mm512_maskz_cvtps_pd(0xff, _mm512_mask_i64gather_ps(_mm256_setzero_ps(), 0xff, a, nullptr, 1));
#endif
#if defined(__AVX2__)
  if constexpr (std::is_base_of_v<xsimd::avx2, Arch>)
    return _mm256_cvtps_pd(_mm256_i64gather_ps(static_cast<const float*>(nullptr), a, 1));
#endif
}

// Lane j of the result: the float at byte address at[j] + offset, as a double.
template <class Arch>
xsimd::batch<double, Arch> floats_at(const std::int64_t* at, std::int64_t offset) {
  using D = xsimd::batch<double, Arch>;
#if defined(__AVX512F__)
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
    return gather_addresses<Arch>(_mm512_maskz_add_epi64(0xff, _mm512_load_si512(at), _mm512_set1_epi64(offset)));
#endif
#if defined(__AVX2__)
  if constexpr (std::is_base_of_v<xsimd::avx2, Arch>) {
    const __m256i a = _mm256_load_si256(reinterpret_cast<const __m256i*>(at));
    return gather_addresses<Arch>(_mm256_add_epi64(a, _mm256_set1_epi64x(offset)));
  }
#endif
  if constexpr (!std::is_base_of_v<xsimd::avx512f, Arch> && !std::is_base_of_v<xsimd::avx2, Arch>) {
    alignas(64) double x[D::size];
    for (std::size_t j = 0; j < D::size; ++j) x[j] = *reinterpret_cast<const float*>(at[j] + offset);
    return D::load_aligned(x);
  }
}

}  // namespace polyhit::simd
