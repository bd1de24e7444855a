// Motion at a constant velocity v, given in a frame that turns at a constant yaw rate ω: the
// path of a robot that walks its command. Exact for any ω (a circular arc), so the CoM path, the
// hips and the footholds agree about where a turn leads.
#pragma once

#include <Eigen/Core>

namespace pronk::planning {

// ∫₀ᵗ R(ω s) v ds, in the frame at s = 0: the displacement after t seconds.
Eigen::Vector2d arcDisplacement(const Eigen::Vector2d& v, double yaw_rate, double t);

}  // namespace pronk::planning
