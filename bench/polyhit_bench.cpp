// polyhit-bench: every test on hit-heavy, miss-heavy and mixed rays, against Embree on the
// same scenes and rays, in the same run.
//   tri/<test>/<isa>/<layout>/<workload>/<coherence>/K:<k>
//   poly/<test>/<isa>/<workload>/n:<n>
//   embree/<api>/<mode>/<workload>/<coherence>/K:<k>
//   embree_poly/<api>/<mode>/<workload>/n:<n>   (fans)    embree_quad/...: 4-gons as quads
//   occ/... and embree_occ/...: any hit
//   model/<model>/<test>/<scene>/<workload>/<coherence>   (scene: spot, K:<k>, or oct-K:<k> octagons)
//   leaf/<test>/<isa>/<workload>: leaf calls of one ray against 16 triangles (calls_per_s)
//   embree/<api>/<mode>/<scene>/<workload>/<coherence>    (the same scenes, Embree's triangles)
//   all/<model>/<test>/spot/<workload>/<coherence>: all_hits() (hits_per_ray)
//   embree_requery/<mode>/spot/<workload>/<coherence>: every hit by re-querying Embree's closest hit
//   inside/<model>/spot and cgal/side_of_triangle_mesh/spot: point-in-mesh on 10^6 points
//     in spot's box (points_per_s; CGAL's case also counts polyhit's disagreements with it)
//   roofline/pipes/avx512/<op>: independent chains of one 16-lane op (zmm_ops_per_s), and
//   roofline/plain_mt/avx512/<workload>/<coherence>/K:<k>: a plain FMA Moller-Trumbore
//     packet loop on the tri/ scenes and rays (bench/roofline.cpp; AVX-512 CPUs only)
// Counters: rays_per_s, tests_per_s (ray x primitive pairs), hit_rate, bytes_per_prim.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <new>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "embree/embree_scene.hpp"
#include "roofline.hpp"
#include "exact/side_of_mesh.hpp"
#include "polyhit/polyhit.hpp"
#include "workloads.hpp"

namespace polyhit::bench {
namespace {

constexpr int ks[] = {1, 4, 16, 64, 256};
constexpr float inf_f = std::numeric_limits<float>::infinity();
constexpr int ns[] = {3, 4, 8, 16, 64};
constexpr Workload workloads[] = {Workload::hit_heavy, Workload::miss_heavy, Workload::mixed};
constexpr Coherence coherences[] = {Coherence::coherent, Coherence::incoherent};

// Arrays that start on a cache line, so that no AVX-512 packet load or store splits one
// and the figures do not depend on where malloc put the batch. polyhit and Embree get
// the same arrays.
template <class T>
struct Aligned {
  struct Free {
    void operator()(T* p) const { std::free(p); }
  };
  std::unique_ptr<T[], Free> p;
  explicit Aligned(std::size_t n) : p(static_cast<T*>(std::aligned_alloc(64, (n * sizeof(T) + 63) / 64 * 64))) {
    if (!p) throw std::bad_alloc();
    std::fill(p.get(), p.get() + n, T{});
  }
  T* data() const { return p.get(); }
};

struct Rays {
  std::size_t n;
  Aligned<float> ox, oy, oz, dx, dy, dz, tnear, tfar;
  explicit Rays(const scenes::RaySet& r)
      : n(r.size()), ox(n), oy(n), oz(n), dx(n), dy(n), dz(n), tnear(n), tfar(n) {
    const std::pair<const std::vector<float>*, const Aligned<float>*> fields[] = {
        {&r.ox, &ox}, {&r.oy, &oy}, {&r.oz, &oz}, {&r.dx, &dx}, {&r.dy, &dy}, {&r.dz, &dz}, {&r.tnear, &tnear}, {&r.tfar, &tfar}};
    for (auto [from, to] : fields) std::copy(from->begin(), from->end(), to->data());
  }
  RayView view() const {
    return {ox.data(), oy.data(), oz.data(), dx.data(), dy.data(), dz.data(), tnear.data(), tfar.data(), n};
  }
};

// Scenes and rays are built once, outside the timed loops, and shared by every case.
struct Data {
  scenes::Mesh mesh;
  std::unique_ptr<Rays> rays;
};
const Data& data(bool polygons, int size, Workload w, Coherence c) {
  static std::map<std::tuple<bool, int, Workload, Coherence>, std::unique_ptr<Data>> cache;
  auto& slot = cache[{polygons, size, w, c}];
  if (!slot) {
    slot = std::make_unique<Data>();
    slot->mesh = polygons ? polygon_scene(size) : triangle_scene(size);
    slot->rays = std::make_unique<Rays>(rays(slot->mesh, w, c, 1000u * static_cast<std::uint64_t>(size) + int(w) * 10 + int(c)));
  }
  return *slot;
}

struct Hits {
  Aligned<float> t{batch}, u{batch}, v{batch};
  Aligned<std::uint32_t> prim{batch};
  Aligned<std::uint8_t> any_hit{batch};
  HitView view() { return {t.data(), u.data(), v.data(), prim.data(), batch}; }
  std::span<std::uint8_t> any() { return {any_hit.data(), batch}; }
  double hit_rate() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < batch; ++i) n += prim.data()[i] != no_hit;
    return double(n) / batch;
  }
  double any_rate() const {
    std::size_t n = 0;
    for (std::size_t i = 0; i < batch; ++i) n += any_hit.data()[i];
    return double(n) / batch;
  }
};

