// dispatch.hpp (internal): runs a job on the ISA the options ask for.
#pragma once

#include "job.hpp"
#include "polyhit/isa.hpp"

namespace polyhit::detail {

// `isa` must already be resolved (resolve_isa): never Isa::best.
void run(const Job& job, Isa isa);

}  // namespace polyhit::detail
