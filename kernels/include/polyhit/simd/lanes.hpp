// polyhit/simd/lanes.hpp: the lane types every kernel body is written over.
//
// Each method is written once over lanes<Arch>: for an xsimd architecture F is
// xsimd::batch<float, Arch>; for scalar_arch it is plain float. The same body at
// width 1 is the scalar path, so scalar and SIMD results agree bit for bit as long
// as the body uses only IEEE-exact operations (+ - * / and comparisons; no FMA,
// no approximate reciprocals). The build sets -ffp-contract=off for that reason.
//
// Everything here is a template or has internal linkage: an inline function with
// external linkage, compiled once with AVX-512 flags and once without, could win
// the ODR merge and run on a CPU without AVX-512.
#pragma once

#include "polyhit/simd/vec3.hpp"
#include <cassert>  // xsimd_arch.hpp uses assert without including it
#include <bit>
#include <immintrin.h>
#include <type_traits>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <xsimd/xsimd.hpp>

namespace polyhit::simd {

// The width-1 "architecture": the scalar path.
struct scalar_arch {
  static constexpr const char* name() { return "scalar"; }
};

template <class Arch>
struct lanes {
  using F = xsimd::batch<float, Arch>;
  using M = xsimd::batch_bool<float, Arch>;
  using I = xsimd::batch<std::int32_t, Arch>;
  static constexpr std::size_t width = F::size;
};

template <>
struct lanes<scalar_arch> {
  using F = float;
  using M = bool;
  using I = std::int32_t;
  static constexpr std::size_t width = 1;
};

inline constexpr float max_float = std::numeric_limits<float>::max();
inline constexpr float inf = std::numeric_limits<float>::infinity();

// ---- scalar overloads (internal linkage, see above) ----
namespace {
[[maybe_unused]] inline float select(bool m, float a, float b) { return m ? a : b; }
[[maybe_unused]] inline std::int32_t select_int(bool m, std::int32_t a, std::int32_t b) { return m ? a : b; }
[[maybe_unused]] inline bool any(bool m) { return m; }
[[maybe_unused]] inline bool all(bool m) { return m; }
[[maybe_unused]] inline bool none(bool m) { return !m; }
[[maybe_unused]] inline float abs(float x) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) & 0x7fffffffu); }
// x with its sign flipped where s has its sign bit set (exact; Embree's signmsk trick).
[[maybe_unused]] inline float xorsign(float x, float s) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) ^ (std::bit_cast<std::uint32_t>(s) & 0x80000000u));
}

// ---- batch overloads (in the same namespace, so that qualified calls see both) ----
template <class A>
inline xsimd::batch<float, A> select(xsimd::batch_bool<float, A> m, xsimd::batch<float, A> a,
                                     xsimd::batch<float, A> b) {
  return xsimd::select(m, a, b);
}
template <class A>
inline xsimd::batch<std::int32_t, A> select_int(xsimd::batch_bool<float, A> m, xsimd::batch<std::int32_t, A> a,
                                                xsimd::batch<std::int32_t, A> b) {
  return xsimd::select(xsimd::bool_cast(m), a, b);
}
template <class A>
inline bool any(xsimd::batch_bool<float, A> m) { return xsimd::any(m); }
template <class A>
inline bool all(xsimd::batch_bool<float, A> m) { return xsimd::all(m); }
template <class A>
inline bool none(xsimd::batch_bool<float, A> m) { return xsimd::none(m); }
template <class A>
inline xsimd::batch<float, A> abs(xsimd::batch<float, A> x) { return xsimd::abs(x); }
// Exclusive or of two masks. Not `a ^ b` nor `a != b`: in xsimd 8.1, batch_bool `^` is
// an OR on AVX-512, and batch_bool<float> `!=` is _mm_cmpneq_ps on SSE, which is true for
// every pair of all-ones (NaN-patterned) lanes. Each ISA gets the operator that works.
[[maybe_unused]] inline bool mask_xor(bool a, bool b) { return a != b; }
template <class A>
inline xsimd::batch_bool<float, A> mask_xor(xsimd::batch_bool<float, A> a, xsimd::batch_bool<float, A> b) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return a != b;
  else return a ^ b;
}

