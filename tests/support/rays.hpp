// tests/support/rays.hpp: owning buffers behind RayView and HitView, and soup builders.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "polyhit/polyhit.hpp"

namespace polyhit::testing {

inline constexpr float inf = std::numeric_limits<float>::infinity();
inline constexpr float nan = std::numeric_limits<float>::quiet_NaN();

struct Rays {
  std::vector<float> ox, oy, oz, dx, dy, dz, tnear, tfar;

  void add(Vec3 o, Vec3 d, float tn = 0.f, float tf = inf) {
    ox.push_back(o.x), oy.push_back(o.y), oz.push_back(o.z);
    dx.push_back(d.x), dy.push_back(d.y), dz.push_back(d.z);
    tnear.push_back(tn), tfar.push_back(tf);
  }
  std::size_t size() const { return ox.size(); }
  RayView view() const {
    return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data(), size()};
  }
  Vec3 origin(std::size_t i) const { return {ox[i], oy[i], oz[i]}; }
  Vec3 direction(std::size_t i) const { return {dx[i], dy[i], dz[i]}; }
};

struct Hits {
  std::vector<float> t, u, v;
  std::vector<std::uint32_t> prim, fan;
  explicit Hits(std::size_t n) : t(n, -1.f), u(n, -1.f), v(n, -1.f), prim(n, 12345), fan(n, 12345) {}
  HitView view() { return {t.data(), u.data(), v.data(), prim.data(), t.size(), fan.data()}; }
  bool hit(std::size_t i) const { return prim[i] != no_hit; }
};

inline TriangleSoup make_triangles(const std::vector<Vec3>& corners) {
  std::vector<std::uint32_t> idx(corners.size());
  for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
  return TriangleSoup(corners, idx);
}

inline PolygonSoup make_polygons(const std::vector<std::vector<Vec3>>& faces, float tolerance = default_planarity_tolerance) {
  std::vector<Vec3> pos;
  std::vector<std::uint32_t> off{0}, idx;
  for (const auto& f : faces) {
    for (const Vec3& v : f) idx.push_back(static_cast<std::uint32_t>(pos.size())), pos.push_back(v);
    off.push_back(static_cast<std::uint32_t>(idx.size()));
  }
  return PolygonSoup(pos, off, idx, tolerance);
}

template <class Soup, class Test>
Hits trace(const Soup& soup, const Rays& rays, Test test, Isa isa = Isa::best, bool cull = false,
           Layout layout = Layout::automatic) {
  Hits hits(rays.size());
  Options<Test> options;
  options.test = test;
  options.isa = isa;
  options.cull_backfaces = cull;
  options.layout = layout;
  intersect(soup, rays.view(), hits.view(), options);
  return hits;
}

}  // namespace polyhit::testing
