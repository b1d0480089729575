// ray_packets.hpp (internal): Layout::ray_packets, W rays in the lanes and each primitive
// broadcast in turn. Included only by the per-ISA translation units.
#pragma once

#include "exact_ordering.hpp"
#include "prim_fetch.hpp"
#include "ray_plumbing.hpp"

namespace polyhit::detail {

using simd::lanes;

// W rays in the lanes against primitives broadcast one at a time, for the closest hit per
// lane (or, with AnyHit, whether there is one). The soup's packets are shown every
// primitive in index order; the blocks model's (scene_drivers.hpp), those of the blocks
// their rays may reach. (Free functions over the caller's prepared rays and Best, not an
// object holding them: the kernels' rare out-of-line paths take the prepared rays by
// reference, and an object's escaping address would keep its Best in memory.)

template <class Arch>
BroadcastPrim<Arch> broadcast_prim(const Prepared& P, std::size_t p) {
  return {P.head.data() + p * P.head_floats, P.slots.data() + P.slot_offset[p], P.slot_floats, P.count[p]};
}

// The rays for the exact-order hooks, spilled once per packet when first needed (only
// named, not built, for the other methods).
template <class Method, class Arch>
struct SpillOnce {
  const simd::RayLanes<Arch>& rays;
  std::conditional_t<exact_order<Method>, std::optional<simd::SpilledRays<Arch>>, char> spilled{};
  const simd::SpilledRays<Arch>& get() {
    if (!spilled) spilled.emplace(rays);
    return *spilled;
  }
};

// Primitive p against the lanes of `valid`: the lanes it hits closer take it. InOrder: the
// primitives come in ascending index order, so a strict < gives a tie in t to the lower
// index; otherwise the index breaks the tie explicitly.
template <class Method, bool Cull, bool InOrder, class Arch, class RayData>
void closest_step(const Prepared& P, std::size_t p, const RayData& rd, typename lanes<Arch>::M valid,
                  Best<Arch>& best, SpillOnce<Method, Arch>& spill) {
  using M = typename lanes<Arch>::M;
  using I = typename lanes<Arch>::I;
  simd::Candidate<Arch> c;
  const M hit = Method::template test<Cull, Arch>(valid, rd, broadcast_prim<Arch>(P, p), P.key[p], c);
  const I pid(static_cast<std::int32_t>(p));
  M closer;
  if constexpr (exact_order<Method>) {
    if (simd::none(hit)) return;
    closer = exact_closer<Method, Arch>(hit, c, pid, best, P, [&](std::size_t j) { return spill.get()[j]; });
  } else if constexpr (InOrder) {
    closer = hit & (c.t < best.t);
  } else {
    closer = hit & ((c.t < best.t) | ((c.t == best.t) & LanePrims<Arch>::int_less(pid, best.prim)));
  }
  best.template take<Method::reports_fan>(closer, c, pid);
}

// Any hit: the lanes of `todo` that primitive p does not hit.
template <class Method, bool Cull, class Arch, class RayData>
typename lanes<Arch>::M unhit_step(const Prepared& P, std::size_t p, const RayData& rd, typename lanes<Arch>::M todo) {
  simd::Candidate<Arch> c;
  return todo & !Method::template test<Cull, Arch>(todo, rd, broadcast_prim<Arch>(P, p), P.key[p], c);
}

// The closest hits, once every primitive is shown: U and V become u and v. (Best by value
// to the out-of-line finish_exact: its address would escape, and the loop before would
// store it at every step.)
template <class Method, class Arch>
void finish_packet(const Prepared& P, SpillOnce<Method, Arch>& spill, Best<Arch>& best) {
  if constexpr (refines_packets<Method, Arch>) {
    best = finish_exact_packet<Method, Arch>(P, spill.rays, best);
  } else if constexpr (exact_order<Method>) {
    // a packet without a hit keeps the initial Best, and spills nothing
    using I = typename lanes<Arch>::I;
    if (simd::none(LanePrims<Arch>::int_less(I(-1), best.prim))) return;
    best = finish_exact<Method, Arch>(P, spill.get(), best);
  } else {
    // one division per ray for u and v (0/1 on a miss)
    best.U = best.U / best.den;
    best.V = best.V / best.den;
  }
}

// One packet against the primitives [first, last): closest hit (the Best per lane) or any hit.
template <class Method, bool AnyHit, class Arch>
Best<Arch> trace_packet(bool cull, const Prepared& P, std::size_t first, std::size_t last,
                        const simd::RayLanes<Arch>& lanes_in, typename lanes<Arch>::M valid, int key,
                        typename lanes<Arch>::M& any) {
  using M = typename lanes<Arch>::M;
  const auto rd = Method::prepare(lanes_in, key);
  Best<Arch> best;
  if constexpr (AnyHit) {
    M todo = valid;
    with_cull(cull, [&]<bool Cull>() {
      for (std::size_t p = first; p < last && simd::any(todo); ++p)
        todo = unhit_step<Method, Cull, Arch>(P, p, rd, todo);
    });
    any = simd::and_not(valid, todo);
  } else {
    SpillOnce<Method, Arch> spill{lanes_in};
    // a packet whose lanes are all invalid, or all outside automatic's soup box, skips the loop
    if (simd::none(valid)) last = first;
    with_cull(cull, [&]<bool Cull>() {
      for (std::size_t p = first; p < last; ++p) closest_step<Method, Cull, true, Arch>(P, p, rd, valid, best, spill);
    });
    finish_packet<Method, Arch>(P, spill, best);
  }
  // a copy, not the named return: that would be the caller's object, whose address goes to
  // scatter, and the loop above would store it at every step
  return Best<Arch>(best);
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

// (internal linkage, as ray_plumbing.hpp's helpers: W alone does not name the ISA, and a
// weak copy could win the link for another; tests/isa_symbols.cmake checks)
namespace {

// A packet's ray indices for the drivers that write ray by ray: the regrouped packet's
// own, or, on the fast path, the W consecutive rays from `base` (filled only when asked).
template <std::size_t W>
struct PacketIds {
  std::uint32_t* buffer;
  const std::uint32_t* given;  // a regrouped packet's, or null
  std::size_t base, n;
  const std::uint32_t* operator()() const {
    if (given) return given;
    for (std::size_t j = 0; j < W; ++j) buffer[j] = static_cast<std::uint32_t>(base + (j < n ? j : 0));
    return buffer;
  }
};

// Valid rays of packets whose lanes span several buckets wait here with their buckets,
// 256 at a time, and are then regrouped into packets of one bucket.
template <std::size_t W>
struct PendingRays {
  static constexpr std::size_t max = 256, buckets = 6;
  struct Packet {
    std::size_t at, n;
    int key;
  };
  std::uint32_t rays[max + W];
  std::int32_t keys[max + W];
  std::size_t count = 0;
  std::uint32_t grouped[max + W];
  Packet packets[max + W];  // at most one per ray
  std::size_t packet_count = 0, next = 0;

  // The rays base + j of a packet (j < n): the valid ones wait, the others get their miss.
  template <class Arch, class OnInvalid>
  void add(std::size_t base, std::size_t n, typename lanes<Arch>::M valid, typename lanes<Arch>::I key,
           OnInvalid&& on_invalid) {
    bool ok[W];
    alignas(64) std::int32_t k[W];
    simd::store_mask_lanes<Arch>(ok, valid);
    simd::store_int_lanes<Arch>(k, key);
    for (std::size_t j = 0; j < n; ++j) {
      if (!ok[j]) {
        on_invalid(base + j);
        continue;
      }
      rays[count] = static_cast<std::uint32_t>(base + j), keys[count] = k[j];
      ++count;
    }
  }

  // By bucket, in order within each: packets of up to W rays.
  void regroup() {
    std::size_t start[buckets + 1] = {};
    for (std::size_t i = 0; i < count; ++i) ++start[keys[i] + 1];
    for (std::size_t b = 0; b < buckets; ++b) start[b + 1] += start[b];
    std::size_t at[buckets];
    for (std::size_t b = 0; b < buckets; ++b) at[b] = start[b];
    for (std::size_t i = 0; i < count; ++i) grouped[at[keys[i]]++] = rays[i];
    packet_count = next = 0;
    for (std::size_t b = 0; b < buckets; ++b)
      for (std::size_t p = start[b]; p < start[b + 1]; p += W)
        packets[packet_count++] = {p, start[b + 1] - p < W ? start[b + 1] - p : W, static_cast<int>(b)};
    count = 0;
  }
};

}  // namespace

// The rays of a job in packets of W, each handed to trace(lanes, valid, key, any, ids, n,
// wrote): it returns the packet's Best (or sets `any`), or sets `wrote` once it wrote the
// rays' results itself (ids() gives their indices). The soup's packets (soup_packets,
// below) trace every primitive; the blocks model's (scene_drivers.hpp), the blocks their
// rays may reach. One call site of trace for both kinds of packet (the caller's W
// consecutive rays, and the regrouped ones): flattened, each would be a copy of it. (Not
// a call per packet: a soup's packets may each test one primitive, and passing the lanes
// through memory then halves the throughput.)
template <class Method, bool AnyHit, class Arch, class Trace>
POLYHIT_FLATTEN void run_ray_packets(const Job& job, Trace&& trace) {
  using L = lanes<Arch>;
  using M = typename L::M;
  constexpr std::size_t W = L::width;
  const RayView& r = job.rays;
  std::uint32_t idx[W];
  PendingRays<W> pending;
  const auto on_invalid = miss_writer<AnyHit>(job);
  const bool bucket = buckets_by_axis<Method, Arch>(job.last - job.first);
  // The fast path: W consecutive rays straight from the caller's arrays (a tail is
  // copied out first, so nothing past the end is read). A test that buckets rays by axis
  // takes it only when the packet's valid rays share one bucket. The pointers are read
  // once, into a local copy: the stores into the caller's arrays could alias the Job, so
  // the compiler would otherwise reload them through it for every packet.
  const RayView rays = r;
  const std::size_t count = rays.count;
  const HitView h = job.hits;
  const bool store_packets = h.t && h.u && h.v && h.prim && (h.fan || !Method::reports_fan) && !job.keep_closer;
  std::size_t next_base = 0;
  for (;;) {
    simd::RayLanes<Arch> lanes_in;
    M valid;
    int key = 0;
    std::size_t base = 0, n;
    const std::uint32_t* given = nullptr;  // a regrouped packet's rays
    if (pending.next < pending.packet_count) {
      const auto& p = pending.packets[pending.next++];
      given = pending.grouped + p.at, n = p.n, key = p.key;
      lanes_in = gather_packet<Arch>(r, given, n, valid);
    } else if (next_base < count) {
      base = next_base;
      next_base += W;
      n = count - base < W ? count - base : W;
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
        RayPacket<Arch> packet;
        packet.gather(r, PacketIds<W>{idx, nullptr, base, n}(), n);
        lanes_in = packet.lanes_();
        valid = simd::load_mask_lanes<Arch>(packet.valid) & valid_lanes<Arch>(lanes_in);
      }
      if (bucket) key = uniform_axis_key<Arch>(lanes_in, valid);
      if (key < 0) {
        pending.template add<Arch>(base, n, valid, axis_keys<Arch>(lanes_in), on_invalid);
        if (pending.count >= pending.max) pending.regroup();
        continue;
      }
    } else if (pending.count) {
      pending.regroup();
      continue;
    } else {
      break;
    }
    M any(false);
    bool wrote = false;
    const PacketIds<W> ids{idx, given, base, n};
    const Best<Arch> best = trace(lanes_in, valid, key, any, ids, n, wrote);
    if (wrote) continue;
    if constexpr (!AnyHit) {
      if (!given && n == W && store_packets) {
        simd::store_unaligned_lanes<Arch>(h.t + base, best.t);
        simd::store_unaligned_lanes<Arch>(h.u + base, best.U);
        simd::store_unaligned_lanes<Arch>(h.v + base, best.V);
        simd::store_unaligned_int_lanes<Arch>(h.prim + base, best.prim);
        if (h.fan) simd::store_unaligned_int_lanes<Arch>(h.fan + base, best.fan);
        continue;
      }
    }
    scatter<Method, AnyHit, Arch>(job, best, any, ids(), n);
  }
}

// Model::soup: every packet against the primitives [first, last). (automatic's soup,
// with its box test, is run_soup_packets in scene_drivers.hpp.)
template <class Method, bool AnyHit, class Arch>
void soup_packets(const Job& job) {
  run_ray_packets<Method, AnyHit, Arch>(job, [&](const simd::RayLanes<Arch>& lanes_in, typename lanes<Arch>::M valid,
                                                int key, typename lanes<Arch>::M& any, auto&&, std::size_t,
                                                bool&) {
    return trace_packet<Method, AnyHit, Arch>(job.cull, *job.prims, job.first, job.last, lanes_in, valid, key, any);
  });
}

}  // namespace polyhit::detail
