// The controller's side of the robot's buses, reduced to what emulator tests need: motor mode,
// one MIT command per joint (joint-side targets through the motor map), SYNC, and the replies and
// IMU sample of the period. Lockstep only.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/model/robot_config.hpp"
#include "firmware_if/can_bus.hpp"
#include "firmware_if/imu_protocol.hpp"

namespace pronk::test {

class LockstepClient {
 public:
  LockstepClient(const model::Robot& robot, const std::string& bus_base);

  // One period: a frame to every motor (enter motor mode, or commands), SYNC, then the replies
  // and the IMU sample. False if not every motor answered within the wall timeout.
  bool enterMotorMode(double timeout_s = 5.0);
  bool command(const Eigen::VectorXd& q_des, const Eigen::VectorXd& qd_des, double kp, double kd,
               const Eigen::VectorXd& tau_ff, double timeout_s = 5.0);

  // Joint side, from the last replies.
  Eigen::VectorXd q, qd, tau;
  std::vector<bool> answered;
  std::optional<can::imu::Sample> imu;
  std::uint64_t malformed_replies = 0;

 private:
  bool finishPeriod(std::uint16_t frames, double timeout_s);
  const model::Robot& robot_;
  std::vector<int> bus_index_;
  std::vector<std::unique_ptr<can::CanBus>> buses_;
  std::size_t imu_slot_ = 0;
  can::imu::Assembler assembler_;
  std::uint32_t period_ = 0;
};

}  // namespace pronk::test
