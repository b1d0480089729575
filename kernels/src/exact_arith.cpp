// The shared scalar arithmetic of the exact tests (exact_arith.hpp).
#include "exact_arith.hpp"

#include <limits>

namespace polyhit::exact_arith {

namespace {
// The sign of num / den - m for a finite double m, exactly: m = M 2^E with M a 53-bit
// integer, so it is the sign of num 2^-E - M den (or of num - M den 2^E) times den's, in
// integers; no fraction is formed, so none is reduced.
int compare_quotient(const mpz_class& num, const mpz_class& den, double m) {
  int e;
  const double f = std::frexp(m, &e);  // m = f 2^e, 1/2 <= |f| < 1
  const mpz_class M(std::ldexp(f, 53));
  const int E = e - 53;
  mpz_class lhs = num, rhs = M * den;
  if (E >= 0) rhs <<= E;
  else lhs <<= -E;
  return sign(mpz_class(lhs - rhs)) * sign(den);
}

// The point halfway from float f to its neighbour g: exact in double; past +-max_float it
// is the overflow threshold, 2^128 - 2^103 (at or beyond it, round-to-nearest gives inf).
double midpoint(float f, float g) {
  if (std::isinf(g)) return std::copysign(0x1p128 - 0x1p103, g);
  return (double(f) + double(g)) / 2;
}

}  // namespace

float round_to_float(const mpz_class& num, const mpz_class& den) {
  if (sign(num) == 0) return 0.f;
  // A guess within a few double ulps of num / den: the quotient of their leading 53 bits,
  // with the exponents apart (so no magnitude overflows the double). Its rounding to float
  // is the correct rounding or next to it; the midpoints to the neighbours, compared
  // exactly, settle which (ties to even).
  long en, ed;
  const double mn = mpz_get_d_2exp(&en, num.get_mpz_t()), md = mpz_get_d_2exp(&ed, den.get_mpz_t());
  const long shift = std::clamp(en - ed, -2000L, 2000L);  // beyond float's range either way
  float f = static_cast<float>(std::ldexp(mn / md, static_cast<int>(shift)));
  if (std::isinf(f)) f = std::copysign(std::numeric_limits<float>::max(), f);
  const auto odd = [](float x) { return (std::bit_cast<std::uint32_t>(x) & 1u) != 0; };
  for (int step = 0; step < 4 && std::isfinite(f); ++step) {
    const float up = next_float(f, true), down = next_float(f, false);
    const int above = compare_quotient(num, den, midpoint(f, up));
    if (above > 0 || (above == 0 && odd(f))) {
      f = up;
      continue;
    }
    const int below = compare_quotient(num, den, midpoint(f, down));
    if (below < 0 || (below == 0 && odd(f))) {
      f = down;
      continue;
    }
    break;
  }
  return f;
}

bool round_certified(double x, double err, float& out) {
  const float f = static_cast<float>(x);
  if (std::isinf(f)) return false;
  // (next to +-max_float is +-inf: that midpoint is past any finite x, as wanted)
  const double below = (double(f) + double(next_float(f, false))) / 2;
  const double above = (double(f) + double(next_float(f, true))) / 2;
  out = f;
  if (f == 0) {
    // zero's sign is the value's: certain only away from 0, and +0 for an exact 0
    if (err == 0 && x == 0) return out = 0.f, true;
    if (!(x - err > 0 || x + err < 0)) return false;
  }
  return x - err > below && x + err < above;
}

bool certified_quotient(double num, double num_err, const Divisor& den, float& out) {
  if (!den.ok) return false;
  const double q = num * den.inv;
  return round_certified(q, 2.01 * (num_err * std::fabs(den.inv) + std::fabs(q) * den.rel) + 3 * eps * std::fabs(q), out);
}

Depth depth_in_double(const Ray& r, double T, double T_err, double den, double den_err, int sd) {
  if (!(2 * den_err < std::fabs(den))) return {false, false, 0, 0};
  // T - tnear den and tfar den - T, each within the sum of its parts' bounds and its own
  // two roundings
  const double near = T - double(r.tnear) * den, far = double(r.tfar) * den - T;
  const double near_err =
      T_err + std::fabs(double(r.tnear)) * den_err + 3 * eps * (std::fabs(T) + std::fabs(double(r.tnear) * den));
  const double far_err =
      T_err + std::fabs(double(r.tfar)) * den_err + 3 * eps * (std::fabs(T) + std::fabs(double(r.tfar) * den));
  if (std::fabs(near) <= near_err || std::fabs(far) <= far_err) return {false, false, 0, 0};
  if (near * sd < 0 || far * sd < 0) return {true, false, 0, 0};
  // |T/den - t| <= (T_err + |t| den_err) / |den| / (1 - den_err/|den|), and den_err < |den|/2
  const double t = T / den;
  const double err = 2 * (T_err + std::fabs(t) * den_err) / std::fabs(den) + 2 * eps * std::fabs(t);
  const float tf = static_cast<float>(t);
  return {true, true, tf, static_cast<float>(err + std::fabs(double(tf) - t)) * (1 + 0x1p-20f) + 0x1p-149f};
}

Depth depth_exactly(const Ray& r, const mpz_class& T, const mpz_class& den) {
  // tnear <= T / den <= tfar, with den's sign folded in, and tnear, tfar as integers
  // times 2^-149 (every float is one)
  const int sd = sign(den);
  const auto scaled = [](float x) { return mpz_class(std::ldexp(double(x), 149)); };
  const mpz_class T149 = T << 149;
  const mpz_class lo = T149 - scaled(r.tnear) * den, hi = scaled(r.tfar) * den - T149;
  if (sd == 0 || sign(lo) * sd < 0 || sign(hi) * sd < 0) return {true, false, 0, 0};
  const float t = round_to_float(T, den);
  return {true, true, t, std::fabs(t) * 0x1p-22f + 0x1p-149f};
}

int compare_in_double(double Ta, double Ta_err, double dena, double dena_err, double Tb, double Tb_err, double denb,
                      double denb_err, bool& sure) {
  // T_a den_b - T_b den_a in double, within the sum of its parts' bounds (first order, and
  // their product terms) and its own three roundings
  const double x = Ta * denb - Tb * dena;
  const double err = Ta_err * std::fabs(denb) + std::fabs(Ta) * denb_err + Ta_err * denb_err +
                     Tb_err * std::fabs(dena) + std::fabs(Tb) * dena_err + Tb_err * dena_err +
                     3 * eps * (std::fabs(Ta * denb) + std::fabs(Tb * dena));
  sure = std::fabs(dena) > dena_err && std::fabs(denb) > denb_err && std::fabs(x) > err * (1 + 8 * eps);
  return sure ? sign(x) * sign(dena) * sign(denb) : 0;
}

}  // namespace polyhit::exact_arith
