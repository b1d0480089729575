// Traces one ray through one triangle with the installed library; exit 0 on the right hit.
#include <polyhit/polyhit.hpp>

#include <cstdio>
#include <string>

int main() {
  const polyhit::Vec3 v[] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const std::uint32_t idx[] = {0, 1, 2};
  const polyhit::TriangleSoup soup(v, idx);
  const float ox = 0.25f, oy = 0.5f, oz = 2, dx = 0, dy = 0, dz = -1, tn = 0, tf = 10;
  float t, u, w;
  std::uint32_t prim;
  polyhit::intersect(soup, {&ox, &oy, &oz, &dx, &dy, &dz, &tn, &tf, 1}, {&t, &u, &w, &prim, nullptr, 1});
  std::printf("prim %u t %g u %g v %g on %s\n", prim, t, u, w, std::string(polyhit::to_string(polyhit::best_isa())).c_str());
  if (std::string(polyhit::version) != POLYHIT_PACKAGE_VERSION) {
    std::printf("version.hpp says %s, the package %s\n", polyhit::version, POLYHIT_PACKAGE_VERSION);
    return 1;
  }
  return prim == 0 && t == 2.f && u == 0.25f && w == 0.5f ? 0 : 1;
}
