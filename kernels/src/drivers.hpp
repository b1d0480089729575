// drivers.hpp (internal): the loops around the kernel bodies, written once over lanes<Arch>.
// Included only by the per-ISA translation units (kernels_<isa>.cpp).
#pragma once

#include <optional>

#include "job.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/ray_axis.hpp"
#include "prepared.hpp"

namespace polyhit::detail {

using simd::lanes;

// ---- primitive access: what a kernel body calls prim(field) and prim.slot(i, field) ----

// Ray packets: one primitive, broadcast to every lane.
template <class Arch>
struct BroadcastPrim {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  const float* head;
  const float* slots;
  int slot_floats;
  int count;
  F operator()(int field) const { return F(head[field]); }
  F slot(int i, int field) const { return F(slots[i * slot_floats + field]); }
  int max_count() const { return count; }
  M live(int i) const { return M(i < count); }
};

// Primitive lanes: W primitives of one SoA block, one per lane (stride block_lanes).
template <class Arch>
struct LanePrims {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  using I = typename lanes<Arch>::I;
  const float* head;
  const float* slots;
  int slot_floats;
  int count;
  I counts;
  F operator()(int field) const { return simd::load_lanes<Arch>(head + field * block_lanes); }
  F slot(int i, int field) const { return simd::load_lanes<Arch>(slots + (i * slot_floats + field) * block_lanes); }
  int max_count() const { return count; }
  M live(int i) const { return int_less(I(i), counts); }

  static M int_less(I a, I b) {
    if constexpr (std::is_same_v<Arch, simd::scalar_arch>) return a < b;
    else return xsimd::bool_cast(a < b);
  }
};

// ---- rays ----
// (non-template helpers have internal linkage: see simd/lanes.hpp)
namespace {

inline bool finite(float x) { return simd::abs(x) <= simd::max_float; }
inline float clamp_tnear(float t) { return t < -simd::max_float ? -simd::max_float : t; }
inline float clamp_tfar(float t) { return t > simd::max_float ? simd::max_float : t; }

// The rays every test misses without looking at a primitive.
inline bool ray_is_valid(const RayView& r, std::size_t i) {
  const float dx = r.dir_x[i], dy = r.dir_y[i], dz = r.dir_z[i];
  return finite(r.org_x[i]) && finite(r.org_y[i]) && finite(r.org_z[i]) && finite(dx) && finite(dy) &&
         finite(dz) && (dx != 0.f || dy != 0.f || dz != 0.f) && r.tnear[i] <= r.tfar[i];  // false for NaN
}

// Ray i's result, into every array the caller gave.
inline void write_hit(const HitView& h, std::size_t i, float t, float u, float v, std::uint32_t prim,
                      std::uint32_t fan) {
  if (h.t) h.t[i] = t;
  if (h.u) h.u[i] = u;
  if (h.v) h.v[i] = v;
  if (h.prim) h.prim[i] = prim;
  if (h.fan) h.fan[i] = fan;
}
inline void write_miss(const HitView& h, std::size_t i) { write_hit(h, i, simd::inf, 0.f, 0.f, no_hit, 0); }

// Ray i's outcome, as the job wants it written: with keep_closer (leaf calls) only a hit
// that beats the (t, prim) already in the caller's arrays, ties to the lower prim, and
// never a miss; so several leaf calls compose into the closest hit. (emit_hit, below,
// also orders equal float t exactly for the exact_order methods.)
inline bool beats_written(const HitView& h, std::size_t i, float t, std::uint32_t prim) {
  return t < h.t[i] || (t == h.t[i] && prim < h.prim[i]);
}
inline void emit_miss(const Job& job, std::size_t i) {
  if (!job.keep_closer) write_miss(job.hits, i);
}
inline void emit_occluded(const Job& job, std::size_t i, bool hit) {
  if (hit) job.occluded[i] = 1;
  else if (!job.keep_closer) job.occluded[i] = 0;
}

}  // namespace

// What a ray that hits nothing gets written (an invalid ray, say: ray_is_valid is false).
template <bool AnyHit>
auto miss_writer(const Job& job) {
  return [&job](std::size_t i) {
    if constexpr (AnyHit) emit_occluded(job, i, false);
    else emit_miss(job, i);
  };
}

// W rays gathered into aligned lanes. Lanes past `n` repeat ray 0 and are not valid.
template <class Arch>
struct RayPacket {
  static constexpr std::size_t W = lanes<Arch>::width;
  alignas(64) float v[8][W];
  bool valid[W];

