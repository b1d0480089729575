// polyhit/simd/scalar_ray.hpp: one ray as plain floats, for the scalar halves of the
// tests (the exact fallbacks and refinement) and the drivers' exact-order hooks.
#pragma once

namespace polyhit::simd {

// The floats are taken exactly; tnear and tfar are already clamped to finite values.
struct ScalarRay {
  float o[3], d[3], tnear, tfar;
};

}  // namespace polyhit::simd
