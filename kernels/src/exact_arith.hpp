// exact_arith.hpp (internal): what the scalar halves of the exact tests share
// (exact_triangle.cpp, exact_polygon.cpp): the fallback counters, Shewchuk's determinant
// bound, the integer frame GMP works in, correct rounding to float, and the depth test
// tnear <= T / den <= tfar in double and exactly.
#pragma once

#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <gmpxx.h>
#include <initializer_list>
#include <span>

#include "polyhit/triangle/exact_lane.hpp"
#include "wide_int.hpp"

namespace polyhit::exact_arith {

using triangle::exact_lane::Ray;

// relaxed: counts, read after the queries that made them (triangle/exact_lane.hpp)
struct Counters {
  std::atomic<std::uint64_t> decide{0}, decide_gmp{0}, order{0}, order_gmp{0}, refine_gmp{0};
};
inline Counters counters;
inline void count(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

inline constexpr double eps = 0x1p-53;                     // half an ulp of 1 in double
inline constexpr double det_bound = (7 + 56 * eps) * eps;  // Shewchuk (1997), orient3d's first bound

template <class R>
int sign(const R& x) {
  return (x > 0) - (x < 0);
}

// det[x; y; z], expanded along x: the shape of Shewchuk's orient3d, whose bound
// det_bound * permanent covers rows that are rounded differences of doubles.
template <class R>
R det3(const R (&x)[3], const R (&y)[3], const R (&z)[3]) {
  return x[0] * (y[1] * z[2] - y[2] * z[1]) + x[1] * (y[2] * z[0] - y[0] * z[2]) + x[2] * (y[0] * z[1] - y[1] * z[0]);
}
inline double permanent3(const double (&x)[3], const double (&y)[3], const double (&z)[3]) {
  using std::fabs;
  return fabs(x[0]) * (fabs(y[1] * z[2]) + fabs(y[2] * z[1])) + fabs(x[1]) * (fabs(y[2] * z[0]) + fabs(y[0] * z[2])) +
         fabs(x[2]) * (fabs(y[0] * z[1]) + fabs(y[1] * z[0]));
}

// The exact frame is in integers: every input times 2^shift, one shift that makes them
// all integers (the smallest exponent of their last bits), so the arithmetic is exact in
// 256-bit integers where their range allows, and GMP works on a few limbs otherwise; no
// fraction is ever reduced. A product of j inputs is then scaled by 2^(j shift), which
// cancels in quotients of equal degree and leaves every sign alone.
struct Fixed {
  int shift = 0;
  int width = 0;  // every input is below 2^width once scaled
  Fixed(const Ray& r, std::initializer_list<std::span<const float>> inputs) {
    int low = 1 << 30, high = -(1 << 30);
    const auto see = [&](float x) {
      int e;
      // x = m 2^(e-24), m an integer, and |x| < 2^e
      if (x != 0) std::frexp(x, &e), low = std::min(low, e - 24), high = std::max(high, e);
    };
    for (int k = 0; k < 3; ++k) see(r.o[k]), see(r.d[k]);
    for (const auto& in : inputs)
      for (const float x : in) see(x);
    shift = low == (1 << 30) ? 0 : -low;
    width = low == (1 << 30) ? 0 : high + shift;
  }
  // exact: |x| 2^shift < 2^128 2^150 fits a double, and is an integer
  mpz_class operator()(float x) const { return mpz_class(std::ldexp(double(x), shift)); }

  // Whether the triangle frame's values fit Wide (wide_int.hpp): its rows (differences of
  // inputs) are below 2^(width+1), so a 3x3 determinant of them is below 6 2^(3 width + 3)
  // < 2^(3 width + 6), and the tie rule's 2x2 minors far less; 3 width + 6 <= 255.
  bool fits_wide() const { return width <= 83; }
  struct ToWide {
    int shift;
    Wide operator()(float x) const { return Wide(std::ldexp(double(x), shift)); }
  };
  ToWide wide() const { return {shift}; }
};

inline const mpz_class& to_mpz(const mpz_class& x) { return x; }
inline mpz_class to_mpz(const Wide& x) { return x.to_mpz(); }

inline const auto to_double = [](float x) { return double(x); };

// The float next to a finite f, up or down (std::nextafter without the library call: this
// runs once per ray).
inline float next_float(float f, bool up) {
  if (f == 0) return up ? 0x1p-149f : -0x1p-149f;
  const std::uint32_t b = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>((f > 0) == up ? b + 1 : b - 1);  // the magnitude grows or shrinks
}

// num / den rounded to the nearest float, ties to even, overflowing to inf at 2^128 - 2^103
// as IEEE's round-to-nearest does. A double guess, then exact comparisons in integers
// with the midpoints to its neighbours (no fraction, so no gcd).
float round_to_float(const mpz_class& num, const mpz_class& den);

// x~ rounded to float, when that is certainly x's correct rounding: x lies within
// |x~ - x| <= err, and that interval holds no midpoint between two floats (nor the float
// range's end). Midpoints of floats are exact in double. A zero is +0 for an exact 0 and
// has the value's sign otherwise (as the exact rounding gives), so its sign must be certain.
bool round_certified(double x, double err, float& out);

// A denominator den~ within den_err of the exact one, as the quotients below divide by it:
// one reciprocal for all of them. `ok` when 2 den_err < |den~|.
struct Divisor {
  double inv, rel;  // 1 / den~ (rounded), den_err / |den~|
  bool ok;
  Divisor(double den, double den_err)
      : inv(1 / den), rel(den_err * std::fabs(1 / den)), ok(2 * den_err < std::fabs(den)) {}
};

// The correctly rounded num / den where the double quotient num~ * inv (num~ within
// num_err) certifies it (see round_certified), else false. |num~/den~ - exact| is at most
// 2 (num_err + |q| den_err) / |den~| when den_err < |den~| / 2, and the product by the
// rounded reciprocal adds 2 eps |q|; 2.01 and 3 eps cover the rest.
bool certified_quotient(double num, double num_err, const Divisor& den, float& out);

// The depth test, for a line that meets the primitive, with t = T / den and den's sign sd
// known: in double, from T~ and den~ within T_err and den_err (undecided: `sure` false), and
// exactly. A hit gets a float t within t_err of the exact t.
struct Depth {
  bool sure, hit;
  float t, t_err;
};
Depth depth_in_double(const Ray& r, double T, double T_err, double den, double den_err, int sd);
Depth depth_exactly(const Ray& r, const mpz_class& T, const mpz_class& den);

// The sign of T_a / den_a - T_b / den_b, from double values within their bounds, when the
// bounds decide it (else 0 and `sure` false).
int compare_in_double(double Ta, double Ta_err, double dena, double dena_err, double Tb, double Tb_err, double denb,
                      double denb_err, bool& sure);

}  // namespace polyhit::exact_arith
