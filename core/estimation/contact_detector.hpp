// Contact from the legs' joint torques: the force a foot presses on the ground is
// F = −(J_leg)⁻ᵀ τ_leg (the leg's own gravity and inertia neglected), with J_leg the foot's
// translation Jacobian in its three joints; a foot is in contact when F_z exceeds a threshold.
// Part of estimation: what is down is as much an estimate as where the base is.
#pragma once

#include <Eigen/Core>
#include <array>

#include "core/model/data.hpp"
#include "core/model/robot_config.hpp"

namespace pronk::estimation {

struct LegContacts {
  std::array<Eigen::Matrix3d, model::kLegs> J_leg{};  // foot Jacobians in the leg's joints, world axes
  std::array<double, model::kLegs> normal_force{};    // N
  std::array<bool, model::kLegs> contact{};
};

class ContactDetector {
 public:
  ContactDetector(const model::Robot& robot, double threshold_N);

  // data: forward kinematics at the tick's orientation and joints; tau: joint torques.
  void update(const model::Data& data, const Eigen::VectorXd& tau, LegContacts& out);

 private:
  const model::Robot& robot_;
  double threshold_;
  Eigen::MatrixXd J_;  // 3 × nu
};

}  // namespace pronk::estimation
