#include "sweep.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>

#include "embree/embree_scene.hpp"
#include "exact/oracle.hpp"
#include "fuzz/judging.hpp"
#include "points.hpp"
#include "polyhit/polygon/winding_angle.hpp"
#include "io/output_file.hpp"

namespace polyhit::sweep {

namespace {

using fuzz::Results;
using fuzz::TestRef;
using fuzz::Truth;
using fuzz::Verdict;

// One line of the output: one test (or Embree mode) on one ISA at one sweep point.
struct Record {
  std::string sweep, param, label, test, isa;
  double value = 0, distance = 0;
  bool embree = false;
  fuzz::Tally tally;
  std::size_t hits = 0, clear_wrong = 0, nan_outputs = 0, cross_isa_mismatch = 0, model_mismatch = 0;
  bool claims_counted = false;
  std::size_t cracks = 0, double_hits = 0;
  std::string refused;
  double ns_per_test = -1;
  std::vector<double> angle_error;  // winding_angle: |sum - 2 pi round(sum / 2 pi)| per ray, in radians
  bool exactly_concave = false, default_refuses = false, has_flags = false;
  bool exact = false;  // the exact test: held to every ray, and to 1 ulp
};

// Nanoseconds per ray-primitive test of `run` (which makes `tests` of them): best of three.
template <class Run>
double ns_per_test(std::size_t tests, Run&& run) {
  double best = 1e30;
  for (int k = 0; k < 3; ++k) {
    const auto t0 = std::chrono::steady_clock::now();
    run();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return 1e9 * best / double(tests);
}

bool has_nan(const Results& r, std::size_t i) { return std::isnan(r.t[i]) || std::isnan(r.u[i]) || std::isnan(r.v[i]); }

// Counts the results of rays [0, n) into the record, against the oracle.
void tally(Record& rec, const TestRef& test, const Results& res, const std::vector<Truth>& truth,
           const std::vector<int>* claimed) {
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Truth& tr = truth[i];
    const Verdict v = rec.tally.add(tr, res.hit(i), res.prim[i], res.t[i], &res.u[i], &res.v[i]);
    rec.hits += res.hit(i);
    rec.clear_wrong += fuzz::counts_as_wrong(test, tr, v);
    rec.nan_outputs += has_nan(res, i);
    if (claimed) fuzz::count_claims(tr, (*claimed)[i], rec.cracks, rec.double_hits);
  }
  if (claimed) rec.claims_counted = true;
}

// A reproducer for every clear wrong answer: on the scalar path, or where an ISA differs from it.
void write_clear_wrong(fuzz::Repro& repro, bool polygons, const TestRef& test, Isa isa, const std::string& where,
                       const fuzz::Case& c, const std::vector<Truth>& truth, const Results& ours, const Results& scalar) {
  if (!repro.enabled()) return;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Verdict v = fuzz::classify(truth[i], ours.hit(i), ours.prim[i]);
    if (!fuzz::counts_as_wrong(test, truth[i], v)) continue;
    if (isa != Isa::scalar && ours.same(scalar, i)) continue;
    repro.write(polygons ? "polygons" : "triangles", test.name, std::string(to_string(isa)), where, c.rays, i, c.mesh,
                truth[i], ours.prim[i], v);
  }
}

// winding_angle's own angle sum (the kernel's code, on the scalar path) at the hit point on
// the aimed polygon's plane (found in double, rounded to float), against the nearest whole
// number of turns; wrong whole numbers show up as the test's false hits and misses.
std::vector<double> angle_errors(const fuzz::Case& c, const PolygonSoup& soup, const std::vector<std::uint32_t>& aimed) {
  std::vector<double> out;
  for (std::size_t i = 0; i < c.rays.size(); ++i) {
    const std::uint32_t f = aimed[i];
    const Vec3 n = soup.normal(f), cen = soup.plane_point(f), o = c.rays.origin(i), d = c.rays.direction(i);
    const double nd = double(n.x) * d.x + double(n.y) * d.y + double(n.z) * d.z;
    if (nd == 0) continue;
    const double t = (double(n.x) * (double(cen.x) - o.x) + double(n.y) * (double(cen.y) - o.y) +
                      double(n.z) * (double(cen.z) - o.z)) / nd;
    const simd::V3<float> p{{float(double(o.x) - cen.x + t * d.x), float(double(o.y) - cen.y + t * d.y),
                             float(double(o.z) - cen.z + t * d.z)}};
    const auto poly = soup.polygon(f);
    const auto vertex = [&](int k, int axis) {
      const Vec3 v = poly[std::size_t(k) % poly.size()];
      return component(v, axis) - component(cen, axis);
    };
    const float sum = polygon::WindingAngle::angle_sum<simd::scalar_arch>(
        simd::v3(n), soup.normal_length(f), p, int(poly.size()), vertex, [](int) { return true; });
    // the sum's distance to the nearest multiple of 2 pi: a sum of signed angles around a
    // closed polygon is exactly 2 pi w for any P off the boundary, so this is its accumulated error
    const double turns = double(sum) / (2 * std::numbers::pi);
    out.push_back(std::abs(turns - std::round(turns)) * 2 * std::numbers::pi);
  }
  return out;
}

nlohmann::json to_json(const Record& r) {
  nlohmann::json j = {{"sweep", r.sweep}, {"param", r.param}, {"value", r.value}, {"label", r.label},
                      {"test", r.test},   {"isa", r.isa},     {"embree", r.embree}};
  if (r.distance > 0) j["distance"] = r.distance;
  if (r.has_flags) j["exactly_concave"] = r.exactly_concave, j["default_planarity_refuses"] = r.default_refuses;
  if (!r.refused.empty()) {
    j["refused"] = r.refused;
    return j;
  }
  const auto q = r.tally.ulp_quantiles();
  j["rays"] = r.tally.rays;
  j["hits"] = r.hits;
  j["false_hit"] = r.tally.false_hit;
  j["false_miss"] = r.tally.false_miss;
  j["wrong_prim"] = r.tally.wrong_prim;
  j["clear_wrong"] = r.clear_wrong;
  j["cracks"] = r.claims_counted ? nlohmann::json(r.cracks) : nlohmann::json(nullptr);
  j["double_hits"] = r.claims_counted ? nlohmann::json(r.double_hits) : nlohmann::json(nullptr);
  j["t_ulps"] = {{"median", q[0]}, {"p99", q[1]}, {"max", q[2]}};
  j["nan_outputs"] = r.nan_outputs;
  if (!r.embree) j["cross_isa_mismatch"] = r.cross_isa_mismatch, j["model_mismatch"] = r.model_mismatch;
  if (r.ns_per_test >= 0) j["ns_per_test"] = r.ns_per_test;
  if (!r.angle_error.empty()) {
    std::vector<double> e = r.angle_error;
    std::sort(e.begin(), e.end());
    j["angle_error_rad"] = {{"median", e[e.size() / 2]}, {"p99", e[std::min(e.size() - 1, e.size() * 99 / 100)]},
                            {"max", e.back()}};
  }
  return j;
}

// The documented guarantees, checked on every record; returns the violations.
std::vector<std::string> violations(const std::vector<Record>& records) {
  std::vector<std::string> out;
  for (const Record& r : records) {
    const std::string where = r.sweep + " " + r.label + " " + r.test + "/" + r.isa + ": ";
    if (!r.refused.empty()) {
      continue;
    }
    if (r.nan_outputs) out.push_back(where + std::to_string(r.nan_outputs) + " NaN outputs");
    if (r.embree) continue;
    if (r.cross_isa_mismatch) out.push_back(where + std::to_string(r.cross_isa_mismatch) + " results differ from scalar");
    if (r.model_mismatch)
      out.push_back(where + std::to_string(r.model_mismatch) + " results differ between scene models");
    if (r.exact) {
      if (r.clear_wrong) out.push_back(where + std::to_string(r.clear_wrong) + " wrong answers");
      const auto ulp = r.tally.ulp_quantiles();
      if (ulp[2] > 1 || r.tally.uv_ulps_max > 1)
        out.push_back(where + "t within " + std::to_string(ulp[2]) + " ulps, u and v within " +
                      std::to_string(r.tally.uv_ulps_max) + ": more than 1 ulp from exact");
    }
    const bool partitions = (r.sweep == "shared-edges" && (r.test == "watertight" || r.test == "exact")) ||
                            (r.sweep == "poly-shared-edges" && (r.test == "winding" || r.test == "exact"));
    if (partitions && (r.cracks || r.double_hits))
      out.push_back(where + std::to_string(r.cracks) + " cracks, " + std::to_string(r.double_hits) + " double hits");
    if (r.sweep == "sliver" && r.label == "collinear" && r.hits)
      out.push_back(where + std::to_string(r.hits) + " hits on zero-area triangles");
    if ((r.sweep == "poly-self-intersecting" && (r.test == "crossing" || r.test == "winding")) ||
        (r.sweep == "poly-vertex-on-ray" && (r.test == "crossing" || r.test == "winding")))
      if (r.clear_wrong) out.push_back(where + std::to_string(r.clear_wrong) + " wrong answers away from the boundary");
  }
  // the convex-only tests refuse polygons that are concave by exact orientation
  for (const Record& r : records)
    if (r.sweep == "poly-concave" && !r.embree && r.exactly_concave && r.refused.empty()) {
      const auto t = parse_test<PolygonTest>(r.test);
      if (t && needs_convex(*t)) out.push_back("poly-concave " + r.label + " " + r.test + "/" + r.isa + ": accepted a concave polygon");
    }
  return out;
}

void print(const std::vector<Record>& records, const std::string& isa) {
  std::string sweep;
  for (const Record& r : records) {
    if (!r.embree && r.isa != isa) continue;
    if (r.sweep != sweep) {
      sweep = r.sweep;
      std::printf("\n== %s (rows: %s and Embree; every ISA gives the same results unless cross_isa says otherwise)\n",
                  sweep.c_str(), isa.c_str());
      std::printf("%-14s %-16s %7s %7s %7s %7s %7s %6s %6s %6s %7s %8s %s\n", r.param.c_str(), "test", "rays", "f_hit",
                  "f_miss", "w_prim", "clear_w", "crack", "dbl", "ulp50", "ulp99", "ulpmax", "note");
    }
    if (!r.refused.empty()) {
      std::printf("%-14s %-16s refused: %s\n", r.label.c_str(), r.test.c_str(), r.refused.c_str());
      continue;
    }
    const auto q = r.tally.ulp_quantiles();
    std::string note;
    if (r.ns_per_test >= 0) note += " " + std::to_string(r.ns_per_test).substr(0, 6) + " ns/test";
    if (!r.angle_error.empty()) {
      double mx = 0;
      for (double e : r.angle_error) mx = std::max(mx, e);
      char b[48];
      std::snprintf(b, sizeof b, " angle err max %.2e rad", mx);
      note += b;
    }
    if (r.cross_isa_mismatch) note += " cross_isa " + std::to_string(r.cross_isa_mismatch);
    if (r.model_mismatch) note += " models " + std::to_string(r.model_mismatch);
    std::printf("%-14s %-16s %7zu %7zu %7zu %7zu %7zu %6s %6s %6u %7u %8u%s\n", r.label.c_str(), r.test.c_str(),
                r.tally.rays, r.tally.false_hit, r.tally.false_miss, r.tally.wrong_prim, r.clear_wrong,
                r.claims_counted ? std::to_string(r.cracks).c_str() : "-",
                r.claims_counted ? std::to_string(r.double_hits).c_str() : "-", q[0], q[1], q[2], note.c_str());
  }
}

}  // namespace

