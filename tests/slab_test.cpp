// simd/slab.hpp: the widening the scene models' box tests trust. Each widened end is the
// float a select on t's sign gives, the widening is monotone (so the box tests may widen
// once, after the maximum of the entries and the minimum of the exits), and a crossing
// computed as (plane - o) * (1 / d) and widened brackets the exact one.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "polyhit/simd/slab.hpp"

namespace polyhit::testing {
namespace {

using Arch = simd::scalar_arch;

// Floats of every magnitude and both signs, with the special values.
std::vector<float> sample_floats() {
  std::vector<float> out = {0.f, -0.f, 1.f, -1.f, std::numeric_limits<float>::denorm_min(),
                            -std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                            std::numeric_limits<float>::max(), -std::numeric_limits<float>::max(), simd::inf,
                            -simd::inf};
  std::mt19937 rng(7);
  for (int i = 0; i < 200000; ++i) {
    const float f = std::bit_cast<float>(static_cast<std::uint32_t>(rng()));
    if (!std::isnan(f)) out.push_back(f);
  }
  return out;
}

bool same_bits(float a, float b) { return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b); }

TEST(Slab, EachWidenedEndIsTheProductTheSignOfTSelects) {
  for (const float t : sample_floats()) {
    const float down = t > 0.f ? t * (1.f - 0x1p-20f) : t * (1.f + 0x1p-20f);
    const float up = t > 0.f ? t * (1.f + 0x1p-20f) : t * (1.f - 0x1p-20f);
    ASSERT_TRUE(same_bits(simd::widened_enter<Arch>(t), down)) << t;
    ASSERT_TRUE(same_bits(simd::widened_leave<Arch>(t), up)) << t;
  }
}

TEST(Slab, WideningIsMonotoneSoItMayFollowTheMaximum) {
  std::vector<float> v = sample_floats();
  std::sort(v.begin(), v.end());
  for (std::size_t i = 1; i < v.size(); ++i) {
    ASSERT_LE(simd::widened_enter<Arch>(v[i - 1]), simd::widened_enter<Arch>(v[i])) << v[i - 1] << " " << v[i];
    ASSERT_LE(simd::widened_leave<Arch>(v[i - 1]), simd::widened_leave<Arch>(v[i])) << v[i - 1] << " " << v[i];
  }
  // the box tests' form (joined_span): the widened largest of three entries is the
  // largest of the widened entries, and likewise for the exits
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::size_t> pick(0, v.size() - 1);
  for (int i = 0; i < 100000; ++i) {
    const float t[3] = {v[pick(rng)], v[pick(rng)], v[pick(rng)]};
    const auto span = simd::joined_span<Arch>(t, t, -simd::inf, simd::inf);
    float enter = -simd::inf, leave = simd::inf;
    for (const float x : t)
      enter = simd::max(simd::widened_enter<Arch>(x), enter), leave = simd::min(simd::widened_leave<Arch>(x), leave);
    ASSERT_EQ(span.enter, enter) << t[0] << " " << t[1] << " " << t[2];
    ASSERT_EQ(span.leave, leave) << t[0] << " " << t[1] << " " << t[2];
  }
}

TEST(Slab, WidenedCrossingsBracketTheExactOnes) {
  // planes and origins of one scale, directions of any: t = (plane - o) * fl(1 / d) is two
  // roundings and a reciprocal's away from (plane - o) / d; the widening must hold it
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coord(-1000.f, 1000.f), mantissa(0.5f, 1.f);
  std::uniform_int_distribution<int> exponent(-60, 60), sign(0, 1);
  int unwidened_misses = 0;
  for (int i = 0; i < 1000000; ++i) {
    const float lo = coord(rng), hi = lo + std::fabs(coord(rng)), o = coord(rng);
    const float d = std::ldexp(mantissa(rng), exponent(rng)) * (sign(rng) ? -1.f : 1.f);
    const float inv = 1.f / d;
    const float t0 = (lo - o) * inv, t1 = (hi - o) * inv;
    const auto [enter, leave] = simd::widened_slab<Arch>(t0, t1);
    // exact enough in double: the differences of floats are exact, the quotient within 2^-53
    const double e0 = (double(lo) - double(o)) / double(d), e1 = (double(hi) - double(o)) / double(d);
    const double near = std::min(e0, e1), far = std::max(e0, e1);
    ASSERT_LE(double(enter), near) << lo << " " << hi << " " << o << " " << d;
    ASSERT_GE(double(leave), far) << lo << " " << hi << " " << o << " " << d;
    unwidened_misses += double(std::min(t0, t1)) > near || double(std::max(t0, t1)) < far;
  }
  // without the widening the rounded crossings would miss the exact interval often
  EXPECT_GT(unwidened_misses, 10000);
}

}  // namespace
}  // namespace polyhit::testing
