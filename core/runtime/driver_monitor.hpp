// Drivers that have left motor mode. A MIT-mode driver answers every frame in every state (the
// firmware packs its reply before it looks at what it received), and the reply's torque comes
// from its q-axis current, which rest mode resets to zero. So a driver in rest mode (after an
// exit-motor-mode frame, a reset or a brown-out) keeps answering like the others, and only its
// torque gives it away: it stays on the codec's zero step whatever it is asked. A joint whose
// replies show no torque for `periods` in a row while the last command asked it for a clear
// torque is reported out of motor mode. Joints moving faster than their velocity limit are not
// judged (the torque–speed limit takes the torque away there too). Allocation-free after
// construction.
#pragma once

#include <vector>

#include "core/common/joint_command.hpp"
#include "core/model/robot_config.hpp"
#include "core/runtime/hardware_interface.hpp"

namespace pronk::runtime {

class DriverMonitor {
 public:
  explicit DriverMonitor(const model::Robot& robot, int periods = 5);

  // sent: the commands of the period before (joint side); r: this period's readings. Returns the
  // first joint judged out of motor mode, or −1.
  int update(const std::vector<JointCommand>& sent, const JointReadings& r);
  void clear();

 private:
  int periods_;
  std::vector<double> zero_band_;  // |τ| a reply of zero current decodes within, N·m
  std::vector<double> asked_min_;  // |τ| asked above which a zero reply means rest mode, N·m
  std::vector<double> effort_, speed_;
  std::vector<int> count_;
};

}  // namespace pronk::runtime