void counters(benchmark::State& s, std::size_t prims, double hit_rate, double bytes) {
  const double rays = double(s.iterations()) * batch;
  s.counters["rays_per_s"] = benchmark::Counter(rays, benchmark::Counter::kIsRate);
  s.counters["tests_per_s"] = benchmark::Counter(rays * double(prims), benchmark::Counter::kIsRate);
  s.counters["hit_rate"] = hit_rate;
  s.counters["bytes_per_prim"] = bytes;
}

template <class Soup, class Test>
void run_polyhit(benchmark::State& s, const Soup& soup, const Rays& r, Options<Test> o, bool any,
                 double bytes) {
  Hits h;
  soup.prepare(o.test);
  if (any) occluded(soup, r.view(), h.any(), o);
  else intersect(soup, r.view(), h.view(), o);  // warm up: the lazy precompute and the SoA copy
  for (auto _ : s) {
    if (any) occluded(soup, r.view(), h.any(), o);
    else intersect(soup, r.view(), h.view(), o);
    benchmark::DoNotOptimize(h.t.data());
    benchmark::ClobberMemory();
  }
  counters(s, soup.size(), any ? h.any_rate() : h.hit_rate(), bytes);
}

void run_embree(benchmark::State& s, const embree::Scene& scene, const Rays& r, std::size_t prims,
                embree::Api api, bool any) {
  Hits h;
  for (auto _ : s) {
    if (any) scene.occluded(r.view(), h.any(), api);
    else scene.intersect(r.view(), h.view(), api);
    benchmark::DoNotOptimize(h.t.data());
    benchmark::ClobberMemory();
  }
  counters(s, prims, any ? h.any_rate() : h.hit_rate(), 0);
}

std::string isa_name(Isa isa) { return std::string(to_string(isa)); }

// The scene-model family: every model on spot and on soups of K = 1 ... 10^6, against
// Embree's triangles on the same scene and rays. The soup stops at K = 4,096 and blocks
// at 65,536, where one batch would take seconds.
constexpr int model_ks[] = {1, 16, 64, 256, 1024, 4096, 65536, 1000000};
constexpr Model models[] = {Model::automatic, Model::soup, Model::blocks, Model::embree};

const Data& model_data(int k, Workload w, Coherence c, bool octagons = false) {
  static std::map<std::tuple<int, Workload, Coherence, bool>, std::unique_ptr<Data>> cache;
  auto& slot = cache[{k, w, c, octagons}];
  if (!slot) {
    slot = std::make_unique<Data>();
    slot->mesh = k == 0 ? spot_mesh() : model_scene(k, octagons);
    slot->rays = std::make_unique<Rays>(rays(slot->mesh, w, c, 77u * static_cast<std::uint64_t>(k) + int(w) * 10 + int(c)));
  }
  return *slot;
}

const TriangleSoup& model_soup(int k) {
  static std::map<int, std::unique_ptr<TriangleSoup>> soups;
  auto& soup = soups[k];
  if (!soup) {
    const Data& d = model_data(k, Workload::hit_heavy, Coherence::coherent);
    soup = std::make_unique<TriangleSoup>(d.mesh.positions, d.mesh.indices);
  }
  return *soup;
}

