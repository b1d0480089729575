// A coverage-guided fuzz target (libFuzzer): arbitrary bytes as OBJ and CSV text to the
// parsers, and as floats for rays and primitives to every kernel. It checks for no crash,
// no undefined behaviour (under ASan + UBSan), no NaN or out-of-range output, and the
// scalar path equal to every SIMD ISA, bit for bit.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>

#include "io/obj.hpp"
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
  HitView view() { return {t.data(), u.data(), v.data(), prim.data(), fan.data(), t.size()}; }
};

void same(const Out& a, const Out& b) {
  for (std::size_t i = 0; i < a.t.size(); ++i) {
    check(a.prim[i] == b.prim[i] && a.fan[i] == b.fan[i], "prim differs from scalar");
    check(std::bit_cast<std::uint32_t>(a.t[i]) == std::bit_cast<std::uint32_t>(b.t[i]), "t differs from scalar");
    check(std::bit_cast<std::uint32_t>(a.u[i]) == std::bit_cast<std::uint32_t>(b.u[i]), "u differs from scalar");
    check(std::bit_cast<std::uint32_t>(a.v[i]) == std::bit_cast<std::uint32_t>(b.v[i]), "v differs from scalar");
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
      intersect(soup, rays, out.view(), o);
      same(ref, out);
      std::vector<std::uint8_t> any(rays.count);
      occluded(soup, rays, any, o);
      for (std::size_t i = 0; i < rays.count; ++i) check(any[i] == (ref.prim[i] != no_hit), "occluded != intersect");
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
  // the same points as one polygon (when planar enough) and as triangles-as-polygons
  std::vector<std::uint32_t> off;
  for (std::uint32_t k = 0; k <= tris; ++k) off.push_back(3 * k);
  try {
    const PolygonSoup polys(pos, off, idx);
    for (PolygonTest t : all_polygon_tests) every_isa(polys, rays, t);
  } catch (const Error&) {
  }
  return 0;
}
