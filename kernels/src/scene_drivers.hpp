// scene_drivers.hpp (internal): the blocks and embree models, and the switch that picks a
// model's driver. Included only by the per-ISA translation units.
//
// Both models run the same BlockTracer the soup's primitive lanes run, on the same
// per-primitive data, so each hit's t, u and v have the same bits as in the soup; ties
// in t go to the lower index whatever order the blocks come in. What the models add is
// culling, and it must never cull a block holding a primitive the kernel would hit:
//  - Space: boxes are padded (scene_blocks.hpp), the ray by its origin's magnitude too,
//    and the slab test widens every t it computes by 2^-20 relatively, which exceeds
//    its rounding (one subtraction and one multiplication: 2 ulps); a zero direction
//    component tests the origin against the slab exactly, and a component below 2^-100
//    (whose reciprocal could overflow) leaves that slab out.
//  - Depth: DepthRule (depth_rule.hpp), the segment's margins and their derivation.
#pragma once

#include <bit>
#include <new>
#include <optional>

#include "block_tracer.hpp"
#include "depth_rule.hpp"
#include "hit_collector.hpp"
#include "ray_packets.hpp"
#include "soup_box.hpp"
#include "polyhit/simd/slab.hpp"
#include "polyhit/triangle/moller_trumbore.hpp"
#include "polyhit/triangle/watertight.hpp"
#include "embree_bvh.hpp"

namespace polyhit::detail {

// (internal linkage, as depth_rule.hpp's helpers: its float code is compiled once per ISA, and
// a weak copy could win the link for another; tests/isa_symbols.cmake checks)
namespace {

// The segment a ray's culling searches (DepthRule): [tnear, limit(best_t)].
template <class Method>
struct CullSegment {
  static constexpr bool depth = DepthRule<Method>::prunes;
  DepthMargin margin;
  float tnear, tfar;
  CullSegment(const Job& job, std::size_t i)
      : margin(depth_margin<Method>(job.rays, i, job.extent)),
        tnear(depth ? margin.below(clamp_tnear(job.rays.tnear[i])) : -simd::inf),
        tfar(clamp_tfar(job.rays.tfar[i])) {}
  float limit(float best_t) const { return depth ? margin.above(best_t < tfar ? best_t : tfar) : simd::inf; }
};
}  // namespace

// One ray against W block boxes at once (the blocks model's flat list).
//
// The slab test of simd/slab.hpp, arranged for a short dependency chain: with the sign of
// each 1/d known, the plane the ray enters a slab by (lo for d > 0, hi for d < 0) is
// known, so near and far need no compare, and the slabs are joined before the one
// widening (joined_span).
template <class Arch>
struct RayBoxes {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  F o[3], inv[3], pad;
  M enters_lo[3];  // d > 0: the slab is entered by its lo plane
  bool exact_zero[3], skip[3];

  RayBoxes(const RayView& r, std::size_t i) {
    const float org[3] = {r.org_x[i], r.org_y[i], r.org_z[i]};
    const float dir[3] = {r.dir_x[i], r.dir_y[i], r.dir_z[i]};
    pad = F(max_abs3(org[0], org[1], org[2]) * box_pad);
    for (int a = 0; a < 3; ++a) {
      o[a] = F(org[a]);
      exact_zero[a] = dir[a] == 0.f;
      // a component below 2^-100 (whose reciprocal could overflow) leaves its slab out
      skip[a] = !exact_zero[a] && simd::abs(dir[a]) < 0x1p-100f;
      const float v = exact_zero[a] || skip[a] ? 0.f : 1.f / dir[a];
      inv[a] = F(v);
      // ((lo - pad) - o) / d <= ((hi + pad) - o) / d when d > 0 (rounding is monotone)
      enters_lo[a] = M(v > 0.f);
    }
  }

