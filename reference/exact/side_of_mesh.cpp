#include "side_of_mesh.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>

#include <map>
#include <string>
#include <tuple>

namespace polyhit::exact {

namespace {
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using Inside = CGAL::Side_of_triangle_mesh<Mesh, K>;
}  // namespace

struct SideOfMesh::Impl {
  Mesh mesh;
  std::unique_ptr<Inside> inside;
};

SideOfMesh::SideOfMesh(const std::vector<std::array<Vec3, 3>>& triangles) : impl_(std::make_unique<Impl>()) {
  std::map<std::tuple<float, float, float>, Mesh::Vertex_index> ids;
  const auto vertex = [&](const Vec3& v) {
    const auto key = std::make_tuple(v.x, v.y, v.z);
    const auto it = ids.find(key);
    if (it != ids.end()) return it->second;
    return ids[key] = impl_->mesh.add_vertex(K::Point_3(v.x, v.y, v.z));
  };
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const auto& t = triangles[i];
    if (impl_->mesh.add_face(vertex(t[0]), vertex(t[1]), vertex(t[2])) == Mesh::null_face())
      throw Error("SideOfMesh: triangle " + std::to_string(i) + " makes the surface non-manifold");
  }
  impl_->inside = std::make_unique<Inside>(impl_->mesh);
}

SideOfMesh::~SideOfMesh() = default;
SideOfMesh::SideOfMesh(SideOfMesh&&) noexcept = default;

Side SideOfMesh::side(double x, double y, double z) const {
  switch ((*impl_->inside)(K::Point_3(x, y, z))) {
    case CGAL::ON_BOUNDED_SIDE: return Side::inside;
    case CGAL::ON_BOUNDARY: return Side::boundary;
    default: return Side::outside;
  }
}

}  // namespace polyhit::exact
