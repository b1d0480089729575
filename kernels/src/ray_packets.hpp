// ray_packets.hpp (internal): Layout::ray_packets, W rays in the lanes and each primitive
// broadcast in turn. Included only by the per-ISA translation units.
#pragma once

#include "exact_ordering.hpp"
#include "prim_fetch.hpp"
#include "ray_plumbing.hpp"
#include "soup_box.hpp"

namespace polyhit::detail {

using simd::lanes;

// One packet against the primitives [first, last): closest hit (the Best per lane) or any hit.
template <class Method, bool Cull, bool AnyHit, class Arch>
Best<Arch> trace_packet(const Prepared& P, std::size_t first, std::size_t last, const simd::RayLanes<Arch>& lanes_in,
                        typename lanes<Arch>::M valid, int key, typename lanes<Arch>::M& any) {
  using M = typename lanes<Arch>::M;
  using I = typename lanes<Arch>::I;
  const auto rd = Method::prepare(lanes_in, key);
  Best<Arch> best;
  if constexpr (AnyHit) {
    M todo = valid;
    for (std::size_t p = first; p < last && simd::any(todo); ++p) {
      const BroadcastPrim<Arch> prim{P.head.data() + p * P.head_floats, P.slots.data() + P.slot_offset[p],
                                     P.slot_floats, P.count[p]};
      simd::Candidate<Arch> c;
      todo = todo & !Method::template test<Cull, Arch>(todo, rd, prim, P.key[p], c);
    }
    any = valid & !todo;
  } else {
    // the rays for the exact-order hooks, spilled once per packet when first needed (only
    // named, not built, for the other methods)
    [[maybe_unused]] std::conditional_t<exact_order<Method>, std::optional<simd::SpilledRays<Arch>>, char> spilled{};
    // a packet whose lanes are all invalid, or all outside automatic's soup box, skips the loop
    if (simd::none(valid)) last = first;
    for (std::size_t p = first; p < last; ++p) {
      const BroadcastPrim<Arch> prim{P.head.data() + p * P.head_floats, P.slots.data() + P.slot_offset[p],
                                     P.slot_floats, P.count[p]};
      simd::Candidate<Arch> c;
      const M hit = Method::template test<Cull, Arch>(valid, rd, prim, P.key[p], c);
      // perform closest test: strict, so the lowest index wins a tie
      M closer;
      if constexpr (exact_order<Method>) {
        closer = exact_closer<Method, Arch>(hit, c, I(static_cast<std::int32_t>(p)), best, P, [&](std::size_t j) {
          if (!spilled) spilled.emplace(lanes_in);  // once per packet, and only if needed
          return (*spilled)[j];
        });
      } else {
        closer = hit & (c.t < best.t);
      }
      best.t = simd::select(closer, c.t, best.t);
      best.U = simd::select(closer, c.U, best.U);
      best.V = simd::select(closer, c.V, best.V);
      best.den = simd::select(closer, c.den, best.den);
      best.prim = simd::select_int(closer, I(static_cast<std::int32_t>(p)), best.prim);
      if constexpr (Method::reports_fan) best.fan = simd::select_int(closer, c.fan, best.fan);
    }
    if constexpr (exact_order<Method>) {
      if (!spilled) spilled.emplace(lanes_in);
      finish_exact<Method, Arch>(P, *spilled, best);
    } else {
      // finalize: one division per ray for u and v (0/1 on a miss)
      best.U = best.U / best.den;
      best.V = best.V / best.den;
    }
  }
  return best;
}

// Lane j's results, written to ray i: prim -1 is no_hit, and a miss already holds
// t = inf, u = v = 0 (the initial Best).
template <class Method, bool AnyHit, class Arch>
void scatter(const Job& job, const Best<Arch>& best, typename lanes<Arch>::M any, const std::uint32_t* idx,
             std::size_t n) {
  constexpr std::size_t W = lanes<Arch>::width;
  if constexpr (AnyHit) {
    bool hit[W];
    simd::store_mask_lanes<Arch>(hit, any);
    for (std::size_t j = 0; j < n; ++j) emit_occluded(job, idx[j], hit[j]);
  } else {
    // U and V already hold u and v (trace_packet divides)
    const auto s = best.spill();
    for (std::size_t j = 0; j < n; ++j)
      if (s.prim[j] < 0) emit_miss(job, idx[j]);
      else emit_hit<Method>(job, idx[j], s.t[j], s.U[j], s.V[j], static_cast<std::uint32_t>(s.prim[j]),
                Method::reports_fan ? static_cast<std::uint32_t>(s.fan[j]) : 0u);
  }
}

template <class Method, bool Cull, bool AnyHit, class Arch>
POLYHIT_FLATTEN void run_ray_packets(const Job& job) {
  using L = lanes<Arch>;
  using M = typename L::M;
  constexpr std::size_t W = L::width;
  const Prepared& P = *job.prims;
  const RayView& r = job.rays;
  std::uint32_t idx[W];
  // Rays of packets whose valid lanes span several buckets wait here, 256 at a time, and
  // then go through the bucketing path, which regroups them into packets of one bucket.
  constexpr std::size_t pending_max = 256;
  std::uint32_t pending[pending_max + W];
  std::size_t pending_count = 0;
  const auto on_invalid = miss_writer<AnyHit>(job);
  const bool bucket = buckets_by_axis<Method, Arch>(job.last - job.first);
  const auto flush = [&] {
    for_each_packet<W>(r, pending, pending_count, true, on_invalid, [&](const std::uint32_t* ids, std::size_t m, int k) {
      RayPacket<Arch> bucket;
      bucket.gather(r, ids, m);
      M any(false);
      const simd::RayLanes<Arch> lanes_in = bucket.lanes_();
      M valid = simd::load_mask_lanes<Arch>(bucket.valid);
      if (job.soup_box) valid = may_reach_box<Method, Arch>(lanes_in, valid, *job.soup_box);
      const Best<Arch> best = trace_packet<Method, Cull, AnyHit, Arch>(P, job.first, job.last, lanes_in, valid, k, any);
      scatter<Method, AnyHit, Arch>(job, best, any, ids, m);
    });
    pending_count = 0;
  };
  // The fast path: W consecutive rays straight from the caller's arrays (a tail is
  // copied out first, so nothing past the end is read). A test that buckets rays by axis
  // takes it only when the packet's valid rays share one bucket. The pointers are read
  // once, into a local copy: the stores into the caller's arrays could alias the Job, so
  // the compiler would otherwise reload them through it for every packet.
  const RayView rays = r;
  const std::size_t count = rays.count;
  const HitView h = job.hits;
  const bool store_packets = h.t && h.u && h.v && h.prim && (h.fan || !Method::reports_fan) && !job.keep_closer;
  for (std::size_t base = 0; base < count; base += W) {
    const std::size_t n = count - base < W ? count - base : W;
    // the rays' indices, for the paths that write ray by ray (not the full packet's stores)
    const auto fill_idx = [&] {
      for (std::size_t j = 0; j < W; ++j) idx[j] = static_cast<std::uint32_t>(base + (j < n ? j : 0));
    };
    simd::RayLanes<Arch> lanes_in;
    M valid;
    if (n == W) {
      const float* const src[8] = {rays.org_x, rays.org_y, rays.org_z, rays.dir_x,
                                   rays.dir_y,  rays.dir_z, rays.tnear, rays.tfar};
      for (int a = 0; a < 3; ++a)
        lanes_in.o[a] = simd::load_unaligned_lanes<Arch>(src[a] + base),
        lanes_in.d[a] = simd::load_unaligned_lanes<Arch>(src[3 + a] + base);
      lanes_in.tnear = simd::load_unaligned_lanes<Arch>(src[6] + base);
      lanes_in.tfar = simd::load_unaligned_lanes<Arch>(src[7] + base);
      valid = valid_lanes<Arch>(lanes_in);
    } else {
      fill_idx();
      RayPacket<Arch> packet;
      packet.gather(r, idx, n);
      lanes_in = packet.lanes_();
      valid = simd::load_mask_lanes<Arch>(packet.valid) & valid_lanes<Arch>(lanes_in);
    }
    int key = 0;
    if (bucket) key = uniform_axis_key<Arch>(lanes_in, valid);
    if (key < 0) {
      for (std::size_t j = 0; j < n; ++j) pending[pending_count++] = static_cast<std::uint32_t>(base + j);
      if (pending_count >= pending_max) flush();
      continue;
    }
    if (job.soup_box) valid = may_reach_box<Method, Arch>(lanes_in, valid, *job.soup_box);
    M any(false);
    const Best<Arch> best = trace_packet<Method, Cull, AnyHit, Arch>(P, job.first, job.last, lanes_in, valid, key, any);
    if constexpr (!AnyHit) {
      if (n == W && store_packets) {
        simd::store_unaligned_lanes<Arch>(h.t + base, best.t);
        simd::store_unaligned_lanes<Arch>(h.u + base, best.U);
        simd::store_unaligned_lanes<Arch>(h.v + base, best.V);
        simd::store_unaligned_int_lanes<Arch>(h.prim + base, best.prim);
        if (h.fan) simd::store_unaligned_int_lanes<Arch>(h.fan + base, best.fan);
        continue;
      }
    }
    fill_idx();
    scatter<Method, AnyHit, Arch>(job, best, any, idx, n);
  }
  if (pending_count) flush();
}

}  // namespace polyhit::detail