  // Boxes g .. g+W-1 that the segment [tlo, thi] may meet.
  M test(const Blocks& B, std::size_t g, float tlo, float thi) const {
    M hit = F(tlo) <= F(thi);
    F near[3], far[3];
    for (int a = 0; a < 3; ++a) {
      // (the planes by a select on the ray's sign, not by a row index, so that the rows'
      // loads wait on nothing)
      const F lo = simd::load_lanes<Arch>(B.box[a].data() + g) - pad;
      const F hi = simd::load_lanes<Arch>(B.box[3 + a].data() + g) + pad;
      if (exact_zero[a] || skip[a]) [[unlikely]] {
        if (exact_zero[a]) hit = hit & (lo <= o[a]) & (o[a] <= hi);
        near[a] = F(-simd::inf), far[a] = F(simd::inf);
        continue;
      }
      near[a] = (simd::select(enters_lo[a], lo, hi) - o[a]) * inv[a];
      far[a] = (simd::select(enters_lo[a], hi, lo) - o[a]) * inv[a];
    }
    const auto [tmin, tmax] = simd::joined_span<Arch>(near, far, F(tlo), F(thi));
    return hit & (tmin <= tmax);
  }
};

template <class Arch>
typename lanes<Arch>::M first_lanes(std::size_t n) {
  alignas(64) static constexpr std::int32_t iota[16] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15};
  using I = typename lanes<Arch>::I;
  return LanePrims<Arch>::int_less(simd::load_int_lanes<Arch>(iota), I(static_cast<std::int32_t>(n)));
}

// tracer.test_block(b), out of line: the models reach it from several loops each
// (ray_plumbing.hpp, POLYHIT_OUT_OF_LINE).
template <class Tracer>
POLYHIT_OUT_OF_LINE bool test_block_apart(Tracer& tracer, std::size_t b) {
  return tracer.test_block(b);
}

// A ray's tracer over blocks B (by default the model's), made on the first block it is
// shown: the kernel's per-ray set-up is wasted on the many rays of a miss-heavy batch that
// reach none.
template <class Tracer>
class LazyTracer {
 public:
  LazyTracer(const Job& job, std::size_t ray, int key, QueuePtr<Tracer> queue)
      : LazyTracer(job, *job.spatial, ray, key, queue) {}
  LazyTracer(const Job& job, const Blocks& B, std::size_t ray, int key, QueuePtr<Tracer> queue)
      : job_(job), blocks_(B), ray_(ray), key_(key), queue_(queue) {}
  LazyTracer(const LazyTracer&) = delete;
  LazyTracer& operator=(const LazyTracer&) = delete;
  ~LazyTracer() {
    if (tracer_) tracer_->~Tracer();
  }

  bool done() const { return tracer_ && tracer_->any; }                   // any hit found
  float best_t() const { return tracer_ ? tracer_->best_t : simd::inf; }  // closest hit so far
  bool test_block(std::size_t b) { return test_block_apart(get(), b); }  // true when it gave a hit (any hit) or a closer one
  Tracer& get() {
    if (!tracer_) tracer_ = new (storage_) Tracer(job_, blocks_, ray_, key_), give_queue(*tracer_, queue_);
    return *tracer_;
  }
  void write() const {
    if (tracer_) tracer_->write(job_, ray_);
    else Tracer::write_untested(job_, ray_);
  }

 private:
  const Job& job_;
  const Blocks& blocks_;
  std::size_t ray_;
  int key_;
  QueuePtr<Tracer> queue_;  // where the tracer sends its hit to be refined (block_tracer.hpp)
  // (not std::optional, which GCC 12 takes for maybe-uninitialized here)
  Tracer* tracer_ = nullptr;
  alignas(Tracer) unsigned char storage_[sizeof(Tracer)];
};

// ---- Model::blocks: a flat list of block boxes, W at a time ----

template <class Arch, class Tracer>
void trace_box_list(const Job& job, std::size_t i, LazyTracer<Tracer>& tracer) {
  constexpr std::size_t W = lanes<Arch>::width;
  const Blocks& S = *job.spatial;
  const std::size_t n = S.blocks.size();
  const RayBoxes<Arch> boxes(job.rays, i);
  const CullSegment<typename Tracer::Method> segment(job, i);
  for (std::size_t g = 0; g < n && !tracer.done(); g += W) {
    auto m = boxes.test(S, g, segment.tnear, segment.limit(tracer.best_t()));
    if (g + W > n) m = m & first_lanes<Arch>(n - g);
    for (std::uint32_t bits = simd::lane_bits<Arch>(m); bits && !tracer.done(); bits &= bits - 1)
      tracer.test_block(g + static_cast<std::size_t>(std::countr_zero(bits)));
  }
}

