// reference/embree/embree_scene.hpp: Embree 3 on the same scenes as polyhit, with its hits
// mapped back into polyhit's HitView.
//
// Embree's default triangle test is Moller-Trumbore with tnear < t <= tfar (tnear is
// exclusive) and an approximate reciprocal; RTC_SCENE_FLAG_ROBUST switches to a Plucker
// test with a tolerance, inclusive at both ends. The fuzz compares on polyhit's inclusive
// rule and calls every disagreement at t == tnear exactly a `boundary` case.
//
// Rays Embree itself rejects (a non-finite origin or direction component, a NaN tnear or
// tfar: its RayK::valid, asserted in Debian's build) are not sent to it and miss.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "polyhit/types.hpp"
#include "scenes/scenes.hpp"

namespace polyhit::embree {

enum class Mode { normal, robust };
enum class Api { one, four, eight, sixteen, stream };  // rtcIntersect1/4/8/16, rtcIntersect1M

const char* to_string(Mode m);  // "default", "robust"
const char* to_string(Api a);   // "1", "4", "8", "16", "1M"
bool parse(const std::string& s, Mode& m);
bool parse(const std::string& s, Api& a);

// The process's one Embree device (threads=1). `isa` ("", "sse2", "sse4.2", "avx",
// "avx2", "avx512") forces Embree's ISA; the first call fixes it for the process.
void init_device(const std::string& isa = "");

// How polyhit primitives become Embree primitives.
//   triangles: one RTC triangle each.
//   polygons:  polyhit::triangulate: convex ones as a fan from vertex 0, concave simple
//              ones by ear clipping;
//              prim_of maps every Embree triangle back to its polygon, fan_of to the fan
//              triangle (meaningful for convex polygons). Self-intersecting polygons are
//              left out: the oracle alone judges them.
//   quads:     4-gons as RTC quads (only for all-quad meshes).
enum class Shape { triangles, polygons, quads };

class Scene {
 public:
  Scene(const scenes::Mesh& mesh, Shape shape, Mode mode);
  ~Scene();
  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;

  // Closest hit, into polyhit's convention (prim = no_hit and t = inf on a miss).
  void intersect(const RayView& rays, const HitView& hits, Api api) const;
  // Any hit (rtcOccluded1 for Api::one, rtcOccluded16 otherwise).
  void occluded(const RayView& rays, std::span<std::uint8_t> out, Api api) const;

  // Every hit along each ray, found the way callers loop without an all-hits query: the
  // closest hit, then again from just past it (tnear = t + 2^-20 (1 + |t|)) until a miss,
  // with rtcIntersect1. counts[i] = the hits ray i met, at most `limit`. The epsilon is
  // the loop's weak point: two sheets closer than it lose one, and without it rounding
  // finds the same hit again and again.
  void hits_by_requery(const RayView& rays, std::span<std::uint32_t> counts, std::uint32_t limit = 1000) const;

  // Polygons Embree was given (false: self-intersecting, or degenerate, so left out).
  const std::vector<bool>& included() const { return included_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<bool> included_;
};

}  // namespace polyhit::embree
