#include "core/runtime/modes.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/min_jerk.hpp"
#include "core/planning/terrain.hpp"

namespace pronk::runtime {

double headingOf(const Eigen::Quaterniond& q_WB) {
  const Eigen::Vector3d x = q_WB * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

void UniformMode::update(const RobotState& s, std::vector<JointCommand>& cmd) {
  for (std::size_t k = 0; k < cmd.size(); ++k)
    cmd[k] = {s.readings->q[static_cast<Eigen::Index>(k)], 0.0, 0.0, kp_, kd_};
}

StandUpMode::StandUpMode(const model::Robot& robot, double duration, double kp, double kd)
    : robot_(robot), duration_(duration), kp_(kp), kd_(kd), q_start_(robot.config.nominal_joints) {}

void StandUpMode::enter(const RobotState& s) {
  start_s_ = s.time;
  q_start_ = s.readings->q;
}

void StandUpMode::update(const RobotState& s, std::vector<JointCommand>& cmd) {
  const double phase = std::clamp((s.time - start_s_) / duration_, 0.0, 1.0);
  const MinJerk mj = minJerk(phase);
  const double b = mj.q, db = mj.dq / duration_;
  for (std::size_t k = 0; k < cmd.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    const double d = robot_.config.nominal_joints[i] - q_start_[i];
    cmd[k] = {q_start_[i] + b * d, db * d, 0.0, kp_, kd_};
  }
  // The weight shared by the four feet, as feed-forward: τ = −J_legᵀ λ, λ = (0, 0, m g / 4) on
  // each foot, so the PD only corrects the path instead of carrying the robot.
  const Eigen::Vector3d lambda(0, 0, -robot_.model.total_mass * robot_.model.gravity_W.z() / model::kLegs);
  for (int f = 0; f < model::kLegs; ++f) {
    const model::Leg& l = robot_.config.legs[f];
    const Eigen::Vector3d tau = -s.legs.J_leg[f].transpose() * lambda;
    for (int i = 0; i < 3; ++i) cmd[static_cast<std::size_t>(l.joints[i])].tau_ff = tau[i];
  }
}

BodyTracking::BodyTracking(const model::Robot& robot, const wbc::WbcGains& gains, double hold_kp, double hold_kd)
    : robot_(robot), wbc_(robot, gains), hold_kp_(hold_kp), hold_kd_(hold_kd) {}

wbc::QpStatus BodyTracking::track(const RobotState& s, std::vector<JointCommand>& cmd) {
  const wbc::WbcOutput& out = wbc_.update(*s.kin, s.q, s.u, ref_);
  status_ = static_cast<int>(out.status);
  if (out.status == wbc::QpStatus::kFailed) {
    // Hold the joints where they are: better than a torque from a failed solve.
    for (std::size_t k = 0; k < cmd.size(); ++k)
      cmd[k] = {robot_.config.nominal_joints[static_cast<Eigen::Index>(k)], 0.0, 0.0, hold_kp_, hold_kd_};
  } else {
    for (std::size_t k = 0; k < cmd.size(); ++k) cmd[k] = out.commands[k];
  }
  return out.status;
}

void StandMode::enter(const RobotState& s) {
  wbc::WbcReference& ref = body_.reference();
  ref = wbc::WbcReference{};
  std::array<Eigen::Vector3d, model::kLegs> contacts;
  for (int f = 0; f < model::kLegs; ++f) contacts[f] = model::contactPoint(robot_.config, s.p_WF[f]);
  planning::TerrainPlane plane = planning::fitTerrain(contacts);  // its height: the contacts' mean
  if (plane.residual > planning::kOnePlaneResidual) plane.gradient.setZero();
  ref.p_WB = s.estimate->p_WB;
  ref.p_WB.z() = plane.height + robot_.config.nominal_base_height;
  ref.yaw = headingOf(s.q_WB_imu);
  ref.q_WB = Eigen::Quaterniond(planning::baseOnSlope(plane.gradient, ref.yaw));
  ref.terrain_normal = plane.normal();
}

}  // namespace pronk::runtime
