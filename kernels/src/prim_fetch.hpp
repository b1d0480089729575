// prim_fetch.hpp (internal): what a kernel body calls prim(field) and prim.slot(i, field),
// in each layout. Included only by the per-ISA translation units.
#pragma once

#include "polyhit/simd/lanes.hpp"
#include "prepared.hpp"

namespace polyhit::detail {

using simd::lanes;

// Ray packets: one primitive, broadcast to every lane.
template <class Arch>
struct BroadcastPrim {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  const float* head;
  const float* slots;
  int slot_floats;
  int count;
  F operator()(int field) const { return F(head[field]); }
  F slot(int i, int field) const { return F(slots[i * slot_floats + field]); }
  // where the fields are, for the sheared space's per-lane permute (simd/lane_permute.hpp)
  const float* address(int field) const { return head + field; }
  const float* slot_address(int i, int field) const { return slots + i * slot_floats + field; }
  int max_count() const { return count; }
  M live(int i) const { return M(i < count); }
};

// Primitive lanes: W primitives of one SoA block, one per lane (stride block_lanes).
template <class Arch>
struct LanePrims {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  using I = typename lanes<Arch>::I;
  const float* head;
  const float* slots;
  int slot_floats;
  int count;
  I counts;
  F operator()(int field) const { return simd::load_lanes<Arch>(head + field * block_lanes); }
  F slot(int i, int field) const { return simd::load_lanes<Arch>(slots + (i * slot_floats + field) * block_lanes); }
  int max_count() const { return count; }
  M live(int i) const { return int_less(I(i), counts); }

  static M int_less(I a, I b) {
    if constexpr (std::is_same_v<Arch, simd::scalar_arch>) return a < b;
    else return xsimd::bool_cast(a < b);
  }
};

}  // namespace polyhit::detail
