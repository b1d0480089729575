// The scalar half of TriangleTest::exact (polyhit/triangle/exact_lane.hpp): a double filter,
// then GMP rationals. Every formula is written once over the number type R, so that the
// filter and the exact fallback evaluate the same polynomials.
#include "polyhit/triangle/exact_lane.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <algorithm>
#include <atomic>
#include <gmpxx.h>
#include <limits>

namespace polyhit::triangle::exact_lane {

namespace {

// relaxed: counts, read after the queries that made them
struct Counters {
  std::atomic<std::uint64_t> decide{0}, decide_gmp{0}, order{0}, order_gmp{0}, refine_gmp{0};
};
Counters counters;
void count(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

constexpr double eps = 0x1p-53;              // half an ulp of 1 in double
constexpr double det_bound = (7 + 56 * eps) * eps;  // Shewchuk (1997), orient3d's first bound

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
double permanent3(const double (&x)[3], const double (&y)[3], const double (&z)[3]) {
  using std::fabs;
  return fabs(x[0]) * (fabs(y[1] * z[2]) + fabs(y[2] * z[1])) + fabs(x[1]) * (fabs(y[2] * z[0]) + fabs(y[0] * z[2])) +
         fabs(x[2]) * (fabs(y[0] * z[1]) + fabs(y[1] * z[0]));
}

// The ray and the triangle relative to the ray's origin: A_i = v_i - o, the edges
// e1 = v1 - v0, e2 = v2 - v0, and from them
//   s[0] = det(A0, A1, d), s[1] = det(A1, A2, d), s[2] = det(A2, A0, d)   (edge signs)
//   T = det(e1, e2, A0) = N.(v0 - o),  den = det(e1, e2, d) = N.d = s[0] + s[1] + s[2]
// with N = e1 x e2, so t = T / den, u = s[2] / den, v = s[0] / den. T and den are not
// taken from the s: in double, their sum would carry the s's cancellation.
// The exact frame is in integers: every input times 2^shift, one shift that makes them
// all integers (the smallest exponent of their last bits), so GMP works on a few limbs and
// never reduces fractions. Every quantity is then scaled by 2^(3 shift), which cancels in
// t, u, v and leaves every sign alone.
struct Fixed {
  int shift;
  Fixed(const Ray& r, const float* v, int n) : shift(0) {
    int low = 1 << 30;
    const auto see = [&](float x) {
      int e;
      if (x != 0) std::frexp(x, &e), low = std::min(low, e - 24);  // x = m 2^(e-24), m an integer
    };
    for (int k = 0; k < 3; ++k) see(r.o[k]), see(r.d[k]);
    for (int i = 0; i < n; ++i) see(v[i]);
    shift = low == (1 << 30) ? 0 : -low;
  }
  // exact: |x| 2^shift < 2^128 2^150 fits a double, and is an integer
  mpz_class operator()(float x) const { return mpz_class(std::ldexp(double(x), shift)); }
};

template <class R>
struct Frame {
  R a[3][3], d[3], e1[3], e2[3], s[3], T, den;
  template <class Convert>
  Frame(const Ray& r, const float* v, Convert&& to) {
    for (int k = 0; k < 3; ++k) {
      d[k] = to(r.d[k]);
      for (int i = 0; i < 3; ++i) a[i][k] = to(v[3 * i + k]) - to(r.o[k]);
      e1[k] = to(v[3 + k]) - to(v[k]), e2[k] = to(v[6 + k]) - to(v[k]);
    }
    s[0] = det3(a[0], a[1], d), s[1] = det3(a[1], a[2], d), s[2] = det3(a[2], a[0], d);
    T = det3(e1, e2, a[0]);
    den = det3(e1, e2, d);
  }
};

const auto to_double = [](float x) { return double(x); };

// The double frame's error bounds: |s[e] - exact| <= s_err[e], and so on. Every one is a
// determinant of rounded differences (or of d, exact), so Shewchuk's bound applies.
struct Bounds {
  double s_err[3], T_err, den_err;
  explicit Bounds(const Frame<double>& f) {
    s_err[0] = det_bound * permanent3(f.a[0], f.a[1], f.d);
    s_err[1] = det_bound * permanent3(f.a[1], f.a[2], f.d);
    s_err[2] = det_bound * permanent3(f.a[2], f.a[0], f.d);
    T_err = det_bound * permanent3(f.e1, f.e2, f.a[0]);
    den_err = det_bound * permanent3(f.e1, f.e2, f.d);
  }
};

// The tie rule (triangle/exact.hpp): the edge a -> b's sign for the ray's origin moved to
// o + eps1 w1 + eps2 w2 (0 < eps2 << eps1 -> 0), w1 and w2 the unit vectors of axes k+1 and
// k+2 (mod 3), k the first axis of largest |d_k|. With e = b - a that sign is the first
// nonzero of  det(a - o, b - o, d),  -(e x d)[k+1],  -(e x d)[k+2].
int perturbed_sign(const Frame<mpz_class>& f, int edge, int k) {
  if (const int s = sign(f.s[edge])) return s;
  const int i = edge, j = (edge + 1) % 3;
  mpz_class e[3];
  for (int c = 0; c < 3; ++c) e[c] = f.a[j][c] - f.a[i][c];  // (b - o) - (a - o) = b - a
  for (const int c : {(k + 1) % 3, (k + 2) % 3}) {
    const mpz_class cross = e[(c + 1) % 3] * f.d[(c + 2) % 3] - e[(c + 2) % 3] * f.d[(c + 1) % 3];
    if (const int s = sign(cross)) return -s;
  }
  return 0;  // e parallel to d: the plane is parallel to d, which is a miss anyway
}

int dominant_axis(const Ray& r) {
  int k = 0;
  for (int c = 1; c < 3; ++c)
    if (std::fabs(r.d[c]) > std::fabs(r.d[k])) k = c;
  return k;
}

// The float next to a finite f, up or down (std::nextafter without the library call: this
// runs once per ray).
float next_float(float f, bool up) {
  if (f == 0) return up ? 0x1p-149f : -0x1p-149f;
  const std::uint32_t b = std::bit_cast<std::uint32_t>(f);
  return std::bit_cast<float>((f > 0) == up ? b + 1 : b - 1);  // the magnitude grows or shrinks
}

// x rounded to the nearest float, ties to even. mpq_get_d truncates to a double, and its
// rounding to float is one of the two floats around x; the nearest of it and its
// neighbours, compared exactly, is the correct rounding.
float round_to_float(const mpz_class& num, const mpz_class& den) {
  mpq_class x(num, den);
  x.canonicalize();
  const float f = static_cast<float>(x.get_d());
  float best = f;
  mpq_class best_gap = abs(x - mpq_class(f));
  for (const float g : {next_float(f, false), next_float(f, true)}) {
    if (std::isinf(g)) continue;
    const mpq_class gap = abs(x - mpq_class(g));
    const int c = cmp(gap, best_gap);
    if (c < 0 || (c == 0 && (std::bit_cast<std::uint32_t>(g) & 1u) == 0)) best = g, best_gap = gap;
  }
  return best;
}

// x~ rounded to float, when that is certainly x's correct rounding: x lies within
// |x~ - x| <= err, and that interval holds no midpoint between two floats (nor the float
// range's end). Midpoints of floats are exact in double.
bool round_certified(double x, double err, float& out) {
  const float f = static_cast<float>(x);
  if (std::isinf(f)) return false;
  // (next to +-max_float is +-inf: that midpoint is past any finite x, as wanted)
  const double below = (double(f) + double(next_float(f, false))) / 2;
  const double above = (double(f) + double(next_float(f, true))) / 2;
  out = f;
  return x - err > below && x + err < above;
}

Decision decide_exactly(const Ray& r, const float* v, bool cull) {
  count(counters.decide_gmp);
  const Frame<mpz_class> f(r, v, Fixed(r, v, 9));
  const int k = dominant_axis(r);
  const int s0 = perturbed_sign(f, 0, k);
  if (s0 == 0 || perturbed_sign(f, 1, k) != s0 || perturbed_sign(f, 2, k) != s0) return {false, 0, 0};
  // equal perturbed signs make den nonzero with that sign (the perturbation terms of the
  // three edges cancel in the sum, so den is a sum of three same-sign values)
  if (cull && s0 > 0) return {false, 0, 0};  // d.N > 0: a back face
  // tnear <= T / den <= tfar, with den's sign folded in
  // with tnear, tfar as integers times 2^-149 (every float is one)
  const auto scaled = [](float x) { return mpz_class(std::ldexp(double(x), 149)); };
  const mpz_class T = f.T << 149;
  const mpz_class lo = T - scaled(r.tnear) * f.den, hi = scaled(r.tfar) * f.den - T;
  if (sign(lo) * s0 < 0 || sign(hi) * s0 < 0) return {false, 0, 0};
  const float t = round_to_float(f.T, f.den);
  return {true, t, std::fabs(t) * 0x1p-22f + 0x1p-149f};
}

}  // namespace

void depth_terms(const float* v, float* out) {
  double e1[3], e2[3];
  for (int k = 0; k < 3; ++k) e1[k] = double(v[3 + k]) - v[k], e2[k] = double(v[6 + k]) - v[k];
  double n1 = 0, err = 0;  // |N~|_1 and the sum over i of the bounds on |N~_i - N_i|
  for (int i = 0; i < 3; ++i) {
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    const double n = e1[j] * e2[k] - e1[k] * e2[j];
    out[i] = static_cast<float>(n);
    // the differences, the products and the subtraction: four roundings in double, then
    // the rounding to float
    err += 5 * eps * (std::fabs(e1[j] * e2[k]) + std::fabs(e1[k] * e2[j])) + std::fabs(double(out[i]) - n);
    n1 += std::fabs(double(out[i]));
  }
  // rounded up to float (the 2^-20 covers the roundings of these sums and of the casts)
  out[3] = static_cast<float>((err + 0x1p-22 * n1) * (1 + 0x1p-20));
  out[4] = static_cast<float>((err + 0x1p-21 * n1) * (1 + 0x1p-20));
}

Fallbacks fallbacks() {
  const auto get = [](const std::atomic<std::uint64_t>& c) { return c.load(std::memory_order_relaxed); };
  return {get(counters.decide), get(counters.decide_gmp), get(counters.order), get(counters.order_gmp),
          get(counters.refine_gmp)};
}

void reset_fallbacks() {
  for (auto* c : {&counters.decide, &counters.decide_gmp, &counters.order, &counters.order_gmp, &counters.refine_gmp})
    c->store(0, std::memory_order_relaxed);
}

Decision decide(const Ray& r, const float* v, bool cull) {
  count(counters.decide);
  const Frame<double> f(r, v, to_double);
  const Bounds b(f);
  int pos = 0, neg = 0;
  for (int e = 0; e < 3; ++e) pos += f.s[e] > b.s_err[e], neg += f.s[e] < -b.s_err[e];
  // two certain signs that differ, or (culling) one certain positive: a miss whatever the rest
  if ((pos && neg) || (cull && pos)) return {false, 0, 0};
  if (pos + neg < 3 || 2 * b.den_err >= std::fabs(f.den)) return decide_exactly(r, v, cull);
  const double sd = pos ? 1.0 : -1.0;
  // T - tnear den and tfar den - T, each within the sum of its parts' bounds and its own
  // two roundings
  const double near = f.T - double(r.tnear) * f.den, far = double(r.tfar) * f.den - f.T;
  const double near_err = b.T_err + std::fabs(double(r.tnear)) * b.den_err + 3 * eps * (std::fabs(f.T) + std::fabs(double(r.tnear) * f.den));
  const double far_err = b.T_err + std::fabs(double(r.tfar)) * b.den_err + 3 * eps * (std::fabs(f.T) + std::fabs(double(r.tfar) * f.den));
  if (std::fabs(near) <= near_err || std::fabs(far) <= far_err) return decide_exactly(r, v, cull);
  if (near * sd < 0 || far * sd < 0) return {false, 0, 0};
  // |T/den - t| <= (T_err + |t| den_err) / |den| / (1 - den_err/|den|), and den_err < |den|/2
  const double t = f.T / f.den;
  const double err = 2 * (b.T_err + std::fabs(t) * b.den_err) / std::fabs(f.den) + 2 * eps * std::fabs(t);
  const float tf = static_cast<float>(t);
  return {true, tf, static_cast<float>(err + std::fabs(double(tf) - t)) * (1 + 0x1p-20f) + 0x1p-149f};
}

int compare_t(const Ray& r, const float* va, const float* vb) {
  count(counters.order);
  // T_a den_b - T_b den_a in double, within the sum of its parts' bounds (first order, and
  // their product terms) and its own three roundings
  const Frame<double> a(r, va, to_double), b(r, vb, to_double);
  const Bounds ea(a), eb(b);
  const double x = a.T * b.den - b.T * a.den;
  const double err = ea.T_err * std::fabs(b.den) + std::fabs(a.T) * eb.den_err + ea.T_err * eb.den_err +
                     eb.T_err * std::fabs(a.den) + std::fabs(b.T) * ea.den_err + eb.T_err * ea.den_err +
                     3 * eps * (std::fabs(a.T * b.den) + std::fabs(b.T * a.den));
  const bool signs_known = std::fabs(a.den) > ea.den_err && std::fabs(b.den) > eb.den_err;
  if (signs_known && std::fabs(x) > err * (1 + 8 * eps)) return sign(x) * sign(a.den) * sign(b.den);
  count(counters.order_gmp);
  const Frame<mpz_class> A(r, va, Fixed(r, va, 9)), B(r, vb, Fixed(r, vb, 9));
  return sign(A.T * B.den - B.T * A.den) * sign(A.den) * sign(B.den);
}

void refine(const Ray& r, const float* v, float& t, float& u, float& w) {
  const Frame<double> f(r, v, to_double);
  const Bounds b(f);
  // |num/den - exact| <= (num_err + |q| den_err) / |den| / (1 - den_err/|den|) + eps |q|
  const auto quotient = [&](double num, double num_err, float& out) {
    const double aden = std::fabs(f.den);
    if (!(2 * b.den_err < aden)) return false;
    const double q = num / f.den;
    return round_certified(q, 2 * (num_err + std::fabs(q) * b.den_err) / aden + 2 * eps * std::fabs(q), out);
  };
  if (quotient(f.T, b.T_err, t) & quotient(f.s[2], b.s_err[2], u) & quotient(f.s[0], b.s_err[0], w)) return;
  count(counters.refine_gmp);
  const Frame<mpz_class> x(r, v, Fixed(r, v, 9));
  t = round_to_float(x.T, x.den), u = round_to_float(x.s[2], x.den), w = round_to_float(x.s[0], x.den);
}

}  // namespace polyhit::triangle::exact_lane
