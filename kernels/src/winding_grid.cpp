#include "winding_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "scene_blocks.hpp"

namespace polyhit::detail {

namespace {
// A primitive's plane in double: n.x = d for its points, give or take `thickness` (the
// rounding for triangles; the planarity tolerance for polygons).
struct Slab {
  double n[3], d, thickness;
};
Slab slab_of(std::span<const Vec3> v) {
  double n[3] = {0, 0, 0};
  for (std::size_t i = 0; i < v.size(); ++i) {  // Newell's normal
    const Vec3& a = v[i];
    const Vec3& b = v[(i + 1) % v.size()];
    n[0] += (double(a.y) - b.y) * (double(a.z) + b.z);
    n[1] += (double(a.z) - b.z) * (double(a.x) + b.x);
    n[2] += (double(a.x) - b.x) * (double(a.y) + b.y);
  }
  double lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : v) {
    const double s = n[0] * p.x + n[1] * p.y + n[2] * p.z;
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  // the rounding of the dots, generously
  const double scale = (std::abs(n[0]) + std::abs(n[1]) + std::abs(n[2])) *
                       std::max({std::abs(lo), std::abs(hi), 1e-300}) * 0x1p-40;
  return {{n[0], n[1], n[2]}, 0.5 * (lo + hi), 0.5 * (hi - lo) + scale};
}
}  // namespace

WindingGrid::WindingGrid(std::span<const Bounds> prims,
                         const std::function<std::span<const Vec3>(std::size_t)>& loop) {
  const std::size_t count = prims.size();
  if (count == 0) return;
  Bounds box = prims[0];
  for (const Bounds& b : prims)
    for (int a = 0; a < 3; ++a) box.lo[a] = std::min(box.lo[a], b.lo[a]), box.hi[a] = std::max(box.hi[a], b.hi[a]);
  double extent[3], volume = 1;
  for (int a = 0; a < 3; ++a) {
    extent[a] = double(box.hi[a]) - double(box.lo[a]);
    if (!(extent[a] > 0)) return;  // flat: no volume to grid
    volume *= extent[a];
  }
  // cubic cells, about 512 per primitive: at spot's 5,856 triangles, 3.5% of the cells
  // are marked (8.4% by the boxes alone; 11.5% at 64 cells per primitive), 3 MB
  const double cell = std::cbrt(volume / (512.0 * double(prims.size())));
  for (int a = 0; a < 3; ++a) {
    n_[a] = static_cast<int>(std::clamp(std::ceil(extent[a] / cell), 1.0, 256.0));
    lo_[a] = box.lo[a];
    h_[a] = extent[a] / n_[a];
    inv_h_[a] = 1 / h_[a];
    box_lo_[a] = box.lo[a], box_hi_[a] = box.hi[a];
  }
  cells_.assign(static_cast<std::size_t>(n_[0]) * static_cast<std::size_t>(n_[1]) * static_cast<std::size_t>(n_[2]), 0);
  // mark the cells each box reaches, with the margin: a cell left unmarked is a
  // sixteenth of a cell away from every primitive, far beyond the rounding of `lookup`
  for (std::size_t p = 0; p < count; ++p) {
    const Bounds& b = prims[p];
    const Slab s = slab_of(loop(p));
    // the slab, grown by the margin and by the cell's half extent along n
    const double reach = s.thickness + (std::abs(s.n[0]) * h_[0] + std::abs(s.n[1]) * h_[1] + std::abs(s.n[2]) * h_[2]) *
                                           (0.5 + 1.0 / 16);
    const bool has_plane = s.n[0] != 0 || s.n[1] != 0 || s.n[2] != 0;  // else (no area) keep the whole box
    int from[3], to[3];
    for (int a = 0; a < 3; ++a) {
      const double margin = h_[a] / 16;
      from[a] = std::clamp(static_cast<int>(std::floor((b.lo[a] - margin - lo_[a]) / h_[a])), 0, n_[a] - 1);
      to[a] = std::clamp(static_cast<int>(std::floor((b.hi[a] + margin - lo_[a]) / h_[a])), 0, n_[a] - 1);
    }
    for (int k = from[2]; k <= to[2]; ++k)
      for (int j = from[1]; j <= to[1]; ++j)
        for (int i = from[0]; i <= to[0]; ++i) {
          if (has_plane) {
            const double c[3] = {lo_[0] + (i + 0.5) * h_[0], lo_[1] + (j + 0.5) * h_[1], lo_[2] + (k + 0.5) * h_[2]};
            if (std::abs(s.n[0] * c[0] + s.n[1] * c[1] + s.n[2] * c[2] - s.d) > reach) continue;
          }
          cells_[index(i, j, k)] = surface;
        }
  }
  mark_coarse_centres();
}

// (called at the end of the constructor) A cell's winding is found at its centre rounded
// to float, which must stay well inside it: where the float grid is coarser than an
// eighth of a cell (a small mesh far from the origin), the cell is traced instead.
void WindingGrid::mark_coarse_centres() {
  for (int a = 0; a < 3; ++a)
    for (int c = 0; c < n_[a]; ++c) {
      const double exact = lo_[a] + (c + 0.5) * h_[a];
      if (std::abs(double(static_cast<float>(exact)) - exact) <= h_[a] / 8) continue;
      for (int u = 0; u < n_[(a + 1) % 3]; ++u)
        for (int v = 0; v < n_[(a + 2) % 3]; ++v) {
          int ijk[3];
          ijk[a] = c, ijk[(a + 1) % 3] = u, ijk[(a + 2) % 3] = v;
          cells_[index(ijk[0], ijk[1], ijk[2])] = surface;
        }
    }
}

Vec3 WindingGrid::centre(int i, int j, int k) const {
  const int c[3] = {i, j, k};
  float p[3];
  for (int a = 0; a < 3; ++a) p[a] = static_cast<float>(lo_[a] + (c[a] + 0.5) * h_[a]);
  return {p[0], p[1], p[2]};
}

bool WindingGrid::lookup(float x, float y, float z, std::int32_t& winding) const {
  if (cells_.empty()) return false;
  const float p[3] = {x, y, z};
  int c[3];
  for (int a = 0; a < 3; ++a) {
    if (p[a] < box_lo_[a] || p[a] > box_hi_[a]) {  // outside the closed box: no surface ahead or around
      winding = 0;
      return true;
    }
    // a product rather than a quotient: its extra rounding is far inside the cells' margin
    c[a] = std::min(static_cast<int>((double(p[a]) - lo_[a]) * inv_h_[a]), n_[a] - 1);
  }
  const std::int8_t w = cells_[index(c[0], c[1], c[2])];
  if (w == surface) return false;
  winding = w;
  return true;
}

}  // namespace polyhit::detail
