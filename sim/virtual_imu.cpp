#include "sim/virtual_imu.hpp"

namespace pronk::sim {

Eigen::Vector3d VirtualImu::noise(double sigma) {
  if (sigma <= 0.0) return Eigen::Vector3d::Zero();
  std::normal_distribution<double> n(0.0, sigma);
  return {n(rng_), n(rng_), n(rng_)};
}

std::array<can::CanFrame, 3> VirtualImu::sample(const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& omega_B,
                                                const Eigen::Vector3d& a_W, const Eigen::Vector3d& g_W) {
  can::imu::Sample s;
  const Eigen::Vector3d tilt = noise(model_.orientation_noise);
  s.q_WB = q_WB * Eigen::Quaterniond(
                      Eigen::AngleAxisd(tilt.norm(), tilt.norm() > 0 ? tilt.normalized() : Eigen::Vector3d::UnitX()));
  s.omega_B = omega_B + model_.gyro_bias + noise(model_.gyro_noise);
  s.f_B = q_WB.conjugate() * (a_W - g_W) + model_.accel_bias + noise(model_.accel_noise);
  s.sequence = sequence_++;
  s.status = can::imu::kValid;
  return can::imu::encode(s);
}

}  // namespace pronk::sim
