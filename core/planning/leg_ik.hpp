// Inverse kinematics of one leg: the joint angles that put the foot at a point
// given in the base frame, within the robot config's joint limits, by bounded nonlinear least
// squares on Ceres with the model's analytic foot Jacobian. For the drivers' joint PD layer:
// the planner turns its foot trajectories into joint targets with it.
#pragma once

#include <Eigen/Core>
#include <memory>

#include "core/model/robot_config.hpp"

namespace pronk::planning {

class LegIk {
 public:
  explicit LegIk(const model::Robot& robot);
  ~LegIk();
  LegIk(const LegIk&) = delete;
  LegIk& operator=(const LegIk&) = delete;

  // q_leg: in, the initial guess (clamped into the limits); out, the solution. Returns the
  // remaining foot position error, m (0 when reachable; the nearest reachable point otherwise).
  double solve(int leg, const Eigen::Vector3d& p_BF, Eigen::Ref<Eigen::Vector3d> q_leg);

  // The foot position in the base frame for a leg's joint angles (the other joints nominal).
  Eigen::Vector3d footPosition(int leg, const Eigen::Vector3d& q_leg);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pronk::planning
