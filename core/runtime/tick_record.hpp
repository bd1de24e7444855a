// What one control tick did, for telemetry: fixed size, so it is copied into a lock-free queue.
#pragma once

#include <array>

#include "core/model/robot_config.hpp"
#include "core/runtime/safety.hpp"

namespace pronk::runtime {

struct TickRecord {
  double time = 0.0;
  Mode mode = Mode::kPassive;
  std::array<double, model::kJoints> q{}, qd{}, tau_measured{}, tau_command{};
  std::array<double, 3> p_WB{}, v_WB{}, omega_B{};
  std::array<double, 4> q_WB{};  // x y z w
  std::array<bool, model::kLegs> contact{};
  std::array<double, model::kLegs> normal_force{};
  std::array<bool, model::kLegs> slipping{};  // stance feet sliding (estimation::SlipDetector)
  double friction_scale = 1.0;                // on the WBC's μ, the lowest of the feet
  long slips = 0;                             // since the walk began
  int wbc_status = 0;  // 0 ok, 1 slack used, 2 failed, −1 not run
  int missed_max = 0;  // the most consecutive periods a motor has missed
  bool all_answered = false;
  double estimator_innovation = 0.0;
  // Locomotion: the reference tracked and the command behind it.
  std::array<bool, model::kLegs> planned_stance{};
  std::array<double, 3> p_ref{}, v_ref{};  // base origin, world
  std::array<double, 3> command{};         // v_x, v_y (heading frame), yaw rate
  int gait = -1;                           // index into the gait library, −1 not walking
  int operator_gait = -1;                  // the gait the operator's motion selects, −1 none
  double plan_age = -1.0;                  // s since the tracked plan's state, −1 none
  bool motion_timed_out = false;           // walking without fresh commands: the motion is zeroed
};

}  // namespace pronk::runtime
