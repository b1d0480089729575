// The scalar half of PolygonTest::exact (polyhit/polygon/exact_lane.hpp). The depth
// is the soup's plane, T = n.(c - o) and den = n.d, in double with certified bounds, then
// GMP. The winding number is the sum over the fan triangles (v0, v[f+1], v[f+2]) of the
// triangle test's crossing signs under the tie rule (the diagonals' signs cancel, so the
// sum is the winding number of the boundary about the perturbed line).
#include "polyhit/polygon/exact_lane.hpp"
#include "polyhit/polygon/exact.hpp"

#include "exact_arith.hpp"

namespace polyhit::polygon::exact_lane {

namespace {

using namespace exact_arith;

// T = n.(c - o), den = n.d, over the number type R.
template <class R>
struct Plane {
  R T = 0, den = 0;
  template <class Convert>
  Plane(const Ray& r, const Poly& p, Convert&& to) {
    for (int k = 0; k < 3; ++k) {
      T += to(p.normal[k]) * (to(p.centre[k]) - to(r.o[k]));
      den += to(p.normal[k]) * to(r.d[k]);
    }
  }
};
Plane<mpz_class> exact_plane(const Ray& r, const Poly& p) {
  return Plane<mpz_class>(r, p, Fixed(r, {{p.normal, 3}, {p.centre, 3}}));
}

// The double plane's bounds: den's products of floats are exact and its two sums round
// (2 eps of the sum of |terms|); T's differences, products and two sums round (4 eps), and
// |c - o| is at most its rounding times 1 + eps. 3 and 5 cover the roundings of the bounds.
struct PlaneBounds {
  double T_err = 0, den_err = 0;
  PlaneBounds(const Ray& r, const Poly& p) {
    for (int k = 0; k < 3; ++k) {
      T_err += std::fabs(double(p.normal[k])) * std::fabs(double(p.centre[k]) - r.o[k]);
      den_err += std::fabs(double(p.normal[k]) * r.d[k]);
    }
    T_err *= 5 * eps, den_err *= 3 * eps;
  }
};

bool finite_plane(const Poly& p) {
  for (int k = 0; k < 3; ++k)
    if (!std::isfinite(p.normal[k]) || !std::isfinite(p.centre[k])) return false;
  return true;
}

// The fan triangles' crossing signs. First from the vertices projected along d in double:
// with k the largest axis of d and A = v - o,
//   X = A_{k+1} d_k - A_k d_{k+1},  Y = A_{k+2} d_k - A_k d_{k+2},
// D(a, b) = X_a Y_b - Y_a X_b is d_k det(a - o, b - o, d), so the signs of a fan triangle's
// three D agree exactly when the line crosses it. Each X and Y is within 4 eps of its two
// products' magnitudes (a rounded difference, two products, a subtraction), and D within
// its first-order terms and three roundings; where a D is not certainly nonzero, the
// triangle test's crossing_sign decides (GMP and the tie rule).
class FanSigns {
 public:
  FanSigns(const Ray& r, const Poly& p) : r_(r), p_(p) {
    int k = 0;
    for (int c = 1; c < 3; ++c)
      if (std::fabs(r.d[c]) > std::fabs(r.d[k])) k = c;
    const int kx = (k + 1) % 3, ky = (k + 2) % 3;
    projected_ = p.count <= max_projected;
    if (!projected_) return;
    const double dk = r.d[k], dx = r.d[kx], dy = r.d[ky];
    d_sign_ = dk < 0 ? -1 : 1;
    for (int i = 0; i < p.count; ++i) {
      const float* v = p.vertices + p.stride * i;
      const double a0 = double(v[k]) - r.o[k], ax = double(v[kx]) - r.o[kx], ay = double(v[ky]) - r.o[ky];
      Point& q = q_[i];
      q.x = ax * dk - a0 * dx, q.y = ay * dk - a0 * dy;
      q.ex = 4 * eps * (std::fabs(ax * dk) + std::fabs(a0 * dx));
      q.ey = 4 * eps * (std::fabs(ay * dk) + std::fabs(a0 * dy));
    }
  }

  // D(a, b) and a bound on its error; unknown (sign 0) where the polygon is not projected
  struct Det {
    double D = 0, err = HUGE_VAL;
    int sign() const { return std::fabs(D) > err ? exact_arith::sign(D) : 0; }
  };
  // A fan triangle's D(0, f+1), D(f+1, f+2), D(f+2, 0)
  struct Dets {
    Det a, b, c;
  };

