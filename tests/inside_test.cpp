// Point-in-mesh: winding_numbers() and inside() agree with CGAL's exact
// Side_of_triangle_mesh on every point off the surface, on closed meshes (spot, spheres,
// tori, boxes of quads), nested shells (winding 2), meshes far from the origin, and the
// points that break other tracers: on lines through vertices. Points exactly on a face
// are flagged; a flagged point is exactly on the surface. Every model and ISA gives the
// same winding numbers. Meshes that are not closed, and bad input, are refused by name.
#include <gtest/gtest.h>

#include <string>

#include "exact/side_of_mesh.hpp"
#include "support/identity.hpp"
#include "support/meshes.hpp"

namespace polyhit::testing {
namespace {

struct Points {
  std::vector<float> x, y, z;
  void add(Vec3 p) { x.push_back(p.x), y.push_back(p.y), z.push_back(p.z); }
  std::size_t size() const { return x.size(); }
  PointView view() const { return {x.data(), y.data(), z.data(), size()}; }
};

struct Windings {
  std::vector<std::int32_t> w;
  std::vector<std::uint8_t> on;
  explicit Windings(std::size_t n) : w(n, 99), on(n, 99) {}
  WindingView view() { return {w.data(), on.data(), w.size()}; }
};

template <class Soup, class Test = decltype(InsideOptions<TriangleTest>{}.test)>
Windings windings(const Soup& soup, const Points& p, Model model = Model::automatic, Isa isa = Isa::best,
                  TriangleTest test = TriangleTest::watertight, PolygonTest poly_test = PolygonTest::winding) {
  Windings out(p.size());
  if constexpr (std::is_same_v<Soup, TriangleSoup>) {
    InsideOptions<TriangleTest> o;
    o.model = model, o.isa = isa, o.test = test;
    winding_numbers(soup, p.view(), out.view(), o);
  } else {
    InsideOptions<PolygonTest> o;
    o.model = model, o.isa = isa, o.test = poly_test;
    winding_numbers(soup, p.view(), out.view(), o);
  }
  return out;
}

// Random points in the mesh's box, grown by a quarter on each side.
Points random_points(const scenes::Mesh& m, std::size_t n, std::uint64_t seed) {
  Vec3 lo, hi;
  scenes::bounds(m, lo, hi);
  scenes::Rng rng(seed);
  const auto in = [&](float a, float b) {
    const float pad = 0.25f * (b - a);
    return std::uniform_real_distribution<float>(a - pad, b + pad)(rng);
  };
  Points p;
  for (std::size_t i = 0; i < n; ++i) p.add({in(lo.x, hi.x), in(lo.y, hi.y), in(lo.z, hi.z)});
  return p;
}

// Points on axis-aligned lines through vertices: two coordinates of a vertex, and the
// third a random one in the box.
Points vertex_lines(const scenes::Mesh& m, std::size_t n, std::uint64_t seed) {
  const Points free = random_points(m, n, seed);
  scenes::Rng rng(seed + 1);
  std::uniform_int_distribution<std::size_t> pick(0, m.positions.size() - 1);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = m.positions[pick(rng)];
    p.add(i % 3 == 0 ? Vec3{a.x, a.y, free.z[i]} : i % 3 == 1 ? Vec3{a.x, free.y[i], a.z} : Vec3{free.x[i], a.y, a.z});
  }
  return p;
}

// Points whose coordinates are vertices' coordinates: each point lies on three
// axis-aligned lines through vertices, and some are vertices.
Points vertex_grid(const scenes::Mesh& m, std::size_t n, std::uint64_t seed) {
  scenes::Rng rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, m.positions.size() - 1);
  Points p;
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 a = m.positions[pick(rng)], b = m.positions[pick(rng)];
    p.add(i % 3 == 0 ? Vec3{a.x, a.y, b.z} : i % 3 == 1 ? Vec3{a.x, b.y, a.z} : Vec3{b.x, a.y, a.z});
  }
  return p;
}

