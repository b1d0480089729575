// polyhit/types.hpp: the values that cross the API: points, ray and hit views, errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace polyhit {

struct Vec3 {
  float x, y, z;
};

// v.x, v.y or v.z for axis 0, 1 or 2.
constexpr float component(const Vec3& v, int axis) { return axis == 0 ? v.x : (axis == 1 ? v.y : v.z); }

// The axis of the largest |component| (the first of equals): the one a 2D projection drops.
constexpr int dominant_axis(float x, float y, float z) {
  const float a[3] = {x < 0 ? -x : x, y < 0 ? -y : y, z < 0 ? -z : z};
  return a[0] >= a[1] ? (a[0] >= a[2] ? 0 : 2) : (a[1] >= a[2] ? 1 : 2);
}

// Index a miss reports in HitView::prim.
inline constexpr std::uint32_t no_hit = std::numeric_limits<std::uint32_t>::max();

// A struct-of-arrays view over caller-owned ray data: ray i is
// r(t) = org[i] + t * dir[i] for tnear[i] <= t <= tfar[i].
// The arrays may have any alignment; only elements [0, count) are read.
struct RayView {
  const float* org_x;
  const float* org_y;
  const float* org_z;
  const float* dir_x;
  const float* dir_y;
  const float* dir_z;
  const float* tnear;
  const float* tfar;
  std::size_t count;
};

// A struct-of-arrays view over caller-owned hit output, one element per ray.
// intersect() writes every array that is non-null; elements [0, count) only.
//   prim: the primitive index, or no_hit.   t: the ray parameter, +inf on a miss.
//   u, v: p = (1-u-v) v0 + u v1 + v v2 (Embree's convention); 0 on a miss.
//   fan:  for polygons, which fan triangle (v0, v[f+1], v[f+2]) u and v refer to; 0 for triangles.
struct HitView {
  float* t;
  float* u;
  float* v;
  std::uint32_t* prim;
  std::uint32_t* fan = nullptr;
  std::size_t count;
};

// Thrown for bad input: what() names the offending item, and item() says which it is, so
// a caller can point at it (the CLI names the OBJ line of a face) without parsing text.
class Error : public std::runtime_error {
 public:
  // face: an index into the caller's faces (offsets); triangle: into its index triples;
  // vertex: into its positions; point: into a PointView.
  enum class Kind { none, face, triangle, vertex, point };
  struct Item {
    Kind kind = Kind::none;
    std::size_t index = 0;
  };
  explicit Error(const std::string& what) : std::runtime_error(what) {}
  Error(const std::string& what, Item item) : std::runtime_error(what), item_(item) {}
  const Item& item() const { return item_; }

 private:
  Item item_;
};

}  // namespace polyhit
