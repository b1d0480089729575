#include "dispatch.hpp"

#include <cassert>
#include <xsimd/xsimd.hpp>

#include "polyhit/simd/lanes.hpp"

namespace polyhit::detail {

// The kernels exist for these; every other TU sees only declarations.
extern template void run_triangles<simd::scalar_arch>(const Job&);
extern template void run_triangles<xsimd::sse4_2>(const Job&);
extern template void run_triangles<xsimd::fma3<xsimd::avx2>>(const Job&);
extern template void run_triangles<xsimd::avx512bw>(const Job&);
extern template void run_polygons<simd::scalar_arch>(const Job&);
extern template void run_polygons<xsimd::sse4_2>(const Job&);
extern template void run_polygons<xsimd::fma3<xsimd::avx2>>(const Job&);
extern template void run_polygons<xsimd::avx512bw>(const Job&);

namespace {
// xsimd's list must end with an arch every x86-64 CPU has; sse2 runs the scalar path.
template <class Arch>
using kernel_arch = std::conditional_t<std::is_same_v<Arch, xsimd::sse2>, simd::scalar_arch, Arch>;
}  // namespace

template <class Arch>
void RunKernels::operator()(Arch, const Job& job) const {
  if (job.kind == PrimKind::triangles) run_triangles<kernel_arch<Arch>>(job);
  else run_polygons<kernel_arch<Arch>>(job);
}

void run(const Job& job, Isa isa) {
  // best first, as xsimd 8.1 requires (it only asserts the order)
  using arch_list = xsimd::arch_list<xsimd::avx512bw, xsimd::fma3<xsimd::avx2>, xsimd::sse4_2, xsimd::sse2>;
  static auto dispatched = xsimd::dispatch<arch_list>(RunKernels{});
  switch (isa) {
    case Isa::scalar: return RunKernels{}(xsimd::sse2{}, job);
    case Isa::sse4_2: return RunKernels{}(xsimd::sse4_2{}, job);
    case Isa::avx2: return RunKernels{}(xsimd::fma3<xsimd::avx2>{}, job);
    case Isa::avx512: return RunKernels{}(xsimd::avx512bw{}, job);
    case Isa::best: return dispatched(job);
  }
}

}  // namespace polyhit::detail
