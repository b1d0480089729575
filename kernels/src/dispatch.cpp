#include "dispatch.hpp"

#include <cassert>
#include <xsimd/xsimd.hpp>

#include "polyhit/simd/lanes.hpp"

namespace polyhit::detail {

// The kernels exist for the ISAs compiled in (POLYHIT_KERNELS_<ISA>, cmake/Isas.cmake);
// every other TU sees only declarations.
#define POLYHIT_KERNELS_FOR(Arch)                         \
  extern template void run_triangles<Arch>(const Job&); \
  extern template void run_polygons<Arch>(const Job&);
POLYHIT_KERNELS_FOR(simd::scalar_arch)
#ifdef POLYHIT_KERNELS_SSE4_2
POLYHIT_KERNELS_FOR(xsimd::sse4_2)
#endif
#ifdef POLYHIT_KERNELS_AVX2
POLYHIT_KERNELS_FOR(xsimd::fma3<xsimd::avx2>)
#endif
#ifdef POLYHIT_KERNELS_AVX512
POLYHIT_KERNELS_FOR(xsimd::avx512bw)
#endif
#undef POLYHIT_KERNELS_FOR

namespace {
// xsimd's list must end with an arch every x86-64 CPU has; sse2 runs the scalar path.
template <class Arch>
using kernel_arch = std::conditional_t<std::is_same_v<Arch, xsimd::sse2>, simd::scalar_arch, Arch>;

// best first, as xsimd 8.1 requires (it only asserts the order); only the compiled ISAs
using arch_list = xsimd::arch_list<
#ifdef POLYHIT_KERNELS_AVX512
    xsimd::avx512bw,
#endif
#ifdef POLYHIT_KERNELS_AVX2
    xsimd::fma3<xsimd::avx2>,
#endif
#ifdef POLYHIT_KERNELS_SSE4_2
    xsimd::sse4_2,
#endif
    xsimd::sse2>;
}  // namespace

template <class Arch>
void RunKernels::operator()(Arch, const Job& job) const {
  if (job.kind == PrimKind::triangles) run_triangles<kernel_arch<Arch>>(job);
  else run_polygons<kernel_arch<Arch>>(job);
}

void run(const Job& job, Isa isa) {
  static auto dispatched = xsimd::dispatch<arch_list>(RunKernels{});
  // resolve_isa has refused an ISA left out of the build
  switch (isa) {
    case Isa::scalar: return RunKernels{}(xsimd::sse2{}, job);
#ifdef POLYHIT_KERNELS_SSE4_2
    case Isa::sse4_2: return RunKernels{}(xsimd::sse4_2{}, job);
#endif
#ifdef POLYHIT_KERNELS_AVX2
    case Isa::avx2: return RunKernels{}(xsimd::fma3<xsimd::avx2>{}, job);
#endif
#ifdef POLYHIT_KERNELS_AVX512
    case Isa::avx512: return RunKernels{}(xsimd::avx512bw{}, job);
#endif
    case Isa::best: return dispatched(job);
    default: assert(false && "an ISA this build has no kernels for"); return;
  }
}

}  // namespace polyhit::detail
