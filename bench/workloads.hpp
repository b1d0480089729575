// bench/workloads.hpp: the benchmark's scenes and ray batches.
#pragma once

#include <string>

#include "scenes/scenes.hpp"

namespace polyhit::bench {

enum class Workload { hit_heavy, miss_heavy, mixed };
enum class Coherence { coherent, incoherent };
const char* to_string(Workload w);
const char* to_string(Coherence c);

inline constexpr std::size_t batch = 4096;

// K random triangles in the unit cube (well shaped), or 16 convex n-gons.
scenes::Mesh triangle_scene(int k);
scenes::Mesh polygon_scene(int n);
// The scene-model family's soups: K well-shaped triangles (or convex octagons) spread
// over the unit cube, each shrunk about its centroid by min(1, 2 / cbrt(K)), so that a ray
// meets a similar number of them at every K (and a BVH has something to prune).
scenes::Mesh model_scene(int k, bool octagons = false);
// tests/data/spot.obj (Keenan Crane, CC0), 5,856 triangles.
scenes::Mesh spot_mesh();

// 4096 rays: hit-heavy (every ray aimed at a point inside a primitive), miss-heavy (2%
// of them), mixed (50%). Coherent rays leave one camera point in the order of a Morton
// curve over their image-plane targets, like the primary rays of a small tile;
// incoherent rays leave random points of a sphere around the scene, shuffled.
scenes::RaySet rays(const scenes::Mesh& m, Workload w, Coherence c, std::uint64_t seed);

}  // namespace polyhit::bench
