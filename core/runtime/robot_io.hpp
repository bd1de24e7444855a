// The controller's side of the robot's CAN buses: one MIT-mode command per joint (joint side
// through the motor map), the special frames, the lockstep SYNC, and per period the replies and
// the IMU sample. Buses are opened at construction; after that nothing allocates and the only
// system calls are the sockets' send/receive and poll.
#pragma once

#include <poll.h>

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/model/robot_config.hpp"
#include "core/wbc/whole_body_controller.hpp"
#include "firmware_if/can_bus.hpp"
#include "firmware_if/imu_protocol.hpp"
#include "firmware_if/mit_protocol.hpp"

namespace pronk::runtime {

struct JointReadings {
  Eigen::VectorXd q, qd, tau;          // joint side, from the newest replies
  std::vector<int> missed;             // consecutive periods without a reply, per joint
  std::vector<std::uint8_t> answered;  // this period
  can::imu::Sample imu;
  bool imu_fresh = false;  // a complete sample arrived this period
  int imu_missed = 0;      // consecutive periods without one
};

struct IoStats {
  std::uint64_t periods = 0, malformed_replies = 0, unknown_frames = 0, send_failures = 0;
};

class RobotIo {
 public:
  // bus_base: "vcan0", "can0", "udp" or "udp:GROUP:PORT": logical bus k is the k-th from it.
  // lockstep: every period ends with a SYNC on the IMU bus.
  RobotIo(const model::Robot& robot, const std::string& bus_base, bool lockstep);
  // With buses from `open` (logical bus index → bus), e.g. recorded ones for a benchmark.
  using BusOpener = std::function<std::unique_ptr<can::CanBus>(int bus)>;
  RobotIo(const model::Robot& robot, const BusOpener& open, bool lockstep);

  void sendSpecial(can::mit::Special s);
  void sendCommands(const std::vector<wbc::JointCommand>& commands);  // joint side, q_j order
  // Ends the period's sends (SYNC in lockstep), then collects replies and the IMU until all are
  // in or deadline_ns (CLOCK_MONOTONIC). Returns true if every motor answered.
  bool collect(std::int64_t deadline_ns);

  const JointReadings& readings() const { return r_; }
  const IoStats& stats() const { return stats_; }
  int buses() const { return static_cast<int>(buses_.size()); }
  const can::CanBus& bus(int slot) const { return *buses_[slot]; }

 private:
  void handle(std::size_t slot, const can::CanFrame& f);

  const model::Robot& robot_;
  bool lockstep_;
  std::vector<int> bus_index_;  // slot → logical bus
  std::vector<std::unique_ptr<can::CanBus>> buses_;
  std::vector<std::size_t> motor_slot_;
  std::vector<const can::mit::ActuatorRanges*> range_;
  std::vector<std::array<std::int16_t, 256>> joint_of_;  // slot → motor id → joint, or −1
  std::size_t imu_slot_ = 0;
  bool done_ = false;              // lockstep: the emulator's DONE for this period arrived
  std::uint32_t sync_period_ = 0;  // the period counter of this period's SYNC
  can::imu::Assembler assembler_;
  std::vector<pollfd> fds_;
  std::uint32_t period_ = 0;
  std::uint16_t sent_ = 0;
  JointReadings r_;
  IoStats stats_;
};

}  // namespace pronk::runtime
