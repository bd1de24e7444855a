// A virtual IMU on the base: orientation, angular rate and specific force with white noise and
// constant bias, sent in Pronk's IMU protocol (firmware_if/imu_protocol.hpp).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <random>

#include "firmware_if/imu_protocol.hpp"
#include "sim/world_config.hpp"

namespace pronk::sim {

class VirtualImu {
 public:
  VirtualImu(const ImuModel& model, unsigned seed) : model_(model), rng_(seed) {}
  // a_W: the base origin's acceleration, g_W: gravity (both world).
  std::array<can::CanFrame, 3> sample(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& omega_B,
                                      const Eigen::Vector3d& a_W, const Eigen::Vector3d& g_W);

 private:
  Eigen::Vector3d noise(double sigma);
  ImuModel model_;
  std::mt19937 rng_;
  std::uint8_t sequence_ = 0;
};

}  // namespace pronk::sim
