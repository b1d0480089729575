// tests/support/identity.hpp: run a query both ways (closest and any hit) and count the
// rays whose results differ in any bit.
#pragma once

#include <gtest/gtest.h>

#include <bit>
#include <cstdlib>

#include "scenes/scenes.hpp"
#include "support/rays.hpp"

namespace polyhit::testing {

// Under the sanitizers everything runs ~10x slower; there the counts are divided by 10.
inline std::size_t scaled(std::size_t n) { return std::getenv("POLYHIT_SANITIZED") ? n / 10 : n; }

// Random rays, rays aimed at edges and at vertices (n / 4 each), and `invalid` invalid rays.
inline scenes::RaySet aimed_workload(const scenes::Mesh& m, std::size_t n, std::uint64_t seed, std::size_t invalid) {
  scenes::Rng rng(seed);
  scenes::RaySet rays = scenes::random_rays(m, n, rng);
  rays.append(scenes::rays_at(scenes::edge_points(m, n / 4, rng), rng));
  rays.append(scenes::rays_at(scenes::vertex_points(m, n / 4, rng), rng));
  rays.append(scenes::invalid_rays(invalid, rng));
  return rays;
}

struct Result {
  Hits hits;
  std::vector<std::uint8_t> any;
};

template <class Soup, class Test>
Result run(const Soup& soup, const scenes::RaySet& rays, Test test, Isa isa, bool cull, Layout layout,
           Model model = Model::soup) {
  Result r{Hits(rays.size()), std::vector<std::uint8_t>(rays.size())};
  Options<Test> o;
  o.test = test, o.isa = isa, o.cull_backfaces = cull, o.layout = layout, o.model = model;
  intersect(soup, rays.view(), r.hits.view(), o);
  occluded(soup, rays.view(), r.any, o);
  return r;
}

// Counts the rays where `b` differs from `a` in any bit; prints the first few.
inline std::size_t mismatches(const Result& a, const Result& b, const scenes::RaySet& rays) {
  std::size_t bad = 0;
  for (std::size_t i = 0; i < rays.size(); ++i) {
    const bool same = a.hits.prim[i] == b.hits.prim[i] && a.hits.fan[i] == b.hits.fan[i] &&
                      std::bit_cast<std::uint32_t>(a.hits.t[i]) == std::bit_cast<std::uint32_t>(b.hits.t[i]) &&
                      std::bit_cast<std::uint32_t>(a.hits.u[i]) == std::bit_cast<std::uint32_t>(b.hits.u[i]) &&
                      std::bit_cast<std::uint32_t>(a.hits.v[i]) == std::bit_cast<std::uint32_t>(b.hits.v[i]) &&
                      a.any[i] == b.any[i];
    if (!same && bad++ < 3)
      ADD_FAILURE() << "ray " << i << " o=(" << rays.ox[i] << "," << rays.oy[i] << "," << rays.oz[i] << ") d=("
                    << rays.dx[i] << "," << rays.dy[i] << "," << rays.dz[i] << "): prim " << a.hits.prim[i] << " vs "
                    << b.hits.prim[i] << ", t " << a.hits.t[i] << " vs " << b.hits.t[i] << ", any " << int(a.any[i])
                    << " vs " << int(b.any[i]);
  }
  return bad;
}

}  // namespace polyhit::testing