// Leaf calls, as a caller's BVH makes them: one ray against one leaf of 16 triangles
// (ranges [16 j, 16 j + 16) of the K = 256 scene), each call keeping the closer hit.
void register_leaf_calls() {
  for (Workload w : {Workload::hit_heavy, Workload::miss_heavy})
    for (TriangleTest t : all_triangle_tests)
      for (Isa isa : supported_isas()) {
        const std::string name = "leaf/" + std::string(to_string(t)) + "/" + isa_name(isa) + "/" + to_string(w);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
          const Data& d = data(false, 256, w, Coherence::incoherent);
          static std::map<int, std::unique_ptr<TriangleSoup>> soups;
          auto& soup = soups[0];
          if (!soup) soup = std::make_unique<TriangleSoup>(d.mesh.positions, d.mesh.indices);
          TriangleOptions o;
          o.test = t, o.isa = isa;
          soup->prepare(t);
          const RayView all = d.rays->view();
          float th = inf_f, uh = 0, vh = 0;
          std::uint32_t ph = no_hit;
          std::size_t calls = 0, ray = 0, leaf = 0;
          for (auto _ : s) {
            const RayView one{all.org_x + ray, all.org_y + ray, all.org_z + ray, all.dir_x + ray, all.dir_y + ray,
                              all.dir_z + ray, all.tnear + ray, all.tfar + ray, 1};
            intersect(*soup, PrimRange{16 * leaf, 16}, one, HitView{&th, &uh, &vh, &ph, 1}, o);
            benchmark::DoNotOptimize(ph);
            ++calls, leaf = (leaf + 1) % 16;
            if (leaf == 0) ray = (ray + 1) % batch, th = inf_f, ph = no_hit;
          }
          s.counters["calls_per_s"] = benchmark::Counter(double(calls), benchmark::Counter::kIsRate);
          s.counters["tests_per_s"] = benchmark::Counter(16.0 * double(calls), benchmark::Counter::kIsRate);
        });
      }
}

// Octagon soups in every model, against Embree's fans of them (up to 65,536 octagons).
void register_polygon_models() {
  for (int k : {16, 256, 4096, 65536})
    for (Workload w : {Workload::hit_heavy, Workload::miss_heavy}) {
      const std::string tail = "oct-K:" + std::to_string(k) + "/" + to_string(w) + "/incoherent";
      for (Model model : models) {
        if (model == Model::soup && k > 4096) continue;
        for (PolygonTest t : {PolygonTest::winding, PolygonTest::crossing}) {
          const std::string name = "model/" + std::string(to_string(model)) + "/" + std::string(to_string(t)) + "/" + tail;
          benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
            static std::map<int, std::unique_ptr<PolygonSoup>> soups;
            auto& soup = soups[k];
            const Data& d = model_data(k, w, Coherence::incoherent, true);
            if (!soup) soup = std::make_unique<PolygonSoup>(d.mesh.positions, d.mesh.offsets, d.mesh.indices);
            PolygonOptions o;
            o.test = t, o.model = model;
            run_polyhit(s, *soup, *d.rays, o, false, double(bytes_per_primitive(*soup, t, model)));
          });
        }
      }
      for (embree::Api api : {embree::Api::one, embree::Api::sixteen})
        benchmark::RegisterBenchmark(("embree/" + std::string(embree::to_string(api)) + "/default/" + tail).c_str(),
                                     [=](benchmark::State& s) {
                                       const Data& d = model_data(k, w, Coherence::incoherent, true);
                                       const embree::Scene scene(d.mesh, embree::Shape::polygons, embree::Mode::normal);
                                       run_embree(s, scene, *d.rays, d.mesh.faces(), api, false);
                                     });
    }
}

