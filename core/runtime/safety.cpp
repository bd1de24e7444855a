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
  entered_s_ = time;
  walk_pending_ = false;
}

void SafetyMonitor::refuse(const char* reason, int detail) {
  refusal_ = Refusal{reason, detail};
  ++refused_;
}

Mode SafetyMonitor::step(const SafetyInputs& in) {
  refusal_ = Refusal{};
  const bool asked = in.request_stand || in.request_walk || in.reset;
  // The operator's e-stop wins over everything, and latches.
  if (in.estop && mode_ != Mode::kEStop) {
    go(Mode::kEStop, in.time, "operator e-stop");
    if (asked) refuse("e-stop: the request was not taken");
    return mode_;
  }
  if (in.shutdown) {
    if (mode_ != Mode::kDamping && mode_ != Mode::kEStop) go(Mode::kDamping, in.time, "controller stopping");
    if (asked) refuse("the controller is stopping");
    return mode_;
  }
  if (mode_ == Mode::kEStop || mode_ == Mode::kDamping) {
    if (in.reset && !in.estop)
      go(Mode::kPassive, in.time, "operator reset");
    else if (in.request_stand || in.request_walk)
      refuse(mode_ == Mode::kEStop ? "the e-stop is latched: reset first" : "in DAMPING after a fault: reset first");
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
  }
  if (mode_ == Mode::kStandUp && in.stand_up_done) go(Mode::kStand, in.time, "stand-up done");
  requests(in);
  return mode_;
}

// The operator's requests, in a mode without a fault this step.
void SafetyMonitor::requests(const SafetyInputs& in) {
  if (in.reset) refuse("nothing to reset: not in DAMPING or E_STOP");
  switch (mode_) {
    case Mode::kPassive:
      if (in.request_walk) {
        refuse("walk starts from STAND: stand first");
      } else if (in.request_stand) {
        int fastest = -1;
        double speed = limits_.stand_up_joint_speed;
        for (int k = 0; in.qd_j != nullptr && !in.stand_at_once && k < in.joints; ++k) {
          if (!(std::abs(in.qd_j[k]) <= speed)) {
            fastest = k;
            speed = std::isfinite(in.qd_j[k]) ? std::abs(in.qd_j[k]) : 1e300;
          }
        }
        if (fastest >= 0)
          refuse(kRefusalStillMoving, fastest);
        else
          go(Mode::kStandUp, in.time, "operator: stand");
      }
      break;
    case Mode::kStandUp:
      if (in.request_walk) refuse("the stand-up is under way: walk once in STAND");
      break;
    case Mode::kStand:
      walk_pending_ = (walk_pending_ || in.request_walk) && !in.request_stand;
      if (walk_pending_ && in.time - entered_s_ >= limits_.stand_settle)
        go(Mode::kLocomotion, in.time, "operator: walk");
      break;
    case Mode::kLocomotion:
      if (in.request_stand) go(Mode::kStand, in.time, "operator: stand");
      break;
    default:
      break;
  }
}

}  // namespace pronk::runtime
