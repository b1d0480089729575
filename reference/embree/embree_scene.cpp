#include "embree_scene.hpp"

#include "polyhit/triangulate.hpp"

#include <embree3/rtcore.h>

#include <array>
#include <cmath>
#include <limits>
#include <mutex>

namespace polyhit::embree {

namespace {

RTCDevice g_device = nullptr;
std::once_flag g_once;

RTCDevice device() {
  init_device();
  return g_device;
}

constexpr float inf = std::numeric_limits<float>::infinity();

// Embree's own precondition (RayK::valid, asserted in Debian's build): finite origin and
// direction components, and tnear, tfar not NaN. Other rays are not sent; they miss.
bool accepted(const RayView& r, std::size_t i) {
  const auto fin = [](float x) { return std::abs(x) <= 1.844674352395373e18f; };  // Embree's FLT_LARGE
  return fin(r.org_x[i]) && fin(r.org_y[i]) && fin(r.org_z[i]) && fin(r.dir_x[i]) && fin(r.dir_y[i]) &&
         fin(r.dir_z[i]) && !std::isnan(r.tnear[i]) && !std::isnan(r.tfar[i]);
}

}  // namespace

const char* to_string(Mode m) { return m == Mode::robust ? "robust" : "default"; }
const char* to_string(Api a) {
  switch (a) {
    case Api::one: return "1";
    case Api::four: return "4";
    case Api::eight: return "8";
    case Api::sixteen: return "16";
    case Api::stream: return "1M";
  }
  return "?";
}
bool parse(const std::string& s, Mode& m) {
  if (s == "default") return m = Mode::normal, true;
  if (s == "robust") return m = Mode::robust, true;
  return false;
}
bool parse(const std::string& s, Api& a) {
  for (Api x : {Api::one, Api::four, Api::eight, Api::sixteen, Api::stream})
    if (s == to_string(x)) return a = x, true;
  return false;
}

void init_device(const std::string& isa) {
  std::call_once(g_once, [&] {
    const std::string config = "threads=1" + (isa.empty() ? std::string() : ",isa=" + isa);
    g_device = rtcNewDevice(config.c_str());
    if (!g_device) throw Error("Embree: rtcNewDevice(\"" + config + "\") failed");
  });
}

struct Scene::Impl {
  RTCScene scene = nullptr;
  std::vector<std::uint32_t> prim_of;  // Embree primID -> polyhit primitive
  std::vector<std::uint32_t> fan_of;   // Embree primID -> fan triangle
  bool quads = false;
  ~Impl() {
    if (scene) rtcReleaseScene(scene);
  }
};

Scene::Scene(const scenes::Mesh& mesh, Shape shape, Mode mode) : impl_(std::make_unique<Impl>()) {
  RTCDevice dev = device();
  impl_->scene = rtcNewScene(dev);
  if (mode == Mode::robust) rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  std::vector<std::uint32_t> idx;
  const std::size_t faces = shape == Shape::triangles ? mesh.indices.size() / 3 : mesh.faces();
  included_.assign(faces, true);
  if (shape == Shape::triangles) {
    idx = mesh.indices;
    for (std::uint32_t t = 0; t < faces; ++t) impl_->prim_of.push_back(t), impl_->fan_of.push_back(0);
  } else if (shape == Shape::quads) {
    impl_->quads = true;
    for (std::uint32_t f = 0; f < faces; ++f) {
      if (mesh.offsets[f + 1] - mesh.offsets[f] != 4) throw Error("Embree quads need 4-gons; face " + std::to_string(f));
      for (int k = 0; k < 4; ++k) idx.push_back(mesh.indices[mesh.offsets[f] + k]);
      impl_->prim_of.push_back(f), impl_->fan_of.push_back(0);
    }
  } else {
    for (std::uint32_t f = 0; f < faces; ++f) {
      const std::vector<Vec3> poly = mesh.face(f);
      const std::uint32_t* fi = &mesh.indices[mesh.offsets[f]];
      // polyhit's own triangulation: the fan from vertex 0 when convex, else ear clipping
      const auto tris = triangulate(poly);
      if (tris.empty()) {  // not simple: left out
        included_[f] = false;
        continue;
      }
      bool is_fan = true;
      for (std::uint32_t k = 0; k < tris.size(); ++k) is_fan = is_fan && tris[k] == std::array<std::uint32_t, 3>{0, k + 1, k + 2};
      for (std::uint32_t k = 0; k < tris.size(); ++k) {
        const auto& e = tris[k];
        idx.insert(idx.end(), {fi[e[0]], fi[e[1]], fi[e[2]]});
        impl_->prim_of.push_back(f), impl_->fan_of.push_back(is_fan ? k : 0);
      }
    }
  }
  RTCGeometry g = rtcNewGeometry(dev, impl_->quads ? RTC_GEOMETRY_TYPE_QUAD : RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vb = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                         3 * sizeof(float), mesh.positions.size()));
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    vb[3 * i] = mesh.positions[i].x, vb[3 * i + 1] = mesh.positions[i].y, vb[3 * i + 2] = mesh.positions[i].z;
  const unsigned per = impl_->quads ? 4 : 3;
  auto* ib = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0,
                                                            impl_->quads ? RTC_FORMAT_UINT4 : RTC_FORMAT_UINT3,
                                                            per * sizeof(unsigned), idx.size() / per));
  for (std::size_t i = 0; i < idx.size(); ++i) ib[i] = idx[i];
  rtcCommitGeometry(g);
  rtcAttachGeometry(impl_->scene, g);
  rtcReleaseGeometry(g);
  rtcCommitScene(impl_->scene);
}

