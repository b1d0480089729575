// polyhit/types.hpp: the values that cross the API: points, ray and hit views, errors.
#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <span>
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
  std::size_t count;
  std::uint32_t* fan = nullptr;  // optional, so last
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

// Views over spans, with the sizes checked: every span must hold as many elements as
// the first, or Error names the one that does not (a short array would otherwise be
// read or written past its end). An empty fan span leaves HitView::fan null.
inline RayView ray_view(std::span<const float> org_x, std::span<const float> org_y, std::span<const float> org_z,
                        std::span<const float> dir_x, std::span<const float> dir_y, std::span<const float> dir_z,
                        std::span<const float> tnear, std::span<const float> tfar) {
  const std::size_t n = org_x.size();
  const char* names[] = {"org_y", "org_z", "dir_x", "dir_y", "dir_z", "tnear", "tfar"};
  std::size_t k = 0;
  for (const std::size_t size : {org_y.size(), org_z.size(), dir_x.size(), dir_y.size(), dir_z.size(), tnear.size(), tfar.size()}) {
    if (size != n)
      throw Error(std::string("ray_view: ") + names[k] + " has " + std::to_string(size) + " elements, org_x " +
                  std::to_string(n));
    ++k;
  }
  return {org_x.data(), org_y.data(), org_z.data(), dir_x.data(), dir_y.data(), dir_z.data(), tnear.data(), tfar.data(), n};
}

inline HitView hit_view(std::span<float> t, std::span<float> u, std::span<float> v, std::span<std::uint32_t> prim,
                        std::span<std::uint32_t> fan = {}) {
  const std::size_t n = t.size();
  const auto check = [n](const char* name, std::size_t size) {
    if (size != n)
      throw Error(std::string("hit_view: ") + name + " has " + std::to_string(size) + " elements, t " + std::to_string(n));
  };
  check("u", u.size()), check("v", v.size()), check("prim", prim.size());
  if (!fan.empty()) check("fan", fan.size());
  return {t.data(), u.data(), v.data(), prim.data(), n, fan.empty() ? nullptr : fan.data()};
}

}  // namespace polyhit
