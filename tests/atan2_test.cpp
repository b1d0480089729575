// simd/atan2.hpp's stated error bound holds in every octant, against std::atan2 in double
// on the same float inputs, including the octant boundaries and both signs of zero.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "polyhit/simd/atan2.hpp"

namespace polyhit::testing {
namespace {

using Arch = simd::scalar_arch;

double max_error_over_circle(int samples, float radius) {
  double worst = 0;
  for (int i = 0; i <= samples; ++i) {
    const double angle = -M_PI + 2 * M_PI * double(i) / samples;
    const float x = static_cast<float>(radius * std::cos(angle)), y = static_cast<float>(radius * std::sin(angle));
    const double exact = std::atan2(double(y), double(x));
    const double got = simd::atan2<Arch>(simd::lanes<Arch>::F(y), simd::lanes<Arch>::F(x));
    // the branch cut: +pi and -pi are the same angle
    double err = std::abs(got - exact);
    err = std::min(err, std::abs(err - 2 * M_PI));
    worst = std::max(worst, err);
  }
  return worst;
}

TEST(Atan2, ErrorStaysBelowTheStatedBoundInEveryOctant) {
  double worst = 0;
  for (float radius : {1e-30f, 1e-3f, 1.f, 3.f, 1e4f, 1e30f}) worst = std::max(worst, max_error_over_circle(1 << 20, radius));
  std::printf("worst atan2 error over all octants: %.3g rad\n", worst);
  EXPECT_LT(worst, simd::atan2_max_error);
  EXPECT_GT(worst, simd::atan2_max_error / 4);  // the bound is not loose by orders of magnitude
}

TEST(Atan2, AxesAndZerosAreExactOrNearly) {
  const auto at = [](float y, float x) {
    return double(simd::atan2<Arch>(simd::lanes<Arch>::F(y), simd::lanes<Arch>::F(x)));
  };
  EXPECT_EQ(at(0.f, 0.f), 0.0);
  EXPECT_EQ(at(0.f, 1.f), 0.0);
  EXPECT_NEAR(at(1.f, 0.f), M_PI / 2, simd::atan2_max_error);
  EXPECT_NEAR(at(-1.f, 0.f), -M_PI / 2, simd::atan2_max_error);
  EXPECT_NEAR(at(0.f, -1.f), M_PI, simd::atan2_max_error);
  EXPECT_NEAR(at(-0.f, -1.f), -M_PI, simd::atan2_max_error);
  EXPECT_NEAR(at(1.f, 1.f), M_PI / 4, simd::atan2_max_error);
}

}  // namespace
}  // namespace polyhit::testing
