// The CAN load a robot's motor map puts on each of its buses at a control rate (motor commands,
// replies of reply_bytes, the IMU's three frames), worst case, against `limit` of 1 Mbit/s: a
// configuration over it is refused with the numbers. The per-frame arithmetic is firmware_if's.
#pragma once

#include <string>
#include <vector>

#include "core/model/robot_config.hpp"

namespace pronk::runtime {

struct BusBudget {
  struct Load {
    int bus;
    double utilization;
  };
  std::vector<Load> loads;
  bool ok = true;
  std::string message;
};
BusBudget busBudget(const model::RobotConfig& config, double rate_hz, int reply_bytes = 6, double limit = 0.8);

}  // namespace pronk::runtime
