// convexity.hpp (internal): is a 2D polygon convex?
#pragma once

#include <vector>

namespace polyhit::detail {

// Convex: no two turns of opposite sign, and the turns add up to one full turn (a
// pentagram turns the same way at every vertex, but twice round). Repeated vertices
// are skipped; fewer than 3 distinct vertices counts as convex (degenerate, never hit).
bool is_convex_2d(std::vector<double> x, std::vector<double> y);

}  // namespace polyhit::detail