// a & !b, and !m. Not operator!: xsimd 8.1 computes it as m == false, which on AVX and
// AVX2 is two SSE compares of the halves (four instructions and a lane crossing); ~ is
// one xor (or a k-mask not), and a & ~b one andnot.
[[maybe_unused]] inline bool and_not(bool a, bool b) { return a && !b; }
[[maybe_unused]] inline bool mask_not(bool m) { return !m; }
template <class A>
inline xsimd::batch_bool<float, A> and_not(xsimd::batch_bool<float, A> a, xsimd::batch_bool<float, A> b) {
  return a & ~b;
}
template <class A>
inline xsimd::batch_bool<float, A> mask_not(xsimd::batch_bool<float, A> m) { return ~m; }

// a > b ? a : b and a < b ? a : b, as one instruction: (v)maxps and (v)minps return their
// second operand unless the first is greater (smaller), NaN and equal zeros included, so
// every ISA and the scalar path give the same bits. GCC 12 does not fuse the select.
// (AVX-512: the masked forms with every lane set, as lane_min explains.)
[[maybe_unused]] inline float max(float a, float b) { return a > b ? a : b; }
[[maybe_unused]] inline float min(float a, float b) { return a < b ? a : b; }
template <class A>
inline xsimd::batch<float, A> max(xsimd::batch<float, A> a, xsimd::batch<float, A> b) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return _mm512_mask_max_ps(a, 0xffff, a, b);
  else if constexpr (std::is_base_of_v<xsimd::avx, A>) return _mm256_max_ps(a, b);
  else return _mm_max_ps(a, b);
}
template <class A>
inline xsimd::batch<float, A> min(xsimd::batch<float, A> a, xsimd::batch<float, A> b) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return _mm512_mask_min_ps(a, 0xffff, a, b);
  else if constexpr (std::is_base_of_v<xsimd::avx, A>) return _mm256_min_ps(a, b);
  else return _mm_min_ps(a, b);
}

// x == 0 or x is NaN, by one unordered compare (SSE4.2: two, or-ed). An edge function
// whose two products both overflow is inf - inf: its float sign is then no sign at all,
// and it needs the exact one as a 0 does (simd/exact_edge.hpp).
[[maybe_unused]] inline bool zero_or_nan(float x) { return !(x < 0.f || x > 0.f); }
template <class A>
inline xsimd::batch_bool<float, A> zero_or_nan(xsimd::batch<float, A> x) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, A>) return _mm512_cmp_ps_mask(x, _mm512_setzero_ps(), _CMP_EQ_UQ);
  else if constexpr (std::is_base_of_v<xsimd::avx, A>) return _mm256_cmp_ps(x, _mm256_setzero_ps(), _CMP_EQ_UQ);
  else return _mm_or_ps(_mm_cmpeq_ps(x, _mm_setzero_ps()), _mm_cmpunord_ps(x, x));
}

// -x as a sign flip. Not unary minus: xsimd 8.1 computes it as 0 - x on AVX-512, which
// gives +0 for x = 0 where SSE, AVX2 and scalar give -0.
[[maybe_unused]] inline float negate(float x) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) ^ 0x80000000u); }
template <class A>
inline xsimd::batch<float, A> negate(xsimd::batch<float, A> x) {
  return x ^ xsimd::batch<float, A>(-0.0f);
}

template <class A>
inline xsimd::batch<float, A> xorsign(xsimd::batch<float, A> x, xsimd::batch<float, A> s) {
  return x ^ (s & xsimd::batch<float, A>(-0.0f));
}
}  // namespace

