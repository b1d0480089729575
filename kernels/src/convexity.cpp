#include "convexity.hpp"

#include <cmath>
#include <numbers>

namespace polyhit::detail {

bool is_convex_2d(std::vector<double> x, std::vector<double> y) {
  std::vector<double> px, py;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!px.empty() && x[i] == px.back() && y[i] == py.back()) continue;  // no direction
    px.push_back(x[i]), py.push_back(y[i]);
  }
  while (px.size() > 1 && px.back() == px.front() && py.back() == py.front()) px.pop_back(), py.pop_back();
  const std::size_t m = px.size();
  if (m < 3) return true;
  int sign = 0;
  double turning = 0;
  for (std::size_t i = 0; i < m; ++i) {
    const std::size_t j = (i + 1) % m, k = (i + 2) % m;
    const double ax = px[j] - px[i], ay = py[j] - py[i], bx = px[k] - px[j], by = py[k] - py[j];
    const double cross = ax * by - ay * bx;
    const int s = (cross > 0) - (cross < 0);
    if (s != 0 && sign != 0 && s != sign) return false;
    if (s != 0) sign = s;
    turning += std::atan2(cross, ax * bx + ay * by);
  }
  return std::abs(std::abs(turning) - 2 * std::numbers::pi) < 1e-6;
}

}  // namespace polyhit::detail
