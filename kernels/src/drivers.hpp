// drivers.hpp (internal): the loops around the kernel bodies, written once over lanes<Arch>.
// Included only by the per-ISA translation units (kernels_<isa>.cpp).
#pragma once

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

inline void write_miss(const HitView& h, std::size_t i) {
  if (h.t) h.t[i] = simd::inf;
  if (h.u) h.u[i] = 0.f;
  if (h.v) h.v[i] = 0.f;
  if (h.prim) h.prim[i] = no_hit;
  if (h.fan) h.fan[i] = 0;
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

// Walks the rays in packets of W valid rays. Invalid rays go to on_invalid(i). A test
// that buckets rays by axis gets packets of one bucket, with the bucket as `key`.
template <class Method, std::size_t W, class OnInvalid, class OnPacket>
void for_each_packet(const RayView& r, OnInvalid&& on_invalid, OnPacket&& on_packet) {
  constexpr std::size_t chunk = 256, buckets = Method::buckets_rays_by_axis ? 6 : 1;
  std::uint32_t index[buckets][chunk];
  for (std::size_t begin = 0; begin < r.count; begin += chunk) {
    const std::size_t end = r.count < begin + chunk ? r.count : begin + chunk;
    std::size_t fill[buckets] = {};
    for (std::size_t i = begin; i < end; ++i) {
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
};

// ---- layout (a): W rays in the lanes, each primitive broadcast in turn ----

template <class Method, bool Cull, bool AnyHit, class Arch>
void run_ray_packets(const Job& job) {
  using L = lanes<Arch>;
  using M = typename L::M;
  using I = typename L::I;
  constexpr std::size_t W = L::width;
  const Prepared& P = *job.prims;
  const auto on_invalid = [&](std::size_t i) {
    if constexpr (AnyHit) job.occluded[i] = 0;
    else write_miss(job.hits, i);
  };
  for_each_packet<Method, W>(job.rays, on_invalid, [&](const std::uint32_t* idx, std::size_t n, int key) {
    RayPacket<Arch> packet;
    packet.gather(job.rays, idx, n);
    const M valid = simd::load_mask_lanes<Arch>(packet.valid);
    const auto rd = Method::prepare(packet.lanes_(), key);

    if constexpr (AnyHit) {
      M todo = valid;
      for (std::size_t p = 0; p < P.prims && simd::any(todo); ++p) {
        const BroadcastPrim<Arch> prim{P.head.data() + p * P.head_floats, P.slots.data() + P.slot_offset[p],
                                       P.slot_floats, P.count[p]};
        simd::Candidate<Arch> c;
        todo = todo & !Method::template test<Cull, Arch>(todo, rd, prim, P.key[p], c);
      }
      bool hit[W];
      simd::store_mask_lanes<Arch>(hit, valid & !todo);
      for (std::size_t j = 0; j < n; ++j) job.occluded[idx[j]] = hit[j] ? 1 : 0;
    } else {
      Best<Arch> best;
      for (std::size_t p = 0; p < P.prims; ++p) {
        const BroadcastPrim<Arch> prim{P.head.data() + p * P.head_floats, P.slots.data() + P.slot_offset[p],
                                       P.slot_floats, P.count[p]};
        simd::Candidate<Arch> c;
        const M hit = Method::template test<Cull, Arch>(valid, rd, prim, P.key[p], c);
        // perform closest test: strict, so the lowest index wins a tie
        const M closer = hit & (c.t < best.t);
        best.t = simd::select(closer, c.t, best.t);
        best.U = simd::select(closer, c.U, best.U);
        best.V = simd::select(closer, c.V, best.V);
        best.den = simd::select(closer, c.den, best.den);
        best.prim = simd::select_int(closer, I(static_cast<std::int32_t>(p)), best.prim);
        if constexpr (Method::reports_fan) best.fan = simd::select_int(closer, c.fan, best.fan);
      }
      // finalize: one division per ray for u and v
      alignas(64) float t[W], u[W], v[W];
      alignas(64) std::int32_t prim[W], fan[W];
      simd::store_lanes<Arch>(t, best.t);
      simd::store_lanes<Arch>(u, best.U / best.den);
      simd::store_lanes<Arch>(v, best.V / best.den);
      simd::store_int_lanes<Arch>(prim, best.prim);
      simd::store_int_lanes<Arch>(fan, best.fan);
      const HitView& h = job.hits;
      for (std::size_t j = 0; j < n; ++j) {
        const std::size_t i = idx[j];
        if (prim[j] < 0) {
          write_miss(h, i);
          continue;
        }
        if (h.t) h.t[i] = t[j];
        if (h.u) h.u[i] = u[j];
        if (h.v) h.v[i] = v[j];
        if (h.prim) h.prim[i] = static_cast<std::uint32_t>(prim[j]);
        if (h.fan) h.fan[i] = Method::reports_fan ? static_cast<std::uint32_t>(fan[j]) : 0u;
      }
    }
  });
}

// ---- layout (b): one ray broadcast, W primitives of an SoA block in the lanes ----

template <class Method, bool Cull, bool AnyHit, class Arch>
void run_primitive_lanes(const Job& job) {
  using L = lanes<Arch>;
  using F = typename L::F;
  using M = typename L::M;
  using I = typename L::I;
  constexpr std::size_t W = L::width;
  const Prepared& P = *job.prims;
  const Blocks& B = P.blocks();
  const auto on_invalid = [&](std::size_t i) {
    if constexpr (AnyHit) job.occluded[i] = 0;
    else write_miss(job.hits, i);
  };
  // one ray at a time: a "packet" of width 1, broadcast
  for_each_packet<Method, 1>(job.rays, on_invalid, [&](const std::uint32_t* idx, std::size_t, int key) {
    const std::size_t i = idx[0];
    simd::RayLanes<Arch> ray;
    ray.o[0] = F(job.rays.org_x[i]), ray.o[1] = F(job.rays.org_y[i]), ray.o[2] = F(job.rays.org_z[i]);
    ray.d[0] = F(job.rays.dir_x[i]), ray.d[1] = F(job.rays.dir_y[i]), ray.d[2] = F(job.rays.dir_z[i]);
    ray.tnear = F(clamp_tnear(job.rays.tnear[i]));
    ray.tfar = F(clamp_tfar(job.rays.tfar[i]));
    const auto rd = Method::prepare(ray, key);

    Best<Arch> best;
    bool any = false;
    for (std::size_t b = 0; b < B.blocks.size() && !any; ++b) {
      const Blocks::Block& block = B.blocks[b];
      for (std::size_t sub = 0; sub < static_cast<std::size_t>(block_lanes) && !any; sub += W) {
        const I pid = simd::load_int_lanes<Arch>(B.prim.data() + b * block_lanes + sub);
        const I counts = simd::load_int_lanes<Arch>(B.count.data() + b * block_lanes + sub);
        const M real = LanePrims<Arch>::int_less(I(-1), pid);
        if (simd::none(real)) break;  // the rest of the block is padding
        const LanePrims<Arch> prim{B.head.data() + block.head + sub, B.slots.data() + block.slots + sub,
                                   P.slot_floats, block.max_count, counts};
        simd::Candidate<Arch> c;
        const M hit = Method::template test<Cull, Arch>(real, rd, prim, block.key, c);
        if constexpr (AnyHit) {
          any = simd::any(hit);  // early exit
        } else {
          // lanes see primitives out of index order, so a tie in t goes to the lower index explicitly
          const M closer = hit & ((c.t < best.t) | ((c.t == best.t) & LanePrims<Arch>::int_less(pid, best.prim)));
          best.t = simd::select(closer, c.t, best.t);
          best.U = simd::select(closer, c.U, best.U);
          best.V = simd::select(closer, c.V, best.V);
          best.den = simd::select(closer, c.den, best.den);
          best.prim = simd::select_int(closer, pid, best.prim);
          if constexpr (Method::reports_fan) best.fan = simd::select_int(closer, c.fan, best.fan);
        }
      }
    }
    if constexpr (AnyHit) {
      job.occluded[i] = any ? 1 : 0;
    } else {
      // reduce across lanes: the smallest (t, prim)
      alignas(64) float t[W], U[W], V[W], den[W];
      alignas(64) std::int32_t prim[W], fan[W];
      simd::store_lanes<Arch>(t, best.t);
      simd::store_lanes<Arch>(U, best.U);
      simd::store_lanes<Arch>(V, best.V);
      simd::store_lanes<Arch>(den, best.den);
      simd::store_int_lanes<Arch>(prim, best.prim);
      simd::store_int_lanes<Arch>(fan, best.fan);
      std::size_t w = W;
      for (std::size_t j = 0; j < W; ++j)
        if (prim[j] >= 0 && (w == W || t[j] < t[w] || (t[j] == t[w] && prim[j] < prim[w]))) w = j;
      const HitView& h = job.hits;
      if (w == W) {
        write_miss(h, i);
        return;
      }
      if (h.t) h.t[i] = t[w];
      if (h.u) h.u[i] = U[w] / den[w];
      if (h.v) h.v[i] = V[w] / den[w];
      if (h.prim) h.prim[i] = static_cast<std::uint32_t>(prim[w]);
      if (h.fan) h.fan[i] = Method::reports_fan ? static_cast<std::uint32_t>(fan[w]) : 0u;
    }
  });
}

template <class Method, class Arch>
void run_method(const Job& job) {
  const auto pick = [&]<bool Cull, bool AnyHit>() {
    if (job.prim_lanes) run_primitive_lanes<Method, Cull, AnyHit, Arch>(job);
    else run_ray_packets<Method, Cull, AnyHit, Arch>(job);
  };
  if (job.cull) {
    if (job.any_hit) pick.template operator()<true, true>();
    else pick.template operator()<true, false>();
  } else {
    if (job.any_hit) pick.template operator()<false, true>();
    else pick.template operator()<false, false>();
  }
}

}  // namespace polyhit::detail
