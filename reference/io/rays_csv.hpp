// reference/io/rays_csv.hpp: rays as CSV, `ox,oy,oz,dx,dy,dz,tnear,tfar`.
#pragma once

#include <string>

#include "scenes/scenes.hpp"

namespace polyhit::io {

// Values are parsed like strtof (decimal, hex floats, inf, nan). Errors throw
// polyhit::Error as "FILE:LINE: what is wrong". Blank lines are skipped.
scenes::RaySet read_rays_csv(const std::string& path);
scenes::RaySet parse_rays_csv(const std::string& text, const std::string& name);

inline constexpr const char* rays_csv_header = "ox,oy,oz,dx,dy,dz,tnear,tfar";

}  // namespace polyhit::io
