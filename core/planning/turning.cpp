#include "core/planning/turning.hpp"

#include <cmath>

namespace pronk::planning {

Eigen::Vector2d arcDisplacement(const Eigen::Vector2d& v, double yaw_rate, double t) {
  // ∫₀ᵗ R(ωs) ds = [[S, −C], [C, S]] with S = sin(ωt)/ω and C = (1 − cos ωt)/ω = 2 sin²(ωt/2)/ω,
  // written so that nothing cancels as ω goes to zero.
  if (yaw_rate == 0.0) return v * t;
  const double a = yaw_rate * t, h = std::sin(0.5 * a);
  const double S = std::sin(a) / yaw_rate, C = 2.0 * h * h / yaw_rate;
  return {S * v.x() - C * v.y(), C * v.x() + S * v.y()};
}

}  // namespace pronk::planning
