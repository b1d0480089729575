#include "polyhit/inside.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>
#include <mutex>
#include <vector>

#include "closed_mesh.hpp"
#include "exact_side.hpp"
#include "soup_access.hpp"
#include "submit.hpp"
#include "winding_grid.hpp"

namespace polyhit {

namespace {

// What each soup contributes: its loops for the closedness check, the exact side of a
// point against primitive p's plane, and the tests whose tie rule is consistent.
struct TriangleMesh {
  const TriangleSoup& soup;
  static constexpr detail::PrimKind kind = detail::PrimKind::triangles;
  static bool consistent(TriangleTest t) { return t == TriangleTest::watertight || t == TriangleTest::exact; }
  static constexpr const char* consistent_names = "watertight or exact";
  detail::UnmatchedEdge check() const {
    const bool faces = soup.from_faces();
    return detail::unmatched_edge(
        soup.size(), [&](std::size_t i) { return loop(i); },
        [&](std::size_t i) { return faces ? soup.face_of(i) : i; }, faces ? "face" : "triangle",
        faces ? Error::Kind::face : Error::Kind::triangle);
  }
  std::span<const Vec3> loop(std::size_t p) const { return soup.triangle(p); }
  int side(std::uint32_t p, const Vec3& x) const {
    const auto& t = soup.triangle(p);
    return detail::side_of_triangle_plane(t[0], t[1], t[2], x);
  }
};

struct PolygonMesh {
  const PolygonSoup& soup;
  static constexpr detail::PrimKind kind = detail::PrimKind::polygons;
  static bool consistent(PolygonTest t) { return t == PolygonTest::winding || t == PolygonTest::exact; }
  static constexpr const char* consistent_names = "winding or exact";
  detail::UnmatchedEdge check() const {
    return detail::unmatched_edge(
        soup.size(), [&](std::size_t p) { return loop(p); },
        [&](std::size_t p) { return soup.split() ? soup.face_of(p) : p; }, "face", Error::Kind::face);
  }
  std::span<const Vec3> loop(std::size_t p) const { return soup.polygon(p); }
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

// The grid's rows: one line along +x through the centres of a row of cells. A crossing
// counts for the centres on the side of its plane the ray arrives from, as in
// WindingSink; along the row that side changes once, so a binary search finds them.
template <class Mesh>
class RowSink final : public detail::HitSink {
 public:
  RowSink(const Mesh& mesh, const detail::WindingGrid& grid, int k, std::vector<std::int32_t>& winding)
      : mesh_(mesh), grid_(grid), k_(k), winding_(winding) {}
  void add(std::size_t row, const HitRecord& hit) override {
    const int j = static_cast<int>(row), n = grid_.size(0);
    const auto side = [&](int i) { return mesh_.side(hit.prim, grid_.centre(i, j, k_)); };
    std::int32_t* w = winding_.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(n);
    const int first = side(0), last = side(n - 1);
    if (first == last) {
      if (first == hit.facing)
        for (int i = 0; i < n; ++i) w[i] -= hit.facing;
      return;
    }
    // the side runs from `first` to `last` (through 0 at most at one centre): find the
    // first centre on `last`'s side
    int lo = 0, hi = n - 1;  // side(lo) != last, side(hi) == last
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      (side(mid) == last ? hi : lo) = mid;
    }
    if (last == hit.facing)
      for (int i = hi; i < n; ++i) w[i] -= hit.facing;
    else if (first == hit.facing)
      for (int i = 0; i < hi; ++i)
        if (side(i) == first) w[i] -= hit.facing;
  }
  void end_ray(std::size_t) override {}

 private:
  const Mesh& mesh_;
  const detail::WindingGrid& grid_;
  int k_;
  std::vector<std::int32_t>& winding_;
};

template <class Mesh, class Test>
std::unique_ptr<detail::WindingGrid> build_grid(const Mesh& mesh, const Options<Test>& o) {
  auto grid = std::make_unique<detail::WindingGrid>(detail::cache_of(mesh.soup).bounds,
                                                    [&](std::size_t p) { return mesh.loop(p); });
  if (grid->empty()) return grid;
  const int nx = grid->size(0), ny = grid->size(1), nz = grid->size(2);
  const float big = std::numeric_limits<float>::max();
  std::vector<float> ox(ny), oy(ny), oz(ny), one(ny, 1.f), zero(ny, 0.f), lo(ny, -big), hi(ny, big);
  std::vector<std::int32_t> winding(static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny));
  for (int k = 0; k < nz; ++k) {  // one slab of rows per query
    for (int j = 0; j < ny; ++j) {
      const Vec3 c = grid->centre(0, j, k);
      ox[j] = c.x, oy[j] = c.y, oz[j] = c.z;
    }
    std::fill(winding.begin(), winding.end(), 0);
    RowSink<Mesh> sink(mesh, *grid, k, winding);
    const RayView rows{ox.data(), oy.data(), oz.data(), one.data(), zero.data(), zero.data(), lo.data(), hi.data(),
                       static_cast<std::size_t>(ny)};
    detail::submit(mesh.soup, Mesh::kind, rows, nullptr, nullptr, o, {}, &sink);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        std::int8_t& cell = grid->at(i, j, k);
        const std::int32_t w = winding[static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i)];
        if (cell != detail::WindingGrid::surface && w > -127 && w < 128) cell = static_cast<std::int8_t>(w);
        else cell = detail::WindingGrid::surface;  // or a winding beyond the cell's range: trace
      }
  }
  return grid;
}

