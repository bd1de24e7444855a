// Drivers that have left motor mode. A MIT-mode driver answers every frame in every state (the
// firmware packs its reply before it looks at what it received), and the reply's torque comes
// from its q-axis current, which rest mode resets to zero. So a driver in rest mode (after an
// exit-motor-mode frame, a reset or a brown-out) keeps answering like the others, and only its
// torque gives it away: it stays on the codec's zero step whatever it is asked. A joint whose
// replies show no torque for `periods` in a row while the last command asked it for a clear
// torque is reported out of motor mode. Joints moving faster than their velocity limit are not
// judged (the torque–speed limit takes the torque away there too).
//
// It also judges each reading against the one before: a position that moved further than three
// times the joint's velocity limit allows in the periods between (plus 0.05 rad for encoder
// noise) is not a motion the actuator can make: a garbled or misrouted reply, a slipped encoder.
// Allocation-free after construction.
#pragma once

#include <vector>

#include "core/common/joint_command.hpp"
#include "core/model/robot_config.hpp"
#include "core/runtime/hardware_interface.hpp"

namespace pronk::runtime {

struct DriverHealth {
  int out_of_motor_mode = -1;  // the first joint whose driver answers but does not act, or −1
  int implausible = -1;        // the first joint whose reading jumped beyond what it can move, or −1
};

class DriverMonitor {
 public:
  // dt: the control period, s.
  DriverMonitor(const model::Robot& robot, double dt, int periods = 5);

  // sent: the commands of the period before (joint side); r: this period's readings.
  DriverHealth update(const std::vector<JointCommand>& sent, const JointReadings& r);
  void clear();

 private:
  int periods_;
  std::vector<double> zero_band_;  // |τ| a reply of zero current decodes within, N·m
  std::vector<double> asked_min_;  // |τ| asked above which a zero reply means rest mode, N·m
  std::vector<double> effort_, speed_;
  std::vector<int> count_;
  double dt_;
  std::vector<double> last_q_;  // the last reading of each joint
  std::vector<int> since_;      // periods since it, −1 before the first
};

}  // namespace pronk::runtime
