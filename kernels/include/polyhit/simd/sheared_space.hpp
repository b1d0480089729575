// polyhit/simd/sheared_space.hpp: the ray's sheared space of Woop, Benthin & Wald (2013),
// where the ray is the +z axis: translate by -o, permute the axes so that z is the
// dominant axis of d (swapping x and y when d_z < 0 keeps the winding), then shear x and
// y by -d_x/d_z and -d_y/d_z. Each vertex is transformed on its own, in one fixed order of
// operations, so a vertex shared by two primitives lands on the same float point for both
// (triangle/watertight.hpp, polygon/winding.hpp).
//
// The permutation is each lane's own (ray_axis_key's rule). When every lane of a packet
// has the same one, it is a packet-uniform index; otherwise each component is picked per
// lane: by one register permute of the vertex's three floats (simd/lane_permute.hpp, on
// AVX2 and AVX-512, when the fetch can give their address) or by two selects. Either way a
// lane gets the same floats as it would alone, so the results do not depend on which rays
// share a packet.
#pragma once

#include "polyhit/simd/lane_permute.hpp"
#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
struct ShearedSpace {
  using F = typename lanes<Arch>::F;
  using M = typename lanes<Arch>::M;
  using I = typename lanes<Arch>::I;
  RayLanes<Arch> ray;
  bool uniform;    // every lane has the same permutation, (kx, ky, kz)
  int kx, ky, kz;  // that permutation (uniform only)
  M x_is0, x_is1, y_is0, y_is1, z_is0, z_is1;  // lane by lane: kx == 0, kx == 1, ... (mixed only)
  F sx, sy, sz;    // shear constants: d_kx/d_kz, d_ky/d_kz and 1/d_kz
  I ix, iy, iz;    // lane by lane: kx, ky and kz (mixed only, for the permute)
  V3<F> o_k;       // lane by lane: (o_kx, o_ky, o_kz) (mixed only, for the permute)

  // (the drivers' key is not needed: the permutation comes from each lane's own d)
  static ShearedSpace make(const RayLanes<Arch>& ray, int /*key*/) {
    const F ax = abs(ray.d[0]), ay = abs(ray.d[1]), az = abs(ray.d[2]), zero(0.f);
    // kz: the dominant axis, ties to the later one (ray_axis_key)
    const M z0 = (ax > ay) & (ax > az);
    const M z1 = and_not(ay > az, ax > ay);
    const M z2 = mask_not(z0 | z1);
    const F dz = select(z0, ray.d[0], select(z1, ray.d[1], ray.d[2]));
    const M neg = dz < zero;
    const M no(false);
    // Member by member, not an aggregate: that zero-fills the whole object first (a
    // rep stos of ~1 KB on AVX-512, paid per ray by the blocks and embree models), and
    // the permute's indices and origin are set on the mixed path only (and zeroed on the
    // ISAs without a permute, which never read them).
    ShearedSpace s;
    s.ray = ray;
    s.uniform = false;
    s.kx = s.ky = s.kz = 0;
    s.x_is0 = s.x_is1 = s.y_is0 = s.y_is1 = s.z_is0 = s.z_is1 = no;
    if constexpr (!has_lane_permute<Arch>) s.ix = s.iy = s.iz = I(0), s.o_k = {{F(0.f), F(0.f), F(0.f)}};
    const bool one_axis = all(z0) || all(z1) || all(z2);
    if (one_axis && (all(neg) || none(neg))) {
      s.uniform = true;
      s.kz = all(z0) ? 0 : (all(z1) ? 1 : 2);
      s.kx = (s.kz + 1) % 3;
      s.ky = (s.kx + 1) % 3;
      if (all(neg)) {  // d[kz] < 0: swap x and y to keep the winding
        const int k = s.kx;
        s.kx = s.ky;
        s.ky = k;
      }
      s.sx = ray.d[s.kx] / ray.d[s.kz];
      s.sy = ray.d[s.ky] / ray.d[s.kz];
      s.sz = F(1.f) / ray.d[s.kz];
      return s;
    }
    // (kx, ky) is (kz + 1, kz + 2) mod 3, swapped where d[kz] < 0
    const M pos = mask_not(neg);
    s.z_is0 = z0, s.z_is1 = z1;
    s.x_is0 = (z2 & pos) | (z1 & neg);
    s.x_is1 = (z0 & pos) | (z2 & neg);
    s.y_is0 = (z1 & pos) | (z2 & neg);
    s.y_is1 = (z2 & pos) | (z0 & neg);
    const F dx = pick(s.x_is0, s.x_is1, ray.d), dy = pick(s.y_is0, s.y_is1, ray.d);
    s.sx = dx / dz;
    s.sy = dy / dz;
    s.sz = F(1.f) / dz;
    if constexpr (has_lane_permute<Arch>) {
      s.ix = axis_index(s.x_is0, s.x_is1), s.iy = axis_index(s.y_is0, s.y_is1), s.iz = axis_index(z0, z1);
      s.o_k = {{pick(s.x_is0, s.x_is1, ray.o), pick(s.y_is0, s.y_is1, ray.o), pick(z0, z1, ray.o)}};
    }
    return s;
  }

  // The vertex whose components are fields first .. first + 2 of prim, or of its slot i,
  // sheared (as vertex() below).
  template <class Fetch>
  void field_vertex(const Fetch& prim, int first, F& x, F& y, F& z) const {
    if constexpr (has_lane_permute<Arch> && requires { prim.address(first); })
      if (!uniform) return permuted(prim.address(first), x, y, z);
    vertex([&](int k) { return prim(first + k); }, x, y, z);
  }
  template <class Fetch>
  void slot_vertex(const Fetch& prim, int i, int first, F& x, F& y, F& z) const {
    if constexpr (has_lane_permute<Arch> && requires { prim.slot_address(i, first); })
      if (!uniform) return permuted(prim.slot_address(i, first), x, y, z);
    vertex([&](int k) { return prim.slot(i, first + k); }, x, y, z);
  }

  // The vertex whose component k is component(k), sheared: x and y, and z = v_kz - o_kz
  // (unscaled; sz z is its sheared depth).
  template <class Component>
  void vertex(Component&& component, F& x, F& y, F& z) const {
    if (uniform) {
      z = component(kz) - ray.o[kz];
      x = (component(kx) - ray.o[kx]) - sx * z;
      y = (component(ky) - ray.o[ky]) - sy * z;
      return;
    }
    // the same differences, each picked per lane
    const V3<F> w{{component(0) - ray.o[0], component(1) - ray.o[1], component(2) - ray.o[2]}};
    z = pick(z_is0, z_is1, w);
    x = pick(x_is0, x_is1, w) - sx * z;
    y = pick(y_is0, y_is1, w) - sy * z;
  }

 private:
  static F pick(M is0, M is1, const V3<F>& v) { return select(is0, v[0], select(is1, v[1], v[2])); }
  static I axis_index(M is0, M is1) { return select_int(is0, I(0), select_int(is1, I(1), I(2))); }

  // The mixed path by permutes: each lane's v_k and o_k, then the same difference as above.
  void permuted(const float* v, F& x, F& y, F& z) const
    requires has_lane_permute<Arch>
  {
    const F row = load_row3<Arch>(v);
    z = permute_lanes<Arch>(row, iz) - o_k[2];
    x = (permute_lanes<Arch>(row, ix) - o_k[0]) - sx * z;
    y = (permute_lanes<Arch>(row, iy) - o_k[1]) - sy * z;
  }
};

}  // namespace polyhit::simd
