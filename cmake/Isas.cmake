# The ISAs polyhit compiles its kernels for: each one's xsimd architecture and compiler
# flags. kernels/ builds one translation unit per (ISA, kind) from them; tests/ builds
# per-ISA checks the same way.
set(POLYHIT_ISAS scalar sse4_2 avx2 avx512)
set(POLYHIT_ARCH_scalar "polyhit::simd::scalar_arch")
set(POLYHIT_ARCH_sse4_2 "xsimd::sse4_2")
set(POLYHIT_ARCH_avx2   "xsimd::fma3<xsimd::avx2>")
set(POLYHIT_ARCH_avx512 "xsimd::avx512bw")
set(POLYHIT_FLAGS_scalar "")
set(POLYHIT_FLAGS_sse4_2 -msse4.2)
set(POLYHIT_FLAGS_avx2   -mavx2 -mfma)
set(POLYHIT_FLAGS_avx512 -mavx512f -mavx512bw -mavx512dq -mavx512vl -mavx512cd -mavx2 -mfma)
