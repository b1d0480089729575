// polyhit/simd/lane_decisions.hpp: the exact tests' way out of SIMD, for the lanes their
// float filter cannot certify: each such lane's ray is spilled and decided by a scalar
// function, and its answer goes back into the lanes.
#pragma once

#include <cstddef>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/spilled_rays.hpp"

namespace polyhit::simd {

// A packet's answers: which lanes hit, their t and the bound on its error.
template <class Arch>
struct LaneAnswers {
  typename lanes<Arch>::M accept;
  typename lanes<Arch>::F t, err;
};

// For each lane j in `which`: d = decide(ray j, j), with d.hit, d.t and d.t_err, which
// replace lane j of the answers. By value in and out: the callers keep their answers in
// registers, and a reference into this rare call would make them live in memory on every
// iteration of the loop around it.
template <class Arch, class Decide>
LaneAnswers<Arch> decide_each_lane(typename lanes<Arch>::M which, const RayLanes<Arch>& r, LaneAnswers<Arch> in,
                                   Decide&& decide) {
  constexpr std::size_t W = lanes<Arch>::width;
  bool lane[W], out[W];
  store_mask_lanes<Arch>(lane, which);
  store_mask_lanes<Arch>(out, in.accept);
  const SpilledRays<Arch> ray(r);
  LaneArray<Arch> t(in.t), err(in.err);
  for (std::size_t j = 0; j < W; ++j) {
    if (!lane[j]) continue;
    const auto d = decide(ray[j], j);
    out[j] = d.hit, t[j] = d.t, err[j] = d.t_err;
  }
  return {load_mask_lanes<Arch>(out), t.get(), err.get()};
}

}  // namespace polyhit::simd