template <class Arch, class Tracer>
POLYHIT_FLATTEN void run_blocks(const Job& job) {
  for_each_valid_ray<Tracer>(job, [&](std::size_t i, int key, QueuePtr<Tracer> queue) {
    LazyTracer<Tracer> tracer(job, i, key, queue);
    trace_box_list<Arch>(job, i, tracer);
    tracer.write();
  });
}

// The rays of a packet one at a time: trace(i, tracer) for each lane of `valid` (ray
// idx[j] of lane j, its tracer over blocks B; the tests that bucket rays give each the
// packet's key), and a miss for the other lanes of the m in the packet (invalid rays, or
// rays that cannot reach the scene's box).
template <class Tracer, class Arch, class Trace>
void trace_lanes_alone(const Job& job, const Blocks& B, typename lanes<Arch>::M valid, const std::uint32_t* idx,
                       std::size_t m, int key, QueuePtr<Tracer> queue, Trace&& trace) {
  bool lane[lanes<Arch>::width];
  simd::store_mask_lanes<Arch>(lane, valid);
  for (std::size_t j = 0; j < m; ++j) {
    if (!lane[j]) {
      miss_writer<Tracer::any_hit>(job)(idx[j]);
      continue;
    }
    LazyTracer<Tracer> tracer(job, B, idx[j], Tracer::Method::buckets_rays_by_axis ? key : 0, queue);
    trace(idx[j], tracer);
    tracer.write();
  }
}

// A model's rays in packets that first test the scene's box together (job.scene_box):
// a packet with no ray left writes its misses by packet stores, and the rest go one at a
// time through trace(i, tracer). Miss-heavy rays then cost a box test per packet, not
// each its own set-up.
// whole(lanes_in, boxes, valid, key, any, ids, m, wrote, queue, best), where given, may
// take a packet whole first: true, with its result in best. (boxes: the packet's rays set
// up for box tests, once, for the scene's box and for whole; job.extent is the scene
// box's, both being the largest |coordinate| of the same primitives' bounds.)
template <class Method, bool AnyHit, class Arch, class Trace, class Whole = std::nullptr_t>
void scene_box_packets(const Job& job, Trace&& trace, Whole&& whole = nullptr) {
  using M = typename lanes<Arch>::M;
  using Tracer = BlockTracer<Method, AnyHit, Arch>;
  with_refine_queue<Tracer>(job, [&](QueuePtr<Tracer> queue) {
    run_ray_packets<Method, AnyHit, Arch>(
        job, [&](const simd::RayLanes<Arch>& lanes_in, M valid, int key, M& any, auto&& ids, std::size_t m,
                 bool& wrote) {
          const PacketBoxes<Method, Arch> boxes(lanes_in, job.extent);
          if (job.scene_box) valid = boxes.reach(valid, job.scene_box->lo, job.scene_box->hi);
          if constexpr (!std::is_same_v<std::remove_cvref_t<Whole>, std::nullptr_t>) {
            Best<Arch> best;
            if (whole(lanes_in, boxes, valid, key, any, ids, m, wrote, queue, best)) return best;
          }
          if (simd::any(valid)) {
            trace_lanes_alone<Tracer, Arch>(job, *job.spatial, valid, ids(), m, key, queue, trace);
            wrote = true;
          }
          return Best<Arch>{};  // no ray can hit: every lane's miss
        });
  });
}

// ---- automatic's soup in ray packets ----
//
// After the soup's box, a packet that few of its rays reach sends those alone through the
// soup's blocks in primitive lanes, W primitives per test, rather than the whole packet
// through every primitive: about block_lanes / W tests per block and ray_own_cost per
// ray, against one test per primitive. Miss-heavy incoherent rays, where one lane in a
// packet may reach the box, then stop paying for the other fifteen. Both layouts give the
// same bits, so the answers are the soup's.

