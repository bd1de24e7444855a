#include "core/runtime/driver_monitor.hpp"

#include <algorithm>
#include <cmath>

#include "firmware_if/mit_protocol.hpp"

namespace pronk::runtime {

DriverMonitor::DriverMonitor(const model::Robot& robot, double dt, int periods) : periods_(periods), dt_(dt) {
  const auto nj = static_cast<std::size_t>(robot.model.nj);
  for (std::size_t k = 0; k < nj; ++k) {
    const can::mit::ActuatorRanges* a = can::mit::findActuator(robot.config.motors[k].model);
    // One step of the 12-bit torque field; a zero current lands within a step of zero.
    const double step = a != nullptr ? (a->t.max - a->t.min) / 4095.0 : 0.05;
    const double effort = robot.config.joint_limits[k].effort;
    zero_band_.push_back(1.5 * step);
    asked_min_.push_back(std::max({0.5, 0.05 * effort, 4.0 * step}));
    effort_.push_back(effort);
    speed_.push_back(robot.config.joint_limits[k].velocity);
  }
  count_.assign(nj, 0);
  last_q_.assign(nj, 0.0);
  since_.assign(nj, -1);
}

void DriverMonitor::clear() {
  std::fill(count_.begin(), count_.end(), 0);
}

DriverHealth DriverMonitor::update(const std::vector<JointCommand>& sent, const JointReadings& r) {
  DriverHealth h;
  for (std::size_t k = 0; k < count_.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (!r.answered[k]) {
      if (since_[k] >= 0) ++since_[k];
      continue;
    }
    if (since_[k] >= 0) {
      const double reach = 3.0 * speed_[k] * dt_ * (since_[k] + 1) + 0.05;
      if (!(std::abs(r.q[i] - last_q_[k]) <= reach) && h.implausible < 0) h.implausible = static_cast<int>(k);
    }
    last_q_[k] = r.q[i];
    since_[k] = 0;
  }
  for (std::size_t k = 0; k < count_.size() && k < sent.size(); ++k) {
    const auto i = static_cast<Eigen::Index>(k);
    if (!r.answered[k] || std::abs(r.qd[i]) > speed_[k]) {
      count_[k] = 0;
      continue;
    }
    const JointCommand& c = sent[k];
    const double asked =
        std::clamp(c.kp * (c.q_des - r.q[i]) + c.kd * (c.qd_des - r.qd[i]) + c.tau_ff, -effort_[k], effort_[k]);
    const bool silent_motor = std::abs(asked) >= asked_min_[k] && std::abs(r.tau[i]) <= zero_band_[k];
    count_[k] = silent_motor ? count_[k] + 1 : 0;
    if (h.out_of_motor_mode < 0 && count_[k] >= periods_) h.out_of_motor_mode = static_cast<int>(k);
  }
  return h;
}

}  // namespace pronk::runtime
