#include "exact_side.hpp"

#include <cmath>
#include <gmpxx.h>

namespace polyhit::detail {

namespace {

constexpr double eps = 0x1p-53;  // half an ulp of 1 in double

int sign(double x) { return (x > 0) - (x < 0); }
int sign(const mpq_class& x) { return sgn(x); }

// orient3d(a, b, c, p) = det[a - p; b - p; c - p], expanded along z. One formula for the
// double filter and the exact fallback, so both evaluate the same polynomial.
template <class R>
R orient3d(const R (&a)[3], const R (&b)[3], const R (&c)[3], const R (&p)[3]) {
  const R adx = a[0] - p[0], ady = a[1] - p[1], adz = a[2] - p[2];
  const R bdx = b[0] - p[0], bdy = b[1] - p[1], bdz = b[2] - p[2];
  const R cdx = c[0] - p[0], cdy = c[1] - p[1], cdz = c[2] - p[2];
  return adz * (bdx * cdy - cdx * bdy) + bdz * (cdx * ady - adx * cdy) + cdz * (adx * bdy - bdx * ady);
}

template <class R>
void load(const Vec3& v, R (&out)[3]) {
  out[0] = v.x, out[1] = v.y, out[2] = v.z;
}

}  // namespace

int side_of_triangle_plane(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& p) {
  // det[b - a, c - a, p - a] = -orient3d(a, b, c, p) (subtract rows, then a cyclic shift)
  double A[3], B[3], C[3], P[3];
  load(a, A), load(b, B), load(c, C), load(p, P);
  const double det = orient3d(A, B, C, P);
  // Shewchuk (1997), "Adaptive Precision Floating-Point Arithmetic and Fast Robust
  // Geometric Predicates", orient3d's first bound: |det - exact| <= (7 + 56 eps) eps
  // times the permanent below, for double inputs (every float is one).
  const double adx = A[0] - P[0], ady = A[1] - P[1], adz = A[2] - P[2];
  const double bdx = B[0] - P[0], bdy = B[1] - P[1], bdz = B[2] - P[2];
  const double cdx = C[0] - P[0], cdy = C[1] - P[1], cdz = C[2] - P[2];
  const double permanent = (std::fabs(bdx * cdy) + std::fabs(cdx * bdy)) * std::fabs(adz) +
                           (std::fabs(cdx * ady) + std::fabs(adx * cdy)) * std::fabs(bdz) +
                           (std::fabs(adx * bdy) + std::fabs(bdx * ady)) * std::fabs(cdz);
  if (std::fabs(det) > (7.0 + 56.0 * eps) * eps * permanent) return -sign(det);
  mpq_class a_[3], b_[3], c_[3], p_[3];
  load(a, a_), load(b, b_), load(c, c_), load(p, p_);
  return -sign(orient3d(a_, b_, c_, p_));
}

int side_of_plane(const Vec3& n, const Vec3& c, const Vec3& p) {
  const double e[3] = {double(p.x) - c.x, double(p.y) - c.y, double(p.z) - c.z};
  const double s = double(n.x) * e[0] + double(n.y) * e[1] + double(n.z) * e[2];
  // each term passes through at most four roundings (the difference, the product, two
  // sums), so |s - exact| <= ((1 + eps)^4 - 1) sum |n_i e_i| < 5 eps sum |n_i e_i|; 8 eps
  // also covers e_i being the rounded differences
  const double bound = 8 * eps * (std::fabs(n.x * e[0]) + std::fabs(n.y * e[1]) + std::fabs(n.z * e[2]));
  if (std::fabs(s) > bound) return sign(s);
  const mpq_class x = mpq_class(n.x) * (mpq_class(p.x) - mpq_class(c.x)) +
                      mpq_class(n.y) * (mpq_class(p.y) - mpq_class(c.y)) +
                      mpq_class(n.z) * (mpq_class(p.z) - mpq_class(c.z));
  return sign(x);
}

}  // namespace polyhit::detail