  // Calls visit(f, sign, dets) for each fan triangle f the line may cross, in order, until
  // it returns true; sign is its crossing sign (+1, -1, or 0 when the line misses it), and
  // `exact` is set when GMP decided. Fan triangle f has the diagonals (or edges) 0 -> f+1
  // and f+2 -> 0, and D(f+2, 0) = -D(0, f+2) exactly, so each diagonal's D is computed once
  // for the two triangles that share it; where D(0, f+1) and D(0, f+2) certainly have one
  // sign, the line is outside the triangle's wedge and certainly misses it, whatever the
  // tie rule, so the triangle costs nothing more.
  template <class Visit>
  void for_each_crossed(bool& exact, Visit&& visit) const {
    Det next = diagonal(1);
    for (int f = 0; f + 2 < p_.count; ++f) {
      const Det d01 = next;
      next = diagonal(f + 2);
      if (const int s = d01.sign(); s != 0 && s == next.sign()) continue;  // outside the wedge
      const Dets dets{d01, projected_ ? det(f + 1, f + 2) : Det{}, {-next.D, next.err}};
      if (visit(f, crossing(f, dets, exact), dets)) return;
    }
  }

  // The barycentrics u, v of v[f+1], v[f+2] where the line crosses fan triangle f, from its
  // three D: correctly rounded D(f+2, 0) / S and D(0, f+1) / S, S the sum of the three D (of
  // one sign, so no cancellation), where double certifies them; else the triangle test's.
  // True when GMP computed them.
  bool barycentrics(int f, const Dets& d, float& u, float& v) const {
    if (projected_) {
      const double S = d.a.D + d.b.D + d.c.D,
                   S_err = d.a.err + d.b.err + d.c.err + 2 * eps * (std::fabs(d.a.D) + std::fabs(d.b.D) + std::fabs(d.c.D));
      const Divisor by(S, S_err);
      if (certified_quotient(d.c.D, d.c.err, by, u) & certified_quotient(d.a.D, d.a.err, by, v)) return false;
    }
    float tri[9];
    triangle(f, tri);
    return triangle::exact_lane::barycentrics(r_, tri, u, v);
  }

  // Fan triangle f: (v0, v[f+1], v[f+2]).
  void triangle(int f, float (&tri)[9]) const {
    for (int k = 0; k < 3; ++k) {
      tri[k] = p_.vertices[k];
      tri[3 + k] = p_.vertices[p_.stride * (f + 1) + k];
      tri[6 + k] = p_.vertices[p_.stride * (f + 2) + k];
    }
  }

 private:
  static constexpr int max_projected = 64;  // larger polygons take crossing_sign throughout
  struct Point {
    double x, y, ex, ey;
  };
  // D(0, j), the diagonal (or edge) from v0 to v[j]
  Det diagonal(int j) const { return projected_ ? det(0, j) : Det{}; }

  // Fan triangle f's crossing sign, from its three D
  int crossing(int f, const Dets& d, bool& exact) const {
    if (projected_) {
      const int s1 = d.a.sign(), s2 = d.b.sign(), s3 = d.c.sign();
      // (the sign of det(a - o, b - o, d) is D's times d_k's, as crossing_sign reports it)
      if (s1 && s2 && s3) return s1 == s2 && s2 == s3 ? s1 * d_sign_ : 0;
      if ((s1 > 0 || s2 > 0 || s3 > 0) && (s1 < 0 || s2 < 0 || s3 < 0)) return 0;  // two certain signs differ
    }
    float tri[9];
    triangle(f, tri);
    return triangle::exact_lane::crossing_sign(r_, tri, exact);
  }

  Det det(int a, int b) const {
    const Point &p = q_[a], &q = q_[b];
    const double err = (std::fabs(p.x) + p.ex) * q.ey + std::fabs(q.y) * p.ex + (std::fabs(p.y) + p.ey) * q.ex +
                       std::fabs(q.x) * p.ey + 3 * eps * (std::fabs(p.x * q.y) + std::fabs(p.y * q.x));
    return {p.x * q.y - p.y * q.x, err * (1 + 8 * eps)};
  }

