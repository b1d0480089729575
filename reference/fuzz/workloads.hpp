// reference/fuzz/workloads.hpp: the fuzz's scenes and rays, by workload name.
#pragma once

#include <string>
#include <vector>

#include "scenes/scenes.hpp"

namespace polyhit::fuzz {

enum class Prims { triangles, polygons };

// One scene with its rays. `single_crossing`: every ray's line meets the surface at
// most once within [tnear, tfar] and the surface has no open boundary near the targets,
// so a watertight test must claim every ray that meets it exactly once.
struct Case {
  std::string name;
  scenes::Mesh mesh;
  scenes::RaySet rays;
  bool single_crossing = false;
};

// uniform, hit-heavy, miss-heavy, edge, vertex, grazing, far, degenerate, invalid; and
// for polygons also concave and self-intersecting.
const std::vector<std::string>& workload_names(Prims prims);
// With a `scene`, the workloads that aim at a soup (uniform, hit-heavy, miss-heavy,
// edge, vertex, invalid) use it instead; the others keep their own surfaces.
std::vector<Case> make_workload(Prims prims, const std::string& name, std::size_t rays, std::uint64_t seed,
                                const scenes::Mesh* scene = nullptr);

}  // namespace polyhit::fuzz
