#include "polyhit/polygon_soup.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "methods.hpp"
#include "convexity.hpp"
#include "faces.hpp"
#include "newell.hpp"
#include "polyhit/triangulate.hpp"
#include "scene_blocks.hpp"
#include "polyhit/simd/vec3.hpp"

namespace polyhit {

namespace {

std::string face_name(std::size_t f) { return "face " + std::to_string(f); }

bool projected_convex(std::span<const Vec3> poly, int axis) {
  std::vector<double> x, y;
  for (const Vec3& v : poly) {
    float px, py;
    polygon::project(v, axis, px, py);
    x.push_back(px), y.push_back(py);
  }
  return detail::is_convex_2d(std::move(x), std::move(y));
}

template <class Method>
void pack_all(std::span<const polygon::Geometry> geometry, detail::Prepared& out) {
  out.head_floats = Method::head_count;
  out.slot_floats = Method::slot_count;
  out.prims = geometry.size();
  out.uses_key = Method::groups_prims_by_axis;
  out.head.resize(geometry.size() * Method::head_count);
  out.key.resize(geometry.size());
  out.count.resize(geometry.size());
  out.slot_offset.resize(geometry.size());
  std::size_t slots = 0;
  for (std::size_t f = 0; f < geometry.size(); ++f) {
    out.slot_offset[f] = slots;
    out.count[f] = static_cast<std::int32_t>(geometry[f].vertices.size());
    slots += (geometry[f].vertices.size() + 1) * Method::slot_count;
  }
  out.slots.resize(slots);
  for (std::size_t f = 0; f < geometry.size(); ++f)
    out.key[f] = static_cast<std::int8_t>(
        Method::pack(geometry[f], out.head.data() + f * Method::head_count, out.slots.data() + out.slot_offset[f]));
}

template <class Method>
std::size_t bytes_of(const PolygonSoup& soup) {
  if (soup.size() == 0) return 0;
  std::size_t vertices = 0;
  for (std::size_t f = 0; f < soup.size(); ++f) vertices += soup.polygon(f).size();
  const std::size_t per_face = Method::head_count * sizeof(float) + sizeof(std::int32_t) /* count */ +
                               sizeof(std::size_t) /* slot offset */ +
                               (Method::groups_prims_by_axis ? sizeof(std::int8_t) : 0);
  const std::size_t slot_bytes = (vertices + soup.size()) * Method::slot_count * sizeof(float);
  return (per_face * soup.size() + slot_bytes + soup.size() / 2) / soup.size();
}

}  // namespace

PolygonSoup::PolygonSoup(std::span<const Vec3> positions, std::span<const std::uint32_t> offsets,
                         std::span<const std::uint32_t> indices, float planarity_tolerance, NonPlanar nonplanar)
    : cache_(std::make_unique<detail::SoupCache>()) {
  detail::check_finite(positions);
  vertices_ = detail::gather_faces(positions, offsets, indices);
  offsets_.assign(offsets.begin(), offsets.end());

  // The plane of polygon `poly` (face f), into planes_; false when it is off its plane
  // and `refuse` is off, else the Error naming the face and vertex.
  const auto add_plane = [&](std::span<const Vec3> poly, std::size_t f, bool refuse) {
    const std::size_t n = poly.size();
    // Newell's normal and the centroid, in double
    double nrm[3], c[3] = {0, 0, 0}, lo[3], hi[3];
    detail::newell_normal(poly, nrm);
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = component(poly[0], a);
    for (std::size_t i = 0; i < n; ++i) {
      for (int a = 0; a < 3; ++a) {
        const double v = component(poly[i], a);
        c[a] += v / n;
        lo[a] = std::min(lo[a], v), hi[a] = std::max(hi[a], v);
      }
    }
    double length = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    // A self-intersecting polygon whose lobes cancel (a bowtie) has a Newell normal near 0
    // although it is planar. Then sum the fan terms (V_i - c) x (V_{i+1} - c) with their
    // signs aligned to the largest: the plane's normal, oriented by that term.
    double fan[3] = {0, 0, 0}, absolute = 0, largest[3] = {0, 0, 0}, largest_len = 0;
    std::vector<std::array<double, 3>> terms;
    const simd::V3<double> centre{{c[0], c[1], c[2]}};
    for (std::size_t i = 0; i < n; ++i) {
      const Vec3& p = poly[i];
      const Vec3& q = poly[(i + 1) % n];
      const simd::V3<double> cr = simd::cross(simd::v3d(p) - centre, simd::v3d(q) - centre);
      const std::array<double, 3> t = {cr[0], cr[1], cr[2]};
      const double l = std::sqrt(simd::dot(cr, cr));
      absolute += l;
      if (l > largest_len) largest_len = l, largest[0] = t[0], largest[1] = t[1], largest[2] = t[2];
      terms.push_back(t);
    }
    if (length < 1e-3 * absolute) {
      for (const auto& t : terms) {
        const double s = t[0] * largest[0] + t[1] * largest[1] + t[2] * largest[2] >= 0 ? 1 : -1;
        for (int a = 0; a < 3; ++a) fan[a] += s * t[a];
      }
      for (int a = 0; a < 3; ++a) nrm[a] = fan[a];
      length = std::sqrt(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
    }
    const double diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                                      (hi[2] - lo[2]) * (hi[2] - lo[2]));
    if (length > 0) {
      for (std::size_t i = 0; i < n; ++i) {
        const double off = (nrm[0] * (poly[i].x - c[0]) + nrm[1] * (poly[i].y - c[1]) + nrm[2] * (poly[i].z - c[2])) / length;
        if (std::abs(off) <= double(planarity_tolerance) * diagonal) continue;
        if (!refuse) return false;
        throw Error(face_name(f) + ": not planar: vertex " + std::to_string(i) + " is " + std::to_string(std::abs(off)) +
                      " off the plane, beyond the tolerance " + std::to_string(planarity_tolerance) +
                      " x the face's diagonal " + std::to_string(diagonal),
                    {Error::Kind::face, f});
      }
    }
    // n and |n| by one power of two, its largest component into [1, 2): |n| is twice the
    // area, so a polygon 10^10 across would have n.n overflow float in the tests that
    // take it (fan_barycentric, winding_angle), and one 10^-10 across underflow. A power
    // of two changes no bits of any test's t, u or v within that range (each is homogeneous
    // in n and rounding commutes with the scaling), and none of any decision.
    const double largest_n = std::max({std::abs(nrm[0]), std::abs(nrm[1]), std::abs(nrm[2])});
    const int scale = largest_n > 0 && std::isfinite(largest_n) ? -std::ilogb(largest_n) : 0;
    for (double& x : nrm) x = std::ldexp(x, scale);
    length = std::ldexp(length, scale);
    Plane pl;
    pl.normal = {float(nrm[0]), float(nrm[1]), float(nrm[2])};
    pl.centre = {float(c[0]), float(c[1]), float(c[2])};
    pl.length = float(length);
    pl.axis = dominant_axis(pl.normal.x, pl.normal.y, pl.normal.z);
    pl.counter_clockwise = component(pl.normal, pl.axis) >= 0.f;
    pl.convex = projected_convex(poly, pl.axis);
    planes_.push_back(pl);
    cache_->bounds.push_back(detail::bounds_of(poly));
    return true;
  };
  std::vector<std::size_t> off_plane;
  planes_.reserve(size());
  for (std::size_t f = 0; f < size(); ++f)
    if (!add_plane(polygon(f), f, nonplanar == NonPlanar::refuse)) off_plane.push_back(f);
  if (off_plane.empty()) return;

  // NonPlanar::split: those faces become their triangles, the others stay whole
  std::vector<Vec3> vertices;
  std::vector<std::uint32_t> polys{0};
  std::size_t next = 0;
  for (std::size_t f = 0; f + 1 < offsets_.size(); ++f) {
    const auto poly = polygon(f);
    std::vector<std::array<std::uint32_t, 3>> parts;
    if (next < off_plane.size() && off_plane[next] == f) {
      ++next;
      parts = triangulate(poly);
      if (parts.empty())
        throw Error(face_name(f) + ": not planar, and its edges cross in its projection, so it cannot be split",
                    {Error::Kind::face, f});
    }
    if (parts.empty()) {  // whole
      vertices.insert(vertices.end(), poly.begin(), poly.end());
      polys.push_back(static_cast<std::uint32_t>(vertices.size()));
      face_of_.push_back(static_cast<std::uint32_t>(f)), fan_base_.push_back(0);
      continue;
    }
    for (std::uint32_t k = 0; k < parts.size(); ++k) {
      for (std::uint32_t c : parts[k]) vertices.push_back(poly[c]);
      polys.push_back(static_cast<std::uint32_t>(vertices.size()));
      face_of_.push_back(static_cast<std::uint32_t>(f)), fan_base_.push_back(k);
    }
  }
  vertices_ = std::move(vertices);
  offsets_ = std::move(polys);
  planes_.clear();
  cache_->bounds.clear();
  for (std::size_t p = 0; p < size(); ++p) add_plane(polygon(p), face_of_[p], true);
}

PolygonSoup::~PolygonSoup() = default;
PolygonSoup::PolygonSoup(PolygonSoup&&) noexcept = default;
PolygonSoup& PolygonSoup::operator=(PolygonSoup&&) noexcept = default;

const detail::Prepared& PolygonSoup::prepared(PolygonTest test) const {
  const int slot = static_cast<int>(test);
  detail::Prepared& out = cache_->prepared[slot];
  std::call_once(cache_->once[slot], [&] {
    if (needs_convex(test))
      for (std::size_t f = 0; f < size(); ++f)
        if (!planes_[f].convex)
          throw Error(face_name(split() ? face_of_[f] : f) + ": not convex, and the " + std::string(to_string(test)) +
                          " test needs convex polygons (use winding or crossing)",
                      {Error::Kind::face, split() ? face_of_[f] : f});
    std::vector<polygon::Geometry> geometry;
    geometry.reserve(size());
    for (std::size_t f = 0; f < size(); ++f) {
      const Plane& p = planes_[f];
      geometry.push_back({polygon(f), {p.normal.x, p.normal.y, p.normal.z}, {p.centre.x, p.centre.y, p.centre.z},
                          p.length, p.axis, p.counter_clockwise});
    }
    detail::with_method(test, [&]<class Method>() { pack_all<Method>(geometry, out); });
  });
  return out;
}

void PolygonSoup::prepare(PolygonTest test) const { (void)prepared(test); }

std::size_t bytes_per_primitive(const PolygonSoup& soup, PolygonTest test) {
  return detail::with_method(test, [&]<class Method>() { return bytes_of<Method>(soup); });
}

}  // namespace polyhit
