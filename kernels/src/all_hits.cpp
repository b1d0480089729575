#include "polyhit/all_hits.hpp"

#include <algorithm>

#include "submit.hpp"

namespace polyhit {

detail::HitSink::~HitSink() = default;

namespace {

bool before(const HitRecord& a, const HitRecord& b) {
  if (a.t != b.t) return a.t < b.t;
  if (a.prim != b.prim) return a.prim < b.prim;
  return a.fan < b.fan;
}

// Rays arrive in the drivers' order (bucketed by axis), each one's hits together: they
// are staged (as faces, for a soup of parts: detail::part_to_face), sorted per ray, and
// laid out in ray order at the end.
template <class Soup>
class Collector final : public detail::HitSink {
 public:
  Collector(std::size_t rays, const Soup& soup) : start_(rays, 0), count_(rays, 0), soup_(soup) {}

  void add(std::size_t, const HitRecord& hit) override {
    staged_.push_back(hit);
    if (detail::has_parts(soup_)) detail::part_to_face(soup_, staged_.back().prim, staged_.back().fan);
  }
  void end_ray(std::size_t ray) override {
    start_[ray] = open_;
    count_[ray] = staged_.size() - open_;
    std::sort(staged_.begin() + static_cast<std::ptrdiff_t>(open_), staged_.end(), before);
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
};

template <class Soup, class Test>
void collect(const Soup& soup, detail::PrimKind kind, const RayView& rays, AllHits& out, const Options<Test>& options) {
  detail::check_rays(rays);  // before the per-ray bookkeeping is sized by rays.count
  Collector<Soup> collector(rays.count, soup);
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
