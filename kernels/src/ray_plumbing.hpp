// ray_plumbing.hpp (internal): what every layout does with rays: the validity rule,
// writing results, gathering packets, bucketing by axis and the closest hit per lane.
// Included only by the per-ISA translation units.
#pragma once

#include "job.hpp"
#include "polyhit/simd/lane_permute.hpp"
#include "polyhit/simd/lanes.hpp"
#include "polyhit/simd/ray_axis.hpp"
#include "view_ray.hpp"

namespace polyhit::detail {

using simd::lanes;

namespace {
// tnear and tfar clamped to finite values, lane by lane, since t = +-inf can never be hit
// (a NaN stays NaN): clamp_tnear and clamp_tfar.
template <class Arch>
void clamp_t_lanes(simd::RayLanes<Arch>& r) {
  using F = typename lanes<Arch>::F;
  const F big(simd::max_float);
  r.tnear = simd::select(r.tnear < simd::negate(big), simd::negate(big), r.tnear);
  r.tfar = simd::select(r.tfar > big, big, r.tfar);
}

// The rays every test misses without looking at a primitive (zero, NaN or infinite o or d
// components; NaN tnear or tfar; tnear > tfar), lane by lane; and t clamped (clamp_t_lanes).
template <class Arch>
typename lanes<Arch>::M valid_lanes(simd::RayLanes<Arch>& r) {
  using F = typename lanes<Arch>::F;
  const F big(simd::max_float), zero(0.f);
  auto ok = (simd::abs(r.o[0]) <= big) & (simd::abs(r.o[1]) <= big) & (simd::abs(r.o[2]) <= big) &
            (simd::abs(r.d[0]) <= big) & (simd::abs(r.d[1]) <= big) & (simd::abs(r.d[2]) <= big) &
            ((r.d[0] != zero) | (r.d[1] != zero) | (r.d[2] != zero)) & (r.tnear <= r.tfar);
  clamp_t_lanes<Arch>(r);
  return ok;
}

// The same rule for ray i of a view.
inline bool ray_is_valid(const RayView& r, std::size_t i) {
  simd::RayLanes<simd::scalar_arch> one{{r.org_x[i], r.org_y[i], r.org_z[i]}, {r.dir_x[i], r.dir_y[i], r.dir_z[i]},
                                        r.tnear[i], r.tfar[i]};
  return valid_lanes<simd::scalar_arch>(one);
}
}  // namespace

// The lanes whose dominant axis of d is x, and y (the others: z), by ray_axis_key's
// first-of-ties rule.
template <class Arch>
void dominant_axis_lanes(const simd::RayLanes<Arch>& r, typename lanes<Arch>::M& x, typename lanes<Arch>::M& y) {
  using F = typename lanes<Arch>::F;
  const F ax = simd::abs(r.d[0]), ay = simd::abs(r.d[1]), az = simd::abs(r.d[2]);
  x = (ax > ay) & (ax > az);
  y = simd::and_not(ay > az, ax > ay);
}

// The packet's bucket (simd::ray_axis_key) when every valid lane has the same one, else -1.
template <class Arch>
int uniform_axis_key(const simd::RayLanes<Arch>& r, typename lanes<Arch>::M valid) {
  using F = typename lanes<Arch>::F;
  const F zero(0.f);
  typename lanes<Arch>::M x, y;
  dominant_axis_lanes<Arch>(r, x, y);
  const auto z = simd::mask_not(x | y);
  for (int k = 0; k < 3; ++k) {
    const auto on = k == 0 ? x : (k == 1 ? y : z);
    if (!simd::all(on | simd::mask_not(valid))) continue;
    const auto neg = r.d[k] < zero;
    if (simd::all(neg | simd::mask_not(valid))) return 2 * k + 1;
    if (simd::none(neg & valid)) return 2 * k;
    return -1;
  }
  return -1;
}

// Each lane's bucket, simd::ray_axis_key.
template <class Arch>
typename lanes<Arch>::I axis_keys(const simd::RayLanes<Arch>& r) {
  using F = typename lanes<Arch>::F;
  using I = typename lanes<Arch>::I;
  typename lanes<Arch>::M x, y;
  dominant_axis_lanes<Arch>(r, x, y);
  const F dk = simd::select(x, r.d[0], simd::select(y, r.d[1], r.d[2]));
  return simd::select_int(x, I(0), simd::select_int(y, I(2), I(4))) + simd::select_int(dk < F(0.f), I(1), I(0));
}

// body.template operator()<Cull>() for the query's culling. The drivers are compiled once
// for both values and branch here, around their innermost loops over primitives: compiled
// once per value, they were almost half of the kernels' compile time. (A branch per test
// instead cost the exact polygons 24% more instructions on miss-heavy rays.)
template <class Body>
inline decltype(auto) with_cull(bool cull, Body&& body) {
  return cull ? body.template operator()<true>() : body.template operator()<false>();
}

// (non-template helpers have internal linkage: see simd/lanes.hpp)
namespace {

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
// never a miss; so several leaf calls compose into the closest hit. (emit_hit, in
// exact_ordering.hpp, also orders equal float t exactly for the exact_order methods.)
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

// What a ray that hits nothing gets written (an invalid ray, say: ray_is_valid is false).
// In here too: its template arguments name no ISA, so its lambda would be one weak symbol
// for every ISA's TU.
template <bool AnyHit>
auto miss_writer(const Job& job) {
  return [&job](std::size_t i) {
    if constexpr (AnyHit) emit_occluded(job, i, false);
    else emit_miss(job, i);
  };
}

}  // namespace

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

// The rays idx[0..n) as lanes, and in `valid` the lanes below n; by hardware gathers where
// the ray indices fit their 32-bit lanes (a regrouped packet's rays are scattered).
template <class Arch>
simd::RayLanes<Arch> gather_packet(const RayView& r, const std::uint32_t* idx, std::size_t n,
                                   typename lanes<Arch>::M& valid) {
  constexpr std::size_t W = lanes<Arch>::width;
  if (std::is_same_v<Arch, simd::scalar_arch> || r.count > 0x7fffffffu) {
    RayPacket<Arch> packet;
    packet.gather(r, idx, n);
    valid = simd::load_mask_lanes<Arch>(packet.valid);
    return packet.lanes_();
  }
  alignas(64) std::int32_t at[W];
  bool below_n[W];
  for (std::size_t j = 0; j < W; ++j) at[j] = static_cast<std::int32_t>(idx[j < n ? j : 0]), below_n[j] = j < n;
  valid = simd::load_mask_lanes<Arch>(below_n);
  const typename lanes<Arch>::I index = simd::load_int_lanes<Arch>(at);
  simd::RayLanes<Arch> out;
  const float* const o[3] = {r.org_x, r.org_y, r.org_z};
  const float* const d[3] = {r.dir_x, r.dir_y, r.dir_z};
  for (int a = 0; a < 3; ++a)
    out.o[a] = simd::gather_lanes<Arch>(o[a], index), out.d[a] = simd::gather_lanes<Arch>(d[a], index);
  out.tnear = simd::gather_lanes<Arch>(r.tnear, index), out.tfar = simd::gather_lanes<Arch>(r.tfar, index);
  clamp_t_lanes<Arch>(out);
  return out;
}

// Whether the rays of a call over `prims` primitives go in packets of one ray_axis_key:
// always for a test that needs it (buckets_rays_by_axis), and from buckets_rays_from
// primitives on for one whose sheared space permutes per lane, on an ISA without a lane
// permute (there the regrouping, paid once per ray, costs less than the two selects per
// component of every test; with the permute, the per-lane path is faster at every K).
template <class Method, class Arch>
bool buckets_by_axis(std::size_t prims) {
  if constexpr (Method::buckets_rays_by_axis) return true;
  else if constexpr (requires { Method::buckets_rays_from; })
    return !simd::has_lane_permute<Arch> && prims >= Method::buckets_rays_from;
  else return false;
}

// Walks the rays idx[0..count) in packets of W valid rays. Invalid rays go to
// on_invalid(i). With `bucket`, packets hold rays of one bucket, with the bucket as
// `key`. `idx` may be null for the rays 0..count.
template <std::size_t W, class OnInvalid, class OnPacket>
void for_each_packet(const RayView& r, const std::uint32_t* idx, std::size_t count, bool bucket,
                     OnInvalid&& on_invalid, OnPacket&& on_packet) {
  constexpr std::size_t chunk = 256, buckets = 6;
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
      if (bucket) b = std::size_t(simd::ray_axis_key(r.dir_x[i], r.dir_y[i], r.dir_z[i]));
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
  using M = typename lanes<Arch>::M;
  F t = F(simd::inf), U = F(0.f), V = F(0.f), den = F(1.f);
  I prim = I(-1), fan = I(0);

  // The lanes of `closer` take candidate c, of primitive p (and its fan triangle, Fan).
  template <bool Fan>
  void take(M closer, const simd::Candidate<Arch>& c, I p) {
    t = simd::select(closer, c.t, t);
    U = simd::select(closer, c.U, U);
    V = simd::select(closer, c.V, V);
    den = simd::select(closer, c.den, den);
    prim = simd::select_int(closer, p, prim);
    if constexpr (Fan) fan = simd::select_int(closer, c.fan, fan);
  }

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

// flatten, on the drivers: GCC's inliner otherwise stops short of the kernel body, and a
// call per primitive (lanes passed through memory) costs a third of the throughput. But
// a flattened driver holds a copy of everything at each place it is reached from, and
// those copies took the polygon kernels' TU from 50 s to 210 s to compile. So a driver
// reaches its per-packet work from one call site (run_ray_packets), and the models reach
// a block's test through POLYHIT_OUT_OF_LINE (test_block_apart): flattened once, and
// called once per block. Not under the sanitizers: there, with debug info, the flattened
// drivers take minutes each to compile, and speed is not what those builds are for.
#if defined(__SANITIZE_ADDRESS__)
#define POLYHIT_FLATTEN
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define POLYHIT_FLATTEN
#endif
#endif
#ifndef POLYHIT_FLATTEN
#define POLYHIT_FLATTEN [[gnu::flatten]]
#define POLYHIT_OUT_OF_LINE [[gnu::flatten, gnu::noinline]]
#else
#define POLYHIT_OUT_OF_LINE [[gnu::noinline]]
#endif

}  // namespace polyhit::detail