  void gather(const RayView& r, const std::uint32_t* idx, std::size_t n) {
    for (std::size_t j = 0; j < W; ++j) {
      const std::size_t i = idx[j < n ? j : 0];
      v[0][j] = r.org_x[i], v[1][j] = r.org_y[i], v[2][j] = r.org_z[i];
      v[3][j] = r.dir_x[i], v[4][j] = r.dir_y[i], v[5][j] = r.dir_z[i];
      // t = +-inf can never be hit; clamping keeps every accepted t finite
      v[6][j] = clamp_tnear(r.tnear[i]);
      v[7][j] = clamp_tfar(r.tfar[i]);
      valid[j] = j < n;
    }
  }
  simd::RayLanes<Arch> lanes_() const {
    simd::RayLanes<Arch> out;
    for (int a = 0; a < 3; ++a) out.o[a] = simd::load_lanes<Arch>(v[a]), out.d[a] = simd::load_lanes<Arch>(v[3 + a]);
    out.tnear = simd::load_lanes<Arch>(v[6]);
    out.tfar = simd::load_lanes<Arch>(v[7]);
    return out;
  }
};

// Walks the rays idx[0..count) in packets of W valid rays. Invalid rays go to
// on_invalid(i). A test that buckets rays by axis gets packets of one bucket, with the
// bucket as `key`. `idx` may be null for the rays 0..count.
template <class Method, std::size_t W, class OnInvalid, class OnPacket>
void for_each_packet(const RayView& r, const std::uint32_t* idx, std::size_t count, OnInvalid&& on_invalid,
                     OnPacket&& on_packet) {
  constexpr std::size_t chunk = 256, buckets = Method::buckets_rays_by_axis ? 6 : 1;
  std::uint32_t index[buckets][chunk];
  for (std::size_t begin = 0; begin < count; begin += chunk) {
    const std::size_t end = count < begin + chunk ? count : begin + chunk;
    std::size_t fill[buckets] = {};
    for (std::size_t k = begin; k < end; ++k) {
      const std::size_t i = idx ? idx[k] : k;
      if (!ray_is_valid(r, i)) {
        on_invalid(i);
        continue;
      }
      std::size_t b = 0;
      if constexpr (Method::buckets_rays_by_axis) b = simd::ray_axis_key(r.dir_x[i], r.dir_y[i], r.dir_z[i]);
      index[b][fill[b]++] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t b = 0; b < buckets; ++b)
      for (std::size_t p = 0; p < fill[b]; p += W)
        on_packet(index[b] + p, fill[b] - p < W ? fill[b] - p : W, static_cast<int>(b));
  }
}

// The closest candidate so far, per lane.
template <class Arch>
struct Best {
  using F = typename lanes<Arch>::F;
  using I = typename lanes<Arch>::I;
  F t = F(simd::inf), U = F(0.f), V = F(0.f), den = F(1.f);
  I prim = I(-1), fan = I(0);

