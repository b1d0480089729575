#include "faces.hpp"

#include <cmath>
#include <string>

namespace polyhit::detail {

void check_finite(std::span<const Vec3> positions) {
  for (std::size_t v = 0; v < positions.size(); ++v) {
    const Vec3& p = positions[v];
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
      throw Error("vertex " + std::to_string(v) + ": coordinate is not finite", {Error::Kind::vertex, v});
  }
}

std::vector<Vec3> gather_faces(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
                               std::span<const std::uint32_t> indices) {
  if (offsets.empty() || offsets[0] != 0) throw Error("offsets must start with 0");
  if (offsets.back() != indices.size())
    throw Error("offsets end at " + std::to_string(offsets.back()) + " but there are " +
                std::to_string(indices.size()) + " indices");
  std::vector<Vec3> vertices;
  vertices.reserve(indices.size());
  for (std::size_t f = 0; f + 1 < offsets.size(); ++f) {
    const std::string face = "face " + std::to_string(f);
    if (offsets[f + 1] < offsets[f]) throw Error(face + ": offsets decrease", {Error::Kind::face, f});
    const std::size_t n = offsets[f + 1] - offsets[f];
    if (n < 3) throw Error(face + ": has " + std::to_string(n) + " vertices; a polygon needs at least 3", {Error::Kind::face, f});
    for (std::size_t i = offsets[f]; i < offsets[f + 1]; ++i) {
      if (indices[i] >= positions.size())
        throw Error(face + ": vertex index " + std::to_string(indices[i]) + " is out of range (the soup has " +
                    std::to_string(positions.size()) + " positions)",
                    {Error::Kind::face, f});
      vertices.push_back(positions[indices[i]]);
    }
  }
  return vertices;
}

}  // namespace polyhit::detail
