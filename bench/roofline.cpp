// The hardware's pace, beside polyhit's: compiled with AVX-512 flags (bench/CMakeLists.txt)
// and run only where the CPU has AVX-512. Bench code, not the library's: raw intrinsics,
// FMA, no validity or tnear checks, no determinism across ISAs.
#include "roofline.hpp"

#include <immintrin.h>


namespace polyhit::bench::roofline {

const char* to_string(Pipe p) {
  switch (p) {
    case Pipe::add: return "add";
    case Pipe::mul: return "mul";
    case Pipe::fma: return "fma";
    case Pipe::add_mul: return "add_mul";
    case Pipe::cmp_blend: return "cmp_blend";
    case Pipe::permute: return "permute";
    case Pipe::mul_cmp: return "mul_cmp";
    case Pipe::add_cmp: return "add_cmp";
  }
  return "?";
}

namespace {

// 24 independent chains: more than latency (3 to 4 cycles) times pipes (up to 4) in flight.
constexpr int chains = 24;

template <class Step>
float run_chains(std::uint64_t rounds, Step&& step) {
  // (step(x, i) with i known at compile time once unrolled, so alternating kinds cost no branch)
  __m512 x[chains];
  for (int i = 0; i < chains; ++i) x[i] = _mm512_set1_ps(1.f + 0x1p-20f * float(i));
  for (std::uint64_t r = 0; r < rounds; ++r)
#pragma GCC unroll 24
    for (int i = 0; i < chains; ++i) x[i] = step(x[i], i);
  __m512 sum = _mm512_setzero_ps();
  for (int i = 0; i < chains; ++i) sum = _mm512_add_ps(sum, x[i]);
  return _mm512_reduce_add_ps(sum);
}

}  // namespace

PipeRun pipe_ops(Pipe p, std::uint64_t rounds) {
  const __m512 a = _mm512_set1_ps(1.0000001f), b = _mm512_set1_ps(0.9999999f), c = _mm512_set1_ps(1e-30f);
  const __m512i perm = _mm512_set_epi32(0, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
  float sum = 0;
  int ops = 1;
  switch (p) {
    case Pipe::add: sum = run_chains(rounds, [&](__m512 x, int) { return _mm512_add_ps(x, c); }); break;
    case Pipe::mul: sum = run_chains(rounds, [&](__m512 x, int i) { return _mm512_mul_ps(x, i % 2 ? a : b); }); break;
    case Pipe::fma: sum = run_chains(rounds, [&](__m512 x, int) { return _mm512_fmadd_ps(x, b, c); }); break;
    case Pipe::add_mul:
      sum = run_chains(rounds, [&](__m512 x, int i) { return i % 2 ? _mm512_add_ps(x, c) : _mm512_mul_ps(x, b); });
      break;
    case Pipe::cmp_blend:
      ops = 2;  // a compare into a mask register, and the blend that uses it
      sum = run_chains(rounds, [&](__m512 x, int) {
        return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(x, a, _CMP_LT_OQ), x, b);
      });
      break;
    case Pipe::permute:
      sum = run_chains(rounds, [&](__m512 x, int) { return _mm512_permutexvar_ps(perm, x); });
      break;
    // Half the chains multiply (or add), half compare into a mask and blend with it, as
    // the kernels' compares feed masks that select results.
    case Pipe::mul_cmp:
    case Pipe::add_cmp: {
      const bool mul = p == Pipe::mul_cmp;
      sum = run_chains(rounds, [&](__m512 x, int i) {
        if (i % 2) return mul ? _mm512_mul_ps(x, b) : _mm512_add_ps(x, c);
        return _mm512_mask_blend_ps(_mm512_cmp_ps_mask(x, a, _CMP_LT_OQ), x, b);
      });
      return {rounds * (chains / 2) * 3, sum};  // per pair of chains: one op, a compare and a blend
    }
  }
  return {rounds * chains * ops, sum};
}

PlainTriangles::PlainTriangles(const std::vector<std::array<Vec3, 3>>& tris) {
  for (const auto& t : tris) {
    const Vec3 e1{t[1].x - t[0].x, t[1].y - t[0].y, t[1].z - t[0].z}, e2{t[2].x - t[0].x, t[2].y - t[0].y, t[2].z - t[0].z};
    const float f[9] = {t[0].x, t[0].y, t[0].z, e1.x, e1.y, e1.z, e2.x, e2.y, e2.z};
    data.insert(data.end(), f, f + 9);
  }
}

// Moller & Trumbore (1997) in its textbook form, 16 rays per packet, each triangle
// broadcast: P = d x e2, det = e1.P, one division, S = o - v0, u = S.P / det,
// Q = S x e1, v = d.Q / det, t = e2.Q / det; FMA wherever a product meets a sum.
std::size_t plain_mt(const PlainTriangles& tris, const RayView& r, float* t_out, std::uint32_t* prim_out) {
  const std::size_t k = tris.data.size() / 9;
  std::size_t hits = 0;
  for (std::size_t base = 0; base + 16 <= r.count; base += 16) {
    const __m512 ox = _mm512_loadu_ps(r.org_x + base), oy = _mm512_loadu_ps(r.org_y + base),
                 oz = _mm512_loadu_ps(r.org_z + base);
    const __m512 dx = _mm512_loadu_ps(r.dir_x + base), dy = _mm512_loadu_ps(r.dir_y + base),
                 dz = _mm512_loadu_ps(r.dir_z + base);
    __m512 best = _mm512_set1_ps(__builtin_inff());
    __m512i prim = _mm512_set1_epi32(-1);
    const __m512 zero = _mm512_setzero_ps(), one = _mm512_set1_ps(1.f);
    for (std::size_t p = 0; p < k; ++p) {
      const float* f = tris.data.data() + 9 * p;
      const __m512 v0x = _mm512_set1_ps(f[0]), v0y = _mm512_set1_ps(f[1]), v0z = _mm512_set1_ps(f[2]);
      const __m512 e1x = _mm512_set1_ps(f[3]), e1y = _mm512_set1_ps(f[4]), e1z = _mm512_set1_ps(f[5]);
      const __m512 e2x = _mm512_set1_ps(f[6]), e2y = _mm512_set1_ps(f[7]), e2z = _mm512_set1_ps(f[8]);
      const __m512 px = _mm512_fmsub_ps(dy, e2z, _mm512_mul_ps(dz, e2y));
      const __m512 py = _mm512_fmsub_ps(dz, e2x, _mm512_mul_ps(dx, e2z));
      const __m512 pz = _mm512_fmsub_ps(dx, e2y, _mm512_mul_ps(dy, e2x));
      const __m512 det = _mm512_fmadd_ps(e1x, px, _mm512_fmadd_ps(e1y, py, _mm512_mul_ps(e1z, pz)));
      const __m512 inv = _mm512_div_ps(one, det);
      const __m512 sx = _mm512_sub_ps(ox, v0x), sy = _mm512_sub_ps(oy, v0y), sz = _mm512_sub_ps(oz, v0z);
      const __m512 u = _mm512_mul_ps(_mm512_fmadd_ps(sx, px, _mm512_fmadd_ps(sy, py, _mm512_mul_ps(sz, pz))), inv);
      const __m512 qx = _mm512_fmsub_ps(sy, e1z, _mm512_mul_ps(sz, e1y));
      const __m512 qy = _mm512_fmsub_ps(sz, e1x, _mm512_mul_ps(sx, e1z));
      const __m512 qz = _mm512_fmsub_ps(sx, e1y, _mm512_mul_ps(sy, e1x));
      const __m512 v = _mm512_mul_ps(_mm512_fmadd_ps(dx, qx, _mm512_fmadd_ps(dy, qy, _mm512_mul_ps(dz, qz))), inv);
      const __m512 t = _mm512_mul_ps(_mm512_fmadd_ps(e2x, qx, _mm512_fmadd_ps(e2y, qy, _mm512_mul_ps(e2z, qz))), inv);
      __mmask16 hit = _mm512_cmp_ps_mask(u, zero, _CMP_GE_OQ) & _mm512_cmp_ps_mask(v, zero, _CMP_GE_OQ) &
                      _mm512_cmp_ps_mask(_mm512_add_ps(u, v), one, _CMP_LE_OQ) &
                      _mm512_cmp_ps_mask(t, zero, _CMP_GT_OQ) & _mm512_cmp_ps_mask(t, best, _CMP_LT_OQ);
      best = _mm512_mask_blend_ps(hit, best, t);
      prim = _mm512_mask_blend_epi32(hit, prim, _mm512_set1_epi32(static_cast<int>(p)));
    }
    _mm512_storeu_ps(t_out + base, best);
    _mm512_storeu_si512(prim_out + base, prim);
    hits += static_cast<std::size_t>(__builtin_popcount(_mm512_cmp_epi32_mask(prim, _mm512_set1_epi32(-1), _MM_CMPINT_NE)));
  }
  return hits;
}

}  // namespace polyhit::bench::roofline
