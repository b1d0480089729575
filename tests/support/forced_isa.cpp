// The tests ctest runs with POLYHIT_ISA forced (tests/CMakeLists.txt) skip, not fail, on a
// CPU without that ISA (or a build without it: POLYHIT_ISAS), where every query would
// throw: ctest then reports them skipped.
#include <gtest/gtest.h>

#include <cstdlib>

#include "polyhit/isa.hpp"

namespace {

class ForcedIsa : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* env = std::getenv("POLYHIT_ISA");
    if (!env || !*env) return;
    const auto isa = polyhit::parse_isa(env);
    if (isa && *isa != polyhit::Isa::best && !polyhit::is_supported(*isa))
      GTEST_SKIP() << "POLYHIT_ISA=" << env << ": this CPU or this build lacks it, so the forced run is skipped";
  }
};

[[maybe_unused]] ::testing::Environment* const forced_isa = ::testing::AddGlobalTestEnvironment(new ForcedIsa);

}  // namespace
