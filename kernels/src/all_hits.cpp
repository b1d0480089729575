#include "polyhit/all_hits.hpp"

#include <algorithm>
#include <type_traits>

#include "methods.hpp"
#include "prepared.hpp"
#include "soup_access.hpp"
#include "submit.hpp"
#include "view_ray.hpp"

namespace polyhit {

detail::HitSink::~HitSink() = default;

namespace {

bool before(const HitRecord& a, const HitRecord& b) {
  if (a.t != b.t) return a.t < b.t;
  if (a.prim != b.prim) return a.prim < b.prim;
  return a.fan < b.fan;
}

// The exact tests' order of two hits on one ray: the sign of t_a - t_b (Method::order_t),
// over the soup's prepared data.
struct ExactOrder {
  const detail::Prepared* prims = nullptr;  // null for the other tests
  int (*order)(const simd::ScalarRay&, const simd::PrimRecord&, const simd::PrimRecord&) = nullptr;

  int operator()(const RayView& r, std::size_t i, std::uint32_t a, std::uint32_t b) const {
    return order(detail::scalar_ray(r, i), prims->record(a), prims->record(b));
  }
};

template <class Soup, class Test>
ExactOrder exact_order_of(const Soup& soup, Test test) {
  ExactOrder out;
  detail::with_method(test, [&]<class Method>() {
    if constexpr (exact_order<Method>) out = {&detail::prepared(soup, test), &Method::order_t};
  });
  return out;
}

// Rays arrive in the drivers' order (bucketed by axis), each one's hits together: they
// are staged, sorted per ray, and laid out in ray order at the end (as faces, for a soup
// of parts: detail::part_to_face; a face's parts are in index order, so sorting by part
// sorts by face, then fan). The exact test's hits at one float t are sorted by exact t.
template <class Soup>
class Collector final : public detail::HitSink {
 public:
  Collector(const RayView& rays, const Soup& soup, ExactOrder exact)
      : start_(rays.count, 0), count_(rays.count, 0), soup_(soup), rays_(rays), exact_(exact) {}

  void add(std::size_t, const HitRecord& hit) override { staged_.push_back(hit); }
  void end_ray(std::size_t ray) override {
    start_[ray] = open_;
    count_[ray] = staged_.size() - open_;
    const auto first = staged_.begin() + static_cast<std::ptrdiff_t>(open_);
    std::sort(first, staged_.end(), [&](const HitRecord& a, const HitRecord& b) {
      if (exact_.prims && a.t == b.t && a.prim != b.prim)
        if (const int order = exact_(rays_, ray, a.prim, b.prim)) return order < 0;
      return before(a, b);
    });
    if (detail::has_parts(soup_))
      for (auto h = first; h != staged_.end(); ++h) detail::part_to_face(soup_, h->prim, h->fan);
    open_ = staged_.size();
  }

  void finish(AllHits& out) const {
    const std::size_t n = start_.size();
    out.offsets.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) out.offsets[i + 1] = out.offsets[i] + count_[i];
    out.hits.resize(staged_.size());
    for (std::size_t i = 0; i < n; ++i)
      std::copy_n(staged_.begin() + static_cast<std::ptrdiff_t>(start_[i]), count_[i],
                  out.hits.begin() + static_cast<std::ptrdiff_t>(out.offsets[i]));
  }

 private:
  std::vector<HitRecord> staged_;
  std::vector<std::size_t> start_, count_;
  std::size_t open_ = 0;
  const Soup& soup_;
  const RayView& rays_;
  ExactOrder exact_;
};

template <class Soup, class Test>
void collect(const Soup& soup, detail::PrimKind kind, const RayView& rays, AllHits& out, const Options<Test>& options) {
  detail::check_rays(rays);  // before the per-ray bookkeeping is sized by rays.count
  Collector<Soup> collector(rays, soup, exact_order_of(soup, options.test));
  detail::submit(soup, kind, rays, nullptr, nullptr, options, {}, &collector);
  collector.finish(out);  // only now, so a throw above leaves `out` as it was
}

}  // namespace

void all_hits(const TriangleSoup& soup, const RayView& rays, AllHits& out, const TriangleOptions& options) {
  collect(soup, detail::PrimKind::triangles, rays, out, options);
}

void all_hits(const PolygonSoup& soup, const RayView& rays, AllHits& out, const PolygonOptions& options) {
  collect(soup, detail::PrimKind::polygons, rays, out, options);
}

}  // namespace polyhit
