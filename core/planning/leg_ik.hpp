// Inverse kinematics of one leg: the joint angles that put the foot at a point given in the base
// frame, within the robot config's joint limits. Bounded nonlinear least squares on the leg's
// own chain (model::chainFramePosition: its three joints, not the whole tree) with its analytic
// first and second derivatives, by a projected, damped Newton iteration in three variables (the
// exact Hessian, so a foot out of reach, a large-residual problem, converges as fast as one in
// reach). For the drivers'
// joint PD layer: the planner turns its foot trajectories into joint targets with it, a few
// hundred solves per re-plan, so a solve allocates nothing.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/model/algorithms.hpp"
#include "core/model/robot_config.hpp"

namespace pronk::planning {

class LegIk {
 public:
  explicit LegIk(const model::Robot& robot);

  // q_leg: in, the initial guess (clamped into the limits); out, the solution. Returns the
  // remaining foot position error, m (0 when reachable; the nearest reachable point otherwise).
  double solve(int leg, const Eigen::Vector3d& p_BF, Eigen::Ref<Eigen::Vector3d> q_leg);

  // The foot position in the base frame for a leg's joint angles (the other joints nominal).
  Eigen::Vector3d footPosition(int leg, const Eigen::Vector3d& q_leg);

  int max_iterations = 30;

 private:
  struct LegChain {
    model::FrameChain chain;
    std::array<int, 3> column;  // each leg joint's column in the chain's Jacobian
    Eigen::Matrix3Xd J_chain, axes;
    Eigen::Vector3d q_min, q_max;
  };
  LegChain& legChain(int leg);
  // The foot for the leg's joint angles; with J, ∂p_BF/∂q_leg, and with S as well, the Hessian
  // of ½‖p_BF − target‖²: JᵀJ + Σ r_i ∇²p_i for the residual r.
  Eigen::Vector3d foot(LegChain& l, int leg, const Eigen::Vector3d& q_leg, Eigen::Matrix3d* J);
  Eigen::Vector3d foot(LegChain& l, int leg, const Eigen::Vector3d& q_leg, const Eigen::Vector3d& target,
                       Eigen::Matrix3d& J, Eigen::Matrix3d& H);

  const model::Robot& robot_;
  Eigen::VectorXd q_j_;  // nominal; a solve writes its leg's joints in
  std::vector<LegChain> legs_;
};

}  // namespace pronk::planning
