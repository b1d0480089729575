// reference/fuzz/judging.hpp: what the fuzz and the sweeps share: running a test over a
// case, asking the exact oracle what it should have returned, and classifying the answer.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "polyhit/polyhit.hpp"
#include "scenes/scenes.hpp"

namespace polyhit::fuzz {

unsigned thread_count(unsigned requested);  // 0: every core

// Runs f(begin, end) over [0, n) in `threads` contiguous slices.
template <class F>
void parallel(std::size_t n, unsigned threads, F&& f) {
  if (threads <= 1 || n < 1024) return f(std::size_t{0}, n);
  std::vector<std::thread> pool;
  const std::size_t step = (n + threads - 1) / threads;
  for (unsigned k = 0; k < threads; ++k) {
    const std::size_t b = k * step, e = std::min(n, b + step);
    if (b < e) pool.emplace_back([&, b, e] { f(b, e); });
  }
  for (auto& t : pool) t.join();
}

RayView slice(const RayView& r, std::size_t b, std::size_t e);

// One closest-hit result per ray.
struct Results {
  std::vector<float> t, u, v;
  std::vector<std::uint32_t> prim;
  explicit Results(std::size_t n = 0) : t(n), u(n), v(n), prim(n) {}
  HitView view(std::size_t b, std::size_t e) { return {t.data() + b, u.data() + b, v.data() + b, prim.data() + b, e - b}; }
  bool hit(std::size_t i) const { return prim[i] != no_hit; }
  // bit-for-bit equal results for ray i
  bool same(const Results& o, std::size_t i) const;
};

// A test by name, for either kind of primitive.
struct TestRef {
  std::string name;
  bool polygon;
  int id;           // TriangleTest or PolygonTest
  bool watertight;  // TestTraits::partitions_shared_edges: documented to partition shared edges and vertices
  bool reports_uv;
  bool exact = false;  // TestTraits::exact: judged on every ray, by the oracle with its tie rule
  bool even_odd_fill = false;  // TestTraits::even_odd_fill
};
std::vector<TestRef> tests_for(bool polygons, const std::string& which);  // "all" or one name
std::vector<Isa> isas_for(const std::string& which);                      // "all" (this CPU's) or one

// The soup a test runs on. Polygon tests that refuse the scene throw from prepare().
struct AnySoup {
  std::optional<TriangleSoup> tri;
  std::optional<PolygonSoup> poly;
  AnySoup(const scenes::Mesh& m, bool polygons, float planarity_tolerance = default_planarity_tolerance);
  // The test's refusal of this soup ("" when it accepts it).
  std::string refusal(const TestRef& t) const;
};

void run_test(const AnySoup& soup, const TestRef& t, const RayView& rays, Results& out, Isa isa, unsigned threads,
              Model model = Model::soup);

// The model --model names ("auto", "soup", "blocks", "embree"); throws naming a bad one.
Model model_for(const std::string& which);
// Rays where any scene model other than `judged` gives results that differ in a bit from
// `ours` (which `judged` gave).
std::size_t model_mismatches(const AnySoup& soup, const TestRef& t, const RayView& rays, const Results& ours,
                             Model judged, Isa isa, unsigned threads);

// Per-ray count of primitives that accept the ray, asking each primitive alone:
// `occluded_one(face, rays, out)` answers for a one-face mesh.
using OccludedOne = std::function<void(const scenes::Mesh&, const RayView&, std::span<std::uint8_t>)>;
std::vector<int> claims(const scenes::Mesh& m, const RayView& rays, unsigned threads, const OccludedOne& occluded_one);
// ... with a polyhit test as the per-primitive test.
std::vector<int> claims(const scenes::Mesh& m, const TestRef& t, const RayView& rays, Isa isa, unsigned threads);

// What the exact oracle says a test should return for one ray.
struct Truth {
  bool valid;
  bool hit;
  bool tie;    // the tie rule decides: boundary point, t at tnear/tfar, or equal t
  bool clear;  // margin and t gap >= 10^-4: far enough from every boundary for float tests to agree
  std::uint32_t prim;
  float t;
  double u, v;
  int winding;    // polygons: the closest hit's winding number
  int crossings;  // sheets of surface the line meets in range: per distinct t, 1 or the hits strictly inside
};

// On a surface of adjacent primitives, a ray needs one claim per point where its line
// meets the surface (one, unless the surface folds): fewer is a crack, more a double hit.
void count_claims(const Truth& truth, int claims, std::size_t& cracks, std::size_t& double_hits);

// The oracle over a whole case: the nonzero rule (triangles; winding tests), and for
// polygons also the even-odd rule (the crossing test).
// Also `perturbed`: the exact test's tie rule (exact::Ties::perturb) decides the boundary
// rays, so none is a tie (for polygons, by the nonzero rule, with u and v).
struct Oracle {
  std::vector<Truth> nonzero, even_odd, perturbed;
  const std::vector<Truth>& for_test(const TestRef& t) const {
    return t.exact ? perturbed : (t.even_odd_fill ? even_odd : nonzero);
  }
};
Oracle judge(const scenes::Mesh& m, const scenes::RaySet& rays, const AnySoup& soup, unsigned threads);

enum class Verdict { right, false_hit, false_miss, wrong_prim, tie };
Verdict classify(const Truth& truth, bool hit, std::uint32_t prim);
const char* to_string(Verdict v);

// The rule polyhit is held to (fuzz and sweeps): no wrong answer on a clear ray (margin
// and t gap >= 10^-4), where rounding cannot decide; and for the exact test, none on
// any ray.
bool counts_as_wrong(const TestRef& t, const Truth& truth, Verdict v);

// Wrong decisions against the oracle, and the t error of the right ones.
struct Tally {
  std::size_t rays = 0, false_hit = 0, false_miss = 0, wrong_prim = 0;
  std::vector<std::uint32_t> ulps;
  std::uint32_t uv_ulps_max = 0;  // of u and v against the oracle's (rounded to float), on right hits
  // Counts the verdict; returns it. u and v are compared when given.
  Verdict add(const Truth& truth, bool hit, std::uint32_t prim, float t, const float* u = nullptr,
              const float* v = nullptr);
  std::size_t wrong() const { return false_hit + false_miss + wrong_prim; }
  std::array<std::uint32_t, 3> ulp_quantiles() const;  // median, p99, max
};

// Reproducers for `polyhit fuzz --replay`: the ray, bit for bit, and the primitives that
// matter (the true one and the one the test claimed). Every ray a test gets wrong on a
// clear case is written; near-boundary ones (decided by rounding, and there by the
// thousand on edge workloads) only up to 100 per key.
struct Repro {
  explicit Repro(const std::string& path);  // "" writes nothing
  bool enabled() const { return out_.is_open(); }
  bool admit(const std::string& key, bool clear);
  void write(const std::string& prims, const std::string& test, const std::string& isa, const std::string& workload,
             const scenes::RaySet& rays, std::size_t i, const scenes::Mesh& m, const Truth& truth,
             std::uint32_t claimed, Verdict verdict);
  std::size_t written = 0, omitted = 0;

 private:
  std::ofstream out_;
  std::map<std::string, std::size_t> near_boundary_;
};

}  // namespace polyhit::fuzz