void register_models() {
  const embree::Mode modes[] = {embree::Mode::normal, embree::Mode::robust};
  std::vector<int> scenes_k{0};  // 0: spot
  scenes_k.insert(scenes_k.end(), std::begin(model_ks), std::end(model_ks));
  for (int k : scenes_k)
    for (Workload w : {Workload::hit_heavy, Workload::miss_heavy})
      for (Coherence c : coherences) {
        const std::string scene = k == 0 ? "spot" : "K:" + std::to_string(k);
        const std::string tail = scene + "/" + to_string(w) + "/" + to_string(c);
        for (Model model : models) {
          if ((model == Model::soup && k > 4096) || (model == Model::blocks && k > 65536)) continue;
          for (TriangleTest t : all_triangle_tests) {
            if (k != 0 && t != TriangleTest::watertight && t != TriangleTest::moller_trumbore) continue;
            const std::string name = "model/" + std::string(to_string(model)) + "/" + std::string(to_string(t)) + "/" + tail;
            benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
              const TriangleSoup& soup = model_soup(k);
              TriangleOptions o;
              o.test = t, o.model = model;
              run_polyhit(s, soup, *model_data(k, w, c).rays, o, false, double(bytes_per_primitive(soup, t, model)));
            });
          }
        }
        for (embree::Api api : {embree::Api::one, embree::Api::sixteen, embree::Api::stream})
          for (embree::Mode mode : modes) {
            const std::string name =
                std::string("embree/") + embree::to_string(api) + "/" + embree::to_string(mode) + "/" + tail;
            benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
              const Data& d = model_data(k, w, c);
              static std::map<std::tuple<int, int>, std::unique_ptr<embree::Scene>> built;
              auto& scene = built[{k, int(mode)}];
              if (!scene) scene = std::make_unique<embree::Scene>(d.mesh, embree::Shape::triangles, mode);
              run_embree(s, *scene, *d.rays, d.mesh.faces(), api, false);
            });
          }
      }
}

// ---- every hit along a ray, and point-in-mesh, on spot ----

void register_mesh_queries() {
  for (Workload w : {Workload::hit_heavy, Workload::miss_heavy})
    for (Coherence c : coherences) {
      const std::string tail = std::string("spot/") + to_string(w) + "/" + to_string(c);
      for (Model model : {Model::soup, Model::blocks, Model::embree})
        for (TriangleTest t : {TriangleTest::watertight, TriangleTest::moller_trumbore}) {
          const std::string name = "all/" + std::string(to_string(model)) + "/" + std::string(to_string(t)) + "/" + tail;
          benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
            const TriangleSoup& soup = model_soup(0);
            const Rays& r = *model_data(0, w, c).rays;
            TriangleOptions o;
            o.test = t, o.model = model;
            AllHits out;
            all_hits(soup, r.view(), out, o);  // warm up: the model and the output's capacity
            for (auto _ : s) {
              all_hits(soup, r.view(), out, o);
              benchmark::DoNotOptimize(out.hits.data());
            }
            counters(s, soup.size(), 0, double(bytes_per_primitive(soup, t, model)));
            s.counters["hits_per_ray"] = double(out.hits.size()) / double(r.n);
          });
        }
      for (embree::Mode mode : {embree::Mode::normal, embree::Mode::robust})
        benchmark::RegisterBenchmark(("embree_requery/" + std::string(embree::to_string(mode)) + "/" + tail).c_str(),
                                     [=](benchmark::State& s) {
                                       const Data& d = model_data(0, w, c);
                                       const embree::Scene scene(d.mesh, embree::Shape::triangles, mode);
                                       std::vector<std::uint32_t> counts(d.rays->n);
                                       for (auto _ : s) {
                                         scene.hits_by_requery(d.rays->view(), counts);
                                         benchmark::DoNotOptimize(counts.data());
                                       }
                                       counters(s, d.mesh.faces(), 0, 0);
                                       std::size_t total = 0;
                                       for (std::uint32_t n : counts) total += n;
                                       s.counters["hits_per_ray"] = double(total) / double(d.rays->n);
                                     });
    }

  // 10^6 points uniformly in spot's box, the same for polyhit and CGAL
  struct Points {
    std::vector<float> x, y, z;
    std::vector<std::int32_t> winding;  // polyhit's, for the comparison with CGAL
  };
  static const auto points = [] {
    const scenes::Mesh m = spot_mesh();
    Vec3 lo, hi;
    scenes::bounds(m, lo, hi);
    scenes::Rng rng(2024);
    Points p;
    const std::size_t n = 1000000;
    const auto in = [&](float a, float b) { return std::uniform_real_distribution<float>(a, b)(rng); };
    for (std::size_t i = 0; i < n; ++i) p.x.push_back(in(lo.x, hi.x)), p.y.push_back(in(lo.y, hi.y)), p.z.push_back(in(lo.z, hi.z));
    p.winding.resize(n);
    const TriangleSoup soup(m.positions, m.indices);
    winding_numbers(soup, {p.x.data(), p.y.data(), p.z.data(), n}, {p.winding.data(), nullptr, n});
    return std::make_unique<Points>(std::move(p));
  };
  for (Model model : {Model::automatic, Model::blocks, Model::embree})
    benchmark::RegisterBenchmark(("inside/" + std::string(to_string(model)) + "/spot").c_str(), [=](benchmark::State& s) {
      static const auto p = points();
      const TriangleSoup& soup = model_soup(0);
      InsideOptions<TriangleTest> o;
      o.model = model;
      std::vector<std::int32_t> w(p->x.size());
      std::vector<std::uint8_t> on(p->x.size());
      const PointView view{p->x.data(), p->y.data(), p->z.data(), p->x.size()};
      for (auto _ : s) {
        winding_numbers(soup, view, {w.data(), on.data(), w.size()}, o);
        benchmark::DoNotOptimize(w.data());
      }
      s.counters["points_per_s"] = benchmark::Counter(double(s.iterations()) * double(w.size()), benchmark::Counter::kIsRate);
      std::size_t in = 0;
      for (std::int32_t v : w) in += v != 0;
      s.counters["inside_fraction"] = double(in) / double(w.size());
    })->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("cgal/side_of_triangle_mesh/spot", [=](benchmark::State& s) {
    static const auto p = points();
    const scenes::Mesh m = spot_mesh();
    std::vector<std::array<Vec3, 3>> tris;
    for (std::size_t f = 0; f < m.faces(); ++f) {
      const auto v = m.face(f);
      tris.push_back({v[0], v[1], v[2]});
    }
    const exact::SideOfMesh judge(tris);
    std::vector<exact::Side> side(p->x.size());
    for (auto _ : s) {
      for (std::size_t i = 0; i < side.size(); ++i) side[i] = judge.side(p->x[i], p->y[i], p->z[i]);
      benchmark::DoNotOptimize(side.data());
    }
    s.counters["points_per_s"] = benchmark::Counter(double(s.iterations()) * double(side.size()), benchmark::Counter::kIsRate);
    std::size_t disagree = 0, boundary = 0;
    for (std::size_t i = 0; i < side.size(); ++i) {
      if (side[i] == exact::Side::boundary) {
        ++boundary;
        continue;
      }
      disagree += (side[i] == exact::Side::inside) != (p->winding[i] != 0);
    }
    s.counters["disagreements"] = double(disagree);
    s.counters["on_boundary"] = double(boundary);
  })->Unit(benchmark::kMillisecond)->Iterations(1);
}