  const Ray& r_;
  const Poly& p_;
  bool projected_;
  int d_sign_ = 1;
  Point q_[max_projected];
};

// The winding number about the perturbed line (up to its sign, which no fill rule reads).
int winding(const Ray& r, const Poly& p, bool& exact) {
  int w = 0;
  FanSigns(r, p).for_each_crossed(exact, [&](int, int sign, const FanSigns::Dets&) {
    w += sign;
    return false;
  });
  return w;
}

}  // namespace

Decision decide(const Ray& r, const Poly& p, bool cull, bool even_odd) {
  count(counters.decide);
  if (!finite_plane(p)) return {false, 0, 0};
  bool exact = false;
  const Plane<double> pl(r, p, to_double);
  const PlaneBounds b(r, p);
  Depth depth{};
  if (std::fabs(pl.den) > b.den_err) {
    const int sd = sign(pl.den);
    if (cull && sd > 0) return {false, 0, 0};  // a back face
    depth = depth_in_double(r, pl.T, b.T_err, pl.den, b.den_err, sd);
  }
  if (!depth.sure) {
    exact = true;
    const Plane<mpz_class> x = exact_plane(r, p);
    if (sign(x.den) == 0 || (cull && sign(x.den) > 0)) {
      count(counters.decide_gmp);
      return {false, 0, 0};
    }
    depth = depth_exactly(r, x.T, x.den);
  }
  bool inside = false;
  if (depth.hit) {
    const int w = winding(r, p, exact);
    inside = even_odd ? (w % 2) != 0 : w != 0;
  }
  if (exact) count(counters.decide_gmp);
  return {inside, inside ? depth.t : 0.f, inside ? depth.t_err : 0.f};
}

int compare_t(const Ray& r, const Poly& a, const Poly& b) {
  count(counters.order);
  const Plane<double> pa(r, a, to_double), pb(r, b, to_double);
  const PlaneBounds ea(r, a), eb(r, b);
  bool sure;
  const int order = compare_in_double(pa.T, ea.T_err, pa.den, ea.den_err, pb.T, eb.T_err, pb.den, eb.den_err, sure);
  if (sure) return order;
  count(counters.order_gmp);
  const Plane<mpz_class> A = exact_plane(r, a), B = exact_plane(r, b);
  return sign(A.T * B.den - B.T * A.den) * sign(A.den) * sign(B.den);
}

void refine(const Ray& r, const Poly& p, float& t, float& u, float& v, std::uint32_t& fan) {
  const Plane<double> pl(r, p, to_double);
  const PlaneBounds b(r, p);
  bool exact = false;
  if (!certified_quotient(pl.T, b.T_err, Divisor(pl.den, b.den_err), t)) {
    exact = true;
    const Plane<mpz_class> x = exact_plane(r, p);
    t = round_to_float(x.T, x.den);
  }
  u = v = 0, fan = 0;
  const FanSigns signs(r, p);
  signs.for_each_crossed(exact, [&](int f, int sign, const FanSigns::Dets& dets) {
    if (sign == 0) return false;
    exact |= signs.barycentrics(f, dets, u, v);
    fan = static_cast<std::uint32_t>(f);
    return true;
  });
  if (exact) count(counters.refine_gmp);
}

namespace {
// The sign of (b - a) x (c - a) for points of floats, exactly: Shewchuk's (1997) first
// orient2d bound on the double expression, then GMP.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double l = (bx - ax) * (cy - ay), r = (by - ay) * (cx - ax);
  const double det = l - r, bound = (3 + 16 * eps) * eps * (std::fabs(l) + std::fabs(r));
  if (det > bound) return 1;
  if (det < -bound) return -1;
  const mpq_class Ax(ax), Ay(ay), Bx(bx), By(by), Cx(cx), Cy(cy);
  return sign(mpq_class((Bx - Ax) * (Cy - Ay) - (By - Ay) * (Cx - Ax)));
}
}  // namespace

