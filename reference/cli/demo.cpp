// polyhit demo: trace the built-in scene (a unit cube of triangles and of quads) with
// every test and print the hits. `make report` runs it until the full report exists.
#include <cstdio>
#include <iostream>

#include "commands.hpp"
#include "polyhit/polyhit.hpp"
#include "scenes/scenes.hpp"

namespace polyhit::cli {

namespace {

// A unit cube at the origin: 8 vertices, 6 quads, and the same as 12 triangles.
scenes::Mesh cube_quads() {
  scenes::Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (auto f : {std::vector<std::uint32_t>{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5},
                 {0, 4, 7, 3}})
    m.add_face(f);
  return m;
}

scenes::RaySet demo_rays() {
  scenes::RaySet r;
  r.add({0.5f, 0.5f, -1}, {0, 0, 1});        // through the middle of the bottom face
  r.add({0.25f, 0.75f, 3}, {0, 0, -1});      // down through the top face
  r.add({-1, 0.3f, 0.6f}, {1, 0, 0});        // in through the side
  r.add({1, 1, -1}, {0, 0, 1});              // along an edge of the cube
  r.add({2, 2, 2}, {-1, -1, -1});            // at the corner (1,1,1)
  r.add({3, 3, 3}, {1, 0, 0});               // away from the cube: a miss
  return r;
}

void demo() {
  const scenes::Mesh quads = cube_quads();
  std::vector<std::uint32_t> tri;
  for (std::size_t f = 0; f < quads.faces(); ++f) {
    const auto* q = &quads.indices[quads.offsets[f]];
    tri.insert(tri.end(), {q[0], q[1], q[2], q[0], q[2], q[3]});
  }
  const TriangleSoup tris(quads.positions, tri);
  const PolygonSoup polys(quads.positions, quads.offsets, quads.indices);
  const scenes::RaySet rays = demo_rays();
  std::vector<float> t(rays.size()), u(rays.size()), v(rays.size());
  std::vector<std::uint32_t> prim(rays.size()), fan(rays.size());
  const HitView hits{t.data(), u.data(), v.data(), prim.data(), rays.size(), fan.data()};
  std::printf("polyhit %s demo: a unit cube, %zu rays, ISA %s\n", version, rays.size(),
              std::string(to_string(best_isa())).c_str());
  const auto print = [&](std::string_view kind, std::string_view name) {
    std::printf("%-9s %-16s", std::string(kind).c_str(), std::string(name).c_str());
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (prim[i] == no_hit) std::printf("  miss             ");
      else std::printf("  #%-2u t=%-5.3f f%u   ", prim[i], t[i], fan[i]);
    std::printf("\n");
  };
  for (TriangleTest test : all_triangle_tests) {
    TriangleOptions o;
    o.test = test;
    intersect(tris, rays.view(), hits, o);
    print("triangles", to_string(test));
  }
  for (PolygonTest test : all_polygon_tests) {
    PolygonOptions o;
    o.test = test;
    intersect(polys, rays.view(), hits, o);
    print("quads", to_string(test));
  }
}

}  // namespace

void add_demo(CLI::App& app) {
  app.add_subcommand("demo", "Trace the built-in demo scene with every test")->callback(demo);
}

}  // namespace polyhit::cli
