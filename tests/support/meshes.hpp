// tests/support/meshes.hpp: the closed meshes the all-hits and point-in-mesh tests use,
// and their triangles for the CGAL judge.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "io/obj.hpp"
#include "scenes/scenes.hpp"

namespace polyhit::testing {

// spot.obj (tests/data, CC0): 5,856 triangles, closed.
inline scenes::Mesh spot() {
  const io::Obj obj = io::read_obj(std::string(POLYHIT_TEST_DATA) + "/spot.obj");
  scenes::Mesh m;
  m.positions = obj.positions, m.offsets = obj.offsets, m.indices = obj.indices;
  return m;
}

// Every face as a fan of triangles (the test meshes' faces are convex).
inline std::vector<std::array<Vec3, 3>> triangles_of(const scenes::Mesh& m) {
  std::vector<std::array<Vec3, 3>> out;
  for (std::size_t f = 0; f < m.faces(); ++f) {
    const std::vector<Vec3> v = m.face(f);
    for (std::size_t k = 1; k + 1 < v.size(); ++k) out.push_back({v[0], v[k], v[k + 1]});
  }
  return out;
}

// The mesh with every face's vertex order reversed: its normals point the other way.
inline scenes::Mesh reversed(scenes::Mesh m) {
  for (std::size_t f = 0; f < m.faces(); ++f)
    std::reverse(m.indices.begin() + m.offsets[f], m.indices.begin() + m.offsets[f + 1]);
  return m;
}

}  // namespace polyhit::testing