// Loads and stores: aligned for batches (all kernel-side buffers are 64-byte aligned).
template <class Arch>
inline typename lanes<Arch>::F load_lanes(const float* p) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return *p;
  else return xsimd::batch<float, Arch>::load_aligned(p);
}
template <class Arch>
inline void store_lanes(float* p, typename lanes<Arch>::F x) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) *p = x;
  else x.store_aligned(p);
}
template <class Arch>
inline typename lanes<Arch>::I load_int_lanes(const std::int32_t* p) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return *p;
  else return xsimd::batch<std::int32_t, Arch>::load_aligned(p);
}
template <class Arch>
inline void store_int_lanes(std::int32_t* p, typename lanes<Arch>::I x) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) *p = x;
  else x.store_aligned(p);
}

// Lane j: base[index[j]]. By the intrinsics: xsimd 8.1's batch<float>::gather names its
// kernel with two template arguments, which its AVX2 and AVX-512 overloads do not take,
// so it always inserts lane by lane.
template <class Arch>
inline typename lanes<Arch>::F gather_lanes(const float* base, typename lanes<Arch>::I index) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return base[index];
  // (AVX-512 masked: GCC 12 warns on the plain form's undefined source)
  else if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>)
    return _mm512_mask_i32gather_ps(_mm512_setzero_ps(), 0xffff, index, base, 4);
  else if constexpr (std::is_base_of_v<xsimd::avx2, Arch>) return _mm256_i32gather_ps(base, index, 4);
  else {
    alignas(64) std::int32_t at[lanes<Arch>::width];
    alignas(64) float out[lanes<Arch>::width];
    index.store_aligned(at);
    for (std::size_t j = 0; j < lanes<Arch>::width; ++j) out[j] = base[at[j]];
    return xsimd::batch<float, Arch>::load_aligned(out);
  }
}
// Unaligned, for the caller's arrays.
template <class Arch>
inline typename lanes<Arch>::F load_unaligned_lanes(const float* p) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return *p;
  else return xsimd::batch<float, Arch>::load_unaligned(p);
}
template <class Arch>
inline void store_unaligned_lanes(float* p, typename lanes<Arch>::F x) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) *p = x;
  else x.store_unaligned(p);
}
template <class Arch>
inline void store_unaligned_int_lanes(std::uint32_t* p, typename lanes<Arch>::I x) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) *p = static_cast<std::uint32_t>(x);
  else x.store_unaligned(reinterpret_cast<std::int32_t*>(p));
}

template <class Arch>
inline typename lanes<Arch>::M load_mask_lanes(const bool* p) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return *p;
  else return xsimd::batch_bool<float, Arch>::load_unaligned(p);
}
template <class Arch>
inline void store_mask_lanes(bool* p, typename lanes<Arch>::M m) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) *p = m;
  else m.store_unaligned(p);
}

// Bit j set where lane j of m is: the drivers walk the set lanes with countr_zero
// instead of a store to bools and a loop over every lane.
template <class Arch>
inline std::uint32_t lane_bits(typename lanes<Arch>::M m) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) return m ? 1u : 0u;
  else if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) return static_cast<__mmask16>(m);
  else if constexpr (std::is_base_of_v<xsimd::avx, Arch>) return static_cast<std::uint32_t>(_mm256_movemask_ps(m));
  else return static_cast<std::uint32_t>(_mm_movemask_ps(m));
}
// The same for a mask of 64-bit lanes (double or integer), as the double-precision
// refinement (triangle/exact_refine.hpp) uses.
template <class Arch, class T>
inline std::uint32_t lane_bits64(xsimd::batch_bool<T, Arch> m) {
  static_assert(sizeof(T) == 8);
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) return static_cast<__mmask8>(m);
  else if constexpr (std::is_base_of_v<xsimd::avx, Arch> && std::is_same_v<T, double>)
    return static_cast<std::uint32_t>(_mm256_movemask_pd(m));
  else if constexpr (std::is_base_of_v<xsimd::avx, Arch>)
    return static_cast<std::uint32_t>(_mm256_movemask_pd(_mm256_castsi256_pd(m)));
  else if constexpr (std::is_same_v<T, double>) return static_cast<std::uint32_t>(_mm_movemask_pd(m));
  else return static_cast<std::uint32_t>(_mm_movemask_pd(_mm_castsi128_pd(m)));
}

