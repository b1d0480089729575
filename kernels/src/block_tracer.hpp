// block_tracer.hpp (internal): one ray against blocks of 16 primitives in the lanes, the
// inner step of Layout::primitive_lanes and of the blocks and embree models. Included only
// by the per-ISA translation units.
#pragma once

#include <bit>
#include <limits>
#include <type_traits>
#include <utility>

#include "exact_ordering.hpp"
#include "prim_fetch.hpp"
#include "ray_plumbing.hpp"

namespace polyhit::detail {

// Ray i of the job, broadcast to every lane, with the clamped tnear and tfar.
template <class Arch>
simd::RayLanes<Arch> broadcast_ray(const RayView& r, std::size_t i) {
  using F = typename lanes<Arch>::F;
  simd::RayLanes<Arch> ray;
  ray.o[0] = F(r.org_x[i]), ray.o[1] = F(r.org_y[i]), ray.o[2] = F(r.org_z[i]);
  ray.d[0] = F(r.dir_x[i]), ray.d[1] = F(r.dir_y[i]), ray.d[2] = F(r.dir_z[i]);
  ray.tnear = F(clamp_tnear(r.tnear[i]));
  ray.tfar = F(clamp_tfar(r.tfar[i]));
  return ray;
}

// Block b's primitives of index in [lo, hi), W lanes at a time: on_group(pid, real, prim,
// key) for each group of lanes holding one, until it returns true.
template <class Arch, class OnGroup>
void for_each_lane_group(const Prepared& P, const Blocks& B, std::size_t b, std::int32_t lo, std::int32_t hi,
                         OnGroup&& on_group) {
  using I = typename lanes<Arch>::I;
  constexpr std::size_t W = lanes<Arch>::width;
  const Blocks::Block& block = B.blocks[b];
  for (std::size_t sub = 0; sub < static_cast<std::size_t>(block_lanes); sub += W) {
    const I pid = simd::load_int_lanes<Arch>(B.prim.data() + b * block_lanes + sub);
    const I counts = simd::load_int_lanes<Arch>(B.count.data() + b * block_lanes + sub);
    const auto real = LanePrims<Arch>::int_less(I(lo - 1), pid) & LanePrims<Arch>::int_less(pid, I(hi));
    if (simd::none(LanePrims<Arch>::int_less(I(-1), pid))) return;  // the rest of the block is padding
    if (simd::none(real)) continue;
    // triangles have no slots: no pointer arithmetic on the empty array's null data()
    const float* slots = B.slots.empty() ? nullptr : B.slots.data() + block.slots + sub;
    const float* head = B.head.data() + b * static_cast<std::size_t>(P.head_floats) * block_lanes + sub;
    const LanePrims<Arch> prim{head, slots, P.slot_floats, block.max_count, counts};
    if (on_group(pid, real, prim, block.key)) return;
  }
}

inline constexpr std::int32_t all_prims = std::numeric_limits<std::int32_t>::max();

// Final hits of rays traced one at a time, held until W are waiting and then refined
// together in SIMD (refine_packet or refine_lanes), not each in scalar code: a driver
// over rays alone gives its tracers one (BlockTracer::queue), and the hits are written
// on flush.
template <class Method, class Arch>
class RefineQueue {
 public:
  static constexpr std::size_t W = lanes<Arch>::width;
  explicit RefineQueue(const Job& job) : job_(job) {}
  RefineQueue(const RefineQueue&) = delete;
  RefineQueue& operator=(const RefineQueue&) = delete;

  // Whether the job's rays are few enough for the gathers' 32-bit indices.
  static bool fits(const Job& job) { return job.rays.count <= std::size_t(std::numeric_limits<std::int32_t>::max()); }

  void push(std::size_t ray, std::int32_t prim, float t) {
    ray_[n_] = static_cast<std::int32_t>(ray), prim_[n_] = prim, t_[n_] = t;
    if (++n_ == W) flush();
  }

