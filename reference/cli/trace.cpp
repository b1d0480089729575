// polyhit trace --scene FILE.obj --rays FILE.csv --test NAME [--query closest|any] [--cull]
//               [--isa NAME] [--model auto|soup|blocks|embree] [--nonplanar refuse|split] --out FILE.csv
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "io/obj.hpp"
#include "io/rays_csv.hpp"
#include "output_file.hpp"
#include "polyhit/polyhit.hpp"

namespace polyhit::cli {

namespace {

struct TraceArgs {
  std::string scene, rays, test, query = "closest", isa = "best", model = "auto", nonplanar = "refuse", out;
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
  OutputFile file(a.out);
  if (a.query == "any") {
    std::vector<std::uint8_t> hit(rays.size());
    occluded(soup, rays.view(), hit, o);
    file.stream() << "ray,hit,prim,t,u,v\n";
    for (std::size_t i = 0; i < hit.size(); ++i) file.stream() << i << ',' << int(hit[i]) << ",,,,\n";
  } else {
    std::vector<float> t(rays.size()), u(rays.size()), v(rays.size());
    std::vector<std::uint32_t> prim(rays.size());
    intersect(soup, rays.view(), HitView{t.data(), u.data(), v.data(), prim.data(), nullptr, rays.size()}, o);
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
  // name the OBJ line of the face a soup complains about
  const auto at_line = [&](const Error& e) {
    const std::string what = e.what();
    std::size_t face = 0;
    if (std::sscanf(what.c_str(), "face %zu:", &face) == 1 && face < obj.faces())
      return Error(a.scene + ":" + std::to_string(obj.face_lines[face]) + ": " + what);
    return Error(a.scene + ": " + what);
  };
  if (triangles) {
    // faces of more than 3 vertices are triangulated; prim stays the face index
    std::unique_ptr<TriangleSoup> soup;
    try {
      soup = obj.all_triangles() ? std::make_unique<TriangleSoup>(obj.positions, obj.indices)
                                 : std::make_unique<TriangleSoup>(obj.positions, obj.offsets, obj.indices);
    } catch (const Error& e) {
      throw at_line(e);
    }
    run(*soup, rays, *tri, a, *isa);
  } else {
    std::unique_ptr<PolygonSoup> soup;
    try {
      soup = std::make_unique<PolygonSoup>(obj.positions, obj.offsets, obj.indices, default_planarity_tolerance,
                                           a.nonplanar == "split" ? NonPlanar::split : NonPlanar::refuse);
      soup->prepare(*poly);
    } catch (const Error& e) {
      throw at_line(e);
    }
    run(*soup, rays, *poly, a, *isa);
  }
}

}  // namespace

void add_trace(CLI::App& app) {
  auto args = std::make_shared<TraceArgs>();
  CLI::App* cmd = app.add_subcommand("trace", "Trace rays from a CSV file through an OBJ scene");
  cmd->add_option("--scene", args->scene, "Scene, Wavefront OBJ (v and f lines)")->required();
  cmd->add_option("--rays", args->rays, "Rays, CSV: ox,oy,oz,dx,dy,dz,tnear,tfar")->required();
  cmd->add_option("--test", args->test, "Test: barycentric, halfspace, moller_trumbore, watertight, winding_angle, "
                                        "winding, crossing, fan_barycentric")
      ->required();
  cmd->add_option("--query", args->query, "closest (t, u, v) or any (hit only)")
      ->check(CLI::IsMember({"closest", "any"}));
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
