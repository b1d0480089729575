// polyhit/isa.hpp: instruction sets the kernels are built for, and which this CPU runs.
#pragma once

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace polyhit {

enum class Isa { scalar, sse4_2, avx2, avx512, best };

// Every concrete ISA (all but best), narrowest first: what POLYHIT_ISAS chooses among.
inline constexpr std::array<Isa, 4> all_isas = {Isa::scalar, Isa::sse4_2, Isa::avx2, Isa::avx512};

std::string_view to_string(Isa isa);
std::optional<Isa> parse_isa(std::string_view name);

// Lanes per ray packet: 1, 4, 8, 16 (best: the width of best_isa()).
int lane_count(Isa isa);

// Whether this build has kernels for `isa` (the CMake option POLYHIT_ISAS; by default all
// of them; scalar and best always).
bool is_compiled(Isa isa);

// The ISAs that are compiled in and that this CPU can run, scalar first.
std::vector<Isa> supported_isas();
bool is_supported(Isa isa);

// The best supported ISA, unless the environment variable POLYHIT_ISA names another.
Isa best_isa();

// Turns a requested ISA into the one that runs: `best` becomes best_isa(); an ISA the
// CPU lacks, or the build left out, throws polyhit::Error naming it (never an illegal
// instruction).
Isa resolve_isa(Isa requested);

}  // namespace polyhit
