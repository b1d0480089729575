// reference/io/obj.hpp: a strict reader for the subset of Wavefront OBJ polyhit uses.
#pragma once

#include <string>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::io {

// `v x y z` and `f a b c ...` lines; face indices are 1-based or negative (relative to the
// vertices read so far), in the forms i, i/j, i//k, i/j/k, of which only i is used. Every
// other line is ignored. Errors throw polyhit::Error as "FILE:LINE: what is wrong".
struct Obj {
  std::vector<Vec3> positions;
  std::vector<std::uint32_t> offsets{0};
  std::vector<std::uint32_t> indices;
  std::vector<std::size_t> face_lines;  // the line each face came from
  std::size_t faces() const { return offsets.size() - 1; }
  bool all_triangles() const;
};

Obj read_obj(const std::string& path);
Obj parse_obj(const std::string& text, const std::string& name);

}  // namespace polyhit::io
