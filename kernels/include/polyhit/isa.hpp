// polyhit/isa.hpp: instruction sets the kernels are built for, and which this CPU runs.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

namespace polyhit {

enum class Isa { scalar, sse4_2, avx2, avx512, best };

std::string_view to_string(Isa isa);
std::optional<Isa> parse_isa(std::string_view name);

// Lanes per ray packet: 1, 4, 8, 16 (best: the width of best_isa()).
int lane_count(Isa isa);

// The ISAs this CPU can run, scalar first.
std::vector<Isa> supported_isas();
bool is_supported(Isa isa);

// The best ISA this CPU has, unless the environment variable POLYHIT_ISA names another.
Isa best_isa();

// Turns a requested ISA into the one that runs: `best` becomes best_isa(); an ISA the
// CPU lacks throws polyhit::Error naming it (never an illegal instruction).
Isa resolve_isa(Isa requested);

}  // namespace polyhit