// The smallest lane of x, by a shuffle tree; for lanes free of NaN (the drivers' best t).
// Which of -0 and +0 it returns is unspecified, so it serves pruning, never a result.
template <class Arch>
inline float lane_min(typename lanes<Arch>::F x) {
  if constexpr (std::is_same_v<Arch, scalar_arch>) {
    return x;
  } else if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) {
    // folded within the zmm register, by the masked forms with every lane set: GCC 12
    // warns on the undefined source of the unmasked ones and of the 256-bit casts
    const auto fold = [](__m512 v, __m512 w) { return _mm512_mask_min_ps(v, 0xffff, v, w); };
    __m512 m = fold(x, _mm512_mask_shuffle_f32x4(x, 0xffff, x, x, _MM_SHUFFLE(3, 2, 3, 2)));
    m = fold(m, _mm512_mask_shuffle_f32x4(m, 0xffff, m, m, _MM_SHUFFLE(1, 1, 1, 1)));
    m = fold(m, _mm512_mask_permute_ps(m, 0xffff, m, _MM_SHUFFLE(1, 0, 3, 2)));
    m = fold(m, _mm512_mask_permute_ps(m, 0xffff, m, _MM_SHUFFLE(2, 3, 0, 1)));
    return _mm512_cvtss_f32(m);
  } else {
    __m128 m;
    if constexpr (std::is_base_of_v<xsimd::avx, Arch>) m = _mm_min_ps(_mm256_castps256_ps128(x), _mm256_extractf128_ps(x, 1));
    else m = x;
    m = _mm_min_ps(m, _mm_movehl_ps(m, m));
    m = _mm_min_ss(m, _mm_shuffle_ps(m, m, 1));
    return _mm_cvtss_f32(m);
  }
}

