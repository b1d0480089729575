// The exact tests' 256-bit integers (kernels/src/wide_int.hpp), against GMP: construction
// from integer-valued doubles, +, -, * and the sign, wherever the true value lies in
// (-2^255, 2^255), which is all the exact frame asks of them (exact_arith.hpp's fits_wide).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <type_traits>

#include "wide_int.hpp"

using polyhit::exact_arith::Wide;

namespace {

mpz_class exact(double x) { return mpz_class(x); }

// a random integer-valued double below 2^bits: 24 random bits (a float's mantissa) at a
// random place, as the frame's inputs are
double random_integer(std::mt19937_64& rng, int bits) {
  std::uniform_int_distribution<std::uint32_t> mant(0, (1u << 24) - 1);
  std::uniform_int_distribution<int> place(0, std::max(0, bits - 24));
  const double x = std::ldexp(double(mant(rng)), place(rng));
  return rng() & 1 ? -x : x;
}

TEST(WideInt, IsExactFromIntegerDoubles) {
  for (const double x : {0.0, 1.0, -1.0, 0x1p52, 0x1p53 - 1, -0x1p53, 0x1p63, 0x1p64, -0x1p64, 0x1p127, 0x1p128,
                         -0x1p191, 0x1p200, 0x1.fffffep250, -0x1.fffffffffffffp254, 12345678.0, -0x1.0000000000001p70})
    EXPECT_EQ(Wide(x).to_mpz(), exact(x)) << std::hexfloat << x;
}

TEST(WideInt, SignIsTheValues) {
  EXPECT_EQ(Wide(0.0).sign(), 0);
  EXPECT_EQ(Wide(3.0).sign(), 1);
  EXPECT_EQ(Wide(-3.0).sign(), -1);
  EXPECT_EQ((Wide(0x1p200) - Wide(0x1p200)).sign(), 0);
  EXPECT_EQ((Wide(-0x1p254) * Wide(1.0)).sign(), -1);
  EXPECT_EQ((Wide(0x1p127) * Wide(0x1p127)).sign(), 1);  // 2^254, in range
  EXPECT_EQ((Wide(-0x1p127) * Wide(0x1p127)).sign(), -1);
}

// The frame's own shapes: differences, 2x2 minors and 3x3 determinants of inputs below
// 2^83 (the widest fits_wide allows), with carries across every limb.
TEST(WideInt, DeterminantsOfFrameSizedInputsAreExact) {
  std::mt19937_64 rng(7);
  for (int bits : {1, 24, 40, 64, 65, 83}) {
    for (int trial = 0; trial < 2000; ++trial) {
      double in[3][3], o[3];
      for (auto& row : in)
        for (double& x : row) x = random_integer(rng, bits);
      for (double& x : o) x = random_integer(rng, bits);
      Wide w[3][3];
      mpz_class g[3][3];
      for (int i = 0; i < 3; ++i)
        for (int k = 0; k < 3; ++k) w[i][k] = Wide(in[i][k]) - Wide(o[k]), g[i][k] = exact(in[i][k]) - exact(o[k]);
      // (returning the number type: gmpxx's expression templates would dangle)
      const auto det = [](const auto& m) -> std::decay_t<decltype(m[0][0])> {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) + m[0][1] * (m[1][2] * m[2][0] - m[1][0] * m[2][2]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
      };
      const Wide dw = det(w);
      const mpz_class dg = det(g);
      ASSERT_EQ(dw.to_mpz(), dg) << "bits " << bits << " trial " << trial;
      ASSERT_EQ(dw.sign(), sgn(dg));
      const Wide minor = w[0][0] * w[1][1] - w[0][1] * w[1][0];
      ASSERT_EQ(minor.to_mpz(), mpz_class(g[0][0] * g[1][1] - g[0][1] * g[1][0]));
    }
  }
}

// A determinant that is exactly zero though its terms are near 2^255: the sign must be 0.
TEST(WideInt, CancellationToZeroIsExact) {
  const double a = 0x1.fffffep82, b = -0x1.abcdep81, c = 0x1p82;
  const Wide x = Wide(a) * Wide(b) * Wide(c), y = Wide(c) * Wide(a) * Wide(b);
  EXPECT_EQ((x - y).sign(), 0);
  EXPECT_EQ(x.to_mpz(), exact(a) * exact(b) * exact(c));
}

}  // namespace
