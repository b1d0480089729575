#include "workloads.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "io/obj.hpp"

namespace polyhit::bench {

const char* to_string(Workload w) {
  switch (w) {
    case Workload::hit_heavy: return "hit-heavy";
    case Workload::miss_heavy: return "miss-heavy";
    case Workload::mixed: return "mixed";
  }
  return "?";
}
const char* to_string(Coherence c) { return c == Coherence::coherent ? "coherent" : "incoherent"; }

scenes::Mesh triangle_scene(int k) {
  scenes::Rng rng(static_cast<std::uint64_t>(k) * 7919u);
  return scenes::random_triangles(static_cast<std::size_t>(k), rng, 0.5f, true);
}

scenes::Mesh model_scene(int k, bool octagons) {
  scenes::Rng rng(static_cast<std::uint64_t>(k) * 6151u + (octagons ? 2 : 1));
  scenes::Mesh m = octagons ? scenes::random_convex_polygons(static_cast<std::size_t>(k), 8, 8, rng, true)
                            : scenes::random_triangles(static_cast<std::size_t>(k), rng, 0.5f, true);
  const float shrink = std::min(1.f, 2.f / std::cbrt(static_cast<float>(k)));
  for (std::size_t f = 0; f < m.faces(); ++f) {
    Vec3 centre{0, 0, 0};
    const std::uint32_t b = m.offsets[f], e = m.offsets[f + 1];
    const float n = static_cast<float>(e - b);
    for (std::uint32_t i = b; i < e; ++i) {
      const Vec3& p = m.positions[m.indices[i]];
      centre = {centre.x + p.x / n, centre.y + p.y / n, centre.z + p.z / n};
    }
    for (std::uint32_t i = b; i < e; ++i) {
      Vec3& p = m.positions[m.indices[i]];
      p = {centre.x + (p.x - centre.x) * shrink, centre.y + (p.y - centre.y) * shrink, centre.z + (p.z - centre.z) * shrink};
    }
  }
  return m;
}

scenes::Mesh spot_mesh() {
  const io::Obj obj = io::read_obj(POLYHIT_DATA_DIR "/spot.obj");
  scenes::Mesh m;
  m.positions = obj.positions;
  for (std::size_t f = 0; f < obj.faces(); ++f)
    m.add_face({obj.indices[obj.offsets[f]], obj.indices[obj.offsets[f] + 1], obj.indices[obj.offsets[f] + 2]});
  return m;
}

scenes::Mesh polygon_scene(int n) {
  scenes::Rng rng(static_cast<std::uint64_t>(n) * 104729u);
  return scenes::random_convex_polygons(16, n, n, rng, true);
}

namespace {
std::uint32_t morton(float x, float y) {
  const auto spread = [](std::uint32_t v) {
    v &= 0xffff;
    v = (v | (v << 8)) & 0x00ff00ff;
    v = (v | (v << 4)) & 0x0f0f0f0f;
    v = (v | (v << 2)) & 0x33333333;
    return (v | (v << 1)) & 0x55555555;
  };
  const auto q = [](float s) { return static_cast<std::uint32_t>(std::clamp(s, 0.f, 1.f) * 65535.f); };
  return spread(q(x)) | (spread(q(y)) << 1);
}
}  // namespace

scenes::RaySet rays(const scenes::Mesh& m, Workload w, Coherence c, std::uint64_t seed) {
  scenes::Rng rng(seed);
  Vec3 lo, hi;
  scenes::bounds(m, lo, hi);
  const int hit_percent = w == Workload::hit_heavy ? 100 : (w == Workload::mixed ? 50 : 2);
  const std::vector<Vec3> inside = scenes::interior_points(m, batch, rng);
  std::uniform_real_distribution<float> u(0.f, 1.f);
  std::vector<Vec3> targets;
  for (std::size_t i = 0; i < batch; ++i) {
    if (static_cast<int>(i % 100) < hit_percent) {
      targets.push_back(inside[i]);
    } else {
      // beside the scene's box, so the ray passes it
      const float side = u(rng) < 0.5f ? lo.x - 0.5f - u(rng) : hi.x + 0.5f + u(rng);
      targets.push_back({side, lo.y + u(rng) * (hi.y - lo.y), lo.z + u(rng) * (hi.z - lo.z)});
    }
  }
  const Vec3 centre{(lo.x + hi.x) / 2, (lo.y + hi.y) / 2, (lo.z + hi.z) / 2};
  scenes::RaySet out;
  if (c == Coherence::coherent) {
    // one camera point above the scene; neighbours in Morton order of the targets' (x, y)
    const Vec3 eye{centre.x, centre.y, hi.z + 2.f};
    std::vector<std::size_t> order(targets.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    const float sx = 1.f / std::max(1e-6f, hi.x - lo.x + 3), sy = 1.f / std::max(1e-6f, hi.y - lo.y + 3);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return morton((targets[a].x - lo.x + 1.5f) * sx, (targets[a].y - lo.y + 1.5f) * sy) <
             morton((targets[b].x - lo.x + 1.5f) * sx, (targets[b].y - lo.y + 1.5f) * sy);
    });
    for (std::size_t i : order) out.add(eye, {targets[i].x - eye.x, targets[i].y - eye.y, targets[i].z - eye.z});
  } else {
    // random directions; a miss target beside the box in x gets a direction with d.x = 0,
    // so that its line never enters the box
    std::vector<std::size_t> order(targets.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::shuffle(order.begin(), order.end(), rng);
    for (std::size_t i : order) {
      const Vec3 t = targets[i];
      const bool miss = t.x < lo.x || t.x > hi.x;
      Vec3 d = scenes::rays_at({t}, rng, 1.f).direction(0);
      if (miss) {
        const float l = std::sqrt(d.y * d.y + d.z * d.z);
        d = l > 1e-3f ? Vec3{0.f, d.y / l, d.z / l} : Vec3{0.f, 0.f, 1.f};
      }
      out.add({t.x - 3 * d.x, t.y - 3 * d.y, t.z - 3 * d.z}, d);
    }
  }
  return out;
}

}  // namespace polyhit::bench
