// exact_ordering.hpp (internal): the drivers' side of the exact-order methods
// (polyhit/method.hpp's ExactOrderMethod): ordering two hits exactly, and the final hit's
// t, u, v and fan. Included only by the per-ISA translation units.
#pragma once

#include <optional>

#include "polyhit/method.hpp"
#include "polyhit/simd/spilled_rays.hpp"
#include "prepared.hpp"
#include "ray_plumbing.hpp"

namespace polyhit::detail {

using simd::lanes;

// ---- exact ordering: methods with exact_order (triangle::Exact) ----
// Their candidates carry t~ and a bound on |t~ - t| (in U). Two hits are ordered by the
// bounds where those are apart, else exactly by Method::order_t; the closest one's t, u
// and v come from Method::refine.
// (polyhit::exact_order, in polyhit/method.hpp)

namespace {
// The exact order: whether hit (t_p, bound U_p) on primitive p beats (t_q, U_q) on q, the
// smaller exact t, ties to the lower prim. The bounds decide where they are apart; else
// Method::order_t.
template <class Method>
bool exact_beats(const simd::ScalarRay& ray, const Prepared& P, std::int32_t p, float tp, float Up,
                 std::int32_t q, float tq, float Uq) {
  if (tp + Up < tq - Uq) return true;
  if (tp - Up > tq + Uq) return false;
  if (const int order = Method::order_t(ray, P.record(std::size_t(p)), P.record(std::size_t(q)))) return order < 0;
  return p < q;
}

// A hit's t, u, v and fan, from Method::refine.
template <class Method>
void finish_lane(const Prepared& P, const simd::ScalarRay& ray, std::int32_t prim, float& t, float& u,
                 float& v, std::int32_t& fan) {
  std::uint32_t f = 0;
  Method::refine(ray, P.record(std::size_t(prim)), t, u, v, f);
  fan = static_cast<std::int32_t>(f);
}
}  // namespace

// exact_closer's lanes whose bounds overlap, one by one: out of line, so that the loop
// around exact_closer keeps its values in registers.
template <class Method, class Arch, class RayOf>
[[gnu::noinline]] typename lanes<Arch>::M exact_closer_lanes(typename lanes<Arch>::M unsure,
                                                            typename lanes<Arch>::M sure, typename lanes<Arch>::F ct,
                                                            typename lanes<Arch>::F cU, typename lanes<Arch>::I pid,
                                                            const typename Best<Arch>::Spilled& s, const Prepared& P,
                                                            RayOf& ray_of) {
  constexpr std::size_t W = lanes<Arch>::width;
  bool lane[W], out[W];
  alignas(64) std::int32_t p[W];
  simd::store_mask_lanes<Arch>(lane, unsure);
  simd::store_mask_lanes<Arch>(out, sure);
  simd::store_int_lanes<Arch>(p, pid);
  const simd::LaneArray<Arch> t(ct), U(cU);
  for (std::size_t j = 0; j < W; ++j)
    if (lane[j]) out[j] = s.prim[j] < 0 || exact_beats<Method>(ray_of(j), P, p[j], t[j], U[j], s.prim[j], s.t[j], s.U[j]);
  return simd::load_mask_lanes<Arch>(out);
}

// The lanes where candidate (c, pid) beats best (exact_beats). ray_of(j) is lane j's ray.
template <class Method, class Arch, class RayOf>
typename lanes<Arch>::M exact_closer(typename lanes<Arch>::M hit, const simd::Candidate<Arch>& c,
                                     typename lanes<Arch>::I pid, const Best<Arch>& best, const Prepared& P,
                                     RayOf&& ray_of) {
  using M = typename lanes<Arch>::M;
  // best.t = inf, best.U = 0 where there is no hit yet
  const M sure = hit & (c.t + c.U < best.t - best.U);
  const M unsure = simd::and_not(hit, sure | (c.t - c.U > best.t + best.U));
  if (simd::none(unsure)) [[likely]] return sure;
  return exact_closer_lanes<Method, Arch>(unsure, sure, c.t, c.U, pid, best.spill(), P, ray_of);
}

namespace {
template <class Method>
void emit_hit(const Job& job, std::size_t i, float t, float u, float v, std::uint32_t prim, std::uint32_t fan) {
  const HitView& h = job.hits;
  if (job.keep_closer) {
    bool closer = beats_written(h, i, t, prim);
    // correctly rounded t keeps exact order but for equal floats: those are ordered exactly
    // (when the written hit is one of this soup's primitives)
    if constexpr (exact_order<Method>)
      if (t == h.t[i] && h.prim[i] < job.prims->prims)
        closer = exact_beats<Method>(scalar_ray(job.rays, i), *job.prims, std::int32_t(prim), t, 0.f,
                                     std::int32_t(h.prim[i]), h.t[i], 0.f);
    if (!closer) return;
  }
  write_hit(h, i, t, u, v, prim, fan);
}
}  // namespace

// How a method refines several final hits at once: from lanes (Method::refine_packet), or
// from spilled rays and records (Method::refine_lanes); else one by one (finish_lane).
template <class Method, class Arch>
inline constexpr bool refines_packets = requires { &Method::template refine_packet<Arch>; };
template <class Method, class Arch>
inline constexpr bool refines_lanes = requires { &Method::template refine_lanes<Arch>; };

// Method::refine_packet over the soup's primitive data.
template <class Method, class Arch>
void refine_packet_of(const Prepared& P, const simd::RayLanes<Arch>& rays, typename lanes<Arch>::I prim,
                      typename lanes<Arch>::F& t, typename lanes<Arch>::F& u, typename lanes<Arch>::F& v) {
  Method::template refine_packet<Arch>(rays, prim, P.head.data(), P.head.size(), std::size_t(P.head_floats), t, u, v);
}

// Method::refine_lanes for the first n <= W lanes: lane j's ray rays[j] hit prim[j] (none
// where prim[j] < 0).
template <class Method, class Arch>
void refine_lanes_of(const Prepared& P, std::size_t n, const simd::ScalarRay* rays, const std::int32_t* prim,
                     float* t, float* u, float* v, std::int32_t* fan) {
  constexpr std::size_t W = lanes<Arch>::width;
  simd::PrimRecord record[W];
  const simd::PrimRecord* prims[W];
  for (std::size_t j = 0; j < n && j < W; ++j) {
    prims[j] = nullptr;
    if (prim[j] >= 0) record[j] = P.record(std::size_t(prim[j])), prims[j] = &record[j];
  }
  Method::template refine_lanes<Arch>(n, rays, prims, t, u, v, fan);
}

// The same for a method that refines a packet's hits from the lanes (refines_packets):
// no fan, and a miss keeps t = inf, U = V = 0 (the initial Best).
template <class Method, class Arch>
[[gnu::noinline]] Best<Arch> finish_exact_packet(const Prepared& P, const simd::RayLanes<Arch>& rays, Best<Arch> best) {
  refine_packet_of<Method, Arch>(P, rays, best.prim, best.t, best.U, best.V);
  return best;
}

// The exact t, u, v and fan of each lane's closest hit (u = v = 0 on a miss, as for the others).
template <class Method, class Arch>
[[gnu::noinline]] Best<Arch> finish_exact(const Prepared& P, const simd::SpilledRays<Arch>& ray, Best<Arch> best) {
  auto s = best.spill();
  constexpr std::size_t W = lanes<Arch>::width;
  for (std::size_t j = 0; j < W; ++j)
    if (s.prim[j] < 0) s.U[j] = s.V[j] = 0.f;
  if constexpr (refines_lanes<Method, Arch>) {
    refine_lanes_of<Method, Arch>(P, W, ray.ray, s.prim, s.t, s.U, s.V, s.fan);
  } else {
    for (std::size_t j = 0; j < W; ++j)
      if (s.prim[j] >= 0) finish_lane<Method>(P, ray[j], s.prim[j], s.t[j], s.U[j], s.V[j], s.fan[j]);
  }
  best.t = simd::load_lanes<Arch>(s.t);
  best.fan = simd::load_int_lanes<Arch>(s.fan);
  best.U = simd::load_lanes<Arch>(s.U);
  best.V = simd::load_lanes<Arch>(s.V);
  return best;
}

}  // namespace polyhit::detail
