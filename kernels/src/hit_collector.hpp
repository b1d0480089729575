// hit_collector.hpp (internal): the Tracer of the all-hits query. Every hit of the ray
// on the blocks it is shown goes to the job's HitSink. Included only by the per-ISA
// translation units, through scene_drivers.hpp.
#pragma once

#include "block_tracer.hpp"

namespace polyhit::detail {

template <class Method_, class Arch>
struct HitCollector : TracerBase<Method_, Arch> {
  using Base = TracerBase<Method_, Arch>;
  using typename Base::Method, typename Base::M, typename Base::I;
  using Base::W, Base::P, Base::B, Base::rd;
  static constexpr bool any_hit = false;

  using Base::ray;
  HitSink& sink;
  // The drivers' stop and prune: never stop, and prune by tnear and tfar alone.
  static constexpr bool any = false;
  static constexpr float best_t = simd::inf;

  HitCollector(const Job& job, const Blocks& B_, std::size_t i, int key)
      : Base(job, B_, i, key), sink(*job.sink) {}

  // Always false: a hit never narrows what the drivers search.
  bool test_block(std::size_t b, std::int32_t lo = 0, std::int32_t hi = all_prims) {
    with_cull(this->cull, [&]<bool Cull>() {
      for_each_lane_group<Arch>(P, B, b, lo, hi, [&](I pid, M real, const LanePrims<Arch>& prim, int key) {
        simd::Candidate<Arch> c;
        const M hit = Method::template test<Cull, Arch>(real, this->rd, prim, key, c);
        if (simd::none(hit)) return false;
        // facing by the culling rule itself: a front face is what the culled test keeps
        M front = hit;
        if constexpr (!Cull) {
          simd::Candidate<Arch> culled;
          front = Method::template test<true, Arch>(hit, this->rd, prim, key, culled);
        }
        emit(pid, hit, front, c);
        return false;
      });
    });
    return false;
  }

  void emit(I pid, M hit, M front, const simd::Candidate<Arch>& c) {
    bool is_hit[W], is_front[W];
    simd::store_mask_lanes<Arch>(is_hit, hit);
    simd::store_mask_lanes<Arch>(is_front, front);
    alignas(64) float t[W], U[W], V[W], den[W];
    alignas(64) std::int32_t p[W], fan[W];
    simd::store_lanes<Arch>(t, c.t);
    simd::store_lanes<Arch>(U, c.U);
    simd::store_lanes<Arch>(V, c.V);
    simd::store_lanes<Arch>(den, c.den);
    simd::store_int_lanes<Arch>(p, pid);
    simd::store_int_lanes<Arch>(fan, c.fan);
    for (std::size_t j = 0; j < W; ++j) {
      if (!is_hit[j]) continue;
      // t, u, v: the same finish as BlockTracer::write, so the same bits
      float u, v;
      this->finish(p[j], t[j], U[j], V[j], den[j], u, v, fan[j]);
      sink.add(ray, HitRecord{t[j], u, v, static_cast<std::uint32_t>(p[j]),
                              Method::reports_fan ? static_cast<std::uint32_t>(fan[j]) : 0u, is_front[j] ? 1 : -1});
    }
  }

  void write(const Job&, std::size_t) const { sink.end_ray(ray); }
  static void write_untested(const Job& job, std::size_t i) { job.sink->end_ray(i); }
};

}  // namespace polyhit::detail
