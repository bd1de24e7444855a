// The controller's modes as objects, each allocated at start-up: enter() when the safety
// supervisor moves into the mode, update() every tick in it, writing one command per joint.
// Every mode reads the tick's RobotState, computed once by the estimation stage; none writes it.
//
//   PASSIVE   zero commands
//   STAND_UP  joints from where they are to the nominal stance along a minimum-jerk path under
//             joint PD, the robot's weight shared by the feet as feed-forward
//   STAND     the whole-body controller holds the base at the nominal height above the feet
//   DAMPING, E_STOP  damping only
// (LOCOMOTION: locomotion.hpp.)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <vector>

#include "core/common/joint_command.hpp"
#include "core/estimation/contact_detector.hpp"
#include "core/estimation/state_estimator.hpp"
#include "core/model/robot_config.hpp"
#include "core/runtime/hardware_interface.hpp"
#include "core/wbc/whole_body_controller.hpp"

namespace pronk::runtime {

// The robot this tick, as estimated: read-only for everything after the estimation stage.
struct RobotState {
  double time = 0.0;                                             // controller clock, s
  double dt = 0.001;                                             // control period, s
  const JointReadings* readings = nullptr;                       // what the hardware said this period
  Eigen::Quaterniond q_WB_imu = Eigen::Quaterniond::Identity();  // the IMU's orientation
  const estimation::BaseEstimate* estimate = nullptr;
  Eigen::VectorXd q, u;                              // the estimate as a model state
  estimation::LegContacts legs;                      // contact forces and flags, leg Jacobians
  std::array<bool, model::kLegs> stance{};           // the feet the estimator took as down (walking:
                                                     // felt and planned)
  std::array<Eigen::Vector3d, model::kLegs> p_WF{};  // foot frames at the estimate, world
  // The tick's one model pass at q: placements (estimate stage) and, in STAND and LOCOMOTION,
  // velocities and dynamics at u (the dynamics stage). Every stage reads it; none writes.
  const model::Data* kin = nullptr;
};

class ControlMode {
 public:
  virtual ~ControlMode() = default;
  virtual void enter(const RobotState&) {}
  virtual void update(const RobotState& s, std::vector<JointCommand>& cmd) = 0;
};

// The same gains on every joint, holding it where it is: PASSIVE (0, 0) and DAMPING (0, kd).
class UniformMode final : public ControlMode {
 public:
  UniformMode(double kp, double kd) : kp_(kp), kd_(kd) {}
  void update(const RobotState& s, std::vector<JointCommand>& cmd) override;

 private:
  double kp_, kd_;
};

class StandUpMode final : public ControlMode {
 public:
  StandUpMode(const model::Robot& robot, double duration, double kp, double kd);
  void enter(const RobotState& s) override;
  void update(const RobotState& s, std::vector<JointCommand>& cmd) override;
  void leave() { start_s_ = -1.0; }
  bool done(double now_s) const { return start_s_ >= 0 && now_s - start_s_ >= duration_; }

 private:
  const model::Robot& robot_;
  double duration_, kp_, kd_;
  double start_s_ = -1.0;
  Eigen::VectorXd q_start_;
};

// The whole-body controller tracking a reference at the tick's state; a failed solve holds the
// joints at the nominal stance under joint PD instead of sending its torques.
class BodyTracking {
 public:
  BodyTracking(const model::Robot& robot, const wbc::WbcGains& gains, double hold_kp, double hold_kd);
  // Returns the WBC's status.
  wbc::QpStatus track(const RobotState& s, std::vector<JointCommand>& cmd);
  wbc::WbcReference& reference() { return ref_; }
  const wbc::WbcReference& reference() const { return ref_; }
  int lastStatus() const { return status_; }  // −1 before the first track of a tick
  void clearStatus() { status_ = -1; }

 private:
  const model::Robot& robot_;
  wbc::WholeBodyController wbc_;
  wbc::WbcReference ref_;
  double hold_kp_, hold_kd_;
  int status_ = -1;
};

// STAND: on entry (not from LOCOMOTION) the base is held where the stand-up left it, at the
// nominal height above the feet (their mean contact height: on a slope the ground under the hind
// feet is not the ground under the front ones), at the heading it has, tilted to the plane through
// the feet as the planner tilts it (level when they stand on no one plane), the friction pyramids
// about that plane's normal.
class StandMode final : public ControlMode {
 public:
  StandMode(const model::Robot& robot, BodyTracking& body) : robot_(robot), body_(body) {}
  void enter(const RobotState& s) override;
  void update(const RobotState& s, std::vector<JointCommand>& cmd) override { body_.track(s, cmd); }

 private:
  const model::Robot& robot_;
  BodyTracking& body_;
};

// Heading (yaw) of an orientation: the angle of its x axis in the ground plane.
double headingOf(const Eigen::Quaterniond& q_WB);

}  // namespace pronk::runtime
