// The exact tests' last step (kernels/src/exact_arith.hpp's round_to_float): num / den, a
// quotient of integers, to the nearest float, ties to even, as IEEE round-to-nearest
// defines it, over the whole float range: subnormals, zero's sign, and overflow to inf at
// 2^128 - 2^103. Judged by exact rational distances (GMP), not by another rounding.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>
#include <random>

#include "exact_arith.hpp"

using polyhit::exact_arith::round_to_float;

namespace {

mpq_class exactly(double x) { return mpq_class(x); }

// f is the correctly rounded num / den: no float is nearer, and a tie goes to the even one
// (for the overflow, inf counts as the float past max_float, at 2^128)
::testing::AssertionResult is_nearest(const mpz_class& num, const mpz_class& den, float f) {
  mpq_class x(num, den);
  x.canonicalize();
  if (std::isinf(f)) {
    const mpq_class edge = exactly(0x1p128 - 0x1p103);
    if ((f > 0 && x >= edge) || (f < 0 && x <= -edge)) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << "inf for " << x.get_d();
  }
  const mpq_class gap = abs(x - exactly(f));
  for (const float g : {std::nextafter(f, -std::numeric_limits<float>::infinity()),
                        std::nextafter(f, std::numeric_limits<float>::infinity())}) {
    const mpq_class other = std::isinf(g) ? abs(x - exactly(std::copysign(0x1p128, g))) : abs(x - exactly(g));
    const bool g_even = std::isinf(g) || (std::bit_cast<std::uint32_t>(g) & 1u) == 0;
    if (other < gap || (other == gap && g_even))
      return ::testing::AssertionFailure() << std::hexfloat << f << " for " << x.get_d() << ", but " << g << " is nearer";
  }
  if (f == 0 && sgn(num) != 0 && std::signbit(f) != (sgn(num) * sgn(den) < 0))
    return ::testing::AssertionFailure() << "zero of the wrong sign";
  if (f == 0 && sgn(num) == 0 && std::signbit(f)) return ::testing::AssertionFailure() << "-0 for an exact 0";
  return ::testing::AssertionSuccess();
}

mpz_class random_integer(std::mt19937_64& rng, int bits) {
  mpz_class x = 0;
  for (int b = 0; b < bits; b += 32) x = (x << 32) + static_cast<unsigned long>(rng() & 0xffffffffu);
  x >>= (bits + 31) / 32 * 32 - bits;
  return rng() & 1 ? mpz_class(-x) : x;
}

TEST(RoundToFloat, RandomQuotientsAreNearest) {
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 20000; ++trial) {
    const mpz_class num = random_integer(rng, 1 + int(rng() % 300)), den = random_integer(rng, 1 + int(rng() % 300));
    if (sgn(den) == 0) continue;
    ASSERT_TRUE(is_nearest(num, den, round_to_float(num, den))) << "trial " << trial;
  }
}

// num / den exactly halfway between two floats, everywhere in the range: ties to even
TEST(RoundToFloat, MidpointsGoToTheEvenFloat) {
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 5000; ++trial) {
    const float a = std::bit_cast<float>(static_cast<std::uint32_t>(rng() % 0x7f7fffffu));  // finite, >= 0
    const float b = std::nextafter(a, std::numeric_limits<float>::infinity());
    const mpq_class mid = (exactly(a) + exactly(b)) / 2;
    // the same value over a random common factor, so the fraction is not in lowest terms
    const mpz_class k = 1 + random_integer(rng, 40) * random_integer(rng, 40);
    for (const int s : {1, -1}) {
      const mpz_class num = s * mid.get_num() * k, den = mid.get_den() * k;
      const float f = round_to_float(num, den);
      const float even = (std::bit_cast<std::uint32_t>(a) & 1u) == 0 ? a : b;
      ASSERT_EQ(f, s * even) << std::hexfloat << a;
      ASSERT_TRUE(is_nearest(num, den, f));
    }
  }
}

TEST(RoundToFloat, ZeroSubnormalsAndOverflow) {
  const mpz_class one = 1, two150 = mpz_class(1) << 150;
  EXPECT_EQ(std::bit_cast<std::uint32_t>(round_to_float(0, 7)), 0u);  // +0 for an exact 0
  EXPECT_EQ(round_to_float(one, two150), 0.f);                     // 2^-150: the tie goes to even 0
  EXPECT_TRUE(std::signbit(round_to_float(-one, two150)));           // -2^-150 -> -0
  EXPECT_EQ(round_to_float(3, two150), 0x1p-148f);                 // 1.5 2^-149: tie, to even 2^-148
  EXPECT_EQ(round_to_float(one, mpz_class(1) << 149), 0x1p-149f);
  const mpz_class edge = (mpz_class(1) << 128) - (mpz_class(1) << 103);
  EXPECT_EQ(round_to_float(edge - 1, 1), std::numeric_limits<float>::max());
  EXPECT_EQ(round_to_float(edge, 1), std::numeric_limits<float>::infinity());  // the tie: to even inf
  EXPECT_EQ(round_to_float(-edge, 1), -std::numeric_limits<float>::infinity());
  EXPECT_EQ(round_to_float(mpz_class(1) << 900, 3), std::numeric_limits<float>::infinity());
  EXPECT_EQ(round_to_float(3, mpz_class(1) << 900), 0.f);
}

}  // namespace
