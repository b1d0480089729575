// polyhit trace --scene FILE.obj --rays FILE.csv --test NAME [--query closest|any|all] [--cull]
//               [--isa NAME] [--model auto|soup|blocks|embree] [--nonplanar refuse|split]
//               [--fill nonzero|even_odd] --out FILE.csv
#include <cstdio>
#include <limits>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "io/obj.hpp"
#include "io/rays_csv.hpp"
#include "io/output_file.hpp"
#include "scene_soups.hpp"
#include "polyhit/polyhit.hpp"

namespace polyhit::cli {

namespace {

struct TraceArgs {
  std::string scene, rays, test, query = "closest", isa = "best", model = "auto", nonplanar = "refuse", fill = "nonzero",
      out;
  bool cull = false;
};

std::string hexfloat(float x) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", static_cast<double>(x));
  return buf;
}

void write_closest(std::ostream& out, const std::vector<float>& t, const std::vector<float>& u,
                   const std::vector<float>& v, const std::vector<std::uint32_t>& prim) {
  out << "ray,hit,prim,t,u,v\n";
  for (std::size_t i = 0; i < t.size(); ++i) {
    const bool hit = prim[i] != no_hit;
    out << i << ',' << (hit ? 1 : 0) << ',' << (hit ? std::to_string(prim[i]) : "-1") << ',' << hexfloat(t[i]) << ','
        << hexfloat(u[i]) << ',' << hexfloat(v[i]) << '\n';
  }
}

template <class Soup, class Test>
void run(const Soup& soup, const scenes::RaySet& rays, Test test, const TraceArgs& a, Isa isa) {
  Options<Test> o;
  o.test = test;
  o.isa = isa;
  o.model = *parse_model(a.model);  // CLI11 checked the name
  o.cull_backfaces = a.cull;
  o.fill = *parse_fill(a.fill);  // CLI11 checked the name
  io::OutputFile file(a.out);
  if (a.query == "all") {
    AllHits all;
    all_hits(soup, rays.view(), all, o);
    file.stream() << "ray,k,prim,t,u,v,facing\n";
    for (std::size_t i = 0; i < rays.size(); ++i) {
      if (all.of(i).empty()) file.stream() << i << ",0,-1," << hexfloat(std::numeric_limits<float>::infinity()) << ",0x0p+0,0x0p+0,0\n";
      std::size_t k = 0;
      for (const HitRecord& h : all.of(i))
        file.stream() << i << ',' << k++ << ',' << h.prim << ',' << hexfloat(h.t) << ',' << hexfloat(h.u) << ','
                      << hexfloat(h.v) << ',' << h.facing << '\n';
    }
  } else if (a.query == "any") {
    std::vector<std::uint8_t> hit(rays.size());
    occluded(soup, rays.view(), hit, o);
    file.stream() << "ray,hit,prim,t,u,v\n";
    for (std::size_t i = 0; i < hit.size(); ++i) file.stream() << i << ',' << int(hit[i]) << ",,,,\n";
  } else {
    std::vector<float> t(rays.size()), u(rays.size()), v(rays.size());
    std::vector<std::uint32_t> prim(rays.size());
    intersect(soup, rays.view(), HitView{t.data(), u.data(), v.data(), prim.data(), rays.size()}, o);
    write_closest(file.stream(), t, u, v, prim);
  }
  file.commit();
}

void trace(const TraceArgs& a) {
  const auto isa = parse_isa(a.isa);
  if (!isa) throw Error("--isa: unknown ISA '" + a.isa + "' (scalar, sse4_2, avx2, avx512, best)");
  const auto tri = parse_test<TriangleTest>(a.test);
  const auto poly = parse_test<PolygonTest>(a.test);
  if (!tri && !poly) throw Error("--test: unknown test '" + a.test + "'");
  const io::Obj obj = io::read_obj(a.scene);
  const scenes::RaySet rays = io::read_rays_csv(a.rays);
  // `halfspace` names both a triangle and a polygon test: triangles when every face is one
  const bool triangles = tri && (!poly || obj.all_triangles());
  if (triangles)
    run(*triangle_soup(obj, a.scene), rays, *tri, a, *isa);
  else
    run(*polygon_soup(obj, a.scene, a.nonplanar == "split" ? NonPlanar::split : NonPlanar::refuse, *poly), rays, *poly, a,
        *isa);
}

}  // namespace

void add_trace(CLI::App& app) {
  auto args = std::make_shared<TraceArgs>();
  CLI::App* cmd = app.add_subcommand("trace", "Trace rays from a CSV file through an OBJ scene");
  cmd->add_option("--scene", args->scene, "Scene, Wavefront OBJ (v and f lines)")->required();
  cmd->add_option("--rays", args->rays, "Rays, CSV: ox,oy,oz,dx,dy,dz,tnear,tfar")->required();
  cmd->add_option("--test", args->test, "Test: barycentric, halfspace, moller_trumbore, watertight, exact, winding_angle, "
                                        "winding, crossing, fan_barycentric")
      ->required();
  cmd->add_option("--fill", args->fill,
                  "Polygons, the exact test: inside where the winding number is nonzero (the default) or odd (even_odd)")
      ->check(CLI::IsMember({"nonzero", "even_odd"}));
  cmd->add_option("--query", args->query,
                  "closest (t, u, v), any (hit only) or all (every hit: ray,k,prim,t,u,v,facing, one row per hit)")
      ->check(CLI::IsMember({"closest", "any", "all"}));
  cmd->add_flag("--cull", args->cull, "Cull back faces");
  cmd->add_option("--nonplanar", args->nonplanar,
                  "Polygon tests: refuse a face off its plane (the default) or split it into triangles")
      ->check(CLI::IsMember({"refuse", "split"}));
  add_model_option(cmd, args->model,
                   "Scene model: auto (by primitive count), soup, blocks or embree; every model gives the same answers");
  cmd->add_option("--isa", args->isa, "scalar, sse4_2, avx2, avx512 or best");
  cmd->add_option("--out", args->out, "Output CSV: ray,hit,prim,t,u,v (t, u, v as hex floats)")->required();
  cmd->callback([args] { trace(*args); });
}

}  // namespace polyhit::cli
