// winding_grid.hpp (internal): point-in-mesh without a ray for most points.
//
// A uniform grid over the mesh's box. A cell that no primitive reaches (its box, and the
// slab of its plane, both grown by a sixteenth of a cell) holds no point of the
// surface, so the winding number
// is the same at every point of it: the cell stores it, from one ray per row of cells at
// build time. A point in such a cell takes the cell's winding; a point outside the mesh's
// box has winding 0 (a ray away from the box meets nothing); the rest are traced.
#pragma once

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::detail {

struct Bounds;

class WindingGrid {
 public:
  static constexpr std::int8_t surface = -128;  // a cell the surface may reach: trace

  // Cells over the mesh's box, about 512 per primitive and at most 256 per axis; cells
  // primitive p (its box bounds[p], its vertices loop(p)) may reach are marked `surface`.
  // Empty (no cells) for a box of zero extent along some axis.
  WindingGrid(std::span<const Bounds> bounds, const std::function<std::span<const Vec3>(std::size_t)>& loop);

  bool empty() const { return cells_.empty(); }
  int size(int axis) const { return n_[axis]; }
  // The centre of cell (i, j, k), rounded to float (still well inside the cell).
  Vec3 centre(int i, int j, int k) const;
  std::int8_t& at(int i, int j, int k) { return cells_[index(i, j, k)]; }

  // The winding of p when the grid knows it (p outside the box, or in a cell the surface
  // does not reach); false when p must be traced.
  bool lookup(float x, float y, float z, std::int32_t& winding) const;

  std::size_t bytes() const { return cells_.size(); }

 private:
  void mark_coarse_centres();
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(n_[1]) + static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(n_[0]) +
           static_cast<std::size_t>(i);
  }
  double lo_[3] = {}, h_[3] = {}, inv_h_[3] = {};
  float box_lo_[3] = {}, box_hi_[3] = {};
  int n_[3] = {};
  std::vector<std::int8_t> cells_;
};

}  // namespace polyhit::detail
