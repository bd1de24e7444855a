// Bring-up's jog, for the person at the robot: one joint moves while a key is held, + (or = k)
// up and - (or j) down, at `speed`, its target inside the controller's limits and within
// torque_cap / kp of the reading; let go, it holds where it is; x, q, ESC or Ctrl-C, or `idle_s`
// without a key, and it leaves motor mode and the jog ends. The other joints stay out of motor
// mode.
#pragma once

#include <functional>

#include "core/bringup/session.hpp"

namespace pronk::bringup {

struct JogOptions {
  double speed = 0.3;       // rad/s
  double kp = 10.0;         // N·m/rad
  double kd = 0.5;          // N·m·s/rad
  double torque_cap = 3.0;  // N·m
  double idle_s = 10.0;     // without a key: the jog ends
  double rate_hz = 200.0;
};

struct JogResult {
  bool answered = false;  // the joint answered at the start
  double q_start = 0.0, q_end = 0.0;
  double target = 0.0;    // the last target
  bool stopped = false;   // by the operator (an e-stop key or the end of input); else idle
};

// `show` is called at about 10 Hz with the reading and the target, for the terminal.
JogResult jog(const model::Robot& robot, Session& session, Operator& op, int joint, const JogOptions& o,
              const std::function<void(double q, double target)>& show = {});

}  // namespace pronk::bringup
