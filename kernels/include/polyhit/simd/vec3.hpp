// polyhit/simd/vec3.hpp: a 3-vector of any arithmetic type, lanes (xsimd::batch<float,
// Arch>), float or double, so the kernels read like their formulas.
//
// Each operation has one fixed order of operations, and every kernel, pack() and helper
// uses these, so a value computed in two places rounds the same way on every ISA:
//   cross(a, b) = (a1 b2 - a2 b1, a2 b0 - a0 b2, a0 b1 - a1 b0)
//   dot(a, b)   = (a0 b0 + a1 b1) + a2 b2
// The components are indexable by axis, so a kernel can pick the ones a projection keeps
// with a packet-uniform index instead of a select.
//
// V3<float> names no ISA, so nothing of it may be emitted out of line by a per-ISA
// translation unit (tests/isa_symbols.cmake): everything here is always inlined.
#pragma once

#include "polyhit/types.hpp"

namespace polyhit::simd {

template <class T>
struct V3 {
  T c[3];
  [[gnu::always_inline]] T& operator[](int k) { return c[k]; }
  [[gnu::always_inline]] const T& operator[](int k) const { return c[k]; }
};

#define POLYHIT_V3_INLINE [[gnu::always_inline]] inline

POLYHIT_V3_INLINE V3<float> v3(const Vec3& p) { return {{p.x, p.y, p.z}}; }
POLYHIT_V3_INLINE V3<double> v3d(const Vec3& p) { return {{p.x, p.y, p.z}}; }

template <class T>
POLYHIT_V3_INLINE V3<T> operator+(const V3<T>& a, const V3<T>& b) {
  return {{a[0] + b[0], a[1] + b[1], a[2] + b[2]}};
}
template <class T>
POLYHIT_V3_INLINE V3<T> operator-(const V3<T>& a, const V3<T>& b) {
  return {{a[0] - b[0], a[1] - b[1], a[2] - b[2]}};
}
template <class T>
POLYHIT_V3_INLINE V3<T> operator*(const T& s, const V3<T>& a) {
  return {{s * a[0], s * a[1], s * a[2]}};
}
template <class T>
POLYHIT_V3_INLINE V3<T> cross(const V3<T>& a, const V3<T>& b) {
  return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}
template <class T>
POLYHIT_V3_INLINE T dot(const V3<T>& a, const V3<T>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

// Three consecutive fields of a primitive (first, first + 1, first + 2) from a fetch, and
// the same of its vertex slot i.
template <class Fetch>
POLYHIT_V3_INLINE auto fields3(const Fetch& prim, int first) {
  return V3<decltype(prim(first))>{{prim(first), prim(first + 1), prim(first + 2)}};
}
template <class Fetch>
POLYHIT_V3_INLINE auto slot3(const Fetch& prim, int i, int first) {
  return V3<decltype(prim.slot(i, first))>{{prim.slot(i, first), prim.slot(i, first + 1), prim.slot(i, first + 2)}};
}

#undef POLYHIT_V3_INLINE

}  // namespace polyhit::simd