int run(const Args& a) {
  std::vector<std::string> sweeps = sweep_names();
  if (a.sweep != "all") {
    if (std::find(sweeps.begin(), sweeps.end(), a.sweep) == sweeps.end()) make_sweep(a.sweep, 0, 0);  // throws the message
    sweeps = {a.sweep};
  }
  if (a.rays == 0) throw Error("--rays: needs at least one ray per point");
  embree::init_device();
  const auto isas = fuzz::isas_for(a.isa);
  const Model model = fuzz::model_for(a.model);
  const unsigned threads = fuzz::thread_count(a.threads);
  const bool tty = isatty(2);
  const auto start = std::chrono::steady_clock::now();
  std::vector<Record> records;
  fuzz::Repro repro(a.repro);
  for (const std::string& name : sweeps) {
    const bool polygons = is_polygon_sweep(name);
    const auto tests = fuzz::tests_for(polygons, "all");
    const std::vector<Point> points = make_sweep(name, a.rays, a.seed);
    for (std::size_t pi = 0; pi < points.size(); ++pi) {
      const Point& p = points[pi];
      if (tty)
        std::fprintf(stderr, "\r[sweep] %-24s point %2zu/%zu (%s)   %5.0f s   ", name.c_str(), pi + 1, points.size(),
                     p.label.c_str(), std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      std::map<std::string, Record> at;  // by test/isa, summed over the point's cases
      const auto record = [&](const std::string& test, const std::string& isa, bool emb) -> Record& {
        Record& r = at[test + "/" + isa];
        r.sweep = name, r.param = p.param, r.label = p.label, r.value = p.value, r.distance = p.distance;
        r.test = test, r.isa = isa, r.embree = emb;
        if (name == "poly-concave" || name == "poly-nonplanar")
          r.has_flags = true, r.exactly_concave = p.exactly_concave, r.default_refuses = p.default_refuses;
        return r;
      };
      std::vector<std::string> order;  // tests in a stable order
      for (const fuzz::Case& c : p.cases) {
        const fuzz::AnySoup soup(c.mesh, polygons, p.planarity_tolerance);
        const fuzz::Oracle oracle = fuzz::judge(c.mesh, c.rays, soup, threads);
        const RayView rays = c.rays.view();
        const std::size_t n = c.rays.size();
        const bool claims = p.count_claims && c.single_crossing;
        for (const TestRef& t : tests) {
          const std::string refusal = soup.refusal(t);
          Results scalar(n);
          if (refusal.empty()) fuzz::run_test(soup, t, rays, scalar, Isa::scalar, threads, model);
          std::vector<double> angles;
          if (refusal.empty() && !p.aimed_face.empty() && t.name == "winding_angle")
            angles = angle_errors(c, *soup.poly, p.aimed_face);
          for (Isa isa : isas) {
            Record& r = record(t.name, std::string(to_string(isa)), false);
            if (!refusal.empty()) {
              r.refused = refusal;
              continue;
            }
            Results ours(n);
            if (isa == Isa::scalar) ours = scalar;
            else fuzz::run_test(soup, t, rays, ours, isa, threads, model);
            for (std::size_t i = 0; i < n; ++i) r.cross_isa_mismatch += !ours.same(scalar, i);
            r.model_mismatch += fuzz::model_mismatches(soup, t, rays, ours, model, isa, threads);
            std::vector<int> claimed;
            if (claims) claimed = fuzz::claims(c.mesh, t, rays, isa, threads);
            tally(r, t, ours, oracle.for_test(t), claims ? &claimed : nullptr);
            r.exact = t.exact;
            write_clear_wrong(repro, polygons, t, isa, name + "/" + p.label, c, oracle.for_test(t), ours, scalar);
            r.angle_error.insert(r.angle_error.end(), angles.begin(), angles.end());
            if (p.timed)  // one thread
              r.ns_per_test = ns_per_test(n * c.mesh.faces(), [&] { fuzz::run_test(soup, t, rays, ours, isa, 1); });
          }
        }
        for (const embree::Mode mode : {embree::Mode::normal, embree::Mode::robust}) {
          const embree::Shape shape = polygons ? embree::Shape::polygons : embree::Shape::triangles;
          const std::string test = std::string("embree-") + embree::to_string(mode);
          Record& r = record(test, "embree", true);
          const embree::Scene scene(c.mesh, shape, mode);
          if (!std::all_of(scene.included().begin(), scene.included().end(), [](bool b) { return b; })) {
            r.refused = "Embree is not given self-intersecting or degenerate polygons";
            continue;
          }
          Results emb(n);
          fuzz::parallel(n, threads, [&](std::size_t b, std::size_t e) {
            scene.intersect(fuzz::slice(rays, b, e), emb.view(b, e), embree::Api::sixteen);
          });
          std::vector<int> claimed;
          if (claims)
            claimed = fuzz::claims(c.mesh, rays, 1, [&](const scenes::Mesh& one, const RayView& r1, std::span<std::uint8_t> out) {
              embree::Scene(one, shape, mode).occluded(r1, out, embree::Api::sixteen);
            });
          tally(r, TestRef{test, polygons, -1, false, false}, emb, oracle.nonzero, claims ? &claimed : nullptr);
          if (p.timed)
            r.ns_per_test = ns_per_test(n * c.mesh.faces(), [&] { scene.intersect(rays, emb.view(0, n), embree::Api::sixteen); });
        }
      }
      // keep polyhit's tests in their order, then Embree
      for (const TestRef& t : tests)
        for (Isa isa : isas) records.push_back(at[t.name + "/" + std::string(to_string(isa))]);
      for (const char* m : {"embree-default", "embree-robust"}) records.push_back(at[std::string(m) + "/embree"]);
    }
  }
  if (tty) std::fprintf(stderr, "\r%100s\r", "");
  print(records, std::string(to_string(isas.back())));
  const std::vector<std::string> bad = violations(records);
  for (const std::string& v : bad) std::printf("guarantee failed: %s\n", v.c_str());
  if (!a.repro.empty()) std::printf("%zu reproducers in %s\n", repro.written, a.repro.c_str());
  std::printf("%zu records over %zu sweeps, %zu rays per point; guarantees: %s\n", records.size(), sweeps.size(), a.rays,
              bad.empty() ? "all hold" : (std::to_string(bad.size()) + " failed").c_str());
  if (!a.json.empty()) {
    nlohmann::json j;
    j["sweeps"] = sweeps;
    j["rays_per_point"] = a.rays;
    j["seed"] = a.seed;
    j["best_isa"] = std::string(to_string(best_isa()));
    j["records"] = nlohmann::json::array();
    for (const Record& r : records) j["records"].push_back(to_json(r));
    j["guarantees"] = {{"pass", bad.empty()}, {"failed", bad}};
    io::OutputFile file(a.json);  // whole or not at all, with the stream and the rename checked
    file.stream() << j.dump(1) << '\n';
    file.commit();
  }
  return a.check && !bad.empty() ? 1 : 0;
}

}  // namespace polyhit::sweep
