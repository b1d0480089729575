// polyhit/simd/triple.hpp: the scalar triple product n.(y x z), in one fixed order of
// operations so that every test that uses it rounds the same way on every ISA.
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
inline typename lanes<Arch>::F triple(const typename lanes<Arch>::F (&n)[3], const typename lanes<Arch>::F (&y)[3],
                                      const typename lanes<Arch>::F (&z)[3]) {
  return n[0] * (y[1] * z[2] - y[2] * z[1]) + n[1] * (y[2] * z[0] - y[0] * z[2]) + n[2] * (y[0] * z[1] - y[1] * z[0]);
}

}  // namespace polyhit::simd
