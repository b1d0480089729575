// A coverage-guided fuzz target (libFuzzer): arbitrary bytes as OBJ and CSV text to the
// parsers, and as floats for rays and primitives to every kernel. It checks for no crash,
// no undefined behaviour (under ASan + UBSan), no NaN or out-of-range output, and the
// scalar path equal to every SIMD ISA, bit for bit; all hits that agree with the closest
// hit; point-in-mesh that agrees between ISAs and scene models.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/obj.hpp"
#include "io/points_csv.hpp"
#include "io/rays_csv.hpp"
#include "polyhit/polyhit.hpp"

namespace {

using namespace polyhit;

void check(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz target: %s\n", what);
    std::abort();
  }
}

struct Out {
  std::vector<float> t, u, v;
  std::vector<std::uint32_t> prim, fan;
  explicit Out(std::size_t n) : t(n), u(n), v(n), prim(n), fan(n) {}
  HitView view() { return {t.data(), u.data(), v.data(), prim.data(), t.size(), fan.data()}; }
};

// What is being compared, for the message of a failed check.
std::string where;

void same(const Out& a, const Out& b) {
  const auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x); };
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    const char* differs = a.prim[i] != b.prim[i] || a.fan[i] != b.fan[i] ? "prim differs from scalar"
                          : bits(a.t[i]) != bits(b.t[i])                  ? "t differs from scalar"
                          : bits(a.u[i]) != bits(b.u[i])                  ? "u differs from scalar"
                          : bits(a.v[i]) != bits(b.v[i])                  ? "v differs from scalar"
                                                                          : nullptr;
    if (!differs) continue;
    std::fprintf(stderr, "fuzz target: %s, ray %zu: prim %u t %a u %a v %a, scalar: prim %u t %a u %a v %a\n", where.c_str(), i,
                 b.prim[i], b.t[i], b.u[i], b.v[i], a.prim[i], a.t[i], a.u[i], a.v[i]);
    check(false, differs);
  }
}

void sane(const Out& o, const RayView& r) {
  for (std::size_t i = 0; i < o.t.size(); ++i) {
    if (o.prim[i] == no_hit) {
      check(o.t[i] == INFINITY && o.u[i] == 0 && o.v[i] == 0, "a miss must be t = inf, u = v = 0");
      continue;
    }
    check(std::isfinite(o.t[i]) && o.t[i] >= r.tnear[i] && o.t[i] <= r.tfar[i], "hit t outside [tnear, tfar]");
    check(std::isfinite(o.u[i]) && std::isfinite(o.v[i]), "NaN or inf u, v");
  }
}

template <class Soup, class Test>
void every_isa(const Soup& soup, const RayView& rays, Test test) {
  Out ref(rays.count);
  Options<Test> o;
  o.test = test, o.isa = Isa::scalar;
  try {
    intersect(soup, rays, ref.view(), o);
  } catch (const Error&) {
    return;  // a convex-only test on a non-convex polygon: refused, as documented
  }
  sane(ref, rays);
  for (Isa isa : supported_isas())
    for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes}) {
      Out out(rays.count);
      o.isa = isa, o.layout = layout;
      where = std::string(to_string(test)) + ", " + std::to_string(soup.size()) + " primitives, " +
              std::string(to_string(isa)) + (layout == Layout::ray_packets ? ", ray packets" : ", primitive lanes");
      intersect(soup, rays, out.view(), o);
      same(ref, out);
      std::vector<std::uint8_t> any(rays.count);
      occluded(soup, rays, any, o);
      for (std::size_t i = 0; i < rays.count; ++i) check(any[i] == (ref.prim[i] != no_hit), "occluded != intersect");
    }
  // every hit: sorted, in range, and the first one is the closest hit
  AllHits all;
  o.isa = Isa::best;
  all_hits(soup, rays, all, o);
  check(all.ray_count() == rays.count, "all_hits: one row per ray");
  for (std::size_t i = 0; i < rays.count; ++i) {
    const auto h = all.of(i);
    check(h.empty() == (ref.prim[i] == no_hit), "all_hits has no record exactly when intersect misses");
    if (h.empty()) continue;
    check(h[0].prim == ref.prim[i] && std::bit_cast<std::uint32_t>(h[0].t) == std::bit_cast<std::uint32_t>(ref.t[i]),
          "all_hits' first record is not the closest hit");
    for (std::size_t k = 0; k < h.size(); ++k) {
      check(h[k].t >= rays.tnear[i] && h[k].t <= rays.tfar[i] && std::isfinite(h[k].u) && std::isfinite(h[k].v),
            "all_hits record out of range or NaN");
      check(h[k].facing == 1 || h[k].facing == -1, "facing is +1 or -1");
      check(k == 0 || h[k - 1].t <= h[k].t, "all_hits records out of order");
    }
  }
}