  // The lanes, stored for scalar access.
  struct Spilled {
    static constexpr std::size_t W = lanes<Arch>::width;
    alignas(64) float t[W], U[W], V[W], den[W];
    alignas(64) std::int32_t prim[W], fan[W];
  };
  Spilled spill() const {
    Spilled s;
    simd::store_lanes<Arch>(s.t, t);
    simd::store_lanes<Arch>(s.U, U);
    simd::store_lanes<Arch>(s.V, V);
    simd::store_lanes<Arch>(s.den, den);
    simd::store_int_lanes<Arch>(s.prim, prim);
    simd::store_int_lanes<Arch>(s.fan, fan);
    return s;
  }
};

// ---- exact ordering: methods with exact_order (triangle::Exact) ----
// Their candidates carry t~ and a bound on |t~ - t| (in U). Two hits are ordered by the
// bounds where those are apart, else exactly by Method::order_t; the closest one's t, u
// and v come from Method::refine.
// (polyhit::exact_order, in polyhit/method.hpp)

// (templates whose arguments do not name the ISA have internal linkage: see simd/lanes.hpp)
namespace {
// Ray i of the job as the exact hooks take it (tnear and tfar clamped, as in the lanes).
template <class Method>
typename Method::ScalarRay scalar_ray(const RayView& r, std::size_t i) {
  return {{r.org_x[i], r.org_y[i], r.org_z[i]}, {r.dir_x[i], r.dir_y[i], r.dir_z[i]}, clamp_tnear(r.tnear[i]),
          clamp_tfar(r.tfar[i])};
}
}  // namespace

// Rays in lanes, spilled for the hooks.
template <class Method, class Arch>
struct SpilledRays {
  simd::LaneArray<Arch> v[8];
  explicit SpilledRays(const simd::RayLanes<Arch>& r) {
    for (int k = 0; k < 3; ++k) v[k] = simd::LaneArray<Arch>(r.o[k]), v[3 + k] = simd::LaneArray<Arch>(r.d[k]);
    v[6] = simd::LaneArray<Arch>(r.tnear), v[7] = simd::LaneArray<Arch>(r.tfar);
  }
  typename Method::ScalarRay operator[](std::size_t j) const {
    return {{v[0][j], v[1][j], v[2][j]}, {v[3][j], v[4][j], v[5][j]}, v[6][j], v[7][j]};
  }
};

namespace {
// The exact order: whether hit (t_p, bound U_p) on primitive p beats (t_q, U_q) on q, the
// smaller exact t, ties to the lower prim. The bounds decide where they are apart; else
// Method::order_t.
template <class Method>
bool exact_beats(const typename Method::ScalarRay& ray, const Prepared& P, std::int32_t p, float tp, float Up,
                 std::int32_t q, float tq, float Uq) {
  if (tp + Up < tq - Uq) return true;
  if (tp - Up > tq + Uq) return false;
  if (const int order = Method::order_t(ray, P.record(std::size_t(p)), P.record(std::size_t(q)))) return order < 0;
  return p < q;
}

// A hit's t, u, v and fan, from Method::refine.
template <class Method>
void finish_lane(const Prepared& P, const typename Method::ScalarRay& ray, std::int32_t prim, float& t, float& u,
                 float& v, std::int32_t& fan) {
  std::uint32_t f = 0;
  Method::refine(ray, P.record(std::size_t(prim)), t, u, v, f);
  fan = static_cast<std::int32_t>(f);
}
}  // namespace

// The lanes where candidate (c, pid) beats best (exact_beats). ray_of(j) is lane j's ray.
template <class Method, class Arch, class RayOf>
typename lanes<Arch>::M exact_closer(typename lanes<Arch>::M hit, const simd::Candidate<Arch>& c,
                                     typename lanes<Arch>::I pid, const Best<Arch>& best, const Prepared& P,
                                     RayOf&& ray_of) {
  using M = typename lanes<Arch>::M;
  // best.t = inf, best.U = 0 where there is no hit yet
  const M sure = hit & (c.t + c.U < best.t - best.U);
  const M unsure = hit & !sure & !(c.t - c.U > best.t + best.U);
  if (simd::none(unsure)) return sure;
  constexpr std::size_t W = lanes<Arch>::width;
  bool lane[W], out[W];
  alignas(64) std::int32_t p[W];
  simd::store_mask_lanes<Arch>(lane, unsure);
  simd::store_mask_lanes<Arch>(out, sure);
  simd::store_int_lanes<Arch>(p, pid);
  const simd::LaneArray<Arch> t(c.t), U(c.U);
  const auto s = best.spill();
  for (std::size_t j = 0; j < W; ++j)
    if (lane[j]) out[j] = s.prim[j] < 0 || exact_beats<Method>(ray_of(j), P, p[j], t[j], U[j], s.prim[j], s.t[j], s.U[j]);
  return simd::load_mask_lanes<Arch>(out);
}

// ---- layout (a): W rays in the lanes, each primitive broadcast in turn ----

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
        closer = exact_beats<Method>(scalar_ray<Method>(job.rays, i), *job.prims, std::int32_t(prim), t, 0.f,
                                     std::int32_t(h.prim[i]), h.t[i], 0.f);
    if (!closer) return;
  }
  write_hit(h, i, t, u, v, prim, fan);
}
}  // namespace