Scene::~Scene() = default;
Scene::Scene(Scene&&) noexcept = default;
Scene& Scene::operator=(Scene&&) noexcept = default;

namespace {

// Ray i of `r` into lane j of an Embree ray (or packet: Lane picks the element), or, for
// a ray Embree would reject, one it never hits (tnear > tfar). Masking the lane off is not
// enough: without a native 16-wide intersector (an AVX2 CPU) Embree runs rtcIntersect16
// through its stream filter, which ignores `valid` and asserts RayK::valid on every lane.
// Returns whether ray i was accepted.
template <class Ray, class Lane>
bool put_ray(Ray& ray, Lane lane, const RayView& r, std::size_t i) {
  const bool ok = accepted(r, i);
  lane(ray.org_x) = ok ? r.org_x[i] : 0.f, lane(ray.org_y) = ok ? r.org_y[i] : 0.f;
  lane(ray.org_z) = ok ? r.org_z[i] : 0.f, lane(ray.dir_x) = ok ? r.dir_x[i] : 1.f;
  lane(ray.dir_y) = ok ? r.dir_y[i] : 0.f, lane(ray.dir_z) = ok ? r.dir_z[i] : 0.f;
  lane(ray.tnear) = ok ? r.tnear[i] : 1.f, lane(ray.tfar) = ok ? r.tfar[i] : 0.f;
  return ok;
}

template <class RH>
void fill_packet(RH& rh, int* valid, const RayView& r, std::size_t base, std::size_t n, std::size_t K) {
  for (std::size_t j = 0; j < K; ++j) {
    const std::size_t i = base + (j < n ? j : 0);
    const bool ok = put_ray(rh.ray, [j](auto& field) -> float& { return field[j]; }, r, i);
    valid[j] = j < n && ok ? -1 : 0;
    rh.ray.time[j] = 0, rh.ray.mask[j] = 0xffffffffu, rh.ray.id[j] = 0, rh.ray.flags[j] = 0;
    rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID, rh.hit.primID[j] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
  }
}

}  // namespace

namespace {
// Ray i of `r` as one Embree ray, with no hit yet; whether Embree may see it (put_ray).
bool fill_ray(RTCRayHit& rh, const RayView& r, std::size_t i) {
  const bool ok = put_ray(rh.ray, [](float& field) -> float& { return field; }, r, i);
  rh.ray.time = 0, rh.ray.mask = 0xffffffffu, rh.ray.id = 0, rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID, rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  return ok;
}
}  // namespace

void Scene::hits_by_requery(const RayView& r, std::span<std::uint32_t> counts, std::uint32_t limit) const {
  if (counts.size() != r.count) throw Error("hits_by_requery: counts has the wrong size");
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  for (std::size_t i = 0; i < r.count; ++i) {
    counts[i] = 0;
    if (!accepted(r, i)) continue;
    float tnear = r.tnear[i];
    while (counts[i] < limit) {
      RTCRayHit rh;
      fill_ray(rh, r, i);
      rh.ray.tnear = tnear;
      rtcIntersect1(impl_->scene, &ctx, &rh);
      if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) break;
      ++counts[i];
      // past the hit by a relative epsilon, as such loops do: without it, rounding finds
      // the same hit again (the next float up is not enough either)
      tnear = rh.ray.tfar + 0x1p-20f * (1.f + std::abs(rh.ray.tfar));
    }
  }
}