// A block broadcast to a packet costs about block_lanes lane-tests of primitive lanes'
// kind (one per primitive), and a ray of its own this many more, for its set-up and its
// result; and a scene of more blocks than packet_max_blocks (scene_blocks.hpp) goes ray by
// ray, since each packet's pass over every box then costs more than packets save. (Both
// measured: polyhit-bench's model/blocks cases at K = 1 to 4,096, README, "Scene models".)
inline constexpr std::size_t ray_own_cost = 3;

// The soup's rays alone go through the blocks model's box list from this many blocks on,
// and test every block below: measured on polyhit-bench's model/auto cases, miss-heavy
// incoherent rays, the list cost 0.77x at one block and 0.91x at 4, and gave 1.36x at 16
// (README, "Scene models"); 8 is between, unmeasured.
inline constexpr std::size_t alone_box_list_min_blocks = 8;

// The soup's step for one packet, once its lanes `valid` are those that may reach the
// soup's box: brute force, or its few rays alone.
template <class Method, bool AnyHit, class Arch>
struct SoupPackets {
  using M = typename lanes<Arch>::M;
  using Tracer = BlockTracer<Method, AnyHit, Arch>;
  const Job& job;
  const Blocks& B;  // the primitive-lanes blocks, for the rays alone
  std::size_t alone_cost, packet_cost;

  explicit SoupPackets(const Job& j)
      : job(j),
        B(j.prims->blocks()),
        alone_cost(B.blocks.size() * block_lanes / lanes<Arch>::width + ray_own_cost),
        packet_cost(j.last - j.first) {}

  // Whether the packet's rays go alone (few reach the box), not brute force.
  bool alone(M valid) const {
    return static_cast<std::size_t>(std::popcount(simd::lane_bits<Arch>(valid))) * alone_cost < packet_cost;
  }

  template <class Ids>
  Best<Arch> step(const simd::RayLanes<Arch>& lanes_in, M valid, int key, M& any, Ids&& ids, std::size_t m,
                  bool& wrote, QueuePtr<Tracer> queue) const {
    const auto reach = static_cast<std::size_t>(std::popcount(simd::lane_bits<Arch>(valid)));
    if (!alone(valid))
      return trace_packet<Method, AnyHit, Arch>(job.cull, *job.prims, job.first, job.last, lanes_in, valid, key, any);
    if (reach) {
      if (B.blocks.size() >= alone_box_list_min_blocks) {
        // through the blocks model's box list (automatic's soup holds its blocks:
        // submit.hpp), which skips the blocks a ray's line misses
        const auto box_list = [&](std::size_t i, LazyTracer<Tracer>& tracer) { trace_box_list<Arch>(job, i, tracer); };
        trace_lanes_alone<Tracer, Arch>(job, *job.spatial, valid, ids(), m, key, queue, box_list);
      } else {
        const auto all_blocks = [&](std::size_t, LazyTracer<Tracer>& tracer) {
          for (std::size_t b = 0; b < B.blocks.size() && !tracer.done(); ++b) tracer.test_block(b);
        };
        trace_lanes_alone<Tracer, Arch>(job, B, valid, ids(), m, key, queue, all_blocks);
      }
      wrote = true;
    }
    return Best<Arch>{};  // no ray reaches the box: every lane's miss
  }
};

// ---- Model::blocks in ray packets ----
//
// A packet's rays are tested against every block's box together (PacketBoxes). When they
// reach few blocks in common, as coherent rays do, each reached block's primitives are
// broadcast to the packet, whose lanes are the rays that may reach it (and, for the tests
// that prune by depth, the box again with each lane's closest hit so far); otherwise each
// ray goes its own way through the box list, as with primitive lanes. Either way every
// lane sees every primitive it could hit, and the kernel's bits do not depend on the
// layout, so the answers are the soup's.

// A broadcast packet bounds its lanes (PacketSpan) to skip the primitives whose own box no
// lane reaches when its blocks hold at least this many: the bounds cost about as much as
// a few primitives' tests.
inline constexpr std::size_t span_min_prims = 8;

// A job's packets through at most packet_max_blocks blocks (job.spatial): trace() is one
// packet, its lanes `valid` already held to the scene's box where the caller tests it.
template <class Method, bool AnyHit, class Arch>
class BlockPackets {
 public:
  using M = typename lanes<Arch>::M;
  using Tracer = BlockTracer<Method, AnyHit, Arch>;

