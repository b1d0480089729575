// polyhit/simd/sheared_space.hpp: the ray's sheared space of Woop, Benthin & Wald (2013),
// where the ray is the +z axis: translate by -o, permute the axes so that z is the
// dominant axis of d (swapping x and y when d_z < 0 keeps the winding), then shear x and
// y by -d_x/d_z and -d_y/d_z. Each vertex is transformed on its own, in one fixed order of
// operations, so a vertex shared by two primitives lands on the same float point for both
// (triangle/watertight.hpp, polygon/winding.hpp).
#pragma once

#include "polyhit/simd/lanes.hpp"

namespace polyhit::simd {

template <class Arch>
struct ShearedSpace {
  using F = typename lanes<Arch>::F;
  RayLanes<Arch> ray;
  int kx, ky, kz;  // the permutation: the packet's rays share one dominant axis and sign
  F sx, sy, sz;    // shear constants: d_kx/d_kz, d_ky/d_kz and 1/d_kz

  // key: ray_axis_key of the packet's rays
  static ShearedSpace make(const RayLanes<Arch>& ray, int key) {
    ShearedSpace s{ray, 0, 0, key / 2, F(0.f), F(0.f), F(0.f)};
    s.kx = (s.kz + 1) % 3;
    s.ky = (s.kx + 1) % 3;
    if (key % 2) {  // d[kz] < 0: swap x and y to keep the winding
      const int k = s.kx;
      s.kx = s.ky;
      s.ky = k;
    }
    s.sx = ray.d[s.kx] / ray.d[s.kz];
    s.sy = ray.d[s.ky] / ray.d[s.kz];
    s.sz = F(1.f) / ray.d[s.kz];
    return s;
  }

  // The vertex whose component k is component(k), sheared: x and y, and z = v_kz - o_kz
  // (unscaled; sz z is its sheared depth).
  template <class Component>
  void vertex(Component&& component, F& x, F& y, F& z) const {
    z = component(kz) - ray.o[kz];
    x = (component(kx) - ray.o[kx]) - sx * z;
    y = (component(ky) - ray.o[ky]) - sy * z;
  }
};

}  // namespace polyhit::simd
