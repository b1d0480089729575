// closed_mesh.hpp (internal): whether a soup bounds a volume, so that the winding number
// of a point is defined by one ray.
#pragma once

#include <functional>
#include <span>
#include <string>

#include "polyhit/types.hpp"

namespace polyhit::detail {

// Faces 0 .. faces-1, each a closed loop of vertices (loop(f)), shared by position (the
// float bits, with -0 = +0). Empty when every edge of nonzero length lies in exactly two
// faces, which run it in opposite directions; else a message naming an edge that does
// not, and why: a boundary edge, faces that run it the same way (inconsistent
// orientation), or more than two faces (non-manifold). `name` is what a face is called
// in the message ("triangle", "face", "polygon").
// The face named is the caller's (caller_index of a loop), and `kind` says what it indexes.
struct UnmatchedEdge {
  std::string message;  // empty: the mesh is closed
  Error::Item item;
};
UnmatchedEdge unmatched_edge(std::size_t faces, const std::function<std::span<const Vec3>(std::size_t)>& loop,
                             const std::function<std::size_t(std::size_t)>& caller_index, const char* name,
                             Error::Kind kind);

}  // namespace polyhit::detail
