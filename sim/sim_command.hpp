// Run-time commands to the emulator (PRONK_SIM_COMMAND, firmware_if/lcm/sim_command_t.lcm),
// validated before anything acts on them: an unknown action, joint or bus, a non-finite number
// or a value outside its physical range is rejected and counted by reason, never clamped (a
// typo in a fault test must not silently become a different test).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "pronk_lcm/sim_command_t.hpp"

namespace pronk::sim {

// What a fault or push may ask for, at run time and in world files alike.
struct SimLimits {
  static constexpr double kMaxForce = 5000.0;    // N, each component of a push
  static constexpr double kMaxTorque = 1000.0;   // N·m
  static constexpr double kMaxPushTime = 10.0;   // s
  static constexpr double kMaxExtraDelay = 0.5;  // s, added to every reply
};

struct SimCommand {
  enum class Action : std::uint8_t {
    kSilence,
    kGarbage,
    kRevive,
    kRest,
    kImuDropout,
    kImuRestore,
    kUnplug,
    kReplug,
    kFrameLoss,
    kExtraDelay,
    kPush,
    kPowerCycle
  };
  Action action = Action::kRevive;
  int joint = -1;      // silence, garbage, revive, rest, power_cycle: index into the robot's joints
  int bus = -1;        // unplug, replug: a logical bus in use
  double value = 0.0;  // frame_loss: probability; extra_delay: s
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero(), torque_W = Eigen::Vector3d::Zero();
  double duration = 0.0;  // push, s
};

enum class SimRejection : std::uint8_t { kAction, kJoint, kBus, kNonFinite, kRange, kCount };
const char* simRejectionName(SimRejection r);

class SimCommandValidator {
 public:
  // joints: the robot's joint names in model order; buses: the logical buses in use.
  SimCommandValidator(std::vector<std::string> joints, std::vector<int> buses);

  // False (and counted) if rejected; `out` is written only when accepted.
  bool validate(const pronk_lcm::sim_command_t& msg, SimCommand& out);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t rejected(SimRejection r) const { return rejected_[static_cast<int>(r)]; }
  std::uint64_t rejectedTotal() const;
  // The reason of the last rejection (for the log).
  SimRejection lastRejection() const { return last_; }

 private:
  bool reject(SimRejection r);

  std::vector<std::string> joints_;
  std::vector<int> buses_;
  std::uint64_t accepted_ = 0;
  std::array<std::uint64_t, static_cast<int>(SimRejection::kCount)> rejected_{};
  SimRejection last_ = SimRejection::kCount;
};

}  // namespace pronk::sim