void register_all() {
  const auto isas = supported_isas();
  const embree::Mode modes[] = {embree::Mode::normal, embree::Mode::robust};
  // triangles
  for (int k : ks)
    for (Workload w : workloads)
      for (Coherence c : coherences) {
        const std::string tail = std::string(to_string(w)) + "/" + to_string(c) + "/K:" + std::to_string(k);
        for (bool any : {false, true}) {
          for (TriangleTest t : all_triangle_tests)
            for (Isa isa : isas)
              for (Layout layout : {Layout::ray_packets, Layout::primitive_lanes}) {
                const std::string name = std::string(any ? "occ/" : "tri/") + std::string(to_string(t)) + "/" +
                                         isa_name(isa) + "/" + (layout == Layout::ray_packets ? "packets" : "lanes") +
                                         "/" + tail;
                auto* b = benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
                  static std::map<int, std::unique_ptr<TriangleSoup>> soups;
                  auto& soup = soups[k];
                  const Data& d = data(false, k, w, c);
                  if (!soup) soup = std::make_unique<TriangleSoup>(d.mesh.positions, d.mesh.indices);
                  TriangleOptions o;
                  o.test = t, o.isa = isa, o.layout = layout;
                  o.model = Model::soup;  // the kernels brute force, not automatic's box test
                  run_polyhit(s, *soup, *d.rays, o, any, double(bytes_per_primitive(t)));
                });
                // the headline cases also on two threads, to show scaling
                if (!any && k == 16 && c == Coherence::coherent && isa == isas.back() && layout == Layout::ray_packets)
                  b->ThreadRange(1, 2);
              }
          for (embree::Api api : any ? std::vector<embree::Api>{embree::Api::one, embree::Api::sixteen}
                                     : std::vector<embree::Api>{embree::Api::one, embree::Api::sixteen, embree::Api::stream})
            for (embree::Mode mode : modes) {
              const std::string name = std::string(any ? "embree_occ/" : "embree/") + embree::to_string(api) + "/" +
                                       embree::to_string(mode) + "/" + tail;
              benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
                const Data& d = data(false, k, w, c);
                const embree::Scene scene(d.mesh, embree::Shape::triangles, mode);
                run_embree(s, scene, *d.rays, d.mesh.faces(), api, any);
              });
            }
        }
      }
  // polygons: 16 n-gons
  for (int n : ns)
    for (Workload w : workloads) {
      const std::string tail = std::string(to_string(w)) + "/n:" + std::to_string(n);
      for (PolygonTest t : all_polygon_tests)
        for (Isa isa : isas)
          benchmark::RegisterBenchmark(("poly/" + std::string(to_string(t)) + "/" + isa_name(isa) + "/" + tail).c_str(),
                                       [=](benchmark::State& s) {
                                         const Data& d = data(true, n, w, Coherence::incoherent);
                                         const PolygonSoup soup(d.mesh.positions, d.mesh.offsets, d.mesh.indices);
                                         PolygonOptions o;
                                         o.test = t, o.isa = isa, o.layout = Layout::ray_packets;
                                         o.model = Model::soup;  // brute force, as the triangles'
                                         run_polyhit(s, soup, *d.rays, o, false, double(bytes_per_primitive(soup, t)));
                                       });
      for (embree::Api api : {embree::Api::one, embree::Api::sixteen, embree::Api::stream})
        for (embree::Mode mode : modes)
          for (bool quads : {false, true}) {
            if (quads && n != 4) continue;
            const std::string name = std::string(quads ? "embree_quad/" : "embree_poly/") + embree::to_string(api) + "/" +
                                     embree::to_string(mode) + "/" + tail;
            benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
              const Data& d = data(true, n, w, Coherence::incoherent);
              const embree::Scene scene(d.mesh, quads ? embree::Shape::quads : embree::Shape::polygons, mode);
              run_embree(s, scene, *d.rays, d.mesh.faces(), api, false);
            });
          }
    }
}

