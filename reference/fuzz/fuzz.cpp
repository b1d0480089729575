#include "fuzz.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "embree/embree_scene.hpp"
#include "exact/oracle.hpp"
#include "polyhit/polyhit.hpp"
#include "io/obj.hpp"
#include "workloads.hpp"

namespace polyhit::fuzz {

namespace {

using Clock = std::chrono::steady_clock;

// ---- small helpers ----

unsigned thread_count(unsigned requested) {
  return requested ? requested : std::max(1u, std::thread::hardware_concurrency());
}

// Runs f(begin, end) over [0, n) in `threads` contiguous slices.
template <class F>
void parallel(std::size_t n, unsigned threads, F&& f) {
  if (threads <= 1 || n < 1024) return f(std::size_t{0}, n);
  std::vector<std::thread> pool;
  const std::size_t step = (n + threads - 1) / threads;
  for (unsigned k = 0; k < threads; ++k) {
    const std::size_t b = k * step, e = std::min(n, b + step);
    if (b < e) pool.emplace_back([&, b, e] { f(b, e); });
  }
  for (auto& t : pool) t.join();
}

RayView slice(const RayView& r, std::size_t b, std::size_t e) {
  return {r.org_x + b, r.org_y + b, r.org_z + b, r.dir_x + b, r.dir_y + b, r.dir_z + b, r.tnear + b, r.tfar + b, e - b};
}

struct Results {
  std::vector<float> t, u, v;
  std::vector<std::uint32_t> prim;
  explicit Results(std::size_t n = 0) : t(n), u(n), v(n), prim(n) {}
  HitView view(std::size_t b, std::size_t e) { return {t.data() + b, u.data() + b, v.data() + b, prim.data() + b, nullptr, e - b}; }
  bool hit(std::size_t i) const { return prim[i] != no_hit; }
};

std::string hex(float x) {
  char b[48];
  std::snprintf(b, sizeof b, "%a", static_cast<double>(x));
  return b;
}

// A progress line on a terminal; silent otherwise.
class Progress {
 public:
  explicit Progress(std::size_t total) : total_(total), tty_(isatty(1)), start_(Clock::now()) {}
  void step(const std::string& what, std::size_t done) {
    if (!tty_) return;
    const double s = std::chrono::duration<double>(Clock::now() - start_).count();
    const double rate = s > 0 ? done / s : 0;
    std::printf("\r[fuzz] %-40s %9zu/%zu rays  %.2f M rays/s  ETA %4.0f s   ", what.c_str(), done, total_, rate / 1e6,
                rate > 0 ? (total_ - done) / rate : 0.0);
    std::fflush(stdout);
  }
  void done() {
    if (tty_) std::printf("\r%120s\r", "");
  }

 private:
  std::size_t total_;
  bool tty_;
  Clock::time_point start_;
};

// ---- what the exact oracle says a test should return ----

struct Truth {
  bool valid;
  bool hit;
  bool tie;    // the tie rule decides: boundary point, t at tnear/tfar, or equal t
  bool clear;  // margin and t gap >= 10^-4: far enough from every boundary for float tests to agree
  std::uint32_t prim;
  float t;
  double u, v;
};

template <class Trace>
std::vector<Truth> judge(std::size_t n, unsigned threads, Trace&& trace) {
  std::vector<Truth> out(n);
  parallel(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const exact::RayResult r = trace(i);
      Truth t{r.valid, r.closest >= 0, r.closest_is_tie, !r.valid || (r.margin >= 1e-4 && r.t_gap >= 1e-4),
              no_hit, 0, 0, 0};
      if (t.hit) {
        const exact::Hit& h = r.hits[static_cast<std::size_t>(r.closest)];
        t.prim = h.prim, t.t = h.t, t.u = h.u, t.v = h.v;
      }
      out[i] = t;
    }
  });
  return out;
}

// ---- one row of the table ----

