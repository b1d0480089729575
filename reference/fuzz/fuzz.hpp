// reference/fuzz/fuzz.hpp: `polyhit fuzz`, hit for hit against Embree, judged by the
// exact oracle.
#pragma once

#include <cstdint>
#include <string>

namespace polyhit::fuzz {

struct Args {
  std::string prims = "triangles";  // triangles | polygons
  std::string test = "all";
  std::string isa = "all";
  std::string model = "auto";       // the model whose answers are judged; the others must match it
  std::string workload = "all";
  std::size_t rays = 100000;        // per workload
  std::uint64_t seed = 1;
  unsigned threads = 0;             // 0: every core
  std::string embree_api = "16";    // 1 | 4 | 8 | 16 | 1M
  std::string embree_mode = "default";
  std::string embree_isa;           // forces Embree's ISA when set
  std::string scene;                // an OBJ file to use instead of the generated soups
  std::string json;
  std::string repro = "fuzz-repro.txt";
  std::string replay;
};

// Returns the exit status: 0, or 1 when (a) an ISA or a scene model differs from scalar
// in the judged model, (b) a test
// documented as watertight cracks or double-hits, or (c) agreement with Embree away
// from the boundary falls below its threshold.
int run(const Args& args);
int replay(const Args& args);

}  // namespace polyhit::fuzz