  explicit BlockPackets(const Job& job) : job_(job), S_(*job.spatial), P_(*job.prims), n_(S_.blocks.size()) {
    for (std::size_t b = 0; b < n_; ++b) {
      filled_[b] = 0;
      for (int j = 0; j < block_lanes; ++j) filled_[b] |= std::uint32_t(S_.prim[b * block_lanes + j] >= 0) << j;
    }
  }

  template <class Ids>
  Best<Arch> trace(const simd::RayLanes<Arch>& lanes_in, const PacketBoxes<Method, Arch>& boxes, M valid, int key,
                   M& any, Ids&& ids, std::size_t m, bool& wrote, QueuePtr<Tracer> queue) const {
    const std::size_t n = n_;
    M reached[coherent_max_blocks];  // the lanes that may reach each block (the packet's first pass)
    // Broadcast when the blocks some ray may reach, times block_lanes, cost no more than
    // the (ray, block) pairs plus each ray's own cost. A block adds block_lanes to the one
    // or nothing, and at most m <= block_lanes to the other, so once lost the choice stays
    // lost: the pass stops there.
    static_assert(lanes<Arch>::width <= static_cast<std::size_t>(block_lanes));
    std::size_t pairs = 0, shared = 0;
    const std::size_t own = m * ray_own_cost;
    bool broadcast = true;
    M reaching(false);         // the lanes that may reach some block
    std::size_t prims_in = 0;  // the primitives of the blocks they may reach
    for (std::size_t b = 0; b < n && broadcast; ++b) {
      float lo[3], hi[3];
      box_of(b, lo, hi);
      reached[b] = boxes.reach(valid, lo, hi);
      reaching = reaching | reached[b];
      const int lanes_in_box = std::popcount(simd::lane_bits<Arch>(reached[b]));
      prims_in += lanes_in_box ? static_cast<std::size_t>(std::popcount(filled_[b])) : 0;
      pairs += static_cast<std::size_t>(lanes_in_box);
      shared += lanes_in_box != 0;
      broadcast = shared * block_lanes <= pairs + own;
    }
    if (!broadcast) {
      // incoherent: ray by ray
      const auto box_list = [&](std::size_t i, LazyTracer<Tracer>& tracer) { trace_box_list<Arch>(job_, i, tracer); };
      trace_lanes_alone<Tracer, Arch>(job_, S_, valid, ids(), m, key, queue, box_list);
      wrote = true;
      return Best<Arch>{};
    }
    if (simd::none(reaching)) return Best<Arch>{};  // no ray can hit: every lane's miss
    Best<Arch> best;
    const auto rd = Method::prepare(lanes_in, key);
    SpillOnce<Method, Arch> spill{lanes_in};
    const PacketSpan<Method, Arch> span =
        prims_in >= span_min_prims ? PacketSpan<Method, Arch>(boxes, reaching) : PacketSpan<Method, Arch>();
    M todo = valid;  // any hit: the lanes still without one
    for (std::size_t b = 0; b < n; ++b) {
      if constexpr (AnyHit) {
        const M tried = reached[b] & todo;
        if (simd::none(tried)) continue;
        M left = tried;
        with_cull(job_.cull, [&]<bool Cull>() {
          prims_of(b, lanes_to_test(span, b, [&] { return span.tfar; }), [&](std::size_t p) {
            return simd::any(left = unhit_step<Method, Cull, Arch>(P_, p, rd, left));
          });
        });
        todo = simd::and_not(todo, simd::and_not(tried, left));
        if (simd::none(todo)) break;
      } else {
        M in = reached[b];
        if (simd::none(in)) continue;
        // (a test that does not prune by depth keeps every segment whole)
        const bool hit_yet = PacketBoxes<Method, Arch>::depth && simd::any(best.t < typename lanes<Arch>::F(simd::inf));
        if constexpr (PacketBoxes<Method, Arch>::depth) {
          // the box again, with each lane's segment ending past its closest hit so far
          if (hit_yet) {
            float lo[3], hi[3];
            box_of(b, lo, hi);
            in = boxes.reach(in, lo, hi, boxes.limit(best.t));
            if (simd::none(in)) continue;
          }
        }
        with_cull(job_.cull, [&]<bool Cull>() {
          const auto seg_far = [&] { return hit_yet ? span.far_of(boxes.limit(best.t), in) : span.tfar; };
          prims_of(b, lanes_to_test(span, b, seg_far), [&](std::size_t p) {
            closest_step<Method, Cull, false, Arch>(P_, p, rd, in, best, spill);
            return true;
          });
        });
      }
    }
    if constexpr (AnyHit) any = simd::and_not(valid, todo);
    else finish_packet<Method, Arch>(P_, spill, best);
    return Best<Arch>(best);  // a copy, as trace_packet explains
  }

