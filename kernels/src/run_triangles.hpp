// run_triangles.hpp (internal): the triangle kernels for one architecture.
#pragma once

#include "scene_drivers.hpp"
#include "polyhit/tests.hpp"
#include "polyhit/triangle/barycentric.hpp"
#include "polyhit/triangle/halfspace.hpp"
#include "polyhit/triangle/moller_trumbore.hpp"
#include "polyhit/triangle/watertight.hpp"

namespace polyhit::detail {

template <class Arch>
void run_triangles(const Job& job) {
  switch (static_cast<TriangleTest>(job.test)) {
    case TriangleTest::barycentric: return run_method<triangle::Barycentric, Arch>(job);
    case TriangleTest::halfspace: return run_method<triangle::Halfspace, Arch>(job);
    case TriangleTest::moller_trumbore: return run_method<triangle::MollerTrumbore, Arch>(job);
    case TriangleTest::watertight: return run_method<triangle::Watertight, Arch>(job);
  }
}

}  // namespace polyhit::detail
