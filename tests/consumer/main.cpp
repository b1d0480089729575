// An outside project against the installed package: one ray through one triangle with the
// library, and the kernel body of moller_trumbore run here, on the scalar lanes, over
// many rays, bit for bit against the library's scalar ISA. Exit 0 when both hold.
#include <polyhit/polyhit.hpp>
#include <polyhit/triangle/moller_trumbore.hpp>

#include <bit>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

namespace {

// The fetch a kernel body reads a packed triangle through (polyhit/method.hpp).
struct Fetch {
  const float* fields;
  float operator()(int f) const { return fields[f]; }
  float slot(int, int) const { return 0; }
  int max_count() const { return 0; }
  bool live(int) const { return false; }
};

int identity_mismatches() {
  using M = polyhit::triangle::MollerTrumbore;
  using Arch = polyhit::simd::scalar_arch;
  const std::vector<polyhit::Vec3> v = {{0.1f, 0.2f, 0.3f}, {1.3f, -0.1f, 0.2f}, {0.2f, 1.1f, -0.4f}};
  const std::uint32_t idx[] = {0, 1, 2};
  const polyhit::TriangleSoup soup(v, idx);
  float packed[M::field_count];
  M::pack({v[0], v[1], v[2]}, packed);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u01(-1, 1);
  int mismatches = 0;
  for (int i = 0; i < 4000; ++i) {
    const float o[3] = {0.5f * u01(rng), 0.5f * u01(rng), 3 + u01(rng)}, d[3] = {0.3f * u01(rng), 0.3f * u01(rng), -1};
    const float tn = 0, tf = 100;
    float t, u, w;
    std::uint32_t prim;
    polyhit::TriangleOptions opt;
    opt.test = polyhit::TriangleTest::moller_trumbore, opt.isa = polyhit::Isa::scalar;
    polyhit::intersect(soup, {&o[0], &o[1], &o[2], &d[0], &d[1], &d[2], &tn, &tf, 1}, {&t, &u, &w, &prim, 1}, opt);
    polyhit::simd::RayLanes<Arch> ray{{o[0], o[1], o[2]}, {d[0], d[1], d[2]}, tn, tf};
    polyhit::simd::Candidate<Arch> c;
    const bool hit = M::test<false, Arch>(true, M::prepare<Arch>(ray, 0), Fetch{packed}, 0, c);
    const auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x); };
    if (hit != (prim == 0) || (hit && (bits(c.t) != bits(t) || bits(c.U / c.den) != bits(u) || bits(c.V / c.den) != bits(w))))
      ++mismatches;
  }
  return mismatches;
}

}  // namespace

int main() {
  const polyhit::Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::uint32_t idx[] = {0, 1, 2};
  const polyhit::TriangleSoup soup(v, idx);
  const float ox = 0.25f, oy = 0.5f, oz = 2, dx = 0, dy = 0, dz = -1, tn = 0, tf = 10;
  float t, u, w;
  std::uint32_t prim;
  polyhit::intersect(soup, {&ox, &oy, &oz, &dx, &dy, &dz, &tn, &tf, 1}, {&t, &u, &w, &prim, 1});
  std::printf("prim %u t %g u %g v %g on %s\n", prim, t, u, w, std::string(polyhit::to_string(polyhit::best_isa())).c_str());
  if (std::string(polyhit::version) != POLYHIT_PACKAGE_VERSION) {
    std::printf("version.hpp says %s, the package %s\n", polyhit::version, POLYHIT_PACKAGE_VERSION);
    return 1;
  }
  const int mismatches = identity_mismatches();
  std::printf("kernel body here vs the library: %d of 4000 rays differ\n", mismatches);
  return prim == 0 && t == 2.f && u == 0.25f && w == 0.5f && mismatches == 0 ? 0 : 1;
}