// The exact t, u, v and fan of each lane's closest hit (u = v = 0 on a miss, as for the others).
template <class Method, class Arch>
[[gnu::noinline]] void finish_exact(const Prepared& P, const simd::RayLanes<Arch>& rays, Best<Arch>& best) {
  auto s = best.spill();
  const SpilledRays<Method, Arch> ray(rays);
  constexpr std::size_t W = lanes<Arch>::width;
  if constexpr (requires { Method::template refine_lanes<Arch>; }) {
    // the method refines the packet's hits at once (fan stays as the test set it)
    typename Method::ScalarRay r[W];
    const float* heads[W];
    for (std::size_t j = 0; j < W; ++j) {
      r[j] = ray[j];
      heads[j] = s.prim[j] < 0 ? nullptr : P.record(std::size_t(s.prim[j])).head;
      if (s.prim[j] < 0) s.U[j] = s.V[j] = 0.f;
    }
    Method::template refine_lanes<Arch>(W, r, heads, s.t, s.U, s.V);
  } else {
    for (std::size_t j = 0; j < W; ++j) {
      if (s.prim[j] < 0) s.U[j] = s.V[j] = 0.f;
      else finish_lane<Method>(P, ray[j], s.prim[j], s.t[j], s.U[j], s.V[j], s.fan[j]);
    }
  }
  best.t = simd::load_lanes<Arch>(s.t);
  best.fan = simd::load_int_lanes<Arch>(s.fan);
  best.U = simd::load_lanes<Arch>(s.U);
  best.V = simd::load_lanes<Arch>(s.V);
}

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
    // exact_closer's rays (only named, not built, for the other methods)
    [[maybe_unused]] std::conditional_t<exact_order<Method>, std::optional<SpilledRays<Method, Arch>>, char> spilled{};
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
      finish_exact<Method, Arch>(P, lanes_in, best);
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

// The validity of ray_is_valid, lane by lane, and the clamped tnear and tfar.
template <class Arch>
typename lanes<Arch>::M valid_lanes(simd::RayLanes<Arch>& r) {
  using F = typename lanes<Arch>::F;
  const F big(simd::max_float), zero(0.f);
  auto ok = (simd::abs(r.o[0]) <= big) & (simd::abs(r.o[1]) <= big) & (simd::abs(r.o[2]) <= big) &
            (simd::abs(r.d[0]) <= big) & (simd::abs(r.d[1]) <= big) & (simd::abs(r.d[2]) <= big) &
            ((r.d[0] != zero) | (r.d[1] != zero) | (r.d[2] != zero)) & (r.tnear <= r.tfar);
  r.tnear = simd::select(r.tnear < F(-simd::max_float), F(-simd::max_float), r.tnear);
  r.tfar = simd::select(r.tfar > big, big, r.tfar);
  return ok;
}

// The packet's bucket (simd::ray_axis_key) when every valid lane has the same one, else -1.
template <class Arch>
int uniform_axis_key(const simd::RayLanes<Arch>& r, typename lanes<Arch>::M valid) {
  using F = typename lanes<Arch>::F;
  const F ax = simd::abs(r.d[0]), ay = simd::abs(r.d[1]), az = simd::abs(r.d[2]), zero(0.f);
  // the same first-of-ties rule as ray_axis_key
  const auto x = (ax > ay) & (ax > az);
  const auto y = (!(ax > ay)) & (ay > az);
  const auto z = (!x) & (!y);
  for (int k = 0; k < 3; ++k) {
    const auto on = k == 0 ? x : (k == 1 ? y : z);
    if (!simd::all(on | !valid)) continue;
    const auto neg = r.d[k] < zero;
    if (simd::all(neg | !valid)) return 2 * k + 1;
    if (simd::none(neg & valid)) return 2 * k;
    return -1;
  }
  return -1;
}

// flatten: GCC's inliner otherwise stops short of the kernel body, and a call per
// primitive (lanes passed through memory) costs a third of the throughput. Not under the
// sanitizers: there, with debug info, the flattened drivers take minutes each to compile,
// and speed is not what those builds are for.
#if defined(__SANITIZE_ADDRESS__)
#define POLYHIT_FLATTEN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define POLYHIT_FLATTEN
#endif
#endif
#ifndef POLYHIT_FLATTEN
#define POLYHIT_FLATTEN [[gnu::flatten]]
#endif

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
  const auto flush = [&] {
    for_each_packet<Method, W>(r, pending, pending_count, on_invalid, [&](const std::uint32_t* ids, std::size_t m, int k) {
      RayPacket<Arch> bucket;
      bucket.gather(r, ids, m);
      M any(false);
      const Best<Arch> best =
          trace_packet<Method, Cull, AnyHit, Arch>(P, job.first, job.last, bucket.lanes_(), simd::load_mask_lanes<Arch>(bucket.valid), k, any);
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
    if constexpr (Method::buckets_rays_by_axis) key = uniform_axis_key<Arch>(lanes_in, valid);
    if (key < 0) {
      for (std::size_t j = 0; j < n; ++j) pending[pending_count++] = static_cast<std::uint32_t>(base + j);
      if (pending_count >= pending_max) flush();
      continue;
    }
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
