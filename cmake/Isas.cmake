# The ISAs polyhit compiles its kernels for: each one's xsimd architecture and compiler
# flags. kernels/ builds one translation unit per (ISA, kind) from them; tests/ builds
# per-ISA checks the same way.
#
# POLYHIT_ISAS picks a subset (scalar is always in it): a list, or `host` for scalar and
# the best ISA of the configuring machine. The instrumented builds use `host`: each kernel
# TU costs minutes under a sanitizer, and an ISA this CPU cannot run would only be skipped.
# A library built without an ISA treats it as one the CPU lacks (polyhit/isa.hpp).
set(POLYHIT_ALL_ISAS scalar sse4_2 avx2 avx512)
set(POLYHIT_ISAS "${POLYHIT_ALL_ISAS}" CACHE STRING
    "ISAs to compile the kernels for: a subset of scalar;sse4_2;avx2;avx512, or host")
set(POLYHIT_ARCH_scalar "polyhit::simd::scalar_arch")
set(POLYHIT_ARCH_sse4_2 "xsimd::sse4_2")
set(POLYHIT_ARCH_avx2   "xsimd::fma3<xsimd::avx2>")
set(POLYHIT_ARCH_avx512 "xsimd::avx512bw")
set(POLYHIT_FLAGS_scalar "")
set(POLYHIT_FLAGS_sse4_2 -msse4.2)
set(POLYHIT_FLAGS_avx2   -mavx2 -mfma)
set(POLYHIT_FLAGS_avx512 -mavx512f -mavx512bw -mavx512dq -mavx512vl -mavx512cd -mavx2 -mfma)

# POLYHIT_KERNEL_ISAS: the resolved list, in POLYHIT_ALL_ISAS order.
if(POLYHIT_ISAS STREQUAL "host")
  # the same flags xsimd 8.1 checks at run time (kernels/src/isa.cpp)
  set(cpu_flags "")
  if(EXISTS /proc/cpuinfo)
    file(STRINGS /proc/cpuinfo cpu_flags REGEX "^flags" LIMIT_COUNT 1)
  endif()
  set(host_best scalar)
  if(cpu_flags MATCHES " sse4_2( |$)")
    set(host_best sse4_2)
  endif()
  if(cpu_flags MATCHES " avx2( |$)" AND cpu_flags MATCHES " fma( |$)")
    set(host_best avx2)
  endif()
  set(has_avx512 TRUE)
  foreach(f avx512f avx512bw avx512dq avx512cd)
    if(NOT cpu_flags MATCHES " ${f}( |$)")
      set(has_avx512 FALSE)
    endif()
  endforeach()
  if(has_avx512)
    set(host_best avx512)
  endif()
  set(requested scalar ${host_best})
else()
  set(requested ${POLYHIT_ISAS} scalar)
endif()
set(POLYHIT_KERNEL_ISAS "")
foreach(isa IN LISTS requested)
  if(NOT isa IN_LIST POLYHIT_ALL_ISAS)
    message(FATAL_ERROR "POLYHIT_ISAS: unknown ISA '${isa}' (known: ${POLYHIT_ALL_ISAS}, or host)")
  endif()
endforeach()
foreach(isa IN LISTS POLYHIT_ALL_ISAS)
  if(isa IN_LIST requested)
    list(APPEND POLYHIT_KERNEL_ISAS ${isa})
  endif()
endforeach()
