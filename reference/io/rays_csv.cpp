#include "rays_csv.hpp"

#include "float_csv.hpp"
#include "read_text.hpp"

namespace polyhit::io {

scenes::RaySet parse_rays_csv(const std::string& text, const std::string& file) {
  scenes::RaySet rays;
  parse_float_csv(text, file, rays_csv_header, 8,
                  [&](const float* v, std::size_t) { rays.add({v[0], v[1], v[2]}, {v[3], v[4], v[5]}, v[6], v[7]); });
  return rays;
}

scenes::RaySet read_rays_csv(const std::string& path) { return parse_rays_csv(read_text(path), path); }

}  // namespace polyhit::io
