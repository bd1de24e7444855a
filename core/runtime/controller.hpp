// One control period of the robot (issue 5): read the replies and the IMU, estimate, run the
// safety state machine, control for the mode, send every command. The controller owns no
// thread and no clock: pronk-controller calls tick() at its rate (real time or lockstep), and
// a test or benchmark can call it directly. After bringUp() a tick allocates nothing.
//
// Modes: PASSIVE sends zero commands; STAND_UP moves the joints from where they are to the
// nominal stance along a minimum-jerk path under joint PD; STAND holds the base at the nominal
// height with the whole-body controller (gravity carried by the contact forces, low joint gains
// as backup); LOCOMOTION runs the gait: the loop hands its state and the operator's command to
// the planner thread every re-plan interval, takes the newest plan, and has the whole-body
// controller track its CoM, heading, stance feet and swing trajectories. A walk that ends
// (operator "stand" or a command timeout) keeps the planner running with the all-feet-down gait
// and zero velocity, so the swings under way land before the robot stands. DAMPING and E_STOP
// send damping only. A tick that comes later than the drivers' watchdog after the one before
// (the process was stalled) means the drivers have gone limp: DAMPING, and motor mode again so
// that the damping acts.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/estimation/state_estimator.hpp"
#include "core/model/data.hpp"
#include "core/model/robot_config.hpp"
#include "core/planning/planner_thread.hpp"
#include "core/runtime/operator_command.hpp"
#include "core/runtime/robot_io.hpp"
#include "core/runtime/safety.hpp"
#include "core/wbc/whole_body_controller.hpp"

namespace pronk::runtime {

struct ControllerOptions {
  double rate = 1000.0;        // Hz, 400..1000
  double stand_up_time = 2.0;  // s, lying to the nominal stance
  double stand_up_kp = 0.0;    // N·m/rad; 0 = a third of the weakest joint's torque per 0.1 rad
  double stand_up_kd = 0.0;    // N·m·s/rad; 0 = kp / 40
  // N·m·s/rad in DAMPING / E_STOP; 0 = kp / 10, so the robot sinks slowly: after an IMU loss
  // mid-trot the a30's joints reach their hard stops at 1.1–1.2 rad/s (at kp / 20: 1.25–1.5).
  double damping_kd = 0.0;
  double contact_force = 30.0;   // N of estimated normal force above which a foot is in contact
  double driver_watchdog = 0.1;  // s: the drivers go limp without a command for this long
  double replan_period = 0.05;   // s, τ: the state goes to the planner this often in LOCOMOTION
  double load_ramp = 0.04;       // s over which a foot is loaded after touch-down and unloaded before lift-off
  double plan_max_age = 0.3;     // s: an older plan is not tracked (the feet hold where they are)
  // The command to the planner has an integral of the velocity error (heading frame v_x, v_y,
  // yaw rate) added: each re-plan starts from the measured state, and without it a trot settles
  // at about 80 % of the speed asked for.
  // The operator's velocity reaches the planner through an acceleration limit; the integral runs
  // only once the ramp is done and, per axis, while the error is below integral_band (it is
  // there for the steady-state deficit, not for transients: no wind-up).
  double velocity_integral_gain = 0.6;   // 1/s
  double velocity_integral_band = 0.35;  // m/s, rad/s
  double velocity_integral_limit = 0.3;  // m/s, rad/s
  double command_acceleration = 1.0;     // m/s², rad/s² of the ramp
  // Swing legs: the drivers' PD follows the plan's joint targets (its IK of the swing), so a leg
  // in the air keeps a sane posture whatever the task-space tracking does; kp per N·m of the
  // joint's torque limit.
  double swing_joint_kp = 1.0;   // 1/rad: kp = this × effort
  double swing_joint_kd = 0.05;  // s/rad: kd = this × effort
  double velocity_filter = 0.3;  // s, time constant of the measured velocity's low-pass
  SafetyLimits safety;
  wbc::WbcGains wbc;
  estimation::EstimatorNoise noise;
};

// What one tick did, for telemetry (fixed size: copied into a lock-free queue).
struct TickRecord {
  double time = 0.0;
  Mode mode = Mode::kPassive;
  std::array<double, 12> q{}, qd{}, tau_measured{}, tau_command{};
  std::array<double, 3> p_WB{}, v_WB{}, omega_B{};
  std::array<double, 4> q_WB{};  // x y z w
  std::array<bool, 4> contact{};
  std::array<double, 4> normal_force{};
  int wbc_status = 0;  // 0 ok, 1 slack used, 2 failed, −1 not run
  int missed_max = 0;  // the most consecutive periods a motor has missed
  bool all_answered = false;
  double estimator_innovation = 0.0;
  // Locomotion: the reference tracked and the command behind it.
  std::array<bool, 4> planned_stance{};
  std::array<double, 3> p_ref{}, v_ref{};  // base origin, world
  std::array<double, 3> command{};         // v_x, v_y (heading frame), yaw rate
  int gait = -1;                           // index into the gait library, −1 not walking
  double plan_age = -1.0;                  // s since the tracked plan's state, −1 none
};

class Controller {
 public:
  // Without gaits and a planner thread, LOCOMOTION holds the stance. The planner thread is
  // started (real time) or stepped after each tick (lockstep) by the caller.
  Controller(const model::Robot& robot, RobotIo& io, const ControllerOptions& options,
             const planning::GaitLibrary* gaits = nullptr, planning::PlannerThread* planner = nullptr);

