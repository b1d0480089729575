// wide_int.hpp (internal): a signed 256-bit integer for the exact tests' integer frame
// (exact_arith.hpp's Fixed), where GMP would allocate for every intermediate value.
//
// Two's complement in four 64-bit limbs; +, - and * are exact modulo 2^256, so they are
// exact whenever the true result lies in (-2^255, 2^255). The caller guarantees that by a
// range check on the inputs (fits_wide), and nothing here detects overflow.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <gmpxx.h>

namespace polyhit::exact_arith {

class Wide {
 public:
  Wide() = default;
  // x an integer with |x| < 2^255 (a float scaled by Fixed is one)
  explicit Wide(double x) {
    if (x == 0) return;
    int e;
    const double m = std::frexp(std::fabs(x), &e);  // |x| = m 2^e, 1/2 <= m < 1
    const std::uint64_t mant = static_cast<std::uint64_t>(std::ldexp(m, 53));  // |x| = mant 2^(e-53)
    const int s = e - 53;
    if (s < 0) {
      limb_[0] = mant >> -s;  // exact: x is an integer
    } else {
      const int q = s / 64, r = s % 64;
      limb_[q] = mant << r;
      if (r && q + 1 < 4) limb_[q + 1] = mant >> (64 - r);
    }
    if (x < 0) *this = -*this;
  }

  friend Wide operator+(const Wide& a, const Wide& b) {
    Wide out;
    unsigned carry = 0;
    for (int i = 0; i < 4; ++i) {
      const std::uint64_t s = a.limb_[i] + b.limb_[i];
      const unsigned c1 = s < a.limb_[i];
      out.limb_[i] = s + carry;
      carry = c1 | (out.limb_[i] < s);
    }
    return out;
  }
  Wide operator-() const {
    Wide out;
    unsigned carry = 1;  // ~x + 1
    for (int i = 0; i < 4; ++i) {
      out.limb_[i] = ~limb_[i] + carry;
      carry = carry && out.limb_[i] == 0;
    }
    return out;
  }
  friend Wide operator-(const Wide& a, const Wide& b) { return a + -b; }
  // the low 256 bits of the product, which are the product's when it fits (two's
  // complement multiplication modulo 2^256 does not depend on the signs)
  friend Wide operator*(const Wide& a, const Wide& b) {
    Wide out;
    for (int i = 0; i < 4; ++i) {
      unsigned __int128 carry = 0;
      for (int j = 0; i + j < 4; ++j) {
        const unsigned __int128 p = static_cast<unsigned __int128>(a.limb_[i]) * b.limb_[j] + out.limb_[i + j] + carry;
        out.limb_[i + j] = static_cast<std::uint64_t>(p);
        carry = p >> 64;
      }
    }
    return out;
  }

  int sign() const {
    if (limb_[3] >> 63) return -1;
    return (limb_[0] | limb_[1] | limb_[2] | limb_[3]) != 0;
  }

  mpz_class to_mpz() const {
    const Wide m = sign() < 0 ? -*this : *this;
    mpz_class out;
    mpz_import(out.get_mpz_t(), 4, -1, sizeof(std::uint64_t), 0, 0, m.limb_);  // least significant limb first
    return sign() < 0 ? mpz_class(-out) : out;
  }

 private:
  std::uint64_t limb_[4] = {0, 0, 0, 0};
};

inline int sign(const Wide& x) { return x.sign(); }

}  // namespace polyhit::exact_arith