  // The waiting hits, refined and written (out of line: the drivers are flattened).
  [[gnu::noinline]] void flush() {
    if (!n_) return;
    const Prepared& P = *job_.prims;
    alignas(64) float t[W], u[W], v[W];
    alignas(64) std::int32_t fan[W] = {};
    if constexpr (refines_packets<Method, Arch>) {
      using F = typename lanes<Arch>::F;
      for (std::size_t j = n_; j < W; ++j) ray_[j] = ray_[0], prim_[j] = -1, t_[j] = simd::inf;
      const RayView& r = job_.rays;
      const typename lanes<Arch>::I at = simd::load_int_lanes<Arch>(ray_);
      simd::RayLanes<Arch> rays;
      rays.o[0] = simd::gather_lanes<Arch>(r.org_x, at), rays.d[0] = simd::gather_lanes<Arch>(r.dir_x, at);
      rays.o[1] = simd::gather_lanes<Arch>(r.org_y, at), rays.d[1] = simd::gather_lanes<Arch>(r.dir_y, at);
      rays.o[2] = simd::gather_lanes<Arch>(r.org_z, at), rays.d[2] = simd::gather_lanes<Arch>(r.dir_z, at);
      rays.tnear = rays.tfar = F(0.f);  // (not read: refinement reads the line only)
      F ft = simd::load_lanes<Arch>(t_), fu(0.f), fv(0.f);
      refine_packet_of<Method, Arch>(P, rays, simd::load_int_lanes<Arch>(prim_), ft, fu, fv);
      simd::store_lanes<Arch>(t, ft), simd::store_lanes<Arch>(u, fu), simd::store_lanes<Arch>(v, fv);
    } else {
      simd::ScalarRay rays[W];
      for (std::size_t j = 0; j < n_ && j < W; ++j) rays[j] = scalar_ray(job_.rays, std::size_t(ray_[j])), t[j] = t_[j];
      refine_lanes_of<Method, Arch>(P, n_, rays, prim_, t, u, v, fan);
    }
    for (std::size_t j = 0; j < n_ && j < W; ++j)  // (n_ <= W; said, for GCC's -Wmaybe-uninitialized)
      emit_hit<Method>(job_, std::size_t(ray_[j]), t[j], u[j], v[j], static_cast<std::uint32_t>(prim_[j]),
                       Method::reports_fan ? static_cast<std::uint32_t>(fan[j]) : 0u);
    n_ = 0;
  }

 private:
  const Job& job_;
  std::size_t n_ = 0;
  alignas(64) std::int32_t ray_[W], prim_[W];
  alignas(64) float t_[W];
};

// The closest hit (or, with AnyHit, whether there is one) of one ray over the blocks it
// is shown. Each of the drivers below is written over a Tracer: this one, or
// HitCollector (hit_collector.hpp), which keeps every hit.
// What every Tracer holds: ray i of the job (of ray_axis_key `key`), prepared for the
// method, and the blocks it is shown.
template <class Method_, class Arch>
struct TracerBase {
  using Method = Method_;
  using L = lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  using I = typename L::I;
  static constexpr std::size_t W = L::width;
  using RayData = decltype(Method::prepare(std::declval<const simd::RayLanes<Arch>&>(), 0));

  const Prepared& P;
  const Blocks& B;
  RayData rd;
  const RayView& rays;
  std::size_t ray;  // its index in rays
  bool cull;        // the query's culling (with_cull)

  TracerBase(const Job& job, const Blocks& B_, std::size_t i, int key)
      : P(*job.prims),
        B(B_),
        rd(Method::prepare(broadcast_ray<Arch>(job.rays, i), key)),
        rays(job.rays),
        ray(i),
        cull(job.cull) {}

  // A hit on primitive prim, as the caller gets it: exact_order methods refine t, u, v and
  // fan; the others divide U and V by den.
  void finish(std::int32_t prim, float& t, float U, float V, float den, float& u, float& v, std::int32_t& fan) const {
    if constexpr (exact_order<Method>) finish_lane<Method>(P, scalar_ray(rays, ray), prim, t, u, v, fan);
    else u = U / den, v = V / den;
  }
};

template <class Method_, bool AnyHit, class Arch>
struct BlockTracer : TracerBase<Method_, Arch> {
  using Base = TracerBase<Method_, Arch>;
  using typename Base::Method, typename Base::M, typename Base::I;
  using Base::W, Base::P, Base::B, Base::rd;
  static constexpr bool any_hit = AnyHit;

