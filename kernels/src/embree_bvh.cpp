#include "embree_bvh.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <bit>
#include <cstdint>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "polyhit/types.hpp"

namespace polyhit::detail {

namespace {

// One Embree device for the process, made on first use. Its memory monitor counts the
// bytes live on the device; builds hold build_mutex, so the count a build leaves behind
// is that BVH's own.
struct Device {
  RTCDevice device = nullptr;
  std::atomic<long long> live{0};
  std::mutex build_mutex;

  Device() {
    device = rtcNewDevice("threads=1");
    if (!device) throw Error("Model::embree: Embree could not create a device (error " +
                             std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")");
    rtcSetDeviceMemoryMonitorFunction(
        device,
        [](void* self, ssize_t bytes, bool) {
          static_cast<Device*>(self)->live += bytes;
          return true;
        },
        this);
  }
  ~Device() { rtcReleaseDevice(device); }
};

Device& device() {
  static Device d;
  return d;
}

// The context Embree hands back to the callbacks: its own first, then the leaf call.
struct LeafContext {
  RTCIntersectContext rtc;
  LeafFn leaf;
  void* state;
  float shift, scale;
};

struct BoundsData {
  const Blocks* blocks;
  float pad;
};

void block_bounds(const RTCBoundsFunctionArguments* args) {
  const auto& d = *static_cast<const BoundsData*>(args->geometryUserPtr);
  const Blocks& B = *d.blocks;
  const unsigned b = args->primID;
  RTCBounds& o = *args->bounds_o;
  o.lower_x = B.box[0][b] - d.pad, o.lower_y = B.box[1][b] - d.pad, o.lower_z = B.box[2][b] - d.pad;
  o.upper_x = B.box[3][b] + d.pad, o.upper_y = B.box[4][b] + d.pad, o.upper_z = B.box[5][b] + d.pad;
}

// rtcIntersect1 and rtcOccluded1 call these with N = 1.
void block_intersect(const RTCIntersectFunctionNArguments* args) {
  if (args->valid[0] != -1) return;
  auto* ctx = reinterpret_cast<LeafContext*>(args->context);
  ctx->leaf(ctx->state, args->primID, RTCRayN_tfar(reinterpret_cast<RTCRayN*>(args->rayhit), args->N, 0), ctx->shift,
            ctx->scale);
}
void block_occluded(const RTCOccludedFunctionNArguments* args) {
  if (args->valid[0] != -1) return;
  auto* ctx = reinterpret_cast<LeafContext*>(args->context);
  ctx->leaf(ctx->state, args->primID, RTCRayN_tfar(args->ray, args->N, 0), ctx->shift, ctx->scale);
}

}  // namespace

struct EmbreeBvh {
  RTCScene scene = nullptr;
  std::size_t bytes = 0;
  double lo[3], hi[3];  // the scene's box, padded as Embree's boxes are
  bool covers = false;  // the BVH holds every block (see build_bvh)
};

bool bvh_covers(const EmbreeBvh& bvh) { return bvh.covers; }

void BvhDeleter::operator()(EmbreeBvh* bvh) const {
  if (bvh->scene) {
    std::lock_guard lock(device().build_mutex);
    rtcReleaseScene(bvh->scene);
  }
  delete bvh;
}

std::unique_ptr<EmbreeBvh, BvhDeleter> build_bvh(const Blocks& blocks, float extent) {
  std::unique_ptr<EmbreeBvh, BvhDeleter> bvh(new EmbreeBvh);
  if (blocks.blocks.empty()) return bvh;  // nothing to hit: bvh_trace returns at once
  const float pad = extent * bvh_pad;
  for (int a = 0; a < 3; ++a) {
    bvh->lo[a] = HUGE_VAL, bvh->hi[a] = -HUGE_VAL;
    for (std::size_t b = 0; b < blocks.blocks.size(); ++b)
      bvh->lo[a] = std::min(bvh->lo[a], double(blocks.box[a][b]) - pad),
      bvh->hi[a] = std::max(bvh->hi[a], double(blocks.box[3 + a][b]) + pad);
  }
  // Embree takes coordinates below its FLT_LARGE (1.844e18) as valid and silently drops a
  // primitive whose bounds reach past it; such a scene gets no BVH (bvh_covers), and the
  // model traces it through the blocks' box list instead
  for (int a = 0; a < 3; ++a)
    if (!(std::fabs(bvh->lo[a]) < embree_coordinate_limit && std::fabs(bvh->hi[a]) < embree_coordinate_limit))
      return bvh;
  // (Embree's t is a distance along the ray: of the scene's scale, which then stays
  // clear of float's subnormals)
  if (!(extent >= 0x1p-100f)) return bvh;
  bvh->covers = true;
  // Embree calls the bounds function during the commit only
  BoundsData bounds{&blocks, pad};
  Device& d = device();
  std::lock_guard lock(d.build_mutex);
  const long long before = d.live;
  RTCScene scene = rtcNewScene(d.device);
  rtcSetSceneBuildQuality(scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(d.device, RTC_GEOMETRY_TYPE_USER);
  rtcSetGeometryUserPrimitiveCount(geom, static_cast<unsigned>(blocks.blocks.size()));
  rtcSetGeometryUserData(geom, &bounds);
  rtcSetGeometryBoundsFunction(geom, block_bounds, nullptr);
  rtcSetGeometryIntersectFunction(geom, block_intersect);
  rtcSetGeometryOccludedFunction(geom, block_occluded);
  rtcCommitGeometry(geom);
  rtcAttachGeometry(scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(scene);
  if (const RTCError e = rtcGetDeviceError(d.device); e != RTC_ERROR_NONE) {
    rtcReleaseScene(scene);
    throw Error("Model::embree: Embree failed to build the BVH (error " + std::to_string(static_cast<int>(e)) + ")");
  }
  bvh->scene = scene;
  bvh->bytes = static_cast<std::size_t>(d.live - before > 0 ? d.live - before : 0);
  return bvh;
}

std::size_t bvh_bytes(const EmbreeBvh& bvh) { return bvh.bytes; }

std::vector<std::vector<std::size_t>> sah_leaves(const std::vector<Bounds>& bounds) {
  std::vector<std::vector<std::size_t>> leaves;
  if (bounds.empty()) return leaves;
  // Embree's builder asserts on bounds past its valid range (FLT_LARGE, as in build_bvh):
  // such a scene gets leaves of 16 in index order, and no BVH (bvh_covers is false)
  for (const Bounds& b : bounds)
    for (int a = 0; a < 3; ++a)
      if (!(std::fabs(b.lo[a]) < embree_coordinate_limit && std::fabs(b.hi[a]) < embree_coordinate_limit)) {
        for (std::size_t p = 0; p < bounds.size(); ++p) {
          if (p % 16 == 0) leaves.emplace_back();
          leaves.back().push_back(p);
        }
        return leaves;
      }
  Device& d = device();
  std::lock_guard lock(d.build_mutex);
  std::vector<RTCBuildPrimitive> prims(bounds.size());
  for (std::size_t p = 0; p < bounds.size(); ++p) {
    const Bounds& b = bounds[p];
    prims[p] = {b.lo[0], b.lo[1], b.lo[2], 0u, b.hi[0], b.hi[1], b.hi[2], static_cast<unsigned>(p)};
  }
  RTCBVH bvh = rtcNewBVH(d.device);
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.buildQuality = RTC_BUILD_QUALITY_MEDIUM;
  args.maxDepth = 64;
  args.maxLeafSize = block_lanes;
  // a block of 16 costs about one traversal step in SIMD: favour full leaves
  args.traversalCost = 1.f;
  args.intersectionCost = 0.1f;
  args.bvh = bvh;
  args.primitives = prims.data();
  args.primitiveCount = prims.size();
  args.primitiveArrayCapacity = prims.size();
  // polyhit keeps only the leaves; the nodes are placeholders (Embree's own scene over
  // the resulting blocks is what gets traversed)
  args.createNode = [](RTCThreadLocalAllocator alloc, unsigned, void*) { return rtcThreadLocalAlloc(alloc, 8, 8); };
  args.setNodeChildren = [](void*, void**, unsigned, void*) {};
  args.setNodeBounds = [](void*, const RTCBounds**, unsigned, void*) {};
  args.createLeaf = [](RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* p, std::size_t n, void* user) {
    auto& out = *static_cast<std::vector<std::vector<std::size_t>>*>(user);
    std::vector<std::size_t> leaf(n);
    for (std::size_t i = 0; i < n; ++i) leaf[i] = p[i].primID;
    out.push_back(std::move(leaf));
    return rtcThreadLocalAlloc(alloc, 8, 8);
  };
  args.userPtr = &leaves;
  const void* root = rtcBuildBVH(&args);
  const RTCError e = rtcGetDeviceError(d.device);
  rtcReleaseBVH(bvh);
  if (!root || e != RTC_ERROR_NONE)
    throw Error("Model::embree: Embree's BVH builder failed (error " + std::to_string(static_cast<int>(e)) + ")");
  return leaves;
}

void bvh_trace(const EmbreeBvh& bvh, LeafFn leaf, void* state, const float org[3], const float dir[3], float tnear,
               float tfar, bool any_hit) {
  if (!bvh.scene) return;
  // the part of the line inside the scene's box, in double (exact enough: the box is
  // padded by far more than double's rounding)
  double enter = tnear, leave = tfar;
  for (int a = 0; a < 3; ++a) {
    if (dir[a] == 0.f) {
      if (org[a] < bvh.lo[a] || org[a] > bvh.hi[a]) return;
      continue;
    }
    // (one division per axis: the reciprocal's rounding adds one ulp of double, which the
    // pad dwarfs as it does the others)
    const double inv = 1.0 / dir[a];
    const double t0 = (bvh.lo[a] - org[a]) * inv, t1 = (bvh.hi[a] - org[a]) * inv;
    enter = std::max(enter, std::min(t0, t1));
    leave = std::min(leave, std::max(t0, t1));
  }
  if (!(enter <= leave)) return;
  // (a tiny direction makes t huge, past float; Embree's t below is of the scene's scale)
  constexpr double big = std::numeric_limits<float>::max();
  LeafContext ctx;
  rtcInitIntersectContext(&ctx.rtc);
  ctx.leaf = leaf;
  ctx.state = state;
  // the direction by 2^-e (exact: a subnormal largest component takes e = -126), and
  // Embree's t = the ray's t * 2^e - shift. (Powers of two by their bits: ilogb and
  // ldexp, calls into libm, cost the spot bench 5-7%.)
  const float largest = std::max({std::fabs(dir[0]), std::fabs(dir[1]), std::fabs(dir[2])});
  const int e = std::max(int(std::bit_cast<std::uint32_t>(largest) >> 23), 1) - 127;
  const auto pow2 = [](int k) { return std::bit_cast<double>(std::uint64_t(1023 + k) << 52); };
  const double up = pow2(e), down = pow2(-e);
  ctx.scale = static_cast<float>(up);
  ctx.shift = static_cast<float>(enter * up);
  const double shift = double(ctx.shift) * down;  // the ray's t at Embree's t = 0
  RTCRayHit rh;
  RTCRay& r = rh.ray;
  const auto to_float = [&](double x) { return static_cast<float>(std::clamp(x, -big, big)); };
  r.org_x = to_float(org[0] + shift * dir[0]);
  r.org_y = to_float(org[1] + shift * dir[1]);
  r.org_z = to_float(org[2] + shift * dir[2]);
  r.dir_x = static_cast<float>(dir[0] * down), r.dir_y = static_cast<float>(dir[1] * down),
  r.dir_z = static_cast<float>(dir[2] * down);
  r.tnear = 0.f;
  r.tfar = static_cast<float>(std::nextafter(leave * up - ctx.shift, HUGE_VAL));  // inf past float
  r.time = 0.f, r.mask = 0xffffffffu, r.id = 0, r.flags = 0;
  if (any_hit) {
    rtcOccluded1(bvh.scene, &ctx.rtc, &r);
  } else {
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(bvh.scene, &ctx.rtc, &rh);
  }
}

}  // namespace polyhit::detail