  // trace(), out of line: for a driver whose packets mostly take another path, which the
  // inlined body would cost more registers than the call costs this one
  template <class Ids>
  [[gnu::noinline]] Best<Arch> trace_apart(const simd::RayLanes<Arch>& lanes_in, const PacketBoxes<Method, Arch>& boxes,
                                           M valid, int key, M& any, Ids&& ids, std::size_t m, bool& wrote,
                                           QueuePtr<Tracer> queue) const {
    return trace(lanes_in, boxes, valid, key, any, ids, m, wrote, queue);
  }

 private:
  const Job& job_;
  const Blocks& S_;
  const Prepared& P_;
  std::size_t n_;
  std::uint32_t filled_[coherent_max_blocks];  // each block's lanes that hold a primitive

  void box_of(std::size_t b, float (&lo)[3], float (&hi)[3]) const {
    for (int a = 0; a < 3; ++a) lo[a] = S_.box[a][b], hi[a] = S_.box[3 + a][b];
  }
  // The lanes of block b to test: those whose primitive's own box some lane may reach
  // before seg_far_of() when the span bounds the packet (PacketSpan), else all it holds.
  template <class SegFar>
  std::uint32_t lanes_to_test(const PacketSpan<Method, Arch>& span, std::size_t b, SegFar&& seg_far_of) const {
    if (!span.culls || S_.prim_box[0].empty()) return filled_[b];
    constexpr std::size_t W = lanes<Arch>::width;
    const float seg_far = seg_far_of();
    std::uint32_t bits = 0;
    for (std::size_t sub = 0; sub < static_cast<std::size_t>(block_lanes) && (filled_[b] >> sub & 1u); sub += W) {
      const std::size_t at = b * block_lanes + sub;
      const float* const lo[3] = {S_.prim_box[0].data() + at, S_.prim_box[1].data() + at, S_.prim_box[2].data() + at};
      const float* const hi[3] = {S_.prim_box[3].data() + at, S_.prim_box[4].data() + at, S_.prim_box[5].data() + at};
      bits |= simd::lane_bits<Arch>(span.reach(lo, hi, seg_far)) << sub;
    }
    return bits & filled_[b];
  }
  // on_prim(p) for the primitive of each lane of `bits` in block b, until it returns false
  template <class OnPrim>
  void prims_of(std::size_t b, std::uint32_t bits, OnPrim&& on_prim) const {
    const std::int32_t* pid = S_.prim.data() + b * block_lanes;
    for (; bits; bits &= bits - 1)
      if (!on_prim(static_cast<std::size_t>(pid[std::countr_zero(bits)]))) return;
  }
};

template <class Method, bool AnyHit, class Arch>
void run_block_packets(const Job& job) {
  using M = typename lanes<Arch>::M;
  using Tracer = BlockTracer<Method, AnyHit, Arch>;
  const std::size_t n = job.spatial->blocks.size();
  if (n > packet_max_blocks)
    return scene_box_packets<Method, AnyHit, Arch>(
        job, [&](std::size_t i, LazyTracer<Tracer>& tracer) { trace_box_list<Arch>(job, i, tracer); });
  const BlockPackets<Method, AnyHit, Arch> blocks(job);
  with_refine_queue<Tracer>(job, [&](QueuePtr<Tracer> queue) {
    run_ray_packets<Method, AnyHit, Arch>(job, [&](const simd::RayLanes<Arch>& lanes_in, M valid, int key, M& any,
                                                  auto&& ids, std::size_t m, bool& wrote) {
      const PacketBoxes<Method, Arch> boxes(lanes_in, job.extent);
      // the scene's box first, when it saves more than one box test
      if (job.scene_box && n > 1) {
        valid = boxes.reach(valid, job.scene_box->lo, job.scene_box->hi);
        if (simd::none(valid)) return Best<Arch>{};
      }
      return blocks.trace(lanes_in, boxes, valid, key, any, ids, m, wrote, queue);
    });
  });
}