ConvexBounds convex_lines(const Vec3* v, int count, const float (&normal)[3], const float (&centre)[3], int axis,
                          float* lines, int stride) {
  const int i1 = (axis + 1) % 3, i2 = (axis + 2) % 3;
  const auto x = [&](int i) { return double(component(v[i % count], i1)); };
  const auto y = [&](int i) { return double(component(v[i % count], i2)); };
  for (int i = 0; i < count; ++i) lines[i * stride] = lines[i * stride + 1] = lines[i * stride + 2] = 0.f;
  const ConvexBounds none{0.f, HUGE_VALF};
  if (count < 3) return none;
  for (int i = 0; i < count; ++i)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(component(v[i], a))) return none;
  // strictly convex: every turn exactly of one sign; and once round: the edge directions
  // pass between the half-planes of angle [0, pi) and [pi, 2 pi) twice (a turn is below pi)
  int sigma = 0, passes = 0;
  const auto upper = [&](int i) {
    const double ex = x(i + 1) - x(i), ey = y(i + 1) - y(i);  // signs exact
    return ey > 0 || (ey == 0 && ex > 0);
  };
  for (int i = 0; i < count; ++i) {
    const int s = orient2d(x(i), y(i), x(i + 1), y(i + 1), x(i + 2), y(i + 2));
    if (s == 0 || (sigma != 0 && s != sigma)) return none;
    sigma = s;
    passes += upper(i) != upper(i + 1);
  }
  if (passes != 2) return none;
  // the lines, in double: each within 2^-23 of the exact edge line's unit normal and
  // offset 2^-23 max |v - c|_1 (roundings of order 2^-50 and the float's 2^-24), which the
  // slack's 2^-21 covers with the test's own roundings (polygon/exact.hpp)
  const double cx = centre[i1], cy = centre[i2];
  double r1 = 0, lift = 0;
  for (int i = 0; i < count; ++i) {
    const double ex = x(i + 1) - x(i), ey = y(i + 1) - y(i), len = std::sqrt(ex * ex + ey * ey);
    const double mx = -sigma * ey / len, my = sigma * ex / len;
    float* l = lines + i * stride;
    l[0] = float(mx), l[1] = float(my), l[2] = float(mx * (x(i) - cx) + my * (y(i) - cy));
    r1 = std::fmax(r1, std::fabs(x(i) - cx) + std::fabs(y(i) - cy));
    // h = n.(v - c) within 4 eps of its terms' magnitudes
    double h = 0, terms = 0;
    for (int a = 0; a < 3; ++a) {
      const double e = double(normal[a]) * (double(component(v[i], a)) - double(centre[a]));
      h += e, terms += std::fabs(e);
    }
    lift = std::fmax(lift, std::fabs(h) + 5 * eps * terms);
  }
  const auto up = [](double z) { return float(z * (1 + 0x1p-20)); };
  return {up(3.6 * lift), up(0x1p-21 * r1)};
}

}  // namespace polyhit::polygon::exact_lane

// The method's hooks (polygon/exact.hpp), here so that no ISA's TU defines them.
namespace polyhit::polygon {

namespace {
// The record as exact_lane reads it: the head's plane (ExactRule's nx.., cx..), the slots.
template <bool EvenOdd>
exact_lane::Poly poly(const simd::PrimRecord& p) {
  using R = ExactRule<EvenOdd>;
  return {p.head + R::nx, p.head + R::cx, p.slots, p.count, R::slot_count};
}
}  // namespace

template <bool EvenOdd>
int ExactRule<EvenOdd>::order_t(const exact_lane::Ray& ray, const simd::PrimRecord& a, const simd::PrimRecord& b) {
  return exact_lane::compare_t(ray, poly<EvenOdd>(a), poly<EvenOdd>(b));
}

template <bool EvenOdd>
void ExactRule<EvenOdd>::refine(const exact_lane::Ray& ray, const simd::PrimRecord& prim, float& t, float& u,
                                float& v, std::uint32_t& fan) {
  exact_lane::refine(ray, poly<EvenOdd>(prim), t, u, v, fan);
}

template int ExactRule<false>::order_t(const exact_lane::Ray&, const simd::PrimRecord&, const simd::PrimRecord&);
template int ExactRule<true>::order_t(const exact_lane::Ray&, const simd::PrimRecord&, const simd::PrimRecord&);
template void ExactRule<false>::refine(const exact_lane::Ray&, const simd::PrimRecord&, float&, float&, float&,
                                       std::uint32_t&);
template void ExactRule<true>::refine(const exact_lane::Ray&, const simd::PrimRecord&, float&, float&, float&,
                                      std::uint32_t&);

}  // namespace polyhit::polygon
