// job.hpp (internal): one query, as handed from the public API to an ISA's kernels.
#pragma once

#include <cstdint>

#include "polyhit/all_hits.hpp"
#include "polyhit/types.hpp"

namespace polyhit::detail {

struct Prepared;
struct Blocks;
struct SceneBox;
struct EmbreeBvh;

// Where a job that wants every hit sends them: add() for each hit of ray `ray`, in no
// particular order, then end_ray(ray) once per ray that reached the kernels. Defined in
// the generic translation units (never inlined into a per-ISA one). The destructor is
// the key function, defined in all_hits.cpp: so the type's vtable and typeinfo live
// there alone, not in every per-ISA translation unit (isa_symbols_are_private).
struct HitSink {
  virtual void add(std::size_t ray, const HitRecord& hit) = 0;
  virtual void end_ray(std::size_t ray) = 0;

 protected:
  virtual ~HitSink();
};

// Which scene model runs the job (Model without `automatic`).
enum class SceneModel { soup, blocks, embree };

enum class PrimKind { triangles, polygons };

struct Job {
  PrimKind kind;
  int test;          // a TriangleTest or PolygonTest, as int
  bool cull;
  bool any_hit;      // occluded() rather than intersect()
  bool prim_lanes;   // Layout::primitive_lanes rather than ray_packets
  SceneModel model;
  const Prepared* prims;
  const Blocks* spatial;      // blocks and embree: the Morton-ordered blocks with boxes
  float extent;               // blocks and embree: the scene's largest |coordinate|
  const EmbreeBvh* bvh;       // embree
  RayView rays;
  HitView hits;               // intersect()
  std::uint8_t* occluded;     // occluded()
  // A leaf call (query.hpp's PrimRange overloads): the soup's primitives [first, last),
  // and with keep_closer only a hit closer than the caller's is written, no miss.
  std::size_t first = 0, last = 0;
  bool keep_closer = false;
  HitSink* sink = nullptr;  // all hits (all_hits.hpp), rather than the closest or any
  bool even_odd = false;    // Fill::even_odd, for the polygon tests that read it (Method::EvenOdd)
  // Ray packets of automatic's soup and of the blocks and embree models: the soup's
  // padded box, which a packet's rays are tested against first (soup_box.hpp); null for
  // brute force
  const SceneBox* scene_box = nullptr;
  // automatic's embree model: its coherent ray packets take the blocks' packet path over
  // the model's own blocks (scene_drivers.hpp, coherent_max_blocks)
  bool coherent_blocks = false;
};

// Run a job with the kernels of one architecture. The per-ISA translation units
// (generated from instantiate.cpp.in, one per ISA and kind) hold the only explicit
// instantiations; everyone else sees these declarations, so an AVX-512 body is never
// inlined into code that runs on a CPU without AVX-512.
template <class Arch>
void run_triangles(const Job& job);
template <class Arch>
void run_polygons(const Job& job);

// The functor xsimd::dispatch calls (and the forced-ISA path calls directly).
struct RunKernels {
  template <class Arch>
  void operator()(Arch, const Job& job) const;
};

}  // namespace polyhit::detail
