#include "closed_mesh.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>
#include <cstdint>
#include <tuple>
#include <vector>

namespace polyhit::detail {

namespace {

using Key = std::array<std::uint32_t, 3>;

Key key_of(const Vec3& v) {
  const auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x == 0.f ? 0.f : x); };
  return {bits(v.x), bits(v.y), bits(v.z)};
}

struct Edge {
  Key lo, hi;         // the endpoints in a fixed order
  bool forward;       // the face runs lo -> hi
  std::uint32_t face;
  Vec3 from, to;      // as the face runs it, for the message
  auto rank() const { return std::tie(lo, hi, face, forward); }
};

std::string point(const Vec3& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "(%.9g, %.9g, %.9g)", double(v.x), double(v.y), double(v.z));
  return buf;
}

}  // namespace

UnmatchedEdge unmatched_edge(std::size_t faces, const std::function<std::span<const Vec3>(std::size_t)>& loop,
                             const std::function<std::size_t(std::size_t)>& caller_index, const char* name,
                             Error::Kind kind) {
  std::vector<Edge> edges;
  for (std::size_t f = 0; f < faces; ++f) {
    const std::span<const Vec3> v = loop(f);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const Vec3& a = v[i];
      const Vec3& b = v[(i + 1) % v.size()];
      const Key ka = key_of(a), kb = key_of(b);
      if (ka == kb) continue;  // no length: no part of any boundary
      const bool forward = ka < kb;
      edges.push_back({forward ? ka : kb, forward ? kb : ka, forward, static_cast<std::uint32_t>(f), a, b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) { return x.rank() < y.rank(); });
  const auto face = [&](const Edge& e) { return std::string(name) + " " + std::to_string(caller_index(e.face)); };
  for (std::size_t g = 0; g < edges.size();) {
    std::size_t end = g + 1;
    while (end < edges.size() && edges[end].lo == edges[g].lo && edges[end].hi == edges[g].hi) ++end;
    const Edge& e = edges[g];
    const std::string which = "edge " + point(e.from) + " -> " + point(e.to) + " of " + face(e);
    const Error::Item item{kind, caller_index(e.face)};
    if (end - g == 1) return {"the mesh is not closed: " + which + " is a boundary edge (no other face has it)", item};
    if (end - g > 2)
      return {"the mesh is not closed: " + which + " is non-manifold (" + std::to_string(end - g) + " faces share it)",
              item};
    if (edges[g].forward == edges[g + 1].forward)
      return {"the mesh is not consistently oriented: " + which + " runs the same way in " + face(edges[g + 1]), item};
    g = end;
  }
  return {};
}

}  // namespace polyhit::detail
