#include "scene_soups.hpp"

namespace polyhit::cli {

Error at_line(const io::Obj& obj, const std::string& path, const Error& e) {
  const Error::Item& item = e.item();
  std::size_t face = obj.faces();
  if (item.kind == Error::Kind::face) face = item.index;
  // a soup of index triples numbers the OBJ's faces when they are all triangles
  if (item.kind == Error::Kind::triangle && obj.all_triangles()) face = item.index;
  if (face < obj.faces()) return Error(path + ":" + std::to_string(obj.face_lines[face]) + ": " + e.what(), item);
  return Error(path + ": " + e.what(), item);
}

std::unique_ptr<TriangleSoup> triangle_soup(const io::Obj& obj, const std::string& path) {
  try {
    return obj.all_triangles() ? std::make_unique<TriangleSoup>(obj.positions, obj.indices)
                               : std::make_unique<TriangleSoup>(obj.positions, obj.offsets, obj.indices);
  } catch (const Error& e) {
    throw at_line(obj, path, e);
  }
}

std::unique_ptr<PolygonSoup> polygon_soup(const io::Obj& obj, const std::string& path, NonPlanar nonplanar,
                                          PolygonTest test) {
  try {
    auto soup = std::make_unique<PolygonSoup>(obj.positions, obj.offsets, obj.indices, default_planarity_tolerance,
                                              nonplanar);
    soup->prepare(test);
    return soup;
  } catch (const Error& e) {
    throw at_line(obj, path, e);
  }
}

}  // namespace polyhit::cli