// The sum of CGAL's sides over the shells, at each point: the exact winding number.
struct Judge {
  std::vector<exact::SideOfMesh> shells;
  explicit Judge(const std::vector<scenes::Mesh>& parts) {
    for (const auto& s : parts) shells.emplace_back(triangles_of(s));
  }
  // -1 for a point on some shell's surface
  int winding(float x, float y, float z) const {
    int w = 0;
    for (const auto& s : shells) {
      const exact::Side side = s.side(x, y, z);
      if (side == exact::Side::boundary) return -1;
      w += side == exact::Side::inside;
    }
    return w;
  }
};

scenes::Mesh joined(const std::vector<scenes::Mesh>& parts) {
  scenes::Mesh m;
  for (const auto& s : parts) m.append(s);
  return m;
}

// Every point off the surface has CGAL's winding, and is not flagged; a flagged point
// is on the surface. Returns the number of points judged off the surface.
std::size_t expect_agrees_with_cgal(const Judge& judge, const Points& p, const Windings& got) {
  std::size_t wrong = 0, off = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int w = judge.winding(p.x[i], p.y[i], p.z[i]);
    const bool ok = w < 0 ? true : (got.w[i] == w && got.on[i] == 0);
    off += w >= 0;
    if (!ok && wrong++ < 5)
      ADD_FAILURE() << "point " << i << " (" << p.x[i] << ", " << p.y[i] << ", " << p.z[i] << "): winding "
                    << got.w[i] << (got.on[i] ? " (on surface)" : "") << ", CGAL " << w;
  }
  EXPECT_EQ(wrong, 0u);
  return off;
}

template <class Soup>
void expect_matches_cgal(const Soup& soup, const std::vector<scenes::Mesh>& shells, const Points& p) {
  const Judge judge(shells);
  const Windings ref = windings(soup, p, Model::soup, Isa::scalar);
  EXPECT_GT(expect_agrees_with_cgal(judge, p, ref), p.size() / 3);  // most points are off the surface
  for (Model model : {Model::blocks, Model::embree}) {
    SCOPED_TRACE(std::string(to_string(model)));
    const Windings w = windings(soup, p, model);
    EXPECT_EQ(w.w, ref.w);
    EXPECT_EQ(w.on, ref.on);
  }
}

TEST(Inside, RandomPointsAgreeWithCgalOnSpotTheTorusAndNestedShells) {
  const scenes::Mesh s = spot();
  expect_matches_cgal(TriangleSoup(s.positions, s.indices), {s}, random_points(s, scaled(20000), 1));
  const scenes::Mesh t = scenes::torus(40, 20, {0.2f, 0.1f, -0.3f}, 1.f, 0.4f);
  expect_matches_cgal(TriangleSoup(t.positions, t.indices), {t}, random_points(t, scaled(20000), 2));
  const std::vector<scenes::Mesh> nested = {scenes::sphere(3, {0, 0, 0}, 1.f), scenes::sphere(2, {0.1f, 0, 0}, 0.5f)};
  const scenes::Mesh n = joined(nested);
  expect_matches_cgal(TriangleSoup(n.positions, n.indices), nested, random_points(n, scaled(20000), 3));
}

TEST(Inside, PointsOnLinesThroughVerticesAgreeWithCgal) {
  const scenes::Mesh s = spot();
  expect_matches_cgal(TriangleSoup(s.positions, s.indices), {s}, vertex_grid(s, scaled(20000), 4));
  expect_matches_cgal(TriangleSoup(s.positions, s.indices), {s}, vertex_lines(s, scaled(20000), 14));
  const scenes::Mesh sp = scenes::sphere(3, {0, 0, 0}, 1.f);
  expect_matches_cgal(TriangleSoup(sp.positions, sp.indices), {sp}, vertex_grid(sp, scaled(20000), 5));
}