// ---- Model::embree: Embree's BVH over the same blocks ----

// What Embree's leaf callback sees of a ray.
template <class Tracer>
struct EmbreeLeaf {
  using Segment = CullSegment<typename Tracer::Method>;
  LazyTracer<Tracer>& tracer;
  const Segment& segment;

  // (the block's test inlined here, where it has its one call site: Embree's callback
  // is a call of its own already)
  POLYHIT_FLATTEN static void call(void* state, unsigned block, float& tfar, float shift, float scale) {
    auto& self = *static_cast<EmbreeLeaf*>(state);
    if (!self.tracer.get().test_block(block)) return;
    if constexpr (Tracer::any_hit) tfar = -simd::inf;  // Embree's signal: occluded, stop
    else if constexpr (Segment::depth) {
      const float limit = self.segment.limit(self.tracer.best_t()) * scale - shift;
      tfar = limit < tfar ? limit : tfar;
    }
  }
};

// Ray i through Embree's BVH.
template <class Arch, class Tracer>
void trace_embree(const Job& job, std::size_t i, LazyTracer<Tracer>& tracer) {
  const RayView& r = job.rays;
  if (max_abs3(r.org_x[i], r.org_y[i], r.org_z[i]) > bvh_origin_limit * job.extent || !bvh_covers(*job.bvh)) {
    // beyond what the BVH's pad covers, or a scene too big for Embree (embree_bvh.hpp)
    return trace_box_list<Arch>(job, i, tracer);
  }
  const CullSegment<typename Tracer::Method> segment(job, i);
  EmbreeLeaf<Tracer> leaf{tracer, segment};
  const float org[3] = {r.org_x[i], r.org_y[i], r.org_z[i]};
  const float dir[3] = {r.dir_x[i], r.dir_y[i], r.dir_z[i]};
  bvh_trace(*job.bvh, &EmbreeLeaf<Tracer>::call, &leaf, org, dir, segment.tnear, segment.limit(simd::inf),
            Tracer::any_hit);
}

template <class Arch, class Tracer>
POLYHIT_FLATTEN void run_embree(const Job& job) {
  for_each_valid_ray<Tracer>(job, [&](std::size_t i, int key, QueuePtr<Tracer> queue) {
    LazyTracer<Tracer> tracer(job, i, key, queue);
    trace_embree<Arch>(job, i, tracer);
    tracer.write();
  });
}

// A packet of at least `min_rays` rays that enter by the same planes on two slabs
// (PacketSpan::shares_planes), as a camera's do, through the blocks' packet path: true,
// with its result in best; false for any other packet, which is left as it was.
template <class Method, bool AnyHit, class Arch, class Ids>
bool coherent_through_blocks(const BlockPackets<Method, AnyHit, Arch>& blocks, int min_rays,
                             const simd::RayLanes<Arch>& lanes_in, const PacketBoxes<Method, Arch>& boxes,
                             typename lanes<Arch>::M valid, int key, typename lanes<Arch>::M& any, Ids&& ids,
                             std::size_t m, bool& wrote, QueuePtr<BlockTracer<Method, AnyHit, Arch>> queue,
                             Best<Arch>& best) {
  if (std::popcount(simd::lane_bits<Arch>(valid)) < min_rays) return false;
  if (!PacketSpan<Method, Arch>::shares_planes(boxes, valid)) return false;
  best = blocks.trace_apart(lanes_in, boxes, valid, key, any, ids, m, wrote, queue);
  return true;
}

