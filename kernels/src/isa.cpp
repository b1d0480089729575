#include "polyhit/isa.hpp"

#include <cassert>
#include <cstdlib>
#include <string>
#include <xsimd/xsimd.hpp>

#include "polyhit/types.hpp"

namespace polyhit {

std::string_view to_string(Isa isa) {
  switch (isa) {
    case Isa::scalar: return "scalar";
    case Isa::sse4_2: return "sse4_2";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
    case Isa::best: return "best";
  }
  return "?";
}

std::optional<Isa> parse_isa(std::string_view name) {
  for (Isa isa : all_isas)
    if (name == to_string(isa)) return isa;
  if (name == to_string(Isa::best)) return Isa::best;
  return std::nullopt;
}

namespace {
// The same conditions under which xsimd 8.1 counts each arch as available.
Isa cpu_best() {
  const auto a = xsimd::available_architectures();
  if (a.avx512bw && a.avx512dq && a.avx512cd && a.avx512f) return Isa::avx512;
  if (a.fma3_avx2) return Isa::avx2;
  if (a.sse4_2) return Isa::sse4_2;
  return Isa::scalar;
}
int rank(Isa isa) { return static_cast<int>(isa); }
}  // namespace

// POLYHIT_ISAS (cmake/Isas.cmake) defines POLYHIT_KERNELS_<ISA> for each ISA compiled in.
bool is_compiled(Isa isa) {
  switch (isa) {
    case Isa::scalar: return true;
#ifdef POLYHIT_KERNELS_SSE4_2
    case Isa::sse4_2: return true;
#endif
#ifdef POLYHIT_KERNELS_AVX2
    case Isa::avx2: return true;
#endif
#ifdef POLYHIT_KERNELS_AVX512
    case Isa::avx512: return true;
#endif
    case Isa::best: return true;
    default: return false;
  }
}

namespace {
// The best supported ISA: the widest one compiled in and run by this CPU (all_isas is
// narrowest first).
Isa usable_best() {
  for (auto isa = all_isas.rbegin(); isa != all_isas.rend(); ++isa)
    if (is_supported(*isa)) return *isa;
  return Isa::scalar;
}

std::string why_unsupported(Isa isa) {
  if (!is_compiled(isa))
    return "this build of polyhit has no " + std::string(to_string(isa)) + " kernels (POLYHIT_ISAS)";
  return "this CPU does not support " + std::string(to_string(isa));
}
}  // namespace

int lane_count(Isa isa) {
  switch (isa) {
    case Isa::scalar: return 1;
    case Isa::sse4_2: return 4;
    case Isa::avx2: return 8;
    case Isa::avx512: return 16;
    case Isa::best: return lane_count(best_isa());
  }
  return 1;
}

bool is_supported(Isa isa) { return isa == Isa::best || (is_compiled(isa) && rank(isa) <= rank(cpu_best())); }

std::vector<Isa> supported_isas() {
  std::vector<Isa> out;
  for (Isa isa : all_isas)
    if (is_supported(isa)) out.push_back(isa);
  return out;
}

Isa best_isa() {
  if (const char* env = std::getenv("POLYHIT_ISA"); env && *env) {
    const auto isa = parse_isa(env);
    if (!isa) throw Error(std::string("POLYHIT_ISA=") + env + ": unknown ISA (scalar, sse4_2, avx2, avx512, best)");
    if (*isa != Isa::best) {
      if (!is_supported(*isa))
        throw Error(std::string("POLYHIT_ISA=") + env + ": " + why_unsupported(*isa));
      return *isa;
    }
  }
  return usable_best();
}

Isa resolve_isa(Isa requested) {
  if (requested == Isa::best) return best_isa();
  if (!is_supported(requested))
    throw Error("ISA " + std::string(to_string(requested)) + ": " + why_unsupported(requested) +
                " (best: " + std::string(to_string(usable_best())) + ")");
  return requested;
}

}  // namespace polyhit