// A query this large builds the grid: its cost is about that of tracing two points per
// row of cells (512 cells per primitive: about (512 K)^(2/3) rows for K primitives), so
// it pays from four points per row; at spot's 5,856 triangles, from 83,000 points.
std::size_t grid_min_points(std::size_t prims) {
  const double rows = std::pow(512.0 * double(prims), 2.0 / 3.0);
  return std::max<std::size_t>(16384, static_cast<std::size_t>(4 * rows));
}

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
  detail::SoupCache& cache = detail::cache_of(mesh.soup);
  std::call_once(cache.closed_once, [&] {
    detail::UnmatchedEdge e = mesh.check();
    cache.open_edge = std::move(e.message), cache.open_item = e.item;
    for (const detail::Bounds& b : cache.bounds)
      for (int a = 0; a < 3; ++a) cache.extent = std::max({cache.extent, std::abs(b.lo[a]), std::abs(b.hi[a])});
  });
  const bool closed = cache.open_edge.empty();
  if (!closed && !options.allow_open)
    throw Error(cache.open_edge + " (InsideOptions::allow_open counts crossings anyway)", cache.open_item);
  const Options<Test> o{options.test, options.isa, false, Layout::automatic, options.model};
  // only a closed mesh has one winding number per point, whatever the ray: the grid's
  // rows run along x, the points' rays along point_ray
  const detail::WindingGrid* grid = nullptr;
  if (closed && points.count >= grid_min_points(mesh.soup.size()))
    std::call_once(cache.grid_once, [&] { cache.grid = build_grid(mesh, o); });
  if (closed && cache.grid && !cache.grid->empty()) grid = cache.grid.get();
  // the whole line: which crossings are ahead of the point is decided exactly after
  constexpr std::size_t chunk = 4096;
  const float big = std::numeric_limits<float>::max();
  std::vector<float> ox(chunk), oy(chunk), oz(chunk), dx(chunk, point_ray.x), dy(chunk, point_ray.y),
      dz(chunk, point_ray.z), lo(chunk, -big), hi(chunk, big);
  // Watertight's t is within 2^-10 |t| + 2^-16 (|o| + R) / |d| of the line's (infinity
  // norms, R the scene's largest |coordinate|: DepthRule in scene_drivers.hpp), so a
  // crossing at or ahead of p never has t below -2^-16 (|p| + R): the line can start at
  // four times that behind p; exact's t is exact (tnear is inclusive), so it can too.
  // Other tests have no such bound and trace the whole line.
  bool half_line = false;
  if constexpr (std::is_same_v<Test, TriangleTest>)
    half_line = options.test == TriangleTest::watertight || options.test == TriangleTest::exact;
  else
    half_line = options.test == PolygonTest::exact;
  const float behind = 0x1p-14f / std::max({std::abs(point_ray.x), std::abs(point_ray.y), std::abs(point_ray.z)});
  std::vector<Vec3> at(chunk);
  std::vector<std::uint8_t> on(chunk);
  std::vector<std::int32_t> traced(chunk);
  std::vector<std::size_t> which(chunk);  // the point each ray of the chunk is
  std::size_t next = 0;
  while (next < points.count) {
    // the next chunk of points the grid does not know
    std::size_t n = 0;
    for (; next < points.count && n < chunk; ++next) {
      std::int32_t w = 0;
      if (grid && grid->lookup(points.x[next], points.y[next], points.z[next], w)) {
        out.winding[next] = w;
        if (out.on_surface) out.on_surface[next] = 0;
        continue;
      }
      ox[n] = points.x[next], oy[n] = points.y[next], oz[n] = points.z[next];
      at[n] = {ox[n], oy[n], oz[n]};
      if (half_line) {
        const float scale = std::max({std::abs(ox[n]), std::abs(oy[n]), std::abs(oz[n])}) + cache.extent;
        lo[n] = -behind * scale;
      }
      which[n++] = next;
    }
    if (n == 0) break;
    std::fill_n(traced.begin(), n, 0);
    std::fill_n(on.begin(), n, 0);
    WindingSink<Mesh> sink(mesh, at.data(), traced.data(), on.data());
    const RayView rays{ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), lo.data(), hi.data(), n};
    detail::submit(mesh.soup, Mesh::kind, rays, nullptr, nullptr, o, {}, &sink);
    for (std::size_t j = 0; j < n; ++j) {
      out.winding[which[j]] = traced[j];
      if (out.on_surface) out.on_surface[which[j]] = on[j];
    }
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