  Best<Arch> best;
  // where the closest hit goes to be refined, if the driver keeps a queue (else at once)
  using Queue = std::conditional_t<(refines_packets<Method, Arch> || refines_lanes<Method, Arch>) && !AnyHit,
                                   RefineQueue<Method, Arch>, void>;
  Queue* queue = nullptr;
  bool any = false;             // any hit: found one (the drivers then stop)
  float best_t = simd::inf;     // closest hit: the smallest t over the lanes (the drivers prune by it)

  using Base::Base;

  // Tests block b, its primitives of index in [lo, hi) only; true when it gave a hit (any
  // hit) or a closer one (closest hit).
  bool test_block(std::size_t b, std::int32_t lo = 0, std::int32_t hi = all_prims) {
    M improved(false);
    with_cull(this->cull, [&]<bool Cull>() {
      for_each_lane_group<Arch>(P, B, b, lo, hi, [&](I pid, M real, const LanePrims<Arch>& prim, int key) {
        simd::Candidate<Arch> c;
        const M hit = Method::template test<Cull, Arch>(real, rd, prim, key, c);
        if constexpr (AnyHit) {
          if (simd::any(hit)) any = true;
          return any;  // early exit
        } else {
          // lanes see primitives out of index order, so a tie in t goes to the lower index explicitly
          M closer;
          if constexpr (exact_order<Method>) {
            closer = exact_closer<Method, Arch>(hit, c, pid, best, P,
                                                [&](std::size_t) { return scalar_ray(this->rays, this->ray); });
          } else {
            closer = hit & ((c.t < best.t) | ((c.t == best.t) & LanePrims<Arch>::int_less(pid, best.prim)));
          }
          best.template take<Method::reports_fan>(closer, c, pid);
          improved = improved | closer;
          return false;
        }
      });
    });
    if constexpr (AnyHit) {
      return any;
    } else {
      if (simd::none(improved)) return false;
      best_t = simd::lane_min<Arch>(best.t);
      return true;
    }
  }

  // Whether lane j's hit beats lane w's for an exact_order method: the smaller exact t,
  // ties to the lower prim (U holds the bound on |t~ - t|).
  bool closer_lane(const typename Best<Arch>::Spilled& s, std::size_t j, std::size_t w) const
    requires exact_order<Method>
  {
    return exact_beats<Method>(scalar_ray(this->rays, this->ray), P, s.prim[j], s.t[j], s.U[j], s.prim[w], s.t[w],
                               s.U[w]);
  }

  // The result of ray i when no block was tested.
  static void write_untested(const Job& job, std::size_t i) { miss_writer<AnyHit>(job)(i); }

