#include "polyhit/inside.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <vector>

#include "closed_mesh.hpp"
#include "exact_side.hpp"
#include "submit.hpp"

namespace polyhit {

namespace {

// What each soup contributes: its loops for the closedness check, the exact side of a
// point against primitive p's plane, and the tests whose tie rule is consistent.
struct TriangleMesh {
  const TriangleSoup& soup;
  static constexpr detail::PrimKind kind = detail::PrimKind::triangles;
  static bool consistent(TriangleTest t) { return t == TriangleTest::watertight; }
  static constexpr const char* consistent_names = "watertight";
  detail::UnmatchedEdge check() const {
    const bool faces = soup.from_faces();
    return detail::unmatched_edge(
        soup.size(), [&](std::size_t i) { return std::span<const Vec3>(soup.triangle(i)); },
        [&](std::size_t i) { return faces ? soup.face_of(i) : i; }, faces ? "face" : "triangle",
        faces ? Error::Kind::face : Error::Kind::triangle);
  }
  int side(std::uint32_t p, const Vec3& x) const {
    const auto& t = soup.triangle(p);
    return detail::side_of_triangle_plane(t[0], t[1], t[2], x);
  }
};

struct PolygonMesh {
  const PolygonSoup& soup;
  static constexpr detail::PrimKind kind = detail::PrimKind::polygons;
  static bool consistent(PolygonTest t) { return t == PolygonTest::winding; }
  static constexpr const char* consistent_names = "winding";
  detail::UnmatchedEdge check() const {
    return detail::unmatched_edge(
        soup.size(), [&](std::size_t p) { return soup.polygon(p); },
        [&](std::size_t p) { return soup.split() ? soup.face_of(p) : p; }, "face", Error::Kind::face);
  }
  int side(std::uint32_t p, const Vec3& x) const {
    return detail::side_of_plane(soup.normal(p), soup.plane_point(p), x);
  }
};

// Each hit of a point's ray: ahead of the point (by the exact side) it counts, on the
// point's plane it flags the point.
template <class Mesh>
class WindingSink final : public detail::HitSink {
 public:
  WindingSink(const Mesh& mesh, const Vec3* points, std::int32_t* winding, std::uint8_t* on)
      : mesh_(mesh), points_(points), winding_(winding), on_(on) {}
  void add(std::size_t ray, const HitRecord& hit) override {
    const int s = mesh_.side(hit.prim, points_[ray]);
    // the line leaves p's side of the plane ahead of p exactly when p is on the side the
    // ray arrives from: behind a back face (s = -1) or before a front face (s = +1)
    if (s == 0) on_[ray] = 1;
    else if (s == hit.facing) winding_[ray] -= hit.facing;
  }
  void end_ray(std::size_t) override {}

 private:
  const Mesh& mesh_;
  const Vec3* points_;
  std::int32_t* winding_;
  std::uint8_t* on_;
};

void check_points(const PointView& p, std::size_t out_count, const char* what) {
  if (out_count != p.count)
    throw Error(std::string(what) + " has " + std::to_string(out_count) + " elements for " + std::to_string(p.count) +
                " points");
  if (p.count && (!p.x || !p.y || !p.z)) throw Error("PointView: x, y and z must be non-null when count > 0");
  const auto finite = [](float v) { return std::isfinite(v); };
  for (std::size_t i = 0; i < p.count; ++i)
    if (!finite(p.x[i]) || !finite(p.y[i]) || !finite(p.z[i]))
      throw Error("point " + std::to_string(i) + ": a coordinate is not finite", {Error::Kind::point, i});
}

template <class Mesh, class Test>
void run_winding(const Mesh& mesh, const PointView& points, const WindingView& out, const InsideOptions<Test>& options) {
  check_points(points, out.count, "WindingView");
  if (points.count && !out.winding) throw Error("WindingView::winding must be non-null when count > 0");
  if (!Mesh::consistent(options.test))
    throw Error(std::string("point-in-mesh needs a test whose tie rule is consistent between neighbours (") +
                Mesh::consistent_names + "), not '" + std::string(to_string(options.test)) + "'");
  if (!options.allow_open) {
    detail::SoupCache& cache = mesh.soup.cache();
    std::call_once(cache.closed_once, [&] {
      detail::UnmatchedEdge e = mesh.check();
      cache.open_edge = std::move(e.message), cache.open_item = e.item;
    });
    if (!cache.open_edge.empty())
      throw Error(cache.open_edge + " (InsideOptions::allow_open counts crossings anyway)", cache.open_item);
  }
  const Options<Test> o{options.test, options.isa, false, Layout::automatic, options.model};
  // the whole line: which crossings are ahead of the point is decided exactly after
  constexpr std::size_t chunk = 4096;
  const float big = std::numeric_limits<float>::max();
  std::vector<float> ox(chunk), oy(chunk), oz(chunk), dx(chunk, point_ray.x), dy(chunk, point_ray.y),
      dz(chunk, point_ray.z), lo(chunk, -big), hi(chunk, big);
  std::vector<Vec3> at(chunk);
  std::vector<std::uint8_t> on(chunk);
  for (std::size_t base = 0; base < points.count; base += chunk) {
    const std::size_t n = std::min(chunk, points.count - base);
    for (std::size_t j = 0; j < n; ++j) {
      ox[j] = points.x[base + j], oy[j] = points.y[base + j], oz[j] = points.z[base + j];
      at[j] = {ox[j], oy[j], oz[j]};
    }
    std::fill_n(out.winding + base, n, 0);
    std::fill_n(on.begin(), n, 0);
    WindingSink<Mesh> sink(mesh, at.data(), out.winding + base, on.data());
    const RayView rays{ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), lo.data(), hi.data(), n};
    detail::submit(mesh.soup, Mesh::kind, rays, nullptr, nullptr, o, {}, &sink);
    if (out.on_surface) std::copy_n(on.begin(), n, out.on_surface + base);
  }
}

template <class Mesh, class Test>
void run_inside(const Mesh& mesh, const PointView& points, std::span<std::uint8_t> out, Fill fill,
                const InsideOptions<Test>& options) {
  check_points(points, out.size(), "the inside output");
  std::vector<std::int32_t> w(points.count);
  run_winding(mesh, points, WindingView{w.data(), nullptr, w.size()}, options);
  for (std::size_t i = 0; i < w.size(); ++i) out[i] = fill == Fill::nonzero ? w[i] != 0 : (w[i] & 1) != 0;
}

}  // namespace

void winding_numbers(const TriangleSoup& soup, const PointView& points, const WindingView& out,
                     const InsideOptions<TriangleTest>& options) {
  run_winding(TriangleMesh{soup}, points, out, options);
}
void winding_numbers(const PolygonSoup& soup, const PointView& points, const WindingView& out,
                     const InsideOptions<PolygonTest>& options) {
  run_winding(PolygonMesh{soup}, points, out, options);
}
void inside(const TriangleSoup& soup, const PointView& points, std::span<std::uint8_t> out, Fill fill,
            const InsideOptions<TriangleTest>& options) {
  run_inside(TriangleMesh{soup}, points, out, fill, options);
}
void inside(const PolygonSoup& soup, const PointView& points, std::span<std::uint8_t> out, Fill fill,
            const InsideOptions<PolygonTest>& options) {
  run_inside(PolygonMesh{soup}, points, out, fill, options);
}

}  // namespace polyhit
