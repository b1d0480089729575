#include "polyhit/triangle_soup.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "methods.hpp"
#include "faces.hpp"
#include "polyhit/triangulate.hpp"
#include "scene_blocks.hpp"
#include "polyhit/simd/vec3.hpp"

namespace polyhit {

namespace {

// Zero area: (B - A) x (C - A) is exactly 0 in double (the float differences are exact in
// double unless their exponents are over 29 apart). Such triangles are packed as all
// zeros, which every test rejects (den = 0, n = 0, or all edge functions 0); without
// this, the shear of watertight could round three collinear points into a sliver.
bool zero_area(const std::array<Vec3, 3>& p) {
  const simd::V3<double> n = simd::cross(simd::v3d(p[1]) - simd::v3d(p[0]), simd::v3d(p[2]) - simd::v3d(p[0]));
  return n[0] == 0 && n[1] == 0 && n[2] == 0;
}

template <class Method>
void pack_all(const std::vector<std::array<Vec3, 3>>& corners, detail::Prepared& out) {
  out.head_floats = Method::field_count;
  out.slot_floats = 0;
  out.prims = corners.size();
  out.uses_key = Method::groups_prims_by_axis;
  out.head.resize(corners.size() * Method::field_count);
  out.key.resize(corners.size());
  out.count.assign(corners.size(), 0);
  out.slot_offset.assign(corners.size(), 0);
  static const std::array<Vec3, 3> nothing{};
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const auto& tri = zero_area(corners[i]) ? nothing : corners[i];
    out.key[i] = static_cast<std::int8_t>(Method::pack(tri, out.head.data() + i * Method::field_count));
  }
}

template <class Method>
std::size_t bytes_of() {
  return Method::field_count * sizeof(float) + (Method::groups_prims_by_axis ? sizeof(std::int8_t) : 0);
}

}  // namespace

TriangleSoup::TriangleSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> indices)
    : cache_(std::make_unique<detail::SoupCache>()) {
  detail::check_finite(positions);
  if (indices.size() % 3 != 0)
    throw Error("index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  corners_.resize(indices.size() / 3);
  for (std::size_t t = 0; t < corners_.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t index = indices[3 * t + c];
      if (index >= positions.size())
        throw Error("triangle " + std::to_string(t) + ": vertex index " + std::to_string(index) +
                        " is out of range (the soup has " + std::to_string(positions.size()) + " positions)",
                    {Error::Kind::triangle, t});
      corners_[t][c] = positions[index];
    }
  finish();
}

TriangleSoup::TriangleSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
                           std::span<const std::uint32_t> indices)
    : cache_(std::make_unique<detail::SoupCache>()) {
  detail::check_finite(positions);
  const std::vector<Vec3> vertices = detail::gather_faces(positions, offsets, indices);
  for (std::size_t f = 0; f + 1 < offsets.size(); ++f) {
    const std::span<const Vec3> face(vertices.data() + offsets[f], offsets[f + 1] - offsets[f]);
    const auto tris = triangulate(face);
    if (tris.empty())
      throw Error("face " + std::to_string(f) + ": its edges cross, so it has no triangulation (use a polygon test)",
                  {Error::Kind::face, f});
    for (std::uint32_t k = 0; k < tris.size(); ++k) {
      corners_.push_back({face[tris[k][0]], face[tris[k][1]], face[tris[k][2]]});
      face_of_.push_back(static_cast<std::uint32_t>(f));
      fan_of_.push_back(k);
    }
  }
  finish();
}

void TriangleSoup::finish() {
  cache_->bounds.reserve(corners_.size());
  for (const auto& corners : corners_) cache_->bounds.push_back(detail::bounds_of(corners));
}

TriangleSoup::~TriangleSoup() = default;
TriangleSoup::TriangleSoup(TriangleSoup&&) noexcept = default;
TriangleSoup& TriangleSoup::operator=(TriangleSoup&&) noexcept = default;

const detail::Prepared& TriangleSoup::prepared(TriangleTest test) const {
  const int slot = static_cast<int>(test);
  detail::Prepared& out = cache_->prepared[slot];
  std::call_once(cache_->once[slot], [&] {
    detail::with_method(test, [&]<class Method>() { pack_all<Method>(corners_, out); });
  });
  return out;
}

void TriangleSoup::prepare(TriangleTest test) const { (void)prepared(test); }

std::size_t bytes_per_primitive(TriangleTest test) {
  return detail::with_method(test, [&]<class Method>() { return bytes_of<Method>(); });
}

}  // namespace polyhit
