// Pronk's IMU protocol: one sample in three classic frames, each 8 bytes, little-endian:
//   base+0 ORIENTATION  quaternion as "smallest three": bits 0-1 the index (x y z w = 0..3) of
//                       the component of largest magnitude, made positive; bits 2-16, 17-31,
//                       32-46 the other three in order, int15, 1/(√2·16383) per LSB (each lies
//                       in ±1/√2). Well conditioned for every rotation, ~1e-4 rad worst error.
//   base+1 RATE         ωx ωy ωz  int16, 0.001 rad/s per LSB (±32.767 rad/s), body axes
//   base+2 ACCEL        ax ay az  (0.002 m/s² per LSB, ±65.534 m/s²), specific force, body axes
//   bytes 6, 7 of each: sequence counter (mod 256, the same in all three frames of a sample), status
// Three frames because 3 × 3 values × 16 bits + sequence and status fill 3 × 8 bytes exactly.
// The default base id 0x080 sits below every motor reply/command id in use (0x000 master, 1..127).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>

#include "firmware_if/can_bus.hpp"

namespace pronk::can::imu {

inline constexpr std::uint32_t kDefaultBaseId = 0x080;
inline constexpr double kQuatScale = 0.70710678118654752 / 16383.0;
inline constexpr double kRateScale = 0.001;
inline constexpr double kAccelScale = 0.002;

enum Status : std::uint8_t {
  kValid = 1u << 0,
  kRateSaturated = 1u << 1,
  kAccelSaturated = 1u << 2,
  kNotCalibrated = 1u << 3,
  kFault = 1u << 7,
};

struct Sample {
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // orientation of the IMU in the world
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();         // angular rate
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();             // specific force (a − g)
  std::uint8_t sequence = 0;
  std::uint8_t status = kValid;
};

// Non-finite inputs give status kFault with zero values; saturation sets the saturated bits.
std::array<CanFrame, 3> encode(const Sample& s, std::uint32_t base_id = kDefaultBaseId);

// Collects the three frames of a sample; complete() once all three of one sequence number arrived.
class Assembler {
 public:
  explicit Assembler(std::uint32_t base_id = kDefaultBaseId) : base_(base_id) {}
  // True if the frame belongs to the IMU (consumed); false for any other id.
  bool add(const CanFrame& frame);
  // The newest complete sample, if one completed since the last take().
  std::optional<Sample> take();
  std::uint64_t malformed() const { return malformed_; }

 private:
  std::uint32_t base_;
  std::uint64_t quat_bits_ = 0;
  std::array<std::int16_t, 6> v_{};
  std::array<int, 3> seq_{-1, -1, -1};
  std::uint8_t status_ = 0;
  std::optional<Sample> ready_;
  std::uint64_t malformed_ = 0;
};

}  // namespace pronk::can::imu
