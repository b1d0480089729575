// The oracle judges a polygon scene under both fill rules in one pass
// (exact::trace_polygons_both_rules, what the fuzz calls): each result is exactly the one
// trace_polygons gives under that rule alone.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "exact/oracle.hpp"

namespace polyhit::testing {
namespace {

// A pentagram in z = 0 (winding 2 about its centre, 1 in its points), and behind it, in
// z = -1, the unit square: a ray down through the star's centre hits the star under
// nonzero and the square under even_odd.
std::vector<exact::Polygon> scene() {
  std::vector<Vec3> star;
  for (int i = 0; i < 5; ++i) {
    const double a = 2 * std::acos(-1.0) * (2 * i) / 5;
    star.push_back({float(0.5 + 0.4 * std::cos(a)), float(0.5 + 0.4 * std::sin(a)), 0.f});
  }
  return {{star, {0, 0, 1}, {0.5f, 0.5f, 0}},
          {{{0, 0, -1}, {1, 0, -1}, {1, 1, -1}, {0, 1, -1}}, {0, 0, 1}, {0.5f, 0.5f, -1}}};
}

exact::Ray down(float x, float y) { return {{x, y, 2}, {0, 0, -1}, 0.f, 10.f}; }

void expect_same(const exact::RayResult& a, const exact::RayResult& b) {
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.closest, b.closest);
  EXPECT_EQ(a.closest_is_tie, b.closest_is_tie);
  EXPECT_EQ(a.margin, b.margin);
  EXPECT_EQ(a.t_gap, b.t_gap);
  ASSERT_EQ(a.hits.size(), b.hits.size());
  for (std::size_t h = 0; h < a.hits.size(); ++h) {
    EXPECT_EQ(a.hits[h].prim, b.hits[h].prim);
    EXPECT_EQ(a.hits[h].where, b.hits[h].where);
    EXPECT_EQ(a.hits[h].winding, b.hits[h].winding);
    EXPECT_EQ(a.hits[h].t, b.hits[h].t);
  }
}

TEST(OracleFillRules, BothRulesInOnePassAreEachRulesOwn) {
  const auto polys = scene();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // the centre, a point of the star, outside the star, on the star's edge, a miss, invalid
  const exact::Ray rays[] = {down(0.5f, 0.5f),  down(0.85f, 0.5f),
                             down(0.05f, 0.95f), down(0.5f, 0.5f + 0.4f * 0.309017f),
                             down(3.f, 3.f),     exact::Ray{{nan, 0, 2}, {0, 0, -1}, 0.f, 10.f}};
  for (const exact::Ray& r : rays) {
    for (bool cull : {false, true}) {
      const auto both = exact::trace_polygons_both_rules(polys, r, cull);
      expect_same(both[0], exact::trace_polygons(polys, r, exact::FillRule::nonzero, cull));
      expect_same(both[1], exact::trace_polygons(polys, r, exact::FillRule::even_odd, cull));
    }
  }
}

TEST(OracleFillRules, TheRulesDifferWhereTheWindingIsEven) {
  const auto both = exact::trace_polygons_both_rules(scene(), down(0.5f, 0.5f));
  ASSERT_EQ(both[0].closest, 0);
  EXPECT_EQ(both[0].hits[0].prim, 0u);  // nonzero: the star, winding 2
  EXPECT_EQ(both[0].hits[0].winding, -2);  // counter-clockwise in +z, so -2 seen along d = -z
  ASSERT_EQ(both[1].closest, 0);
  EXPECT_EQ(both[1].hits[0].prim, 1u);  // even_odd: through the star's even centre to the square
}

}  // namespace
}  // namespace polyhit::testing
