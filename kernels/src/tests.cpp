#include "polyhit/tests.hpp"

#include "polyhit/options.hpp"

#include <string>

#include "methods.hpp"

namespace polyhit {

std::string_view to_string(TriangleTest test) {
#define POLYHIT_TEST_NAME(name, Method) \
  case TriangleTest::name: return #name;
  switch (test) { POLYHIT_TRIANGLE_TESTS(POLYHIT_TEST_NAME) }
#undef POLYHIT_TEST_NAME
  return "?";
}

std::string_view to_string(PolygonTest test) {
#define POLYHIT_TEST_NAME(name, Method) \
  case PolygonTest::name: return #name;
  switch (test) { POLYHIT_POLYGON_TESTS(POLYHIT_TEST_NAME) }
#undef POLYHIT_TEST_NAME
  return "?";
}

namespace {
template <class M>
TestTraits traits_of(bool triangle) {
  TestTraits t;
  t.reports_barycentrics = triangle || M::reports_fan;  // every triangle test reports u, v
  if constexpr (requires { M::convex_only; }) t.convex_only = M::convex_only;
  if constexpr (requires { M::partitions_shared_edges; }) t.partitions_shared_edges = M::partitions_shared_edges;
  t.exact = exact_order<M>;
  if constexpr (requires { M::even_odd_fill; }) t.even_odd_fill = M::even_odd_fill;
  return t;
}
}  // namespace

TestTraits traits(TriangleTest test) {
  return detail::with_method(test, []<class M>() { return traits_of<M>(true); });
}
TestTraits traits(PolygonTest test) {
  return detail::with_method(test, []<class M>() { return traits_of<M>(false); });
}

template <>
std::optional<TriangleTest> parse_test<TriangleTest>(std::string_view name) {
  for (TriangleTest t : all_triangle_tests)
    if (to_string(t) == name) return t;
  return std::nullopt;
}

template <>
std::optional<PolygonTest> parse_test<PolygonTest>(std::string_view name) {
  for (PolygonTest t : all_polygon_tests)
    if (to_string(t) == name) return t;
  return std::nullopt;
}

std::string_view to_string(Model model) {
  switch (model) {
    case Model::automatic: return "auto";
    case Model::soup: return "soup";
    case Model::blocks: return "blocks";
    case Model::embree: return "embree";
  }
  return "?";
}

std::optional<Model> parse_model(std::string_view name) {
  for (Model m : {Model::automatic, Model::soup, Model::blocks, Model::embree})
    if (to_string(m) == name) return m;
  return std::nullopt;
}

std::string_view to_string(Fill fill) { return fill == Fill::even_odd ? "even_odd" : "nonzero"; }

std::optional<Fill> parse_fill(std::string_view name) {
  for (Fill f : {Fill::nonzero, Fill::even_odd})
    if (to_string(f) == name) return f;
  return std::nullopt;
}

Model choose_model(Model requested, std::size_t prim_count) {
  if (requested != Model::automatic) return requested;
  if (prim_count <= soup_max_prims) return Model::soup;
  return prim_count <= blocks_max_prims ? Model::blocks : Model::embree;
}

Layout choose_layout(Layout requested, std::size_t ray_count, std::size_t prim_count, int lanes) {
  if (requested != Layout::automatic) return requested;
  // Fewer rays than lanes would leave packet lanes empty; with enough primitives to fill
  // a block, put the primitives in the lanes instead.
  const auto w = static_cast<std::size_t>(lanes);
  return ray_count < w && prim_count >= w ? Layout::primitive_lanes : Layout::ray_packets;
}

namespace detail {
void unknown_test(const char* kind, int value) {
  throw Error(std::string("unknown ") + kind + " test " + std::to_string(value));
}
}  // namespace detail

}  // namespace polyhit