// The hardware's pace (roofline.hpp), on CPUs with AVX-512: the FP pipes, and the plain
// FMA Moller-Trumbore loop on the tri/ family's scenes and rays.
void register_roofline() {
  if (!is_supported(Isa::avx512)) return;
  for (const roofline::Pipe p : roofline::all_pipes)
    benchmark::RegisterBenchmark(("roofline/pipes/avx512/" + std::string(roofline::to_string(p))).c_str(),
                                 [=](benchmark::State& s) {
                                   std::uint64_t ops = 0;
                                   float sum = 0;
                                   for (auto _ : s) {
                                     const roofline::PipeRun r = roofline::pipe_ops(p, 1u << 14);
                                     ops += r.ops, sum += r.checksum;
                                   }
                                   benchmark::DoNotOptimize(sum);
                                   s.counters["zmm_ops_per_s"] = benchmark::Counter(double(ops), benchmark::Counter::kIsRate);
                                 });
  for (int k : {1, 16, 256})
    for (Workload w : {Workload::hit_heavy, Workload::miss_heavy})
      for (Coherence c : coherences) {
        const std::string name = "roofline/plain_mt/avx512/" + std::string(to_string(w)) + "/" + to_string(c) + "/K:" +
                                 std::to_string(k);
        benchmark::RegisterBenchmark(name.c_str(), [=](benchmark::State& s) {
          const Data& d = data(false, k, w, c);
          std::vector<std::array<Vec3, 3>> tris;
          for (std::size_t f = 0; f < d.mesh.faces(); ++f) {
            const auto v = d.mesh.face(f);
            tris.push_back({v[0], v[1], v[2]});
          }
          const roofline::PlainTriangles plain(tris);
          Hits h;
          for (auto _ : s) {
            roofline::plain_mt(plain, d.rays->view(), h.t.data(), h.prim.data());
            benchmark::DoNotOptimize(h.t.data());
            benchmark::ClobberMemory();
          }
          counters(s, d.mesh.faces(), h.hit_rate(), 36.0);
        });
      }
}

}  // namespace
}  // namespace polyhit::bench

int main(int argc, char** argv) {
  polyhit::embree::init_device();
  polyhit::bench::register_all();
  polyhit::bench::register_models();
  polyhit::bench::register_leaf_calls();
  polyhit::bench::register_polygon_models();
  polyhit::bench::register_mesh_queries();
  polyhit::bench::register_roofline();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("polyhit_best_isa", std::string(polyhit::to_string(polyhit::best_isa())));
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