TEST(Inside, TheExactTestAgreesWithCgalOnLinesThroughVertices) {
  // exact's tie rule claims a line through a shared vertex exactly once, like watertight's
  const scenes::Mesh s = spot();
  const TriangleSoup soup(s.positions, s.indices);
  const Judge judge({s});
  for (const Points& p : {vertex_lines(s, scaled(5000), 24), random_points(s, scaled(5000), 25)}) {
    const Windings ref = windings(soup, p, Model::soup, Isa::scalar, TriangleTest::exact);
    EXPECT_GT(expect_agrees_with_cgal(judge, p, ref), p.size() / 3);
    const Windings w = windings(soup, p, Model::embree, Isa::best, TriangleTest::exact);
    EXPECT_EQ(w.w, ref.w);
    EXPECT_EQ(w.on, ref.on);
  }
}

TEST(Inside, MeshesFarFromTheOriginAgreeWithCgal) {
  for (float offset : {1e3f, 1e4f, 1e5f, 1e6f}) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    // the radius keeps the sphere resolved by float coordinates at its distance
    const scenes::Mesh m = scenes::sphere(3, {offset, -offset, 0.5f * offset}, offset / 1000.f);
    expect_matches_cgal(TriangleSoup(m.positions, m.indices), {m}, random_points(m, scaled(5000), 6));
    expect_matches_cgal(TriangleSoup(m.positions, m.indices), {m}, vertex_grid(m, scaled(5000), 7));
  }
}

TEST(Inside, BoxesOfQuadsAgreeWithCgalAsTrianglesAndAsPolygons) {
  const std::vector<scenes::Mesh> shells = {scenes::box({-1, -1, -1}, {1, 1, 1}),
                                            scenes::box({-0.5f, -0.25f, -0.5f}, {0.5f, 0.25f, 0.75f})};
  const scenes::Mesh m = joined(shells);
  const Points p = random_points(m, scaled(10000), 8);
  expect_matches_cgal(TriangleSoup(m.positions, m.offsets, m.indices), shells, p);
  expect_matches_cgal(PolygonSoup(m.positions, m.offsets, m.indices), shells, p);
  expect_matches_cgal(TriangleSoup(m.positions, m.offsets, m.indices), shells, vertex_lines(m, 3000, 9));
  expect_matches_cgal(PolygonSoup(m.positions, m.offsets, m.indices), shells, vertex_lines(m, 3000, 9));
}

TEST(Inside, ThePolygonExactTestAgreesWithCgalOnBoxesOfQuadsThroughTheirVertices) {
  const std::vector<scenes::Mesh> shells = {scenes::box({-1, -1, -1}, {1, 1, 1}),
                                            scenes::box({-0.5f, -0.25f, -0.5f}, {0.5f, 0.25f, 0.75f})};
  const scenes::Mesh m = joined(shells);
  const PolygonSoup soup(m.positions, m.offsets, m.indices);
  const Judge judge(shells);
  for (const Points& p : {vertex_lines(m, 3000, 26), random_points(m, scaled(5000), 27)}) {
    const Windings ref = windings(soup, p, Model::soup, Isa::scalar, TriangleTest::watertight, PolygonTest::exact);
    EXPECT_GT(expect_agrees_with_cgal(judge, p, ref), p.size() / 3);
    const Windings w = windings(soup, p, Model::embree, Isa::best, TriangleTest::watertight, PolygonTest::exact);
    EXPECT_EQ(w.w, ref.w);
    EXPECT_EQ(w.on, ref.on);
  }
}

