// Swing foot trajectories: from the lift-off point to the planned foothold, with a lift height
// above the higher of the two, at rest at lift-off and touch-down, so the foot neither scuffs nor
// strikes. Horizontal: a quartic blend that leaves at once (zero velocity, full acceleration at
// lift-off) and lands with zero velocity and acceleration; vertical: the minimum-jerk ramp
// between the end heights plus a bump 16 s²(1 − s)² of the lift height. A minimum-jerk start
// lingers: at 1.6 m/s the body ran on while the foot still sat behind it, and the trailing knee
// was pulled straight into its limit.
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

struct SwingBlend {
  double q, dq, ddq;  // value and derivatives with respect to s
};
// The horizontal blend from 0 to 1 on s ∈ [0, 1]: q = 6s² − 8s³ + 3s⁴ (q' = 12 s (1 − s)²).
inline SwingBlend swingBlend(double s) {
  const double u = 1 - s;
  return {s * s * (6 - 8 * s + 3 * s * s), 12 * s * u * u, 12 * u * (1 - 3 * s)};
}

}  // namespace pronk::planning
