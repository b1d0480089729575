// polyhit/method.hpp: what an intersection method is, as C++20 concepts.
//
// A method is a struct of static members, written once over lanes<Arch> (simd/lanes.hpp):
//   buckets_rays_by_axis  the drivers hand it packets whose rays share one ray_axis_key
//   buckets_rays_from     (optional) the same from this many primitives per call on,
//                         on ISAs without a lane permute (simd/lane_permute.hpp)
//   groups_prims_by_axis  pack() returns a per-primitive key that test() is given
//   reports_fan           test() sets Candidate::fan (polygons: the fan triangle), or
//                         for the exact-order methods (below), refine does
//   prepare(ray, key)     per-ray set-up, hoisted out of the primitive loop
//   pack(...)             the primitive's floats, once per soup; returns its key
//   test<Cull, Arch>(valid, ray data, fetch, key, candidate)
//                         the lanes that hit, with t, U, V, den (u = U/den) in candidate
// The fetch is how a body reads the packed floats: fetch(field) for the fixed fields,
// fetch.slot(i, field) for vertex i's (polygons), fetch.max_count() and fetch.live(i).
// The drivers provide one per layout (a primitive broadcast, or a primitive per lane).
// Registering a method is one line in polyhit/tests.hpp.
#pragma once

#include <array>
#include <concepts>
#include <cstdint>

#include "polyhit/polygon/geometry.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/prim_record.hpp"
#include "polyhit/simd/scalar_ray.hpp"
#include "polyhit/types.hpp"

namespace polyhit {

namespace simd {
// The fetch interface, as a type the concepts can call a body with (never defined).
template <class Arch>
struct FetchArchetype {
  typename lanes<Arch>::F operator()(int field) const;
  typename lanes<Arch>::F slot(int i, int field) const;
  int max_count() const;
  typename lanes<Arch>::M live(int i) const;
};
}  // namespace simd

template <class M>
concept IntersectionMethod =
    requires(const simd::RayLanes<simd::scalar_arch>& ray, const simd::FetchArchetype<simd::scalar_arch>& fetch,
             simd::Candidate<simd::scalar_arch>& hit) {
      { M::buckets_rays_by_axis } -> std::convertible_to<bool>;
      { M::groups_prims_by_axis } -> std::convertible_to<bool>;
      { M::reports_fan } -> std::convertible_to<bool>;
      M::prepare(ray, 0);
      { M::template test<false, simd::scalar_arch>(true, M::prepare(ray, 0), fetch, 0, hit) } -> std::same_as<bool>;
      { M::template test<true, simd::scalar_arch>(true, M::prepare(ray, 0), fetch, 0, hit) } -> std::same_as<bool>;
    };

// A triangle method packs field_count floats per triangle from its three corners.
template <class M>
concept TriangleMethod = IntersectionMethod<M> && requires(const std::array<Vec3, 3>& corners, float* out) {
  { M::field_count } -> std::convertible_to<int>;
  { M::pack(corners, out) } -> std::same_as<int>;
};

// A polygon method packs head_count floats per polygon, and slot_count per vertex
// (slot n repeats vertex 0, so edge i is slots i and i + 1).
template <class M>
concept PolygonMethod =
    IntersectionMethod<M> && requires(const polygon::Geometry& g, float* head, float* slots) {
      { M::head_count } -> std::convertible_to<int>;
      { M::slot_count } -> std::convertible_to<int>;
      { M::pack(g, head, slots) } -> std::same_as<int>;
    };

// An exact-order method (triangle::Exact, polygon::Exact) carries t~ and a bound on
// |t~ - t| in Candidate::U, and gives the drivers two scalar hooks over one ray and the
// primitives' stored data: order_t, the sign of t_a - t_b, exactly, and refine, the final
// hit's t, u, v and fan.
template <class M>
concept ExactOrderMethod =
    M::exact_order && requires(const simd::ScalarRay& ray, const simd::PrimRecord& a, float& x,
                               std::uint32_t& fan) {
      { M::order_t(ray, a, a) } -> std::same_as<int>;
      M::refine(ray, a, x, x, x, fan);
    };

// Whether the drivers order M's hits by the hooks above.
template <class M>
inline constexpr bool exact_order = requires { requires M::exact_order; };

}  // namespace polyhit
