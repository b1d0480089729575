// reference/cli/scene_soups.hpp: an OBJ scene as the soup a test needs, with errors that
// name the OBJ line of the face (or triangle) they are about.
#pragma once

#include <memory>
#include <string>

#include "io/obj.hpp"
#include "polyhit/polyhit.hpp"

namespace polyhit::cli {

// The error, prefixed with FILE:LINE of the face it names (else with FILE).
Error at_line(const io::Obj& obj, const std::string& path, const Error& e);

// Triangles, with faces of more than 3 vertices triangulated (prim stays the face).
std::unique_ptr<TriangleSoup> triangle_soup(const io::Obj& obj, const std::string& path);
// Polygons, prepared for `test` so that a convex-only test on a concave face fails here.
std::unique_ptr<PolygonSoup> polygon_soup(const io::Obj& obj, const std::string& path, NonPlanar nonplanar,
                                          PolygonTest test);

}  // namespace polyhit::cli