// Point-in-mesh on whatever the bytes make (allow_open: they are rarely closed), with
// the rays' origins as points: no crash, and the same windings on the scalar path, the
// best ISA and every scene model. (corpus/winding_soup_vs_embree_model.bin once found
// the embree model dropping a triangle out at 10^24: Embree's coordinate limit.)
template <class Soup, class Test>
void point_in_mesh(const Soup& soup, const RayView& rays, Test test) {
  std::vector<float> x, y, z;
  for (std::size_t i = 0; i < rays.count; ++i)
    if (std::isfinite(rays.org_x[i]) && std::isfinite(rays.org_y[i]) && std::isfinite(rays.org_z[i]))
      x.push_back(rays.org_x[i]), y.push_back(rays.org_y[i]), z.push_back(rays.org_z[i]);
  const PointView p{x.data(), y.data(), z.data(), x.size()};
  InsideOptions<Test> o;
  o.test = test, o.allow_open = true, o.model = Model::soup, o.isa = Isa::scalar;
  std::vector<std::int32_t> ref(x.size()), w(x.size());
  winding_numbers(soup, p, {ref.data(), nullptr, ref.size()}, o);
  o.isa = Isa::best;
  winding_numbers(soup, p, {w.data(), nullptr, w.size()}, o);
  check(w == ref, "winding numbers differ between the scalar path and the best ISA");
  for (Model model : {Model::blocks, Model::embree}) {
    o.model = model;
    winding_numbers(soup, p, {w.data(), nullptr, w.size()}, o);
    for (std::size_t i = 0; i < w.size(); ++i)
      if (w[i] != ref[i]) {
        std::fprintf(stderr, "fuzz target: point %zu (%a, %a, %a): winding %d in the %s model, %d in the soup\n", i,
                     x[i], y[i], z[i], w[i], std::string(to_string(model)).c_str(), ref[i]);
        check(false, "winding numbers differ between scene models");
      }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // the parsers: the bytes as text
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)io::parse_obj(text, "input.obj");
  } catch (const Error&) {
  }
  try {
    (void)io::parse_rays_csv(std::string(io::rays_csv_header) + "\n" + text, "input.csv");
  } catch (const Error&) {
  }
  try {
    (void)io::parse_points_csv(std::string(io::points_csv_header) + "\n" + text, "input.csv");
  } catch (const Error&) {
  }

  // the kernels: the bytes as floats, 9 per triangle, then 8 per ray
  if (size < 4 * (9 + 8)) return 0;
  const std::size_t floats = size / 4;
  std::vector<float> f(floats);
  std::memcpy(f.data(), data, floats * 4);
  const std::size_t tris = 1 + f.size() % 5;
  if (f.size() < tris * 9 + 8) return 0;
  std::vector<Vec3> pos;
  for (std::size_t k = 0; k < tris * 3; ++k) {
    // non-finite vertex coordinates are refused by the soup; keep the rest as they are
    Vec3 p{f[3 * k], f[3 * k + 1], f[3 * k + 2]};
    if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) p = {0, 0, 0};
    pos.push_back(p);
  }
  std::vector<float> r(f.begin() + static_cast<std::ptrdiff_t>(tris * 9), f.end());
  const std::size_t n = r.size() / 8;
  std::vector<float> c[8];
  for (std::size_t i = 0; i < n; ++i)
    for (int k = 0; k < 8; ++k) c[k].push_back(r[8 * i + k]);
  const RayView rays{c[0].data(), c[1].data(), c[2].data(), c[3].data(), c[4].data(), c[5].data(), c[6].data(), c[7].data(), n};

  std::vector<std::uint32_t> idx(pos.size());
  for (std::uint32_t k = 0; k < idx.size(); ++k) idx[k] = k;
  const TriangleSoup soup(pos, idx);
  for (TriangleTest t : all_triangle_tests) every_isa(soup, rays, t);
  point_in_mesh(soup, rays, TriangleTest::watertight);
  // the same points as one polygon (when planar enough) and as triangles-as-polygons
  std::vector<std::uint32_t> off;
  for (std::uint32_t k = 0; k <= tris; ++k) off.push_back(3 * k);
  try {
    const PolygonSoup polys(pos, off, idx);
    for (PolygonTest t : all_polygon_tests) every_isa(polys, rays, t);
    point_in_mesh(polys, rays, PolygonTest::winding);
  } catch (const Error&) {
  }
  return 0;
}
