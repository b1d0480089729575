// faces.hpp (internal): the checks both soups make of their input.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::detail {

// Throws polyhit::Error naming the first vertex with a non-finite coordinate.
void check_finite(std::span<const Vec3> positions);

// Checks an indexed polygon mesh (offsets start at 0, never decrease and end at the index
// count; every face has at least 3 vertices and every index is in range) and returns the
// faces' vertices, face after face, so that face f is [offsets[f], offsets[f+1]) of it.
// Throws polyhit::Error naming the face.
std::vector<Vec3> gather_faces(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
                               std::span<const std::uint32_t> indices);

}  // namespace polyhit::detail
