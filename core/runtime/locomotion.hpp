// LOCOMOTION: the walk, made of three parts.
//   GaitScheduler  the gait clock and gait changes (from a gait that never lifts a foot the new
//                  one starts at once; otherwise at the running gait's cycle boundary)
//   CommandShaper  the operator's velocity through an acceleration limit
//   PlanTracker    (core/planning) the newest plan read at the controller's time: the WBC's
//                  reference and the swing legs' joint targets
//   SlipDetector   (core/estimation) loaded feet that slide: the WBC's friction pyramids lowered
// Every re-plan interval the walk hands the tick's state and the shaped command to the planner
// (a PlanSource, never waited for). A walk that ends (operator "stand": the supervisor goes back
// to STAND) keeps running with the all-feet-down gait and zero velocity, so the swings under way
// land before the robot stands.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/estimation/slip_detector.hpp"
#include "core/planning/gait.hpp"
#include "core/planning/plan_source.hpp"
#include "core/planning/plan_tracker.hpp"
#include "core/runtime/modes.hpp"

namespace pronk::runtime {

struct LocomotionOptions {
  double replan_period = 0.05;  // s, τ: the state goes to the planner this often
  double load_ramp = 0.04;      // s over which a foot is loaded after touch-down and unloaded before lift-off
  double plan_max_age = 0.3;    // s: an older plan is not tracked (the feet hold where they are)
  // The command goes to the planner as asked, through this ramp: no integral of the velocity
  // error on it, since the re-plans carry the path on (PlannerConfig::path_memory) and settle on
  // the command themselves (docs/method.md §4 has the figures with and without one).
  double command_acceleration = 1.0;  // m/s², rad/s² of the ramp
  // Swing legs: the drivers' PD follows the plan's joint targets (its IK of the swing), so a
  // leg in the air keeps a sane posture whatever the task-space tracking does; gains per N·m of
  // the joint's torque limit.
  double swing_joint_kp = 1.0;   // 1/rad: kp = this × effort
  double swing_joint_kd = 0.05;  // s/rad: kd = this × effort
  // Plan from the model's CoM (p_WCoM, J_CoM u) and have the WBC track the plan's CoM through
  // the contact forces (wbc::CentreOfMassMotion); off: the point fixed to the base at the nominal
  // offset, the base tracked (docs/method.md §3 measures both).
  bool track_model_com = true;
};

// What the operator asked for, as the loop last took it.
struct OperatorMotion {
  double v_x = 0.0, v_y = 0.0, yaw_rate = 0.0, height = 0.0;
  int gait = -1;  // index into the gait library, −1 none asked yet
};

class GaitScheduler {
 public:
  explicit GaitScheduler(const planning::GaitLibrary* gaits);

  void start();  // a new walk, all feet down; the ground under the feet unknown until the first submission
  void advance(double dt) { planning::advanceGaitClock(in_, dt); }
  // The gait wanted now (the operator's while walking, all feet down once the walk is over).
  void request(const planning::Gait* want);
  // A gait that lifts feet runs, with no change or full stance pending.
  bool steady() const;
  const planning::Gait* operatorGait(const OperatorMotion& op) const;
  const planning::Gait& standGait() const { return stand_; }
  int libraryIndex() const;  // of the gait running, −1 for the built-in all-feet-down one
  planning::PlannerInput& input() { return in_; }
  const planning::PlannerInput& input() const { return in_; }

 private:
  const planning::GaitLibrary* gaits_;
  planning::Gait stand_;
  planning::PlannerInput in_;  // the gait clock and the command; the state is filled at each submission
};

class CommandShaper {
 public:
  CommandShaper(const LocomotionOptions& options, double dt) : opt_(options), dt_(dt) {}
  void reset();
  // asked: the operator's heading-frame v_x, v_y and yaw rate (zero when not moving).
  void update(const Eigen::Vector3d& asked);
  Eigen::Vector3d reference() const { return v_ramped_; }

 private:
  LocomotionOptions opt_;
  double dt_;
  Eigen::Vector3d v_ramped_ = Eigen::Vector3d::Zero();
};

class LocomotionMode {
 public:
  LocomotionMode(const model::Robot& robot, const LocomotionOptions& options, double dt,
                 const planning::GaitLibrary* gaits, planning::PlanSource* planner, BodyTracking& body);

  bool available() const { return planner_ != nullptr; }
  bool walking() const { return walking_; }
  void stop() { walking_ = false; }
  // One tick: `go` in LOCOMOTION, false in STAND while a walk is ending.
  void update(const RobotState& s, const OperatorMotion& op, bool go, std::vector<JointCommand>& cmd);

  // Where the plan has the feet down (all down when not walking).
  std::array<bool, model::kLegs> plannedStance() const;
  int gait() const { return walking_ ? scheduler_.libraryIndex() : -1; }
  // Stance feet sliding now (none when not walking), and the slip detector's state.
  bool slipping(int foot) const { return walking_ && slip_.slipping(foot); }
  const estimation::SlipDetector& slip() const { return slip_; }
  double planAge() const { return plan_age_; }

 private:
  void submit(const RobotState& s, const OperatorMotion& op, bool go);

  const model::Robot& robot_;
  LocomotionOptions opt_;
  double dt_;
  planning::PlanSource* planner_;
  BodyTracking& body_;
  Eigen::Vector3d p_BC_;  // the CoM in the base frame at the nominal stance (the planner's too)
  GaitScheduler scheduler_;
  CommandShaper shaper_;
  planning::PlanTracker tracker_;
  planning::FeetSensed sensed_;
  estimation::SlipDetector slip_;
  bool walking_ = false;
  double next_submit_s_ = 0.0, plan_age_ = -1.0;
  Eigen::VectorXd knot_q_, knot_q_next_;  // the plan's joint targets now and a period later
};

}  // namespace pronk::runtime