struct Row {
  std::string prims, test, isa, workload;
  std::size_t rays = 0, ours_hits = 0, embree_hits = 0, agree = 0, judged = 0, judged_agree = 0;
  std::size_t ours_right = 0, embree_right = 0, both_wrong = 0, boundary = 0;
  std::size_t ours_false_hit = 0, ours_false_miss = 0, ours_wrong_prim = 0;
  std::size_t embree_false_hit = 0, embree_false_miss = 0, embree_wrong_prim = 0;
  std::vector<std::uint32_t> ulps;
  double uv_abs_max = 0;
  std::size_t cross_isa_mismatch = 0, cracks = 0, double_hits = 0;
  bool watertight_claimed = false, uv_reported = false, embree_compared = true;
  double threshold = 0;
  std::string skipped;

  double agreement() const { return judged ? double(judged_agree) / judged : 1.0; }
  // median, p99 and max of the t errors in ulps
  std::array<std::uint32_t, 3> ulp_quantiles() const {
    std::vector<std::uint32_t> u = ulps;
    std::sort(u.begin(), u.end());
    const auto q = [&](double p) { return u.empty() ? 0u : u[std::min(u.size() - 1, std::size_t(p * u.size()))]; };
    return {q(0.5), q(0.99), u.empty() ? 0u : u.back()};
  }
  bool failed() const {
    if (!skipped.empty()) return false;
    return cross_isa_mismatch > 0 || (watertight_claimed && (cracks > 0 || double_hits > 0)) ||
           (embree_compared && agreement() < threshold);
  }
};

enum class Verdict { right, false_hit, false_miss, wrong_prim, tie };

Verdict classify(const Truth& truth, bool hit, std::uint32_t prim) {
  if (!truth.valid) return hit ? Verdict::false_hit : Verdict::right;
  if (truth.tie) return Verdict::tie;
  if (hit && !truth.hit) return Verdict::false_hit;
  if (!hit && truth.hit) return Verdict::false_miss;
  if (hit && prim != truth.prim) return Verdict::wrong_prim;
  return Verdict::right;
}

void count(Verdict v, std::size_t& fh, std::size_t& fm, std::size_t& wp) {
  fh += v == Verdict::false_hit, fm += v == Verdict::false_miss, wp += v == Verdict::wrong_prim;
}

// The documented threshold for agreement with Embree: counted on the clear rays only
// (margin and t gap >= 10^-4, see exact/oracle.hpp), where two correct float tests can
// differ only through a gross error, and with the disagreements the oracle settles in
// polyhit's favour counted as agreement (Embree's own cracks must not fail polyhit).
// Closer to an edge the answer is decided by rounding, and the oracle alone judges it.
double threshold_for(const std::string&) { return 0.999; }

// ---- reproducers ----

// Every ray polyhit gets wrong on a clear case is written; near-boundary ones (decided
// by rounding, and there by the thousand on the edge workloads) up to 100 per test and
// workload. Only the scalar result is written unless an ISA differs from it.
struct Repro {
  std::ofstream out;
  std::size_t written = 0, omitted = 0;
  std::map<std::string, std::size_t> near_boundary;
  bool admit(const std::string& key, bool clear) {
    if (clear) return true;
    if (near_boundary[key]++ < 100) return true;
    ++omitted;
    return false;
  }
  void write(const std::string& prims, const std::string& test, const std::string& isa, const std::string& workload,
             const scenes::RaySet& rays, std::size_t i, const scenes::Mesh& m, const std::vector<std::uint32_t>& faces,
             const std::string& why) {
    if (!out) return;
    out << "polyhit-repro 1\nprims " << prims << "\ntest " << test << "\nisa " << isa << "\nworkload " << workload
        << "\nwhy " << why << "\nray " << hex(rays.ox[i]) << ' ' << hex(rays.oy[i]) << ' ' << hex(rays.oz[i]) << ' '
        << hex(rays.dx[i]) << ' ' << hex(rays.dy[i]) << ' ' << hex(rays.dz[i]) << ' ' << hex(rays.tnear[i]) << ' '
        << hex(rays.tfar[i]) << '\n';
    for (std::uint32_t f : faces) {
      const auto poly = m.face(f);
      out << "prim " << f << ' ' << poly.size();
      for (const Vec3& p : poly) out << ' ' << hex(p.x) << ' ' << hex(p.y) << ' ' << hex(p.z);
      out << '\n';
    }
    out << '\n';
    ++written;
  }
};

// ---- per test kind ----

