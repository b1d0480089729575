// The scalar half of TriangleTest::exact (polyhit/triangle/exact_lane.hpp): a double filter,
// then GMP rationals. Every formula is written once over the number type R, so that the
// filter and the exact fallback evaluate the same polynomials.
#include "polyhit/triangle/exact_lane.hpp"
#include "polyhit/triangle/exact.hpp"

#include "exact_arith.hpp"

namespace polyhit::triangle::exact_lane {

namespace {

using namespace exact_arith;

// The ray and the triangle relative to the ray's origin: A_i = v_i - o, the edges
// e1 = v1 - v0, e2 = v2 - v0, and from them
//   s[0] = det(A0, A1, d), s[1] = det(A1, A2, d), s[2] = det(A2, A0, d)   (edge signs)
//   T = det(e1, e2, A0) = N.(v0 - o),  den = det(e1, e2, d) = N.d = s[0] + s[1] + s[2]
// with N = e1 x e2, so t = T / den, u = s[2] / den, v = s[0] / den. T and den are not
// taken from the s: in double, their sum would carry the s's cancellation.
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
template <class R>
int perturbed_sign(const Frame<R>& f, int edge, int k) {
  if (const int s = sign(f.s[edge])) return s;
  const int i = edge, j = (edge + 1) % 3;
  R e[3];
  for (int c = 0; c < 3; ++c) e[c] = f.a[j][c] - f.a[i][c];  // (b - o) - (a - o) = b - a
  for (const int c : {(k + 1) % 3, (k + 2) % 3}) {
    const R cross = e[(c + 1) % 3] * f.d[(c + 2) % 3] - e[(c + 2) % 3] * f.d[(c + 1) % 3];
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

// The tie rule's verdict: +1 or -1 when the perturbed line crosses the triangle (the three
// perturbed signs, which are then that one), 0 when it misses.
template <class R>
int perturbed_crossing(const Frame<R>& f, const Ray& r) {
  const int k = dominant_axis(r);
  const int s0 = perturbed_sign(f, 0, k);
  if (s0 == 0 || perturbed_sign(f, 1, k) != s0 || perturbed_sign(f, 2, k) != s0) return 0;
  return s0;
}

// fn(the exact frame): in 256-bit integers where the inputs' range allows
// (Fixed::fits_wide: all but extreme spreads of magnitude), else in GMP.
template <class Fn>
auto with_exact_frame(const Ray& r, const float* v, Fn&& fn) {
  const Fixed fixed(r, {{v, 9}});
  if (fixed.fits_wide()) return fn(Frame<Wide>(r, v, fixed.wide()));
  return fn(Frame<mpz_class>(r, v, fixed));
}

Decision decide_exactly(const Ray& r, const float* v, bool cull) {
  count(counters.decide_gmp);
  return with_exact_frame(r, v, [&](const auto& f) -> Decision {
    const int s0 = perturbed_crossing(f, r);
    if (s0 == 0) return {false, 0, 0};
    // equal perturbed signs make den nonzero with that sign (the perturbation terms of the
    // three edges cancel in the sum, so den is a sum of three same-sign values)
    if (cull && s0 > 0) return {false, 0, 0};  // d.N > 0: a back face
    const Depth d = depth_exactly(r, to_mpz(f.T), to_mpz(f.den));
    return {d.hit, d.t, d.t_err};
  });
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
  if (pos + neg < 3) return decide_exactly(r, v, cull);
  const Depth d = depth_in_double(r, f.T, b.T_err, f.den, b.den_err, pos ? 1 : -1);
  if (!d.sure) return decide_exactly(r, v, cull);
  return {d.hit, d.t, d.t_err};
}

int crossing_sign(const Ray& r, const float* v, bool& exact) {
  const Frame<double> f(r, v, to_double);
  const Bounds b(f);
  int pos = 0, neg = 0;
  for (int e = 0; e < 3; ++e) pos += f.s[e] > b.s_err[e], neg += f.s[e] < -b.s_err[e];
  if (pos && neg) return 0;
  if (pos == 3 || neg == 3) return pos ? 1 : -1;
  exact = true;
  return with_exact_frame(r, v, [&](const auto& f) { return perturbed_crossing(f, r); });
}

int compare_t(const Ray& r, const float* va, const float* vb) {
  count(counters.order);
  const Frame<double> a(r, va, to_double), b(r, vb, to_double);
  const Bounds ea(a), eb(b);
  bool sure;
  const int order = compare_in_double(a.T, ea.T_err, a.den, ea.den_err, b.T, eb.T_err, b.den, eb.den_err, sure);
  if (sure) return order;
  count(counters.order_gmp);
  // T_a den_b has degree 6, past Wide's range: the products in GMP
  const auto plane = [](const auto& f) { return std::pair(to_mpz(f.T), to_mpz(f.den)); };
  const auto [Ta, dena] = with_exact_frame(r, va, plane);
  const auto [Tb, denb] = with_exact_frame(r, vb, plane);
  return sign(mpz_class(Ta * denb - Tb * dena)) * sign(dena) * sign(denb);
}

bool barycentrics(const Ray& r, const float* v, float& u, float& w) {
  const Frame<double> f(r, v, to_double);
  const Bounds b(f);
  const Divisor by(f.den, b.den_err);
  if (certified_quotient(f.s[2], b.s_err[2], by, u) & certified_quotient(f.s[0], b.s_err[0], by, w))
    return false;
  with_exact_frame(r, v, [&](const auto& x) {
    const mpz_class den = to_mpz(x.den);
    u = round_to_float(to_mpz(x.s[2]), den), w = round_to_float(to_mpz(x.s[0]), den);
  });
  return true;
}

bool round_certified(double x, double err, float& out) { return exact_arith::round_certified(x, err, out); }

void refine(const Ray& r, const float* v, float& t, float& u, float& w) {
  const Frame<double> f(r, v, to_double);
  const Bounds b(f);
  const Divisor by(f.den, b.den_err);
  if (certified_quotient(f.T, b.T_err, by, t) & certified_quotient(f.s[2], b.s_err[2], by, u) &
      certified_quotient(f.s[0], b.s_err[0], by, w))
    return;
  count(counters.refine_gmp);
  with_exact_frame(r, v, [&](const auto& x) {
    const mpz_class den = to_mpz(x.den);
    t = round_to_float(to_mpz(x.T), den), u = round_to_float(to_mpz(x.s[2]), den), w = round_to_float(to_mpz(x.s[0]), den);
  });
}

}  // namespace polyhit::triangle::exact_lane

// The method's hooks (triangle/exact.hpp), here so that no ISA's TU defines them.
namespace polyhit::triangle {

int Exact::order_t(const exact_lane::Ray& ray, const simd::PrimRecord& a, const simd::PrimRecord& b) {
  return exact_lane::compare_t(ray, a.head, b.head);
}

void Exact::refine(const exact_lane::Ray& ray, const simd::PrimRecord& prim, float& t, float& u, float& v,
                   std::uint32_t& fan) {
  exact_lane::refine(ray, prim.head, t, u, v);
  fan = 0;
}

}  // namespace polyhit::triangle
