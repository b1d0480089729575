// run_methods.hpp (internal): the kernels of one architecture, dispatched through the
// registry. Each per-ISA translation unit instantiates one of the two (kernels/CMakeLists.txt).
#pragma once

#include "methods.hpp"
#include "scene_drivers.hpp"

namespace polyhit::detail {

template <class Arch>
void run_triangles(const Job& job) {
  with_method(static_cast<TriangleTest>(job.test), [&]<class Method>() { run_method<Method, Arch>(job); });
}

template <class Arch>
void run_polygons(const Job& job) {
  with_method(static_cast<PolygonTest>(job.test), [&]<class Method>() {
    // a method with a fill rule of its choosing runs its even-odd variant for Fill::even_odd
    if constexpr (requires { typename Method::EvenOdd; })
      if (job.even_odd) return run_method<typename Method::EvenOdd, Arch>(job);
    run_method<Method, Arch>(job);
  });
}

}  // namespace polyhit::detail