struct TestRef {
  std::string name;
  bool polygon;
  int id;
  bool watertight;  // documented to partition shared edges and vertices
  bool reports_uv;
};

std::vector<TestRef> tests_for(bool polygons, const std::string& which) {
  std::vector<TestRef> out;
  if (!polygons) {
    for (TriangleTest t : all_triangle_tests)
      out.push_back({std::string(to_string(t)), false, int(t), t == TriangleTest::watertight, true});
  } else {
    for (PolygonTest t : all_polygon_tests)
      out.push_back({std::string(to_string(t)), true, int(t), t == PolygonTest::winding, reports_barycentrics(t)});
  }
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

// The test's soup over the case, or an error message when it refuses the scene.
struct AnySoup {
  std::optional<TriangleSoup> tri;
  std::optional<PolygonSoup> poly;
};

void run_test(const AnySoup& soup, const TestRef& t, const RayView& rays, Results& out, Isa isa, unsigned threads) {
  parallel(rays.count, threads, [&](std::size_t b, std::size_t e) {
    if (t.polygon) {
      PolygonOptions o;
      o.test = PolygonTest(t.id), o.isa = isa;
      intersect(*soup.poly, slice(rays, b, e), out.view(b, e), o);
    } else {
      TriangleOptions o;
      o.test = TriangleTest(t.id), o.isa = isa;
      intersect(*soup.tri, slice(rays, b, e), out.view(b, e), o);
    }
  });
}

// Per-ray count of primitives that accept the ray (one occluded query per primitive).
std::vector<int> claims(const scenes::Mesh& m, const TestRef& t, const RayView& rays, Isa isa, unsigned threads) {
  std::vector<int> n(rays.count, 0);
  std::vector<std::uint8_t> hit(rays.count);
  for (std::size_t f = 0; f < m.faces(); ++f) {
    scenes::Mesh one;
    one.positions = m.face(f);
    std::vector<std::uint32_t> idx(one.positions.size());
    for (std::uint32_t k = 0; k < idx.size(); ++k) idx[k] = k;
    one.add_face(idx);
    parallel(rays.count, threads, [&](std::size_t b, std::size_t e) {
      std::span<std::uint8_t> out(hit.data() + b, e - b);
      if (t.polygon) {
        PolygonOptions o;
        o.test = PolygonTest(t.id), o.isa = isa;
        occluded(PolygonSoup(one.positions, one.offsets, one.indices), slice(rays, b, e), out, o);
      } else {
        TriangleOptions o;
        o.test = TriangleTest(t.id), o.isa = isa;
        occluded(TriangleSoup(one.positions, one.indices), slice(rays, b, e), out, o);
      }
    });
    for (std::size_t i = 0; i < rays.count; ++i) n[i] += hit[i];
  }
  return n;
}

void print_table(const std::vector<Row>& rows) {
  std::printf("%-9s %-16s %-7s %-17s %9s %7s %8s %9s | %6s %6s %6s %6s | %6s %6s %6s | %6s %6s %6s | %5s %5s %6s %5s %5s %s\n",
              "prims", "test", "isa", "workload", "rays", "ours%", "embree%", "agree%", "ours_r", "emb_r", "both_w",
              "bound", "o_fh", "o_fm", "o_wp", "e_fh", "e_fm", "e_wp", "ulp50", "ulp99", "ulpmax", "crack", "dbl",
              "status");
  for (const Row& r : rows) {
    if (!r.skipped.empty()) {
      std::printf("%-9s %-16s %-7s %-17s skipped: %s\n", r.prims.c_str(), r.test.c_str(), r.isa.c_str(),
                  r.workload.c_str(), r.skipped.c_str());
      continue;
    }
    const auto ulp = r.ulp_quantiles();
    const auto pct = [&](std::size_t x) { return r.rays ? 100.0 * double(x) / double(r.rays) : 0.0; };
    std::printf("%-9s %-16s %-7s %-17s %9zu %7.2f %8.2f %9.4f | %6zu %6zu %6zu %6zu | %6zu %6zu %6zu | %6zu %6zu %6zu | "
                "%5u %5u %6u %5s %5s %s\n",
                r.prims.c_str(), r.test.c_str(), r.isa.c_str(), r.workload.c_str(), r.rays, pct(r.ours_hits),
                r.embree_compared ? pct(r.embree_hits) : 0.0, r.embree_compared ? 100 * r.agreement() : 0.0,
                r.ours_right, r.embree_right, r.both_wrong, r.boundary, r.ours_false_hit, r.ours_false_miss,
                r.ours_wrong_prim, r.embree_false_hit, r.embree_false_miss, r.embree_wrong_prim, ulp[0], ulp[1],
                ulp[2], r.watertight_claimed ? std::to_string(r.cracks).c_str() : "-",
                r.watertight_claimed ? std::to_string(r.double_hits).c_str() : "-", r.failed() ? "FAIL" : "ok");
  }
}

nlohmann::json to_json(const Row& r) {
  nlohmann::json j = {{"prims", r.prims}, {"test", r.test}, {"isa", r.isa}, {"workload", r.workload}};
  if (!r.skipped.empty()) {
    j["skipped"] = r.skipped;
    return j;
  }
  j["rays"] = r.rays;
  j["ours_hits"] = r.ours_hits;
  j["embree_hits"] = r.embree_compared ? nlohmann::json(r.embree_hits) : nlohmann::json(nullptr);
  j["agree"] = r.embree_compared ? nlohmann::json(r.agree) : nlohmann::json(nullptr);
  j["agreement_away_from_boundary"] = r.agreement();
  j["agreement_threshold"] = r.threshold;
  j["disagree"] = {{"ours_right", r.ours_right}, {"embree_right", r.embree_right}, {"both_wrong", r.both_wrong},
                   {"boundary", r.boundary}};
  j["ours_vs_exact"] = {{"false_hit", r.ours_false_hit}, {"false_miss", r.ours_false_miss},
                        {"wrong_prim", r.ours_wrong_prim}};
  j["embree_vs_exact"] = {{"false_hit", r.embree_false_hit}, {"false_miss", r.embree_false_miss},
                          {"wrong_prim", r.embree_wrong_prim}};
  const auto ulp = r.ulp_quantiles();
  j["t_ulps"] = {{"median", ulp[0]}, {"p99", ulp[1]}, {"max", ulp[2]}};
  j["uv_abs_max"] = r.uv_reported ? nlohmann::json(r.uv_abs_max) : nlohmann::json(nullptr);
  j["cross_isa_mismatch"] = r.cross_isa_mismatch;
  j["cracks"] = r.watertight_claimed ? nlohmann::json(r.cracks) : nlohmann::json(nullptr);
  j["double_hits"] = r.watertight_claimed ? nlohmann::json(r.double_hits) : nlohmann::json(nullptr);
  j["pass"] = !r.failed();
  return j;
}

}  // namespace

