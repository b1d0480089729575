// reference/io/points_csv.hpp: points as CSV, `x,y,z`, parsed like the rays CSV.
#pragma once

#include <string>
#include <vector>

#include "polyhit/types.hpp"

namespace polyhit::io {

// Errors throw polyhit::Error as "FILE:LINE: what is wrong"; a point with a non-finite
// coordinate is one (nothing can be inside at infinity).
std::vector<Vec3> read_points_csv(const std::string& path);
std::vector<Vec3> parse_points_csv(const std::string& text, const std::string& name);

inline constexpr const char* points_csv_header = "x,y,z";

}  // namespace polyhit::io
