// Swing foot trajectories: from the lift-off point to the planned foothold, with a lift height
// above the higher of the two, and zero velocity and acceleration at lift-off and touch-down, so
// the foot neither scuffs nor strikes. Horizontal: the minimum-jerk quintic; vertical: that
// quintic between the end heights plus a bump 64 s³(1 − s)³ of the lift height.
#pragma once

#include <Eigen/Core>

namespace pronk::planning {

struct SwingSpec {
  Eigen::Vector3d from = Eigen::Vector3d::Zero();
  Eigen::Vector3d to = Eigen::Vector3d::Zero();
  double t_lift = 0.0;  // s, in the plan's time
  double t_touch = 0.3;
  double height = 0.08;  // apex above the higher end, m
};

struct FootState {
  Eigen::Vector3d p, v, a;
};

// Before t_lift the foot is at `from`, after t_touch at `to`, both at rest.
FootState swingState(const SwingSpec& swing, double t);

}  // namespace pronk::planning