  // Motor mode on every driver; true once every one answered (why says who did not).
  bool bringUp(double timeout_s, std::string& why);

  // One period. now_s: the controller clock; deadline_ns: when to stop waiting for replies.
  void tick(double now_s, std::int64_t deadline_ns);

  // The operator's side (set from the loop's thread, from what the command thread handed over).
  void command(const OperatorCommand& c, double received_s);
  void estop() { estop_ = true; }
  void shutdown() { shutdown_ = true; }  // DAMPING for good (reason "controller stopping")

  const TickRecord& record() const { return rec_; }
  const SafetyMonitor& safety() const { return safety_; }
  const estimation::StateEstimator& estimator() const { return est_; }
  const RobotIo& io() const { return io_; }

 private:
  void fillContacts();
  void controlStandUp(double now_s);
  void controlStand();
  void controlLocomotion(double now_s, Mode mode);
  void submitPlannerInput(double now_s, Mode mode);
  void uniform(double kp, double kd);

  const model::Robot& robot_;
  RobotIo& io_;
  ControllerOptions opt_;
  estimation::StateEstimator est_;
  estimation::EstimatorInput ein_;
  SafetyMonitor safety_;
  SafetyInputs sin_;
  wbc::WholeBodyController wbc_;
  wbc::WbcReference ref_;
  model::Data data_;
  Eigen::VectorXd q_, u_, q_stand_start_;
  Eigen::MatrixXd J_;
  std::array<Eigen::Matrix3d, 4> J_leg_{};  // foot Jacobians in the leg's joints, base level
  std::vector<wbc::JointCommand> cmd_;
  std::vector<double> lim_min_, lim_max_, qj_;  // the fault check's joint limits; joint angles
  double stand_up_start_ = -1.0, last_command_s_ = -1e9, last_tick_s_ = -1.0;
  double kp_up_ = 0.0, kd_up_ = 0.0, kd_damp_ = 0.0;
  bool estop_ = false, shutdown_ = false, request_stand_ = false, request_walk_ = false, reset_ = false;
  bool estimator_started_ = false;
  Mode last_mode_ = Mode::kPassive;
  TickRecord rec_;

  // Locomotion.
  const planning::GaitLibrary* gaits_;
  planning::PlannerThread* planner_;
  planning::Gait stand_gait_;   // all feet down: where a walk starts and ends
  planning::PlannerInput pin_;  // the gait clock and the command; the state is filled at each submission
  double plan_t0_ = -1.0, plan_shift_ = 0.0, next_submit_s_ = 0.0;
  bool walking_ = false;
  int op_gait_ = -1;
  double op_vx_ = 0.0, op_vy_ = 0.0, op_yaw_rate_ = 0.0, op_height_ = 0.0;
  std::array<bool, 4> planned_stance_{};
  std::array<double, 4> touch_down_s_{};
  Eigen::VectorXd knot_q_, knot_q_next_;  // the plan's joint targets now and a period later
  Eigen::Vector3d p_BC_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_filtered_ = Eigen::Vector3d::Zero(), v_integral_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_ramped_ = Eigen::Vector3d::Zero();  // the operator's command, acceleration-limited
};

}  // namespace pronk::runtime
