// The scalar half of TriangleTest::exact (polyhit/triangle/exact_lane.hpp): a double filter,
// then GMP rationals. Every formula is written once over the number type R, so that the
// filter and the exact fallback evaluate the same polynomials.
#include "polyhit/triangle/exact_lane.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <gmpxx.h>
#include <limits>

namespace polyhit::triangle::exact_lane {

namespace {

constexpr float float_inf = std::numeric_limits<float>::infinity();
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

// The ray and the triangle relative to the ray's origin: A_i = v_i - o, and from them
//   s[0] = det(A0, A1, d), s[1] = det(A1, A2, d), s[2] = det(A2, A0, d)   (edge signs)
//   T = det(A0, A1, A2) = N.(v0 - o),  den = s[0] + s[1] + s[2] = N.d
// with N = (v1 - v0) x (v2 - v0), so t = T / den, u = s[2] / den, v = s[0] / den.
template <class R>
struct Frame {
  R a[3][3], d[3], s[3], T, den;
  Frame(const Ray& r, const float* v) {
    for (int k = 0; k < 3; ++k) {
      d[k] = R(r.d[k]);
      for (int i = 0; i < 3; ++i) a[i][k] = R(v[3 * i + k]) - R(r.o[k]);
    }
    s[0] = det3(a[0], a[1], d), s[1] = det3(a[1], a[2], d), s[2] = det3(a[2], a[0], d);
    T = det3(a[0], a[1], a[2]);
    den = s[0] + s[1] + s[2];
  }
};

// The double frame's error bounds: |s[e] - exact| <= s_err[e], and so on.
struct Bounds {
  double s_err[3], T_err, den_err;
  explicit Bounds(const Frame<double>& f) {
    s_err[0] = det_bound * permanent3(f.a[0], f.a[1], f.d);
    s_err[1] = det_bound * permanent3(f.a[1], f.a[2], f.d);
    s_err[2] = det_bound * permanent3(f.a[2], f.a[0], f.d);
    T_err = det_bound * permanent3(f.a[0], f.a[1], f.a[2]);
    // two more roundings in the sum, each <= eps times a partial sum
    den_err = s_err[0] + s_err[1] + s_err[2] + 3 * eps * (std::fabs(f.s[0]) + std::fabs(f.s[1]) + std::fabs(f.s[2]));
  }
};

// The tie rule (triangle/exact.hpp): the edge a -> b's sign for the ray's origin moved to
// o + eps1 w1 + eps2 w2 (0 < eps2 << eps1 -> 0), w1 and w2 the unit vectors of axes k+1 and
// k+2 (mod 3), k the first axis of largest |d_k|. With e = b - a that sign is the first
// nonzero of  det(a - o, b - o, d),  -(e x d)[k+1],  -(e x d)[k+2].
int perturbed_sign(const Frame<mpq_class>& f, int edge, int k) {
  if (const int s = sign(f.s[edge])) return s;
  const int i = edge, j = (edge + 1) % 3;
  mpq_class e[3];
  for (int c = 0; c < 3; ++c) e[c] = f.a[j][c] - f.a[i][c];  // (b - o) - (a - o) = b - a
  for (const int c : {(k + 1) % 3, (k + 2) % 3}) {
    const mpq_class cross = e[(c + 1) % 3] * f.d[(c + 2) % 3] - e[(c + 2) % 3] * f.d[(c + 1) % 3];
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

// x rounded to the nearest float, ties to even. mpq_get_d truncates to a double, and its
// rounding to float is one of the two floats around x; the nearest of it and its
// neighbours, compared exactly, is the correct rounding.
float round_to_float(const mpq_class& x) {
  const float f = static_cast<float>(x.get_d());
  float best = f;
  mpq_class best_gap = abs(x - mpq_class(f));
  for (const float g : {std::nextafter(f, -float_inf), std::nextafter(f, float_inf)}) {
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
  const double below = (double(f) + double(std::nextafter(f, -float_inf))) / 2;
  const double above = (double(f) + double(std::nextafter(f, float_inf))) / 2;
  out = f;
  return x - err > below && x + err < above;
}

Decision decide_exactly(const Ray& r, const float* v, bool cull) {
  const Frame<mpq_class> f(r, v);
  const int k = dominant_axis(r);
  const int s0 = perturbed_sign(f, 0, k);
  if (s0 == 0 || perturbed_sign(f, 1, k) != s0 || perturbed_sign(f, 2, k) != s0) return {false, 0, 0};
  // equal perturbed signs make den nonzero with that sign (the perturbation terms of the
  // three edges cancel in the sum, so den is a sum of three same-sign values)
  if (cull && s0 > 0) return {false, 0, 0};  // d.N > 0: a back face
  // tnear <= T / den <= tfar, with den's sign folded in
  const mpq_class lo = f.T - mpq_class(r.tnear) * f.den, hi = mpq_class(r.tfar) * f.den - f.T;
  if (sign(lo) * s0 < 0 || sign(hi) * s0 < 0) return {false, 0, 0};
  const float t = round_to_float(f.T / f.den);
  return {true, t, std::fabs(t) * 0x1p-22f + 0x1p-149f};
}

}  // namespace

Decision decide(const Ray& r, const float* v, bool cull) {
  const Frame<double> f(r, v);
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
  const Frame<mpq_class> a(r, va), b(r, vb);
  return sign(a.T * b.den - b.T * a.den) * sign(a.den) * sign(b.den);
}

void refine(const Ray& r, const float* v, float& t, float& u, float& w) {
  const Frame<double> f(r, v);
  const Bounds b(f);
  // |num/den - exact| <= (num_err + |q| den_err) / |den| / (1 - den_err/|den|) + eps |q|
  const auto quotient = [&](double num, double num_err, float& out) {
    const double aden = std::fabs(f.den);
    if (!(2 * b.den_err < aden)) return false;
    const double q = num / f.den;
    return round_certified(q, 2 * (num_err + std::fabs(q) * b.den_err) / aden + 2 * eps * std::fabs(q), out);
  };
  if (quotient(f.T, b.T_err, t) & quotient(f.s[2], b.s_err[2], u) & quotient(f.s[0], b.s_err[0], w)) return;
  const Frame<mpq_class> x(r, v);
  t = round_to_float(x.T / x.den), u = round_to_float(x.s[2] / x.den), w = round_to_float(x.s[0] / x.den);
}

}  // namespace polyhit::triangle::exact_lane
