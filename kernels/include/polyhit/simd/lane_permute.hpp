// polyhit/simd/lane_permute.hpp: lane j takes one of three consecutive floats, p[k_j], by
// a register permute, on the ISAs that have a variable one (AVX2 and AVX-512). The sheared
// space's per-lane axis permutation uses it: one permute per component instead of two
// selects. The three floats are read by a masked load, which reads p[0..2] and nothing
// past them, so a row at the end of an array is safe.
//
// It only moves floats, so a lane gets exactly the float it would get from a select.
#pragma once

#include <immintrin.h>
#include <type_traits>

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
inline constexpr bool has_lane_permute =
    std::is_base_of_v<xsimd::avx512f, Arch> || std::is_base_of_v<xsimd::avx2, Arch>;

// p[0], p[1], p[2] in lanes 0..2 (the other lanes are 0 and never picked).
template <class Arch>
  requires has_lane_permute<Arch>
inline typename lanes<Arch>::F load_row3(const float* p) {
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) return _mm512_mask_loadu_ps(_mm512_setzero_ps(), 0x7, p);
  else return _mm256_maskload_ps(p, _mm256_setr_epi32(-1, -1, -1, 0, 0, 0, 0, 0));
}

// Lane j of the result is lane k_j of row (k_j in 0..2).
template <class Arch>
  requires has_lane_permute<Arch>
inline typename lanes<Arch>::F permute_lanes(typename lanes<Arch>::F row, typename lanes<Arch>::I k) {
  // (the masked form with every lane set: GCC 12 warns on the unmasked form's undefined source)
  if constexpr (std::is_base_of_v<xsimd::avx512f, Arch>) return _mm512_mask_permutexvar_ps(row, 0xffff, k, row);
  else return _mm256_permutevar8x32_ps(row, k);
}

}  // namespace polyhit::simd
