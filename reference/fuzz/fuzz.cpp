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
#include "polyhit/triangle/exact_lane.hpp"
#include "polyhit/polyhit.hpp"
#include "io/obj.hpp"
#include "judging.hpp"
#include "workloads.hpp"
#include "io/output_file.hpp"

namespace polyhit::fuzz {

namespace {

using Clock = std::chrono::steady_clock;

// ---- small helpers ----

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

// ---- one row of the table ----

struct Row {
  std::string prims, test, isa, workload;
  std::size_t ours_hits = 0, embree_hits = 0, agree = 0, judged = 0, judged_agree = 0;
  std::size_t ours_right = 0, embree_right = 0, both_wrong = 0, boundary = 0;
  Tally ours, embree;  // against the exact oracle
  double uv_abs_max = 0;
  std::size_t cross_isa_mismatch = 0, model_mismatch = 0, cracks = 0, double_hits = 0;
  std::size_t clear_wrong = 0;  // wrong answers by polyhit, judged by the oracle (counts_as_wrong)
  // the exact test: its slow levels over the row's query (rays x primitives lane tests)
  triangle::exact_lane::Fallbacks fallbacks;
  std::size_t lane_tests = 0;
  double query_seconds = 0;  // the judged query's wall time (all threads), for slowdowns between workloads
  bool watertight_claimed = false, uv_reported = false, embree_compared = true, exact = false;
  std::string skipped;

