#include "judging.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cstdio>

#include "exact/oracle.hpp"

namespace polyhit::fuzz {

unsigned thread_count(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

RayView slice(const RayView& r, std::size_t b, std::size_t e) {
  return {r.org_x + b, r.org_y + b, r.org_z + b, r.dir_x + b, r.dir_y + b, r.dir_z + b, r.tnear + b, r.tfar + b, e - b};
}

bool Results::same(const Results& o, std::size_t i) const {
  const auto bits = [](float x) { return std::bit_cast<std::uint32_t>(x); };
  return prim[i] == o.prim[i] && bits(t[i]) == bits(o.t[i]) && bits(u[i]) == bits(o.u[i]) && bits(v[i]) == bits(o.v[i]);
}

std::vector<TestRef> tests_for(bool polygons, const std::string& which) {
  std::vector<TestRef> out;
  const auto add = [&](auto t) {
    const TestTraits k = traits(t);
    out.push_back({std::string(to_string(t)), polygons, int(t), k.partitions_shared_edges, k.reports_barycentrics,
                   k.exact, k.even_odd_fill});
  };
  if (polygons) std::ranges::for_each(all_polygon_tests, add);
  else std::ranges::for_each(all_triangle_tests, add);
  if (which != "all") {
    std::erase_if(out, [&](const TestRef& t) { return t.name != which; });
    if (out.empty()) throw Error("--test: unknown " + std::string(polygons ? "polygon" : "triangle") + " test '" + which + "'");
  }
  return out;
}

std::vector<Isa> isas_for(const std::string& which) {
  if (which == "all") return supported_isas();
  const auto isa = parse_isa(which);
  if (!isa) throw Error("--isa: unknown ISA '" + which + "'");
  return {resolve_isa(*isa)};
}

AnySoup::AnySoup(const scenes::Mesh& m, bool polygons, float planarity_tolerance) {
  if (polygons) poly.emplace(m.positions, m.offsets, m.indices, planarity_tolerance);
  else tri.emplace(m.positions, m.indices);
}

std::string AnySoup::refusal(const TestRef& t) const {
  if (!t.polygon) return "";
  try {
    poly->prepare(PolygonTest(t.id));
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

void run_test(const AnySoup& soup, const TestRef& t, const RayView& rays, Results& out, Isa isa, unsigned threads,
              Model model) {
  parallel(rays.count, threads, [&](std::size_t b, std::size_t e) {
    if (t.polygon) {
      PolygonOptions o;
      o.test = PolygonTest(t.id), o.isa = isa, o.model = model;
      intersect(*soup.poly, slice(rays, b, e), out.view(b, e), o);
    } else {
      TriangleOptions o;
      o.test = TriangleTest(t.id), o.isa = isa, o.model = model;
      intersect(*soup.tri, slice(rays, b, e), out.view(b, e), o);
    }
  });
}

Model model_for(const std::string& which) {
  const auto model = parse_model(which);
  if (!model) throw Error("--model: unknown model '" + which + "' (auto, soup, blocks, embree)");
  return *model;
}

std::size_t model_mismatches(const AnySoup& soup, const TestRef& t, const RayView& rays, const Results& ours,
                             Model judged, Isa isa, unsigned threads) {
  const std::size_t prims = t.polygon ? soup.poly->size() : soup.tri->size();
  judged = choose_model(judged, prims);
  std::size_t bad = 0;
  for (Model m : {Model::soup, Model::blocks, Model::embree}) {
    if (m == judged) continue;
    Results other(rays.count);
    run_test(soup, t, rays, other, isa, threads, m);
    for (std::size_t i = 0; i < rays.count; ++i) bad += !other.same(ours, i);
  }
  return bad;
}

std::vector<int> claims(const scenes::Mesh& m, const RayView& rays, unsigned threads, const OccludedOne& occluded_one) {
  std::vector<int> n(rays.count, 0);
  std::vector<std::uint8_t> hit(rays.count);
  for (std::size_t f = 0; f < m.faces(); ++f) {
    scenes::Mesh one;
    one.positions = m.face(f);
    std::vector<std::uint32_t> idx(one.positions.size());
    for (std::uint32_t k = 0; k < idx.size(); ++k) idx[k] = k;
    one.add_face(idx);
    parallel(rays.count, threads, [&](std::size_t b, std::size_t e) {
      occluded_one(one, slice(rays, b, e), std::span<std::uint8_t>(hit.data() + b, e - b));
    });
    for (std::size_t i = 0; i < rays.count; ++i) n[i] += hit[i];
  }
  return n;
}

std::vector<int> claims(const scenes::Mesh& m, const TestRef& t, const RayView& rays, Isa isa, unsigned threads) {
  return claims(m, rays, threads, [&](const scenes::Mesh& one, const RayView& r, std::span<std::uint8_t> out) {
    if (t.polygon) {
      PolygonOptions o;
      o.test = PolygonTest(t.id), o.isa = isa;
      occluded(PolygonSoup(one.positions, one.offsets, one.indices), r, out, o);
    } else {
      TriangleOptions o;
      o.test = TriangleTest(t.id), o.isa = isa;
      occluded(TriangleSoup(one.positions, one.indices), r, out, o);
    }
  });
}

namespace {

Truth truth_of(const exact::RayResult& r) {
  Truth t{r.valid, r.closest >= 0, r.closest_is_tie, !r.valid || (r.margin >= 1e-4 && r.t_gap >= 1e-4),
          no_hit, 0, 0, 0, 0, 0};
  // per point (t value): one sheet, or as many as contain it strictly inside (a flat fold)
  for (std::size_t h = 0, inside = 0; h < r.hits.size(); ++h) {
    inside += r.hits[h].where == exact::Where::inside;
    if (h + 1 == r.hits.size() || r.hits[h + 1].t != r.hits[h].t) t.crossings += int(std::max<std::size_t>(1, inside)), inside = 0;
  }
  if (t.hit) {
    const exact::Hit& h = r.hits[static_cast<std::size_t>(r.closest)];
    t.prim = h.prim, t.t = h.t, t.u = h.u, t.v = h.v, t.winding = h.winding;
  }
  return t;
}

// K judgings of every ray in one pass: trace(i) gives ray i's K results, out[k][i] their truths.
template <std::size_t K, class Trace>
std::array<std::vector<Truth>, K> judge_rays_each(std::size_t n, unsigned threads, Trace&& trace) {
  std::array<std::vector<Truth>, K> out;
  for (auto& o : out) o.resize(n);
  parallel(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const std::array<exact::RayResult, K> r = trace(i);
      for (std::size_t k = 0; k < K; ++k) out[k][i] = truth_of(r[k]);
    }
  });
  return out;
}

template <class Trace>
std::vector<Truth> judge_rays(std::size_t n, unsigned threads, Trace&& trace) {
  return std::move(judge_rays_each<1>(n, threads, [&](std::size_t i) { return std::array{trace(i)}; })[0]);
}

}  // namespace

Oracle judge(const scenes::Mesh& m, const scenes::RaySet& rays, const AnySoup& soup, unsigned threads) {
  const auto exact_ray = [&](std::size_t i) {
    return exact::Ray{rays.origin(i), rays.direction(i), rays.tnear[i], rays.tfar[i]};
  };
  Oracle o;
  if (soup.tri) {
    std::vector<std::array<Vec3, 3>> tris;
    for (std::size_t f = 0; f < m.faces(); ++f) {
      const auto v = m.face(f);
      tris.push_back({v[0], v[1], v[2]});
    }
    o.nonzero = judge_rays(rays.size(), threads, [&](std::size_t i) { return exact::trace_triangles(tris, exact_ray(i)); });
    // the tie rule only changes rays whose closest hit is a tie (a boundary point, t at a
    // range end, or equal t): elsewhere that hit comes first in both
    o.perturbed = judge_rays(rays.size(), threads, [&](std::size_t i) {
      if (!o.nonzero[i].tie) return exact::RayResult{};
      return exact::trace_triangles(tris, exact_ray(i), false, exact::Ties::perturb);
    });
    for (std::size_t i = 0; i < rays.size(); ++i)
      if (!o.nonzero[i].tie) o.perturbed[i] = o.nonzero[i];
      else o.perturbed[i].crossings = o.nonzero[i].crossings, o.perturbed[i].clear = false;
    return o;
  }
  std::vector<exact::Polygon> polys;
  for (std::size_t f = 0; f < m.faces(); ++f) polys.push_back({m.face(f), soup.poly->normal(f), soup.poly->plane_point(f)});
  auto [nonzero, even_odd] = judge_rays_each<2>(
      rays.size(), threads, [&](std::size_t i) { return exact::trace_polygons_both_rules(polys, exact_ray(i)); });
  o.nonzero = std::move(nonzero), o.even_odd = std::move(even_odd);
  // the exact test's nonzero rule under its tie rule, which also gives u and v: where the
  // line meets no polygon's closed region in range (no hit, no tie), it is a miss there too
  o.perturbed = judge_rays(rays.size(), threads, [&](std::size_t i) {
    if (!o.nonzero[i].hit && !o.nonzero[i].tie) return exact::RayResult{o.nonzero[i].valid, {}, -1, false};
    return exact::trace_polygons(polys, exact_ray(i), exact::FillRule::nonzero, false, exact::Ties::perturb);
  });
  for (std::size_t i = 0; i < rays.size(); ++i)
    o.perturbed[i].crossings = o.nonzero[i].crossings, o.perturbed[i].clear = o.nonzero[i].clear && !o.nonzero[i].tie;
  return o;
}

void count_claims(const Truth& truth, int claims, std::size_t& cracks, std::size_t& double_hits) {
  if (!truth.valid) return;
  cracks += claims < truth.crossings;
  double_hits += claims > truth.crossings;
}

Verdict classify(const Truth& truth, bool hit, std::uint32_t prim) {
  if (!truth.valid) return hit ? Verdict::false_hit : Verdict::right;
  if (truth.tie) return Verdict::tie;
  if (hit && !truth.hit) return Verdict::false_hit;
  if (!hit && truth.hit) return Verdict::false_miss;
  if (hit && prim != truth.prim) return Verdict::wrong_prim;
  return Verdict::right;
}

bool counts_as_wrong(const TestRef& t, const Truth& truth, Verdict v) {
  if (t.exact) return v != Verdict::right;
  return truth.clear && v != Verdict::right && v != Verdict::tie;
}

const char* to_string(Verdict v) {
  static const char* names[] = {"right", "false_hit", "false_miss", "wrong_prim", "tie"};
  return names[int(v)];
}

Verdict Tally::add(const Truth& truth, bool hit, std::uint32_t prim, float t, const float* u, const float* v) {
  const Verdict verdict = classify(truth, hit, prim);
  ++rays;
  false_hit += verdict == Verdict::false_hit, false_miss += verdict == Verdict::false_miss,
      wrong_prim += verdict == Verdict::wrong_prim;
  if (hit && truth.hit && !truth.tie && prim == truth.prim) {
    ulps.push_back(exact::ulp_distance(t, truth.t));
    if (u && v)
      uv_ulps_max = std::max({uv_ulps_max, exact::ulp_distance(*u, static_cast<float>(truth.u)),
                              exact::ulp_distance(*v, static_cast<float>(truth.v))});
  }
  return verdict;
}

std::array<std::uint32_t, 3> Tally::ulp_quantiles() const {
  std::vector<std::uint32_t> u = ulps;
  std::sort(u.begin(), u.end());
  const auto q = [&](double p) { return u.empty() ? 0u : u[std::min(u.size() - 1, std::size_t(p * u.size()))]; };
  return {q(0.5), q(0.99), u.empty() ? 0u : u.back()};
}

Repro::Repro(const std::string& path) {
  if (path.empty()) return;
  out_.open(path);
  if (!out_) throw Error(path + ": cannot write the reproducer file");
}

bool Repro::admit(const std::string& key, bool clear) {
  if (clear || near_boundary_[key]++ < 100) return true;
  ++omitted;
  return false;
}

namespace {
std::string hex(float x) {
  char b[48];
  std::snprintf(b, sizeof b, "%a", static_cast<double>(x));
  return b;
}
}  // namespace

void Repro::write(const std::string& prims, const std::string& test, const std::string& isa,
                  const std::string& workload, const scenes::RaySet& rays, std::size_t i, const scenes::Mesh& m,
                  const Truth& truth, std::uint32_t claimed, Verdict verdict) {
  if (!enabled()) return;
  std::vector<std::uint32_t> faces;
  if (truth.hit) faces.push_back(truth.prim);
  if (claimed != no_hit && claimed != truth.prim) faces.push_back(claimed);
  out_ << "polyhit-repro 1\nprims " << prims << "\ntest " << test << "\nisa " << isa << "\nworkload " << workload
       << "\nwhy " << to_string(verdict) << (truth.clear ? "(clear)" : "(near-boundary)") << "\nray "
       << hex(rays.ox[i]) << ' ' << hex(rays.oy[i]) << ' ' << hex(rays.oz[i]) << ' ' << hex(rays.dx[i]) << ' '
       << hex(rays.dy[i]) << ' ' << hex(rays.dz[i]) << ' ' << hex(rays.tnear[i]) << ' ' << hex(rays.tfar[i]) << '\n';
  for (std::uint32_t f : faces) {
    const auto poly = m.face(f);
    out_ << "prim " << f << ' ' << poly.size();
    for (const Vec3& p : poly) out_ << ' ' << hex(p.x) << ' ' << hex(p.y) << ' ' << hex(p.z);
    out_ << '\n';
  }
  out_ << '\n' << std::flush;
  ++written;
}

}  // namespace polyhit::fuzz