void Scene::intersect(const RayView& r, const HitView& h, Api api) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  const Impl& I = *impl_;
  // quads report Embree's (u, v) over the whole quad, v0 = (0,0) ... v3 = (0,1): the
  // benchmarks use them for speed only
  const auto store = [&](std::size_t i, unsigned geom, unsigned prim, float t, float u, float v) {
    if (geom == RTC_INVALID_GEOMETRY_ID) {
      if (h.t) h.t[i] = inf;
      if (h.u) h.u[i] = 0;
      if (h.v) h.v[i] = 0;
      if (h.prim) h.prim[i] = no_hit;
      if (h.fan) h.fan[i] = 0;
      return;
    }
    if (h.t) h.t[i] = t;
    if (h.u) h.u[i] = u;
    if (h.v) h.v[i] = v;
    if (h.prim) h.prim[i] = I.prim_of[prim];
    if (h.fan) h.fan[i] = I.fan_of[prim];
  };
  switch (api) {
    case Api::one:
      for (std::size_t i = 0; i < r.count; ++i) {
        RTCRayHit rh;
        if (fill_ray(rh, r, i)) rtcIntersect1(I.scene, &ctx, &rh);
        store(i, rh.hit.geomID, rh.hit.primID, rh.ray.tfar, rh.hit.u, rh.hit.v);
      }
      break;
    case Api::stream: {
      ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
      constexpr std::size_t chunk = 256;
      std::vector<RTCRayHit> rh(chunk);
      for (std::size_t b = 0; b < r.count; b += chunk) {
        const std::size_t n = std::min(chunk, r.count - b);
        for (std::size_t j = 0; j < n; ++j) {
          fill_ray(rh[j], r, b + j);  // a ray Embree would reject becomes one it never hits
        }
        rtcIntersect1M(I.scene, &ctx, rh.data(), static_cast<unsigned>(n), sizeof(RTCRayHit));
        for (std::size_t j = 0; j < n; ++j)
          store(b + j, rh[j].hit.geomID, rh[j].hit.primID, rh[j].ray.tfar, rh[j].hit.u, rh[j].hit.v);
      }
      break;
    }
    case Api::four:
    case Api::eight:
    case Api::sixteen: {
      const std::size_t K = api == Api::four ? 4 : (api == Api::eight ? 8 : 16);
      for (std::size_t b = 0; b < r.count; b += K) {
        const std::size_t n = std::min(K, r.count - b);
        alignas(64) int valid[16];
        const auto finish = [&](auto& rh) {
          for (std::size_t j = 0; j < n; ++j)
            store(b + j, rh.hit.geomID[j], rh.hit.primID[j], rh.ray.tfar[j], rh.hit.u[j], rh.hit.v[j]);
        };
        if (K == 4) {
          alignas(16) RTCRayHit4 rh;
          fill_packet(rh, valid, r, b, n, 4);
          rtcIntersect4(valid, I.scene, &ctx, &rh);
          finish(rh);
        } else if (K == 8) {
          alignas(32) RTCRayHit8 rh;
          fill_packet(rh, valid, r, b, n, 8);
          rtcIntersect8(valid, I.scene, &ctx, &rh);
          finish(rh);
        } else {
          alignas(64) RTCRayHit16 rh;
          fill_packet(rh, valid, r, b, n, 16);
          rtcIntersect16(valid, I.scene, &ctx, &rh);
          finish(rh);
        }
      }
      break;
    }
  }
}

void Scene::occluded(const RayView& r, std::span<std::uint8_t> out, Api api) const {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  if (api == Api::one) {
    for (std::size_t i = 0; i < r.count; ++i) {
      RTCRay ray;
      const bool ok = put_ray(ray, [](float& field) -> float& { return field; }, r, i);
      ray.time = 0, ray.mask = 0xffffffffu, ray.id = 0, ray.flags = 0;
      if (ok) rtcOccluded1(impl_->scene, &ctx, &ray);
      out[i] = ray.tfar == -inf ? 1 : 0;
    }
    return;
  }
  for (std::size_t b = 0; b < r.count; b += 16) {
    const std::size_t n = std::min<std::size_t>(16, r.count - b);
    alignas(64) int valid[16];
    alignas(64) RTCRay16 ray;
    for (std::size_t j = 0; j < 16; ++j) {
      const std::size_t i = b + (j < n ? j : 0);
      const bool ok = put_ray(ray, [j](auto& field) -> float& { return field[j]; }, r, i);
      valid[j] = j < n && ok ? -1 : 0;
      ray.time[j] = 0, ray.mask[j] = 0xffffffffu;
      ray.id[j] = 0, ray.flags[j] = 0;
    }
    rtcOccluded16(valid, impl_->scene, &ctx, &ray);
    for (std::size_t j = 0; j < n; ++j) out[b + j] = ray.tfar[j] == -inf ? 1 : 0;
  }
}

}  // namespace polyhit::embree
