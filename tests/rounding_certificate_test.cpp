// The SIMD rounding certificate of the exact test's refinement (certain_lanes in
// triangle/exact_refine.hpp) certifies a lane only where the scalar rule
// (exact_lane::round_certified) does, with the same float, and, for normal floats, every
// lane that the scalar rule does. Run for each SIMD ISA this CPU has.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>
#include <xsimd/xsimd.hpp>

#include "polyhit/polyhit.hpp"
#include "polyhit/triangle/exact_lane.hpp"

namespace polyhit::testing {

std::uint64_t rounding_certificate_sse4_2(const double* x, const double* err, std::size_t n);
std::uint64_t rounding_certificate_avx2(const double* x, const double* err, std::size_t n);
std::uint64_t rounding_certificate_avx512(const double* x, const double* err, std::size_t n);

namespace {

struct Case {
  double x, err;
};

// x at, next to and between the floats around f and their midpoints, with errors from 0 to
// past a float's half ulp; f of every kind (normal, the extremes, subnormal, zero), both signs.
std::vector<Case> cases() {
  constexpr float fmax = std::numeric_limits<float>::max(), fmin = std::numeric_limits<float>::min();
  std::vector<Case> out;
  for (float f : {1.f, 1.5f, 3.f, 0x1.4p-120f, 0x1.b3p100f, 0x1.fffffep-1f, fmax, fmin, 0x1p-149f, 0.f, 1e-30f, 7.f / 3}) {
    for (float s : {1.f, -1.f}) {
      const float g = s * f;
      const double up = (double(g) + double(std::nextafter(g, s * INFINITY))) / 2;
      const double down = (double(g) + double(std::nextafter(g, -s * INFINITY))) / 2;
      for (double base : {double(g), up, down}) {
        for (int k : {0, 1, -1, 2, -2, 3, -3, 1000, -1000}) {
          double x = base;
          for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
          const double ulp = std::fabs(std::nextafter(x, INFINITY) - x);
          for (double err : {0.0, ulp, 2 * ulp, 1000 * ulp, 0x1p-30 * std::fabs(x), 0x1p-25 * std::fabs(x),
                             double(INFINITY), double(NAN)})
            out.push_back({x, err});
        }
      }
    }
  }
  for (double x : {double(INFINITY), -double(INFINITY), double(NAN)}) out.push_back({x, 0.0});
  return out;
}

std::uint32_t bits(float x) { return std::bit_cast<std::uint32_t>(x); }

void check(std::uint64_t (*certificate)(const double*, const double*, std::size_t)) {
  const std::vector<Case> all = cases();
  std::size_t certified = 0, normal_uncertified = 0;
  for (std::size_t i = 0; i < all.size(); i += 64) {
    const std::size_t n = std::min<std::size_t>(64, all.size() - i);
    std::vector<double> x(n), err(n);
    for (std::size_t j = 0; j < n; ++j) x[j] = all[i + j].x, err[j] = all[i + j].err;
    const std::uint64_t sure = certificate(x.data(), err.data(), n);
    for (std::size_t j = 0; j < n; ++j) {
      float out = 0;
      const bool scalar = triangle::exact_lane::round_certified(x[j], err[j], out);
      const bool simd = (sure >> j & 1u) != 0;
      const std::string what = "x = " + std::to_string(x[j]) + " (" + std::to_string(std::bit_cast<std::uint64_t>(x[j])) +
                               "), err = " + std::to_string(err[j]);
      if (simd) {
        ++certified;
        EXPECT_TRUE(scalar) << what;
        EXPECT_EQ(bits(static_cast<float>(x[j])), bits(out)) << what;
      }
      // for normal floats with a small error the two rules are one
      const double ax = std::fabs(x[j]);
      if (ax >= 0x1p-120 && ax <= 0x1p120 && err[j] <= 0x1p-30 * ax) {
        EXPECT_EQ(simd, scalar) << what;
        normal_uncertified += !simd;
      }
    }
  }
  // both answers occur: the cases reach midpoints and clear gaps alike
  EXPECT_GT(certified, 100u);
  EXPECT_GT(normal_uncertified, 100u);
}

// Whether this CPU runs the ISA: the certificates are compiled here for every SIMD ISA,
// whatever the library's POLYHIT_ISAS left out (xsimd 8.1's conditions, as isa.cpp's).
bool has(Isa isa) {
  const auto a = xsimd::available_architectures();
  switch (isa) {
    case Isa::sse4_2: return a.sse4_2;
    case Isa::avx2: return a.fma3_avx2;
    case Isa::avx512: return a.avx512bw && a.avx512dq && a.avx512cd && a.avx512f;
    default: return true;
  }
}

TEST(RoundingCertificate, Sse42CertifiesWhatTheScalarRuleDoes) {
  if (!has(Isa::sse4_2)) GTEST_SKIP() << "no SSE4.2";
  check(rounding_certificate_sse4_2);
}
TEST(RoundingCertificate, Avx2CertifiesWhatTheScalarRuleDoes) {
  if (!has(Isa::avx2)) GTEST_SKIP() << "no AVX2";
  check(rounding_certificate_avx2);
}
TEST(RoundingCertificate, Avx512CertifiesWhatTheScalarRuleDoes) {
  if (!has(Isa::avx512)) GTEST_SKIP() << "no AVX-512";
  check(rounding_certificate_avx512);
}

}  // namespace
}  // namespace polyhit::testing
