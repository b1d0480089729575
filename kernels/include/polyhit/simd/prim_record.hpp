// polyhit/simd/prim_record.hpp: one primitive's stored data, as the scalar hooks of the
// exact tests read it (order_t, refine): its fixed fields, and for polygons its vertex
// slots and vertex count.
#pragma once

namespace polyhit::simd {

struct PrimRecord {
  const float* head;
  const float* slots;  // null for triangles
  int count;           // vertices (0 for triangles)
};

}  // namespace polyhit::simd
