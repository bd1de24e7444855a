#include "core/runtime/safety.hpp"

#include <cmath>

namespace pronk::runtime {

const char* modeName(Mode m) {
  switch (m) {
    case Mode::kPassive:
      return "PASSIVE";
    case Mode::kStandUp:
      return "STAND_UP";
    case Mode::kStand:
      return "STAND";
    case Mode::kLocomotion:
      return "LOCOMOTION";
    case Mode::kDamping:
      return "DAMPING";
    case Mode::kEStop:
      return "E_STOP";
  }
  return "?";
}

SafetyMonitor::SafetyMonitor(const SafetyLimits& limits) : limits_(limits) {}

const Transition& SafetyMonitor::transition(int back) const {
  static const Transition none{};
  if (back < 0 || static_cast<std::uint64_t>(back) >= count_ || back >= kHistory) return none;
  return ring_[(count_ - 1 - static_cast<std::uint64_t>(back)) % kHistory];
}

void SafetyMonitor::go(Mode to, double time, const char* reason, int detail) {
  ring_[count_ % kHistory] = Transition{time, mode_, to, reason, detail};
  ++count_;
  mode_ = to;
}

Mode SafetyMonitor::step(const SafetyInputs& in) {
  // The operator's e-stop wins over everything, and latches.
  if (in.estop && mode_ != Mode::kEStop) {
    go(Mode::kEStop, in.time, "operator e-stop");
    return mode_;
  }
  if (in.shutdown) {
    if (mode_ != Mode::kDamping && mode_ != Mode::kEStop) go(Mode::kDamping, in.time, "controller stopping");
    return mode_;
  }
  if (mode_ == Mode::kEStop || mode_ == Mode::kDamping) {
    if (in.reset && !in.estop) go(Mode::kPassive, in.time, "operator reset");
    return mode_;
  }

  // Faults: only where motors are powered (PASSIVE sends nothing but zero commands).
  if (mode_ != Mode::kPassive) {
    for (int k = 0; in.missed_replies != nullptr && k < in.joints; ++k) {
      if (in.missed_replies[k] >= limits_.missed_replies) {
        go(Mode::kDamping, in.time, "motor lost: no reply", k);
        return mode_;
      }
    }
    // Without the IMU the orientation is unknown within a few periods: stop.
    if (in.imu_missed >= limits_.imu_missed) {
      go(Mode::kDamping, in.time, "IMU lost: no sample");
      return mode_;
    }
    for (int k = 0; in.q_j != nullptr && k < in.joints; ++k) {
      const double q = in.q_j[k];
      if (!std::isfinite(q) || q < in.q_min[k] - limits_.joint_margin || q > in.q_max[k] + limits_.joint_margin) {
        go(Mode::kDamping, in.time, "joint beyond its limits", k);
        return mode_;
      }
    }
    if (!(std::abs(in.roll) <= limits_.max_roll) || !(std::abs(in.pitch) <= limits_.max_pitch)) {
      go(Mode::kDamping, in.time, "base roll or pitch beyond limits");
      return mode_;
    }
    if (in.loop_stalled) {
      go(Mode::kDamping, in.time, "loop stalled past the drivers' watchdog");
      return mode_;
    }
    // A reading no actuator can produce: what the joint really does is unknown.
    if (in.implausible_joint >= 0) {
      go(Mode::kDamping, in.time, "implausible joint reading", in.implausible_joint);
      return mode_;
    }
    if (in.driver_out_of_motor_mode >= 0 && (mode_ == Mode::kStand || mode_ == Mode::kLocomotion)) {
      go(Mode::kDamping, in.time, "driver out of motor mode", in.driver_out_of_motor_mode);
      return mode_;
    }
    // Another master on the bus (a second controller, a stray tool) commands our motors: what
    // they do is no longer ours to know.
    if (limits_.foreign_commands_fault && in.foreign_commands > 0) {
      go(Mode::kDamping, in.time, "foreign command frames on the bus", in.foreign_joint);
      return mode_;
    }
    if (in.estimator_diverged) {
      go(Mode::kDamping, in.time, "state estimator diverged");
      return mode_;
    }
    // A lost operator is not a fault of the robot: it stops walking and stands (the controller
    // lands the swings under way first), rather than collapsing in DAMPING mid-stride.
    if (mode_ == Mode::kLocomotion && in.time - in.last_command_time > limits_.command_timeout) {
      go(Mode::kStand, in.time, "command timeout");
      return mode_;
    }
  }

  // Requests.
  switch (mode_) {
    case Mode::kPassive:
      if (in.request_stand) go(Mode::kStandUp, in.time, "operator: stand");
      if (in.request_walk) ++refused_;
      break;
    case Mode::kStandUp:
      if (in.stand_up_done) go(Mode::kStand, in.time, "stand-up done");
      if (in.request_walk) ++refused_;
      break;
    case Mode::kStand:
      if (in.request_walk) go(Mode::kLocomotion, in.time, "operator: walk");
      break;
    case Mode::kLocomotion:
      if (in.request_stand) go(Mode::kStand, in.time, "operator: stand");
      break;
    default:
      break;
  }
  return mode_;
}

}  // namespace pronk::runtime