TEST(Inside, NestedShellsHaveWindingTwoAndFillRulesDiffer) {
  const scenes::Mesh m = joined({scenes::sphere(2, {0, 0, 0}, 1.f), scenes::sphere(2, {0, 0, 0}, 0.5f)});
  const TriangleSoup soup(m.positions, m.indices);
  Points p;
  p.add({0.1f, 0.05f, 0.f});   // inside both
  p.add({0.75f, 0.f, 0.05f});  // between
  p.add({2.f, 0.f, 0.f});      // outside
  EXPECT_EQ(windings(soup, p).w, (std::vector<std::int32_t>{2, 1, 0}));
  std::vector<std::uint8_t> nonzero(3), even_odd(3);
  inside(soup, p.view(), nonzero, Fill::nonzero);
  inside(soup, p.view(), even_odd, Fill::even_odd);
  EXPECT_EQ(nonzero, (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(even_odd, (std::vector<std::uint8_t>{0, 1, 0}));
  // with the normals turned inward, the winding counts negative
  const scenes::Mesh r = reversed(m);
  EXPECT_EQ(windings(TriangleSoup(r.positions, r.indices), p).w, (std::vector<std::int32_t>{-2, -1, 0}));
}

TEST(Inside, PointsOnTheSurfaceAreFlaggedAndFlaggedPointsAreOnIt) {
  const scenes::Mesh b = scenes::box({-1, -1, -1}, {1, 1, 1});
  const TriangleSoup soup(b.positions, b.offsets, b.indices);
  const Judge judge({b});
  scenes::Rng rng(10);
  std::uniform_real_distribution<float> in(-0.99f, 0.99f);
  Points on_faces;
  for (int i = 0; i < 600; ++i) {
    const float u = in(rng), v = in(rng), side = i % 2 ? 1.f : -1.f;
    on_faces.add(i % 6 < 2 ? Vec3{side, u, v} : i % 6 < 4 ? Vec3{u, side, v} : Vec3{u, v, side});
  }
  const Windings w = windings(soup, on_faces);
  for (std::size_t i = 0; i < on_faces.size(); ++i) {
    ASSERT_EQ(judge.winding(on_faces.x[i], on_faces.y[i], on_faces.z[i]), -1);  // exactly on the surface
    EXPECT_EQ(w.on[i], 1) << "point " << i;
  }
  // points on the box's edges: where the line crosses the surface there (it runs from
  // inside to outside, or back: both other coordinates at +1 or both at -1, since
  // point_ray's components are all positive), flagged; everywhere, a flag means the
  // point is on the surface
  Points on_edges;
  std::vector<bool> crossing;
  for (int i = 0; i < 240; ++i) {
    const float u = in(rng), a = (i / 3) % 2 ? 1.f : -1.f, b = (i / 6) % 2 ? 1.f : -1.f;
    on_edges.add(i % 3 == 0 ? Vec3{u, a, b} : i % 3 == 1 ? Vec3{a, u, b} : Vec3{a, b, u});
    crossing.push_back(a == b);
  }
  const Windings we = windings(soup, on_edges);
  for (std::size_t i = 0; i < on_edges.size(); ++i) {
    ASSERT_EQ(judge.winding(on_edges.x[i], on_edges.y[i], on_edges.z[i]), -1);
    if (crossing[i]) EXPECT_EQ(we.on[i], 1) << "edge point " << i;
  }
  // spot's vertices: whatever is flagged is on the surface
  const scenes::Mesh s = spot();
  Points verts;
  for (std::size_t i = 0; i < s.positions.size(); i += 3) verts.add(s.positions[i]);
  const Windings wv = windings(TriangleSoup(s.positions, s.indices), verts);
  const Judge spot_judge({s});
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < verts.size(); ++i) {
    if (!wv.on[i]) continue;
    ++flagged;
    EXPECT_EQ(spot_judge.winding(verts.x[i], verts.y[i], verts.z[i]), -1);
  }
  EXPECT_GT(flagged, verts.size() / 2);  // most vertices are crossings, not silhouette touches
}

// A large query answers most points from the winding grid (winding_grid.hpp), a small
// one traces every point: both give the same windings and flags, bit for bit, also
// where the float grid is coarse (a small sphere far from the origin) and for nested
// shells.
TEST(Inside, TheWindingGridGivesWhatTracingEveryPointGives) {
  const std::vector<scenes::Mesh> meshes = {
      spot(), joined({scenes::sphere(3, {0, 0, 0}, 1.f), scenes::sphere(2, {0.1f, 0, 0}, 0.5f)}),
      scenes::sphere(3, {1e6f, 0, 0}, 8.f), scenes::torus(40, 20, {0, 0, 0}, 1.f, 0.3f)};
  for (std::size_t k = 0; k < meshes.size(); ++k) {
    SCOPED_TRACE("mesh " + std::to_string(k));
    const scenes::Mesh& m = meshes[k];
    Points p = random_points(m, 90000, 20 + k);  // not scaled: spot's grid needs 83,000
    const Points v = vertex_lines(m, 10000, 30 + k);
    for (std::size_t i = 0; i < v.size(); ++i) p.add({v.x[i], v.y[i], v.z[i]});
    const TriangleSoup traced(m.positions, m.indices), gridded(m.positions, m.indices);
    Windings one_by_one(p.size());
    for (std::size_t base = 0; base < p.size(); base += 1000) {  // small queries never build the grid
      const std::size_t n = std::min<std::size_t>(1000, p.size() - base);
      winding_numbers(traced, {p.x.data() + base, p.y.data() + base, p.z.data() + base, n},
                      {one_by_one.w.data() + base, one_by_one.on.data() + base, n});
    }
    const Windings all = windings(gridded, p);
    EXPECT_EQ(all.w, one_by_one.w);
    EXPECT_EQ(all.on, one_by_one.on);
  }
}

TEST(Inside, AMeshThatIsNotClosedIsRefusedNamingAnEdge) {
  const scenes::Mesh m = scenes::sphere(1, {0, 0, 0}, 1.f);
  Points p;
  p.add({0, 0, 0});
  Windings w(1);
  const auto message = [&](const TriangleSoup& soup, bool allow_open = false) {
    InsideOptions<TriangleTest> o;
    o.allow_open = allow_open;
    try {
      winding_numbers(soup, p.view(), w.view(), o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::vector<std::uint32_t> open(m.indices.begin(), m.indices.end() - 3);  // one triangle gone
  EXPECT_NE(message(TriangleSoup(m.positions, open)).find("is a boundary edge"), std::string::npos);
  EXPECT_EQ(w.w[0], 99);  // nothing written
  EXPECT_EQ(message(TriangleSoup(m.positions, open), true), "");
  std::vector<std::uint32_t> flipped = m.indices;
  std::swap(flipped[0], flipped[1]);
  EXPECT_NE(message(TriangleSoup(m.positions, flipped)).find("not consistently oriented"), std::string::npos);
  std::vector<std::uint32_t> fin = m.indices;
  fin.insert(fin.end(), {m.indices[0], m.indices[1], m.indices[2], m.indices[1], m.indices[0], m.indices[2]});
  EXPECT_NE(message(TriangleSoup(m.positions, fin)).find("non-manifold"), std::string::npos);
  const std::string named = message(TriangleSoup(m.positions, open));
  EXPECT_NE(named.find("triangle "), std::string::npos) << named;
}

TEST(Inside, BadInputIsRefusedBeforeAnythingIsWritten) {
  const scenes::Mesh m = scenes::sphere(1, {0, 0, 0}, 1.f);
  const TriangleSoup soup(m.positions, m.indices);
  Points p;
  p.add({0, 0, 0});
  p.add({0, NAN, 0});
  Windings w(2);
  try {
    winding_numbers(soup, p.view(), w.view());
    ADD_FAILURE() << "a NaN point was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
  EXPECT_EQ(w.w[0], 99);
  Windings short_out(1);
  EXPECT_THROW(winding_numbers(soup, p.view(), short_out.view()), Error);
  Points ok;
  ok.add({0, 0, 0});
  Windings one(1);
  InsideOptions<TriangleTest> mt;
  mt.test = TriangleTest::moller_trumbore;  // inclusive on edges: may count a crossing twice
  EXPECT_THROW(winding_numbers(soup, ok.view(), one.view(), mt), Error);
  winding_numbers(soup, ok.view(), one.view());
  EXPECT_EQ(one.w[0], 1);
}

}  // namespace
}  // namespace polyhit::testing
