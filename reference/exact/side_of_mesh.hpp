// reference/exact/side_of_mesh.hpp: the point-in-mesh judge. CGAL's
// Side_of_triangle_mesh (exact predicates, its own AABB tree) on one closed shell; the
// winding number of nested shells is the sum over shells. Shares no code with kernels/.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::exact {

enum class Side { outside, inside, boundary };

class SideOfMesh {
 public:
  // One closed, consistently oriented triangle mesh; vertices are shared by position.
  // Throws polyhit::Error when CGAL cannot build it as a manifold surface.
  explicit SideOfMesh(const std::vector<std::array<Vec3, 3>>& triangles);
  ~SideOfMesh();
  SideOfMesh(SideOfMesh&&) noexcept;
  Side side(double x, double y, double z) const;  // the exact side of the point (x, y, z)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace polyhit::exact