// The smallest lane of each of the N rows x[0..N), N <= 16, free of NaN (as lane_min).
// A butterfly: each step folds two rows' halves into one row, so that AVX-512 takes 45
// shuffles and minima for 16 rows, where lane_min row by row takes 128. (Packets' bounds,
// soup_box.hpp's PacketSpan.)
template <class Arch, std::size_t N>
inline void lane_minima(const typename lanes<Arch>::F (&x)[N], float (&out)[N]) {
  static_assert(N >= 1 && N <= 16);
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) {
    // (the masked forms with every lane set, as lane_min explains)
    const auto fold = [](__m512 a, __m512 b) { return _mm512_mask_min_ps(a, 0xffff, a, b); };
    __m512 v[16];
    for (std::size_t i = 0; i < 16; ++i) v[i] = i < N ? __m512(x[i]) : _mm512_set1_ps(inf);
    // rows 2i and 2i+1 -> their 256-bit halves folded: [a lo | b lo] and [a hi | b hi]
    __m512 w[8];
    for (std::size_t i = 0; i < 8; ++i)
      w[i] = fold(_mm512_mask_shuffle_f32x4(v[2 * i], 0xffff, v[2 * i], v[2 * i + 1], _MM_SHUFFLE(1, 0, 1, 0)),
                  _mm512_mask_shuffle_f32x4(v[2 * i], 0xffff, v[2 * i], v[2 * i + 1], _MM_SHUFFLE(3, 2, 3, 2)));
    // -> one 128-bit quarter per row: rows 4i .. 4i+3
    __m512 z[4];
    for (std::size_t i = 0; i < 4; ++i)
      z[i] = fold(_mm512_mask_shuffle_f32x4(w[2 * i], 0xffff, w[2 * i], w[2 * i + 1], _MM_SHUFFLE(2, 0, 2, 0)),
                  _mm512_mask_shuffle_f32x4(w[2 * i], 0xffff, w[2 * i], w[2 * i + 1], _MM_SHUFFLE(3, 1, 3, 1)));
    // -> two floats per row in each quarter
    __m512 r[2];
    for (std::size_t i = 0; i < 2; ++i)
      r[i] = fold(_mm512_mask_shuffle_ps(z[2 * i], 0xffff, z[2 * i], z[2 * i + 1], _MM_SHUFFLE(1, 0, 1, 0)),
                  _mm512_mask_shuffle_ps(z[2 * i], 0xffff, z[2 * i], z[2 * i + 1], _MM_SHUFFLE(3, 2, 3, 2)));
    // -> lane 4q + k holds row q + 4k
    const __m512 f = fold(_mm512_mask_shuffle_ps(r[0], 0xffff, r[0], r[1], _MM_SHUFFLE(2, 0, 2, 0)),
                          _mm512_mask_shuffle_ps(r[0], 0xffff, r[0], r[1], _MM_SHUFFLE(3, 1, 3, 1)));
    alignas(64) float lane[16];
    _mm512_store_ps(lane, f);
    for (std::size_t i = 0; i < N; ++i) out[i] = lane[4 * (i % 4) + i / 4];
  } else if constexpr (std::is_base_of_v<xsimd::avx, Arch>) {
    // the same, in groups of 8 rows: lane 4h + k of a group holds its row h + 2k
    for (std::size_t g = 0; g < N; g += 8) {
      __m256 v[8];
      for (std::size_t i = 0; i < 8; ++i) v[i] = g + i < N ? __m256(x[g + i]) : _mm256_set1_ps(inf);
      __m256 w[4];
      for (std::size_t i = 0; i < 4; ++i)
        w[i] = _mm256_min_ps(_mm256_permute2f128_ps(v[2 * i], v[2 * i + 1], 0x20),
                             _mm256_permute2f128_ps(v[2 * i], v[2 * i + 1], 0x31));
      __m256 z[2];
      for (std::size_t i = 0; i < 2; ++i)
        z[i] = _mm256_min_ps(_mm256_shuffle_ps(w[2 * i], w[2 * i + 1], _MM_SHUFFLE(1, 0, 1, 0)),
                             _mm256_shuffle_ps(w[2 * i], w[2 * i + 1], _MM_SHUFFLE(3, 2, 3, 2)));
      const __m256 f = _mm256_min_ps(_mm256_shuffle_ps(z[0], z[1], _MM_SHUFFLE(2, 0, 2, 0)),
                                     _mm256_shuffle_ps(z[0], z[1], _MM_SHUFFLE(3, 1, 3, 1)));
      alignas(32) float lane[8];
      _mm256_store_ps(lane, f);
      for (std::size_t i = 0; g + i < N && i < 8; ++i) out[g + i] = lane[4 * (i % 2) + i / 2];
    }
  } else {
    for (std::size_t i = 0; i < N; ++i) out[i] = lane_min<Arch>(x[i]);
  }
}

// A ray in lanes.
template <class Arch>
struct RayLanes {
  using F = typename lanes<Arch>::F;
  V3<F> o, d;
  F tnear, tfar;
};

// What a test hands back for the lanes it accepts: unnormalised barycentrics
// (u = U / den, v = V / den, divided once per ray in finalize), the ray parameter t,
// and for polygons the fan triangle.
template <class Arch>
struct Candidate {
  using F = typename lanes<Arch>::F;
  using I = typename lanes<Arch>::I;
  F t, U, V, den;
  I fan;
};

// Per-lane scalar access, for the rare slow paths (exact fallbacks) that run lane by lane.
// The same function serves every width, so the slow path is bit-identical everywhere.
template <class Arch>
struct LaneArray {
  static constexpr std::size_t W = lanes<Arch>::width;
  alignas(64) float v[W];
  LaneArray() = default;
  explicit LaneArray(typename lanes<Arch>::F x) { store_lanes<Arch>(v, x); }
  typename lanes<Arch>::F get() const { return load_lanes<Arch>(v); }
  float& operator[](std::size_t i) { return v[i]; }
  float operator[](std::size_t i) const { return v[i]; }
};

}  // namespace polyhit::simd
