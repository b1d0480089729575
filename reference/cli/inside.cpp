// polyhit inside --scene FILE.obj --points FILE.csv [--test watertight|exact|winding]
//                [--fill nonzero|even-odd] [--model ...] [--isa ...] [--allow-open] --out FILE.csv
// Point-in-mesh: the winding number of the scene about each point (polyhit/inside.hpp).
#include <memory>

#include "commands.hpp"
#include "io/obj.hpp"
#include "io/points_csv.hpp"
#include "io/output_file.hpp"
#include "polyhit/polyhit.hpp"
#include "scene_soups.hpp"

namespace polyhit::cli {

namespace {

struct InsideArgs {
  std::string scene, points, test = "watertight", fill = "nonzero", model = "auto", isa = "best", out;
  bool allow_open = false;
};

template <class Soup, class Test>
void run(const Soup& soup, const io::Obj& obj, const std::vector<Vec3>& p, Test test, const InsideArgs& a, Isa isa) {
  InsideOptions<Test> o;
  o.test = test, o.isa = isa, o.model = *parse_model(a.model), o.allow_open = a.allow_open;
  std::vector<float> x(p.size()), y(p.size()), z(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) x[i] = p[i].x, y[i] = p[i].y, z[i] = p[i].z;
  std::vector<std::int32_t> w(p.size());
  std::vector<std::uint8_t> on(p.size());
  try {
    winding_numbers(soup, PointView{x.data(), y.data(), z.data(), p.size()}, WindingView{w.data(), on.data(), w.size()},
                    o);
  } catch (const Error& e) {
    if (e.item().kind == Error::Kind::point) throw Error(a.points + ": " + e.what(), e.item());
    throw at_line(obj, a.scene, e);
  }
  io::OutputFile file(a.out);
  file.stream() << "point,winding,inside,on_surface\n";
  const bool even_odd = a.fill == "even-odd";
  for (std::size_t i = 0; i < p.size(); ++i)
    file.stream() << i << ',' << w[i] << ',' << (even_odd ? (w[i] & 1) != 0 : w[i] != 0) << ',' << int(on[i]) << '\n';
  file.commit();
}

void inside_command(const InsideArgs& a) {
  const auto isa = parse_isa(a.isa);
  if (!isa) throw Error("--isa: unknown ISA '" + a.isa + "' (scalar, sse4_2, avx2, avx512, best)");
  const io::Obj obj = io::read_obj(a.scene);
  const std::vector<Vec3> points = io::read_points_csv(a.points);
  if (a.test != "winding")
    run(*triangle_soup(obj, a.scene), obj, points, *parse_test<TriangleTest>(a.test), a, *isa);
  else run(*polygon_soup(obj, a.scene, NonPlanar::refuse, PolygonTest::winding), obj, points, PolygonTest::winding, a, *isa);
}

}  // namespace

void add_inside(CLI::App& app) {
  auto args = std::make_shared<InsideArgs>();
  CLI::App* cmd = app.add_subcommand("inside", "Point-in-mesh: the winding number of a closed OBJ mesh about each point");
  cmd->add_option("--scene", args->scene, "Closed mesh, Wavefront OBJ (v and f lines)")->required();
  cmd->add_option("--points", args->points, "Points, CSV: x,y,z")->required();
  cmd->add_option("--test", args->test, "watertight (triangles, faces triangulated) or winding (polygons)")
      ->check(CLI::IsMember({"watertight", "exact", "winding"}));
  cmd->add_option("--fill", args->fill, "inside by nonzero winding or by even-odd")
      ->check(CLI::IsMember({"nonzero", "even-odd"}));
  add_model_option(cmd, args->model, "Scene model: auto, soup, blocks or embree; every model gives the same answers");
  cmd->add_option("--isa", args->isa, "scalar, sse4_2, avx2, avx512 or best");
  cmd->add_flag("--allow-open", args->allow_open, "Count crossings on a mesh that is not closed instead of refusing it");
  cmd->add_option("--out", args->out, "Output CSV: point,winding,inside,on_surface")->required();
  cmd->callback([args] { inside_command(*args); });
}

}  // namespace polyhit::cli
