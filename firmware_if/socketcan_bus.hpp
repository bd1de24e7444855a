// SocketCAN (CAN_RAW) on a named interface: vcan0.. in simulation, can0.. on the robot.
// Non-blocking; error frames on and decoded into the bus state; kernel receive timestamps;
// kernel drops counted through SO_RXQ_OVFL; a full transmit queue is a counted drop, never a
// retry with a sleep.
#pragma once

#include <string>

#include "firmware_if/can_bus.hpp"

namespace pronk::can {

class SocketCanBus final : public CanBus {
 public:
  // Throws BusError that says what to do: no AF_CAN in the kernel, no such interface.
  explicit SocketCanBus(const std::string& interface);
  ~SocketCanBus() override;

  const std::string& name() const override { return name_; }
  bool send(const CanFrame& frame) override;
  bool receive(CanFrame& frame, std::int64_t deadline_ns) override;
  void setFilters(std::span<const CanFilter> filters) override;
  int fd() const override { return fd_; }

  // Whether this kernel offers AF_CAN at all (a CAN_RAW socket can be created).
  static bool kernelHasCan();

 private:
  void handleErrorFrame(std::uint32_t can_id, const std::uint8_t* data);

  std::string name_;
  int fd_ = -1;
  std::uint32_t kernel_drops_ = 0;
};

}  // namespace pronk::can
