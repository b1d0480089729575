// The queries on ray structs (polyhit/query.hpp): views of the structs for the SoA queries.
#include <string>

#include "polyhit/query.hpp"

namespace polyhit {

namespace {

template <class Soup, class Options>
Hit intersect_one(const Soup& soup, const Ray& r, const Options& options) {
  const RayView rays{&r.org.x, &r.org.y, &r.org.z, &r.dir.x, &r.dir.y, &r.dir.z, &r.tnear, &r.tfar, 1};
  Hit h;
  intersect(soup, rays, HitView{&h.t, &h.u, &h.v, &h.prim, 1, &h.fan}, options);
  return h;
}

template <class Soup, class Options>
bool occluded_one(const Soup& soup, const Ray& r, const Options& options) {
  const RayView rays{&r.org.x, &r.org.y, &r.org.z, &r.dir.x, &r.dir.y, &r.dir.z, &r.tnear, &r.tfar, 1};
  std::uint8_t hit = 0;
  occluded(soup, rays, std::span<std::uint8_t>(&hit, 1), options);
  return hit != 0;
}

template <class Soup, class Options>
void intersect_many(const Soup& soup, std::span<const Ray> rays, std::span<Hit> hits, const Options& options) {
  if (rays.size() != hits.size())
    throw Error("intersect: " + std::to_string(rays.size()) + " rays but " + std::to_string(hits.size()) + " hits");
  constexpr std::size_t chunk = 256;
  float in[8][chunk], t[chunk], u[chunk], v[chunk];
  std::uint32_t prim[chunk], fan[chunk];
  for (std::size_t begin = 0; begin < rays.size(); begin += chunk) {
    const std::size_t n = rays.size() - begin < chunk ? rays.size() - begin : chunk;
    for (std::size_t i = 0; i < n; ++i) {
      const Ray& r = rays[begin + i];
      in[0][i] = r.org.x, in[1][i] = r.org.y, in[2][i] = r.org.z;
      in[3][i] = r.dir.x, in[4][i] = r.dir.y, in[5][i] = r.dir.z;
      in[6][i] = r.tnear, in[7][i] = r.tfar;
    }
    intersect(soup, RayView{in[0], in[1], in[2], in[3], in[4], in[5], in[6], in[7], n},
              HitView{t, u, v, prim, n, fan}, options);
    for (std::size_t i = 0; i < n; ++i) hits[begin + i] = Hit{t[i], u[i], v[i], prim[i], fan[i]};
  }
}

}  // namespace

Hit intersect(const TriangleSoup& soup, const Ray& ray, const TriangleOptions& options) {
  return intersect_one(soup, ray, options);
}
Hit intersect(const PolygonSoup& soup, const Ray& ray, const PolygonOptions& options) {
  return intersect_one(soup, ray, options);
}
bool occluded(const TriangleSoup& soup, const Ray& ray, const TriangleOptions& options) {
  return occluded_one(soup, ray, options);
}
bool occluded(const PolygonSoup& soup, const Ray& ray, const PolygonOptions& options) {
  return occluded_one(soup, ray, options);
}
void intersect(const TriangleSoup& soup, std::span<const Ray> rays, std::span<Hit> hits, const TriangleOptions& options) {
  intersect_many(soup, rays, hits, options);
}
void intersect(const PolygonSoup& soup, std::span<const Ray> rays, std::span<Hit> hits, const PolygonOptions& options) {
  intersect_many(soup, rays, hits, options);
}

}  // namespace polyhit
