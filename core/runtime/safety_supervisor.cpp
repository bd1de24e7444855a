#include "core/runtime/safety_supervisor.hpp"

#include <algorithm>
#include <cmath>

namespace pronk::runtime {

SafetySupervisor::SafetySupervisor(const model::Robot& robot, const SafetyLimits& limits, double driver_watchdog)
    : robot_(robot), driver_watchdog_(driver_watchdog), monitor_(limits) {
  const auto nj = static_cast<std::size_t>(robot.model.nj);
  q_min_.resize(nj);
  q_max_.resize(nj);
  q_j_.assign(nj, 0.0);
  qd_j_.assign(nj, 0.0);
  for (std::size_t k = 0; k < nj; ++k) {
    q_min_[k] = robot.config.joint_limits[k].q_min;
    q_max_[k] = robot.config.joint_limits[k].q_max;
  }
  in_.joints = robot.model.nj;
  in_.q_min = q_min_.data();
  in_.q_max = q_max_.data();
  in_.q_j = q_j_.data();
  in_.qd_j = qd_j_.data();
}

SupervisedMode SafetySupervisor::step(double now_s, const JointReadings& r, const Eigen::Quaterniond& q_WB,
                                      bool estimator_diverged, bool stand_up_done, const DriverHealth& drivers,
                                      OperatorRequests& op) {
  const Mode before = monitor_.mode();
  for (std::size_t k = 0; k < q_j_.size(); ++k) {
    q_j_[k] = r.q[static_cast<Eigen::Index>(k)];
    qd_j_[k] = r.qd[static_cast<Eigen::Index>(k)];
  }
  // Roll and pitch from the gravity direction in the base frame (no Euler wrap-around).
  const Eigen::Vector3d z_B = q_WB.conjugate() * Eigen::Vector3d::UnitZ();
  in_.time = now_s;
  in_.missed_replies = r.missed.data();
  in_.imu_missed = r.imu_missed;
  in_.roll = std::atan2(z_B.y(), z_B.z());
  in_.pitch = -std::asin(std::clamp(z_B.x(), -1.0, 1.0));
  in_.estimator_diverged = estimator_diverged && before != Mode::kPassive;
  in_.estop = op.estop;
  in_.shutdown = op.shutdown;
  in_.loop_stalled = last_tick_s_ >= 0 && now_s - last_tick_s_ > 0.8 * driver_watchdog_;
  in_.driver_out_of_motor_mode = drivers.out_of_motor_mode;
  in_.implausible_joint = drivers.implausible;
  in_.foreign_commands = r.foreign_commands;
  in_.foreign_joint = r.foreign_joint;
  last_tick_s_ = now_s;
  in_.reset = op.reset;
  in_.request_stand = op.stand;
  in_.stand_at_once = op.stand_at_once;
  in_.request_walk = op.walk;
  in_.stand_up_done = stand_up_done;
  const Mode mode = monitor_.step(in_);
  op.reset = op.stand = op.walk = op.stand_at_once = false;
  if (mode == Mode::kEStop) op.estop = false;  // latched there now

  // The joint limits of the next checks: the config's, except that a stand-up may start from a
  // collapsed posture beyond them (inside the hardware's); it is then held to where it started,
  // with 0.2 rad of room for a robot still collapsing when the stand-up starts.
  if (mode != before) {
    for (std::size_t k = 0; k < q_j_.size(); ++k) {
      const model::JointLimits& lim = robot_.config.joint_limits[k];
      const bool up = mode == Mode::kStandUp;
      q_min_[k] = up ? std::min(lim.q_min, q_j_[k] - 0.2) : lim.q_min;
      q_max_[k] = up ? std::max(lim.q_max, q_j_[k] + 0.2) : lim.q_max;
    }
  }
  return {mode, mode != before, before, in_.loop_stalled};
}

}  // namespace pronk::runtime