int run(const Args& a) {
  const bool polygons = a.prims == "polygons";
  if (!polygons && a.prims != "triangles") throw Error("--prims: 'triangles' or 'polygons', not '" + a.prims + "'");
  embree::Mode mode;
  embree::Api api;
  if (!embree::parse(a.embree_mode, mode)) throw Error("--embree-mode: 'default' or 'robust', not '" + a.embree_mode + "'");
  if (!embree::parse(a.embree_api, api)) throw Error("--embree-api: 1, 4, 8, 16 or 1M, not '" + a.embree_api + "'");
  embree::init_device(a.embree_isa);
  const Prims kind = polygons ? Prims::polygons : Prims::triangles;
  const auto tests = tests_for(polygons, a.test);
  const auto isas = isas_for(a.isa);
  std::vector<std::string> workloads = workload_names(kind);
  if (a.workload != "all") {
    if (std::find(workloads.begin(), workloads.end(), a.workload) == workloads.end())
      throw Error("--workload: unknown workload '" + a.workload + "'");
    workloads = {a.workload};
  }
  const unsigned threads = thread_count(a.threads);
  Repro repro;
  if (!a.repro.empty()) repro.out.open(a.repro);

  std::optional<scenes::Mesh> scene;
  if (!a.scene.empty()) {
    const io::Obj obj = io::read_obj(a.scene);
    scene.emplace();
    scene->positions = obj.positions;
    scene->indices = obj.indices;
    scene->offsets = obj.offsets;
    if (!polygons && !obj.all_triangles())
      throw Error(a.scene + ": --prims triangles needs every face to be a triangle (use --prims polygons)");
  }
  std::vector<Row> rows;
  Progress progress(a.rays * workloads.size());
  std::size_t done = 0;
  for (const std::string& wl : workloads) {
    const std::vector<Case> cases = make_workload(kind, wl, a.rays, a.seed, scene ? &*scene : nullptr);
    std::map<std::pair<std::string, Isa>, Row> table;
    for (const Case& c : cases) {
      const RayView rays = c.rays.view();
      const std::size_t n = c.rays.size();
      progress.step(wl + ": exact oracle", done);
      // the oracle, once per fill rule
      std::vector<std::array<Vec3, 3>> tris;
      std::vector<exact::Polygon> polys;
      AnySoup soup;
      if (!polygons) {
        for (std::size_t f = 0; f < c.mesh.faces(); ++f) {
          const auto v = c.mesh.face(f);
          tris.push_back({v[0], v[1], v[2]});
        }
        soup.tri.emplace(c.mesh.positions, c.mesh.indices);
      } else {
        soup.poly.emplace(c.mesh.positions, c.mesh.offsets, c.mesh.indices);
        for (std::size_t f = 0; f < c.mesh.faces(); ++f)
          polys.push_back({c.mesh.face(f), soup.poly->normal(f), soup.poly->plane_point(f)});
      }
      const auto exact_ray = [&](std::size_t i) {
        return exact::Ray{c.rays.origin(i), c.rays.direction(i), c.rays.tnear[i], c.rays.tfar[i]};
      };
      const std::vector<Truth> truth_nz = judge(n, threads, [&](std::size_t i) {
        return polygons ? exact::trace_polygons(polys, exact_ray(i), exact::FillRule::nonzero)
                        : exact::trace_triangles(tris, exact_ray(i));
      });
      std::vector<Truth> truth_eo;
      if (polygons)
        truth_eo = judge(n, threads, [&](std::size_t i) {
          return exact::trace_polygons(polys, exact_ray(i), exact::FillRule::even_odd);
        });

      // Embree on the same scene (self-intersecting polygons are left out)
      progress.step(wl + ": embree", done);
      const embree::Scene escene(c.mesh, polygons ? embree::Shape::polygons : embree::Shape::triangles, mode);
      const bool embree_complete =
          std::all_of(escene.included().begin(), escene.included().end(), [](bool b) { return b; });
      Results emb(n);
      parallel(n, threads, [&](std::size_t b, std::size_t e) { escene.intersect(slice(rays, b, e), emb.view(b, e), api); });

      for (const TestRef& t : tests) {
        const std::vector<Truth>& truth = t.polygon && t.id == int(PolygonTest::crossing) ? truth_eo : truth_nz;
        progress.step(wl + ": " + t.name, done);
        std::string refusal;
        try {
          if (t.polygon) soup.poly->prepare(PolygonTest(t.id));
        } catch (const Error& e) {
          refusal = e.what();
        }
        Results scalar(n);
        if (refusal.empty()) run_test(soup, t, rays, scalar, Isa::scalar, threads);
        for (Isa isa : isas) {
          Row& r = table[{t.name, isa}];
          r.prims = a.prims, r.test = t.name, r.isa = std::string(to_string(isa)), r.workload = wl;
          r.threshold = threshold_for(wl);
          r.uv_reported = t.reports_uv && !t.polygon;
          r.embree_compared = embree_complete;
          if (!refusal.empty()) {
            r.skipped = "the test refuses this scene: " + refusal;
            continue;
          }
          Results ours(n);
          if (isa == Isa::scalar) ours = scalar;
          else run_test(soup, t, rays, ours, isa, threads);
          std::optional<std::vector<int>> claimed;
          if (t.watertight && c.single_crossing) {
            claimed = claims(c.mesh, t, rays, isa, threads);
            r.watertight_claimed = true;
          }
          r.rays += n;
          for (std::size_t i = 0; i < n; ++i) {
            const Truth& tr = truth[i];
            r.cross_isa_mismatch += ours.prim[i] != scalar.prim[i] ||
                                    std::bit_cast<std::uint32_t>(ours.t[i]) != std::bit_cast<std::uint32_t>(scalar.t[i]) ||
                                    std::bit_cast<std::uint32_t>(ours.u[i]) != std::bit_cast<std::uint32_t>(scalar.u[i]) ||
                                    std::bit_cast<std::uint32_t>(ours.v[i]) != std::bit_cast<std::uint32_t>(scalar.v[i]);
            const bool oh = ours.hit(i), eh = emb.hit(i);
            r.ours_hits += oh, r.embree_hits += eh;
            const Verdict vo = classify(tr, oh, ours.prim[i]), ve = classify(tr, eh, emb.prim[i]);
            count(vo, r.ours_false_hit, r.ours_false_miss, r.ours_wrong_prim);
            count(ve, r.embree_false_hit, r.embree_false_miss, r.embree_wrong_prim);
            const bool same = oh == eh && (!oh || ours.prim[i] == emb.prim[i]);
            r.agree += same;
            // agreement on clear rays, where a disagreement the oracle settles for polyhit
            // (Embree wrong, polyhit right) does not count against it
            if (vo != Verdict::tie && tr.clear) r.judged += 1, r.judged_agree += same || (vo == Verdict::right);
            if (!same) {
              if (vo == Verdict::tie) ++r.boundary;
              else if (vo == Verdict::right) ++r.ours_right;
              else if (ve == Verdict::right) ++r.embree_right;
              else ++r.both_wrong;
            }
            if (oh && tr.hit && !tr.tie && ours.prim[i] == tr.prim) {
              r.ulps.push_back(exact::ulp_distance(ours.t[i], tr.t));
              if (r.uv_reported)
                r.uv_abs_max = std::max({r.uv_abs_max, std::abs(ours.u[i] - tr.u), std::abs(ours.v[i] - tr.v)});
            }
            if (claimed && tr.valid) {
              // on a single-crossing surface, a line the oracle sees meeting it needs exactly one claim
              const bool meets = tr.hit;
              r.cracks += meets && (*claimed)[i] == 0;
              r.double_hits += (*claimed)[i] > 1;
            }
            const bool differs = ours.prim[i] != scalar.prim[i] || ours.t[i] != scalar.t[i];
            if ((vo == Verdict::false_hit || vo == Verdict::false_miss || vo == Verdict::wrong_prim) &&
                (isa == Isa::scalar || differs) && repro.admit(t.name + "/" + wl, tr.clear)) {
              std::vector<std::uint32_t> faces;
              if (tr.hit) faces.push_back(tr.prim);
              if (oh && ours.prim[i] != tr.prim) faces.push_back(ours.prim[i]);
              static const char* why[] = {"right", "false_hit", "false_miss", "wrong_prim", "tie"};
              repro.write(a.prims, t.name, r.isa, wl, c.rays, i, c.mesh, faces,
                          std::string(why[int(vo)]) + (tr.clear ? "(clear)" : "(near-boundary)"));
            }
          }
        }
      }
      done += n;
    }
    for (auto& [key, row] : table) rows.push_back(std::move(row));
  }
  progress.done();
  print_table(rows);
  int status = 0;
  for (const Row& r : rows) status |= r.failed();
  std::printf("%zu rows; %zu reproducers in %s (%zu more near-boundary ones omitted); embree %s, api %s; %s\n",
              rows.size(), repro.written, a.repro.empty() ? "(none)" : a.repro.c_str(), repro.omitted, to_string(mode),
              to_string(api), status ? "FAIL" : "pass");
  if (!a.json.empty()) {
    nlohmann::json j;
    j["prims"] = a.prims;
    j["embree"] = {{"mode", to_string(mode)}, {"api", to_string(api)}};
    j["rays_per_workload"] = a.rays;
    j["seed"] = a.seed;
    j["best_isa"] = std::string(to_string(best_isa()));
    for (const Row& r : rows) j["rows"].push_back(to_json(r));
    j["pass"] = status == 0;
    j["reproducers"] = {{"file", a.repro}, {"written", repro.written}, {"omitted_near_boundary", repro.omitted}};
    const std::string tmp = a.json + ".tmp";
    std::ofstream(tmp) << j.dump(1) << '\n';
    std::rename(tmp.c_str(), a.json.c_str());
  }
  return status;
}

}  // namespace polyhit::fuzz