// Ray packets: the scene's box per packet, then Embree ray by ray; for automatic
// (job.coherent_blocks), a coherent packet of a quarter of the lanes or more takes the
// blocks' packet path over the model's blocks first.
template <class Method, bool AnyHit, class Arch>
POLYHIT_FLATTEN void run_embree_packets(const Job& job) {
  using Tracer = BlockTracer<Method, AnyHit, Arch>;
  const auto through_embree = [&](std::size_t i, LazyTracer<Tracer>& tracer) { trace_embree<Arch>(job, i, tracer); };
  if (!job.coherent_blocks) return scene_box_packets<Method, AnyHit, Arch>(job, through_embree);
  const BlockPackets<Method, AnyHit, Arch> blocks(job);
  constexpr int min_rays = std::max<int>(1, int(lanes<Arch>::width) / 4);
  scene_box_packets<Method, AnyHit, Arch>(job, through_embree, [&](auto&&... a) {
    return coherent_through_blocks<Method, AnyHit, Arch>(blocks, min_rays, a...);
  });
}

// automatic's soup: the step above for each packet, or for a coherent one the blocks
// model's packet path.
template <class Method, bool AnyHit, class Arch>
void run_soup_packets(const Job& job) {
  if (!job.scene_box) return soup_packets<Method, AnyHit, Arch>(job);  // Model::soup: brute force
  using M = typename lanes<Arch>::M;
  using Tracer = BlockTracer<Method, AnyHit, Arch>;
  const SoupPackets<Method, AnyHit, Arch> soup(job);
  // the blocks model's blocks beside the soup (submit.hpp), for its coherent packets
  std::optional<BlockPackets<Method, AnyHit, Arch>> blocks;
  if (job.spatial && job.spatial->blocks.size() <= packet_max_blocks) blocks.emplace(job);
  with_refine_queue<Tracer>(job, [&](QueuePtr<Tracer> queue) {
    run_ray_packets<Method, AnyHit, Arch>(
        job, [&](const simd::RayLanes<Arch>& lanes_in, M valid, int key, M& any, auto&& ids, std::size_t m,
                 bool& wrote) {
          // (one set-up of the rays for the soup's box and the blocks' path; job.extent is
          // the soup box's, as scene_box_packets says)
          const PacketBoxes<Method, Arch> boxes(lanes_in, job.extent);
          valid = boxes.reach(valid, job.scene_box->lo, job.scene_box->hi);
          // a packet the soup would test whole goes through the blocks instead when its rays
          // share their entry planes on two slabs (PacketSpan): then its blocks' and its
          // primitives' boxes can drop most of the soup
          if (blocks && !soup.alone(valid)) {
            Best<Arch> best;
            if (coherent_through_blocks<Method, AnyHit, Arch>(*blocks, 1, lanes_in, boxes, valid, key, any, ids, m,
                                                              wrote, queue, best))
              return best;
          }
          return soup.step(lanes_in, valid, key, any, ids, m, wrote, queue);
        });
  });
}

// One tracer through the job's model. The soup's ray packets are the closest/any-hit
// loop of ray_packets.hpp; a HitCollector always runs the soup in primitive lanes.
template <class Arch, class Tracer>
void run_model(const Job& job) {
  switch (job.model) {
    case SceneModel::blocks: return run_blocks<Arch, Tracer>(job);
    case SceneModel::embree: return run_embree<Arch, Tracer>(job);
    case SceneModel::soup:
      if (job.prim_lanes && job.keep_closer) return run_leaf_lanes<Tracer>(job);
      return run_primitive_lanes<Tracer>(job);
  }
}

// (culling is a run-time choice, around the loops over primitives: with_cull)
template <class Method, class Arch>
void run_method(const Job& job) {
  if (job.sink) return run_model<Arch, HitCollector<Method, Arch>>(job);
  const auto closest_or_any = [&]<bool AnyHit>() {
    if (!job.prim_lanes && job.model == SceneModel::soup) return run_soup_packets<Method, AnyHit, Arch>(job);
    if (!job.prim_lanes && job.model == SceneModel::blocks) return run_block_packets<Method, AnyHit, Arch>(job);
    if (!job.prim_lanes && job.model == SceneModel::embree) return run_embree_packets<Method, AnyHit, Arch>(job);
    run_model<Arch, BlockTracer<Method, AnyHit, Arch>>(job);
  };
  if (job.any_hit) closest_or_any.template operator()<true>();
  else closest_or_any.template operator()<false>();
}

}  // namespace polyhit::detail
