// polyhit info [--scene FILE.obj]: the version, the ISAs compiled in, those this CPU
// supports and the one `best` picks; with a scene, what the mesh is and what each scene
// model costs on it.
#include <cstdlib>
#include <iostream>
#include <map>
#include <memory>
#include <utility>

#include "commands.hpp"
#include "io/obj.hpp"
#include "polyhit/polyhit.hpp"

namespace polyhit::cli {

namespace {

void describe_isas() {
  // first, so that a POLYHIT_ISA this build or CPU lacks is refused before any output
  const Isa best = best_isa();
  std::cout << "polyhit " << version << "\n";
  std::cout << "compiled ISAs:";
  for (Isa isa : all_isas)
    if (is_compiled(isa)) std::cout << ' ' << to_string(isa);
  std::cout << "\nsupported ISAs:";
  for (Isa isa : supported_isas()) std::cout << ' ' << to_string(isa);
  std::cout << "\nbest: " << to_string(best);
  if (const char* env = std::getenv("POLYHIT_ISA"); env && *env) std::cout << " (POLYHIT_ISA=" << env << ")";
  std::cout << "\nlanes: " << lane_count(best) << "\n";
}

void describe_scene(const std::string& path) {
  const io::Obj obj = io::read_obj(path);
  std::cout << "scene: " << path << "\n";
  std::map<std::size_t, std::size_t> by_count;
  std::size_t nonplanar = 0, concave = 0, not_simple = 0;
  // directed edges by vertex index: closed and consistently oriented when each appears
  // once and its reverse once
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::size_t> directed;
  for (std::size_t f = 0; f < obj.faces(); ++f) {
    const std::uint32_t b = obj.offsets[f], e = obj.offsets[f + 1];
    ++by_count[e - b];
    for (std::uint32_t i = b; i < e; ++i) ++directed[{obj.indices[i], obj.indices[i + 1 < e ? i + 1 : b]}];
    if (e - b == 3) continue;
    std::vector<Vec3> face;
    for (std::uint32_t i = b; i < e; ++i) face.push_back(obj.positions[obj.indices[i]]);
    not_simple += !is_simple(face);
    std::vector<std::uint32_t> idx(face.size()), off{0, static_cast<std::uint32_t>(face.size())};
    for (std::uint32_t i = 0; i < idx.size(); ++i) idx[i] = i;
    try {
      const PolygonSoup one(face, off, idx);
      concave += !one.is_convex(0);
    } catch (const Error&) {
      ++nonplanar;  // the only refusal left: the face's own checks passed in read_obj
    }
  }
  std::cout << "faces: " << obj.faces() << " (";
  const char* sep = "";
  for (auto [n, count] : by_count) std::cout << sep << n << " vertices: " << count, sep = ", ";
  std::cout << ")\nnon-planar: " << nonplanar << " (beyond " << default_planarity_tolerance
            << " x the face's diagonal)\nconcave: " << concave << "\nnot simple: " << not_simple << "\n";
  std::size_t boundary = 0, nonmanifold = 0;
  for (auto [edge, count] : directed) {
    const auto back = directed.find({edge.second, edge.first});
    const std::size_t reverse = back == directed.end() ? 0 : back->second;
    if (count > 1 || reverse > 1) ++nonmanifold;
    else if (reverse == 0) ++boundary;
  }
  std::cout << "closed: " << (boundary == 0 && nonmanifold == 0 ? "yes" : "no") << " (" << boundary
            << " boundary edges, " << nonmanifold << " non-manifold or inconsistently oriented)\n";
  // bytes per primitive of each model, for the triangle tests (faces triangulated)
  std::unique_ptr<TriangleSoup> tri;
  try {
    tri = obj.all_triangles() ? std::make_unique<TriangleSoup>(obj.positions, obj.indices)
                              : std::make_unique<TriangleSoup>(obj.positions, obj.offsets, obj.indices);
  } catch (const Error& e) {
    std::cout << "triangle tests: refused: " << e.what() << "\n";
    return;
  }
  std::cout << "triangles: " << tri->size() << "; automatic model: "
            << to_string(choose_model(Model::automatic, tri->size())) << "\nbytes per triangle:\n";
  for (TriangleTest t : all_triangle_tests) {
    std::cout << "  " << to_string(t) << ":";
    for (Model m : {Model::soup, Model::blocks, Model::embree})
      std::cout << ' ' << to_string(m) << ' ' << bytes_per_primitive(*tri, t, m);
    std::cout << "\n";
  }
}

}  // namespace

void add_info(CLI::App& app) {
  auto scene = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("info", "Show the version and the ISAs of this CPU; with --scene, what a mesh is");
  cmd->add_option("--scene", *scene, "An OBJ mesh: faces by vertex count, non-planar, concave, closed, bytes per model");
  cmd->callback([scene] {
    describe_isas();
    if (!scene->empty()) describe_scene(*scene);
  });
}

}  // namespace polyhit::cli