  // Ray i's result: the smallest (t, prim) over the lanes.
  void write(const Job& job, std::size_t i) const {
    if constexpr (AnyHit) {
      emit_occluded(job, i, any);
    } else if (best_t == simd::inf) {
      emit_miss(job, i);  // no lane ever hit (every hit has a finite t): nothing to reduce
    } else {
      const auto s = best.spill();
      std::size_t w = W;
      if constexpr (exact_order<Method>) {
        for (std::size_t j = 0; j < W; ++j)
          if (s.prim[j] >= 0 && (w == W || closer_lane(s, j, w))) w = j;
      } else {
        // only the lanes at the smallest t can win (a lane's t is finite only if it hit),
        // and most often there is one: walk their bits, not all W lanes
        using F = typename Base::F;
        for (std::uint32_t bits = simd::lane_bits<Arch>(best.t == F(best_t)); bits; bits &= bits - 1) {
          const auto j = static_cast<std::size_t>(std::countr_zero(bits));
          if (w == W || s.prim[j] < s.prim[w]) w = j;
        }
      }
      // some lane hit, so w < W
      if constexpr (!std::is_void_v<Queue>)
        if (queue) return queue->push(i, s.prim[w], s.t[w]);
      float t = s.t[w], u, v;
      std::int32_t fan = s.fan[w];
      this->finish(s.prim[w], t, s.U[w], s.V[w], s.den[w], u, v, fan);
      emit_hit<Method>(job, i, t, u, v, static_cast<std::uint32_t>(s.prim[w]),
                       Method::reports_fan ? static_cast<std::uint32_t>(fan) : 0u);
    }
  }
};

// Tracer::Queue*, or std::nullptr_t for a tracer without a queue.
template <class Tracer>
struct QueuePtrOf {
  using type = std::nullptr_t;
};
template <class Tracer>
  requires(!std::is_void_v<typename Tracer::Queue>)
struct QueuePtrOf<Tracer> {
  using type = typename Tracer::Queue*;
};
template <class Tracer>
using QueuePtr = typename QueuePtrOf<Tracer>::type;

// A driver's refine queue for its tracers, which trace rays one at a time:
// with_refine_queue(job, body) runs body(queue), a QueuePtr<Tracer> (null if the job's
// rays are too many for the queue, or one: a single hit costs less refined alone), and
// then writes what the queue still holds.
template <class Tracer, class Body>
void with_refine_queue(const Job& job, Body&& body) {
  using Ptr = QueuePtr<Tracer>;
  if constexpr (std::is_same_v<Ptr, std::nullptr_t>) {
    body(nullptr);
  } else {
    using Queue = std::remove_pointer_t<Ptr>;
    if (!Queue::fits(job) || job.rays.count <= 1) return body(Ptr{});
    Queue queue(job);
    body(&queue);
    queue.flush();
  }
}

// tracer's queue, if it has one
template <class Tracer, class Queue>
void give_queue(Tracer& tracer, Queue queue) {
  if constexpr (requires { tracer.queue = queue; }) tracer.queue = queue;
}

// Each valid ray of the job, one at a time ("packets" of width 1, bucketed by axis for
// the tests that need it): per_ray(i, key, queue), queue the job's refine queue
// (with_refine_queue). Invalid rays get their miss written.
template <class Tracer, class PerRay>
void for_each_valid_ray(const Job& job, PerRay&& per_ray) {
  with_refine_queue<Tracer>(job, [&](QueuePtr<Tracer> queue) {
    for_each_packet<1>(job.rays, nullptr, job.rays.count, Tracer::Method::buckets_rays_by_axis,
                       miss_writer<Tracer::any_hit>(job),
                       [&](const std::uint32_t* idx, std::size_t, int key) { per_ray(idx[0], key, queue); });
  });
}

// ---- layout (b): one ray broadcast, W primitives of an SoA block in the lanes ----

template <class Tracer>
POLYHIT_FLATTEN void run_primitive_lanes(const Job& job) {
  const Blocks& B = job.prims->blocks();
  for_each_valid_ray<Tracer>(job, [&](std::size_t i, int key, QueuePtr<Tracer> queue) {
    Tracer tracer(job, B, i, key);
    give_queue(tracer, queue);
    for (std::size_t b = 0; b < B.blocks.size() && !tracer.any; ++b) tracer.test_block(b);
    tracer.write(job, i);
  });
}

// ---- leaf calls: a few rays against a range of primitives, in index-ordered blocks ----

template <class Tracer>
POLYHIT_FLATTEN void run_leaf_lanes(const Job& job) {
  const Blocks& B = job.prims->index_blocks();
  const auto lo = static_cast<std::int32_t>(job.first), hi = static_cast<std::int32_t>(job.last);
  for_each_valid_ray<Tracer>(job, [&](std::size_t i, int key, QueuePtr<Tracer> queue) {
    Tracer tracer(job, B, i, key);
    give_queue(tracer, queue);
    // the blocks that hold [first, last); none for an empty range
    for (std::size_t b = job.first / block_lanes; b * block_lanes < job.last && !tracer.any; ++b)
      tracer.test_block(b, lo, hi);
    tracer.write(job, i);
  });
}

}  // namespace polyhit::detail
