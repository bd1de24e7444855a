// The safety stage of a tick: the SafetyMonitor's inputs built from what the tick read and
// estimated and what the operator asked, the joint-limit band it checks against (widened for a
// stand-up that starts from a collapsed posture), and the step itself. The monitor stays a pure
// state machine; this is where the robot's facts are gathered for it.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "core/model/robot_config.hpp"
#include "core/runtime/driver_monitor.hpp"
#include "core/runtime/hardware_interface.hpp"
#include "core/runtime/safety.hpp"

namespace pronk::runtime {

// The operator's requests since the last tick (each taken once) and the e-stop latch request.
struct OperatorRequests {
  bool stand = false, walk = false, reset = false, estop = false, shutdown = false;
  bool stand_at_once = false;    // the stand does not wait for the joints to come to rest
  double last_command_s = -1e9;  // controller time of the last valid command
};

struct SupervisedMode {
  Mode mode = Mode::kPassive;
  bool entered = false;  // a transition happened this tick
  Mode from = Mode::kPassive;
  bool loop_stalled = false;  // the drivers have gone limp: motor mode again
};

class SafetySupervisor {
 public:
  SafetySupervisor(const model::Robot& robot, const SafetyLimits& limits, double driver_watchdog);

  // One step: now_s, the readings, the IMU orientation, whether the estimator diverged, whether
  // the stand-up is done, and the operator's requests (consumed: the flags are cleared).
  // drivers: what the DriverMonitor found this period.
  SupervisedMode step(double now_s, const JointReadings& r, const Eigen::Quaterniond& q_WB, bool estimator_diverged,
                      bool stand_up_done, const DriverHealth& drivers, OperatorRequests& op);

  const SafetyMonitor& monitor() const { return monitor_; }

 private:
  const model::Robot& robot_;
  double driver_watchdog_;
  SafetyMonitor monitor_;
  SafetyInputs in_;
  std::vector<double> q_min_, q_max_, q_j_, qd_j_;
  double last_tick_s_ = -1.0;
};

}  // namespace pronk::runtime