  double agreement() const { return judged ? double(judged_agree) / judged : 1.0; }
  bool failed() const {
    if (!skipped.empty()) return false;
    // the exact test: t, u and v within 1 ulp of the exact values too
    const bool imprecise = exact && (ours.ulp_quantiles()[2] > 1 || ours.uv_ulps_max > 1);
    return cross_isa_mismatch > 0 || model_mismatch > 0 || (watertight_claimed && (cracks > 0 || double_hits > 0)) ||
           clear_wrong > 0 || imprecise;
  }
};
// The sweeps' rule: no wrong answer by polyhit on a clear ray (margin and t gap >= 10^-4,
// see exact/oracle.hpp), judged by the oracle, not by Embree. Closer to an edge the
// answer is decided by rounding; agreement with Embree is reported, not required.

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
    const auto ulp = r.ours.ulp_quantiles();
    const auto pct = [&](std::size_t x) { return r.ours.rays ? 100.0 * double(x) / double(r.ours.rays) : 0.0; };
    std::printf("%-9s %-16s %-7s %-17s %9zu %7.2f %8.2f %9.4f | %6zu %6zu %6zu %6zu | %6zu %6zu %6zu | %6zu %6zu %6zu | "
                "%5u %5u %6u %5s %5s %s\n",
                r.prims.c_str(), r.test.c_str(), r.isa.c_str(), r.workload.c_str(), r.ours.rays, pct(r.ours_hits),
                r.embree_compared ? pct(r.embree_hits) : 0.0, r.embree_compared ? 100 * r.agreement() : 0.0,
                r.ours_right, r.embree_right, r.both_wrong, r.boundary, r.ours.false_hit, r.ours.false_miss,
                r.ours.wrong_prim, r.embree.false_hit, r.embree.false_miss, r.embree.wrong_prim, ulp[0], ulp[1],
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
  j["rays"] = r.ours.rays;
  j["ours_hits"] = r.ours_hits;
  j["embree_hits"] = r.embree_compared ? nlohmann::json(r.embree_hits) : nlohmann::json(nullptr);
  j["agree"] = r.embree_compared ? nlohmann::json(r.agree) : nlohmann::json(nullptr);
  j["agreement_away_from_boundary"] = r.agreement();
  j["clear_wrong"] = r.clear_wrong;
  j["disagree"] = {{"ours_right", r.ours_right}, {"embree_right", r.embree_right}, {"both_wrong", r.both_wrong},
                   {"boundary", r.boundary}};
  const auto tally = [](const Tally& t) {
    return nlohmann::json{{"false_hit", t.false_hit}, {"false_miss", t.false_miss}, {"wrong_prim", t.wrong_prim}};
  };
  j["ours_vs_exact"] = tally(r.ours);
  j["embree_vs_exact"] = tally(r.embree);
  const auto ulp = r.ours.ulp_quantiles();
  j["t_ulps"] = {{"median", ulp[0]}, {"p99", ulp[1]}, {"max", ulp[2]}};
  j["uv_ulps_max"] = r.ours.uv_ulps_max;
  j["query_seconds"] = r.query_seconds;
  if (r.exact) {
    const auto& f = r.fallbacks;
    j["exact_fallbacks"] = {{"lane_tests", r.lane_tests}, {"decide", f.decide},   {"decide_gmp", f.decide_gmp},
                            {"order", f.order},           {"order_gmp", f.order_gmp}, {"refine_gmp", f.refine_gmp}};
  }
  j["uv_abs_max"] = r.uv_reported ? nlohmann::json(r.uv_abs_max) : nlohmann::json(nullptr);
  j["cross_isa_mismatch"] = r.cross_isa_mismatch;
  j["model_mismatch"] = r.model_mismatch;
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
  const Model model = model_for(a.model);
  std::vector<std::string> workloads = workload_names(kind);
  if (a.workload != "all") {
    if (std::find(workloads.begin(), workloads.end(), a.workload) == workloads.end())
      throw Error("--workload: unknown workload '" + a.workload + "'");
    workloads = {a.workload};
  }
  const unsigned threads = thread_count(a.threads);
  Repro repro(a.repro);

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
      const AnySoup soup(c.mesh, polygons);
      const Oracle oracle = judge(c.mesh, c.rays, soup, threads);

      // Embree on the same scene (self-intersecting polygons are left out)
      progress.step(wl + ": embree", done);
      const embree::Scene escene(c.mesh, polygons ? embree::Shape::polygons : embree::Shape::triangles, mode);
      const bool embree_complete =
          std::all_of(escene.included().begin(), escene.included().end(), [](bool b) { return b; });
      Results emb(n);
      parallel(n, threads, [&](std::size_t b, std::size_t e) { escene.intersect(slice(rays, b, e), emb.view(b, e), api); });

      for (const TestRef& t : tests) {
        const std::vector<Truth>& truth = oracle.for_test(t);
        progress.step(wl + ": " + t.name, done);
        const std::string refusal = soup.refusal(t);
        // the query whose results are judged, with the exact test's slow levels counted
        double seconds = 0;
        const auto query = [&](Results& out, Isa isa) {
          triangle::exact_lane::reset_fallbacks();
          const auto start = Clock::now();
          run_test(soup, t, rays, out, isa, threads, model);
          seconds = std::chrono::duration<double>(Clock::now() - start).count();
          return triangle::exact_lane::fallbacks();
        };
        Results scalar(n);
        triangle::exact_lane::Fallbacks scalar_fallbacks;
        if (refusal.empty()) scalar_fallbacks = query(scalar, Isa::scalar);
        const double scalar_seconds = seconds;
        for (Isa isa : isas) {
          Row& r = table[{t.name, isa}];
          r.prims = a.prims, r.test = t.name, r.isa = std::string(to_string(isa)), r.workload = wl;
          r.uv_reported = t.reports_uv && (!t.polygon || t.exact);
          r.exact = t.exact;
          r.embree_compared = embree_complete;
          if (!refusal.empty()) {
            r.skipped = "the test refuses this scene: " + refusal;
            continue;
          }
          Results ours(n);
          const auto fallbacks = isa == Isa::scalar ? (ours = scalar, scalar_fallbacks) : query(ours, isa);
          r.query_seconds += isa == Isa::scalar ? scalar_seconds : seconds;
          if (t.exact) {
            r.fallbacks.decide += fallbacks.decide, r.fallbacks.decide_gmp += fallbacks.decide_gmp;
            r.fallbacks.order += fallbacks.order, r.fallbacks.order_gmp += fallbacks.order_gmp;
            r.fallbacks.refine_gmp += fallbacks.refine_gmp;
            r.lane_tests += n * c.mesh.faces();
          }
          r.model_mismatch = model_mismatches(soup, t, rays, ours, model, isa, threads);
          std::optional<std::vector<int>> claimed;
          if (t.watertight && c.single_crossing) {
            claimed = claims(c.mesh, t, rays, isa, threads);
            r.watertight_claimed = true;
          }
          for (std::size_t i = 0; i < n; ++i) {
            const Truth& tr = truth[i];
            r.cross_isa_mismatch += !ours.same(scalar, i);
            const bool oh = ours.hit(i), eh = emb.hit(i);
            r.ours_hits += oh, r.embree_hits += eh;
            const Verdict vo = r.ours.add(tr, oh, ours.prim[i], ours.t[i], &ours.u[i], &ours.v[i]);
            const Verdict ve = r.embree.add(tr, eh, emb.prim[i], emb.t[i]);
            const bool same = oh == eh && (!oh || ours.prim[i] == emb.prim[i]);
            r.agree += same;
            // agreement on clear rays, where a disagreement the oracle settles for polyhit
            // (Embree wrong, polyhit right) does not count against it
            if (vo != Verdict::tie && tr.clear) r.judged += 1, r.judged_agree += same || (vo == Verdict::right);
            r.clear_wrong += counts_as_wrong(t, tr, vo);
            if (!same) {
              if (vo == Verdict::tie) ++r.boundary;
              else if (vo == Verdict::right) ++r.ours_right;
              else if (ve == Verdict::right) ++r.embree_right;
              else ++r.both_wrong;
            }
            if (r.uv_reported && vo == Verdict::right && oh)
              r.uv_abs_max = std::max({r.uv_abs_max, std::abs(ours.u[i] - tr.u), std::abs(ours.v[i] - tr.v)});
            if (claimed) count_claims(tr, (*claimed)[i], r.cracks, r.double_hits);
            // every wrong ray of the first ISA judged; of the others, those that differ from it
            // (the ISAs agree bit for bit, so those would be the same rays again)
            const bool differs = ours.prim[i] != scalar.prim[i] || ours.t[i] != scalar.t[i];
            if ((vo == Verdict::false_hit || vo == Verdict::false_miss || vo == Verdict::wrong_prim) &&
                (isa == isas.front() || differs) && repro.admit(t.name + "/" + wl, tr.clear)) {
              repro.write(a.prims, t.name, r.isa, wl, c.rays, i, c.mesh, tr, ours.prim[i], vo);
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
    j["model"] = a.model;
    for (const Row& r : rows) j["rows"].push_back(to_json(r));
    j["pass"] = status == 0;
    j["reproducers"] = {{"file", a.repro}, {"written", repro.written}, {"omitted_near_boundary", repro.omitted}};
    io::OutputFile file(a.json);  // whole or not at all, with the stream and the rename checked
    file.stream() << j.dump(1) << '\n';
    file.commit();
  }
  return status;
}

}  // namespace polyhit::fuzz
