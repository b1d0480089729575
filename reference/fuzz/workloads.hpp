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

// ---- the pieces, for the sweeps ----
// Rays from inside a closed sphere (near its centre) at the targets: one crossing each.
scenes::RaySet from_inside(const std::vector<Vec3>& targets, Vec3 centre, float jitter, scenes::Rng& rng);
// The targets that keep `margin` inside the grid's square [lo, lo + 1]^2.
std::vector<Vec3> inner(const std::vector<Vec3>& pts, Vec3 lo, float margin);
// Rays at the targets from 2 away, on either side of their plane (normal z), at least
// 0.2 in cos from grazing.
scenes::RaySet through_plane(const std::vector<Vec3>& targets, scenes::Rng& rng);
// The surface for edge/vertex/far, moved by `offset`, with n rays at its shared edges or
// vertices: a closed sphere of triangles, or a grid of quads for polygons.
Case boundary_case(Prims prims, const std::string& name, bool vertices, Vec3 offset, std::size_t n, scenes::Rng& rng);

}  // namespace polyhit::fuzz
