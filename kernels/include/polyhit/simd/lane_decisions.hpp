// polyhit/simd/lane_decisions.hpp: the exact tests' way out of SIMD, for the lanes their
// float filter cannot certify: each such lane's ray is spilled and decided by a scalar
// function, and its answer goes back into the lanes.
#pragma once

#include <cstddef>

#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/spilled_rays.hpp"

namespace polyhit::simd {

// For each lane j in `which`: d = decide(ray j, j), with d.hit, d.t and d.t_err, which
// replace lane j of accept, hit.t and hit.U (the exact tests keep the bound on t in U).
template <class Arch, class Decide>
void decide_each_lane(typename lanes<Arch>::M which, const RayLanes<Arch>& r, typename lanes<Arch>::M& accept,
                      Candidate<Arch>& hit, Decide&& decide) {
  constexpr std::size_t W = lanes<Arch>::width;
  bool lane[W], out[W];
  store_mask_lanes<Arch>(lane, which);
  store_mask_lanes<Arch>(out, accept);
  const SpilledRays<Arch> ray(r);
  LaneArray<Arch> t(hit.t), err(hit.U);
  for (std::size_t j = 0; j < W; ++j) {
    if (!lane[j]) continue;
    const auto d = decide(ray[j], j);
    out[j] = d.hit, t[j] = d.t, err[j] = d.t_err;
  }
  accept = load_mask_lanes<Arch>(out);
  hit.t = t.get();
  hit.U = err.get();
}

}  // namespace polyhit::simd
