// reference/sweep/sweep.hpp: `polyhit sweep`, stability where the methods fail. Each
// sweep varies one condition; every test on every ISA, and Embree in both modes, is
// judged at each point by the exact oracle.
#pragma once

#include <cstdint>
#include <string>

namespace polyhit::sweep {

struct Args {
  std::string sweep = "all";
  std::size_t rays = 2000;  // per point
  std::uint64_t seed = 1;
  unsigned threads = 0;     // 0: every core
  std::string isa = "all";
  std::string model = "auto";  // the model whose answers are judged; the others must match it
  std::string json;
  std::string repro;        // reproducers of the clear wrong answers ("" writes none)
  bool check = false;       // assert the documented guarantees (exit status 1 if one fails)
};

// Returns the exit status: 0, or with `check` 1 when a documented guarantee fails.
int run(const Args& args);

}  // namespace polyhit::sweep
