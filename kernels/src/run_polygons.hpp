// run_polygons.hpp (internal): the polygon kernels for one architecture.
#pragma once

#include "scene_drivers.hpp"
#include "polyhit/polygon/crossing.hpp"
#include "polyhit/polygon/fan_barycentric.hpp"
#include "polyhit/polygon/halfspace.hpp"
#include "polyhit/polygon/winding.hpp"
#include "polyhit/polygon/winding_angle.hpp"
#include "polyhit/tests.hpp"

namespace polyhit::detail {

template <class Arch>
void run_polygons(const Job& job) {
  switch (static_cast<PolygonTest>(job.test)) {
    case PolygonTest::winding_angle: return run_method<polygon::WindingAngle, Arch>(job);
    case PolygonTest::winding: return run_method<polygon::Winding, Arch>(job);
    case PolygonTest::crossing: return run_method<polygon::Crossing, Arch>(job);
    case PolygonTest::halfspace: return run_method<polygon::Halfspace, Arch>(job);
    case PolygonTest::fan_barycentric: return run_method<polygon::FanBarycentric, Arch>(job);
  }
}

}  // namespace polyhit::detail
