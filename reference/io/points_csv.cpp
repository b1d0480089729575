#include "points_csv.hpp"

#include <cmath>

#include "float_csv.hpp"
#include "read_text.hpp"

namespace polyhit::io {

std::vector<Vec3> parse_points_csv(const std::string& text, const std::string& file) {
  std::vector<Vec3> points;
  parse_float_csv(text, file, points_csv_header, 3, [&](const float* v, std::size_t line) {
    if (!std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
      throw Error(file + ":" + std::to_string(line) + ": point " + std::to_string(points.size()) +
                  ": a coordinate is not finite");
    points.push_back({v[0], v[1], v[2]});
  });
  return points;
}

std::vector<Vec3> read_points_csv(const std::string& path) { return parse_points_csv(read_text(path), path); }

}  // namespace polyhit::io
