// Whole-body control by hierarchical optimization (docs/method.md §6). Decision ξ = [u̇; λ] with
// λ the stance feet's contact forces. Levels, highest priority first, each a list of named tasks
// (tasks.hpp):
//   kDynamics  equations of motion                 [M_fb  −J_s,fbᵀ] ξ = −h_fb
//   kContacts  stance feet still                   [J_s  0] ξ = −J̇_s u
//   kLimits    friction pyramids and normal-force bounds per stance foot (ramped with the foot's
//              load, so forces rise and fall smoothly at touch-down and lift-off); joint torques
//   kMotion    base linear and angular motion in the control frame (the heading on the terrain), swing
//              feet: PD plus feed-forward
//   kForces    least contact forces                [0  I] ξ = 0
// Torques τ = [M_j  −J_s,jᵀ] ξ + h_j, and per joint an MIT-mode command with τ as feed-forward
// and low joint gains as a damping backup.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <vector>

#include "core/common/joint_command.hpp"
#include "core/model/data.hpp"
#include "core/model/robot_config.hpp"
#include "core/wbc/hierarchical_qp.hpp"
#include "core/wbc/tasks.hpp"

namespace pronk::wbc {

// The levels of the hierarchy by name, highest priority first (indices into the solver's levels).
enum WbcLevel : int { kDynamics = 0, kContacts, kLimits, kMotion, kForces, kLevelCount };
const char* levelName(WbcLevel level);

struct WbcGains {
  Eigen::Vector3d base_kp{100.0, 100.0, 150.0};  // control frame axes, 1/s²
  Eigen::Vector3d base_kd{20.0, 20.0, 25.0};     // 1/s
  Eigen::Vector3d orientation_kp{150.0, 150.0, 80.0};
  Eigen::Vector3d orientation_kd{25.0, 25.0, 18.0};
  double swing_kp = 600.0;
  double swing_kd = 50.0;
  double friction = 0.6;                 // μ of the pyramid (a little inside the true cone)
  double min_normal_force = 2.0;         // N at full load
  double max_normal_force_factor = 3.0;  // × the robot's weight, at full load
  double joint_kp = 5.0;                 // the drivers' backup PD, N·m/rad
  double joint_kd = 0.5;                 // N·m·s/rad
  double command_lookahead = 0.001;      // s: p_des, v_des = the state integrated this far ahead
};

struct WbcReference {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();  // base origin, world
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w_WB = Eigen::Vector3d::Zero();   // angular velocity, world
  Eigen::Vector3d dw_WB = Eigen::Vector3d::Zero();  // angular acceleration, world
  double yaw = 0.0;                                 // heading of the control frame
  // The linear motion tracked: the robot's CoM at p_WC, v_WC, a_WC (world), or the base origin.
  bool track_com = false;
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WC = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WC = Eigen::Vector3d::Zero();
  // Unit, world: the friction pyramids' axis and the control frame's z (the ground the feet stand on).
  Eigen::Vector3d terrain_normal = Eigen::Vector3d::UnitZ();
  std::array<bool, model::kLegs> stance{true, true, true, true};
  std::array<double, model::kLegs> load{1.0, 1.0, 1.0, 1.0};  // stance feet: 0..1 of the force bounds
  // Stance feet: the factor on the gains' μ (0..1), lowered where the ground has shown less grip.
  std::array<double, model::kLegs> friction_scale{1.0, 1.0, 1.0, 1.0};
  std::array<Eigen::Vector3d, model::kLegs> p_foot =
      model::zeroPerLeg();  // swing feet: position, velocity, acceleration
  std::array<Eigen::Vector3d, model::kLegs> v_foot = model::zeroPerLeg();
  std::array<Eigen::Vector3d, model::kLegs> a_foot = model::zeroPerLeg();
};

struct WbcOutput {
  QpStatus status = QpStatus::kFailed;
  Eigen::VectorXd u_dot;                              // nu
  Eigen::VectorXd tau;                                // nj, joint torques (joint side)
  std::array<Eigen::Vector3d, model::kLegs> force{};  // contact forces on the feet, world (zero in swing)
  std::vector<JointCommand> commands;                 // nj
};

class WholeBodyController {
 public:
  WholeBodyController(const model::Robot& robot, const WbcGains& gains);
  ~WholeBodyController();

  // One control tick at state (q, u). Allocates nothing.
  const WbcOutput& update(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const WbcReference& ref);
  // The same with the model pass at (q, u) already done by the caller (computeAll, or its two
  // halves): the control loop computes it once per tick for every stage.
  const WbcOutput& update(const model::Data& data, const Eigen::VectorXd& q, const Eigen::VectorXd& u,
                          const WbcReference& ref);
  const WbcOutput& output() const { return out_; }
  // The solver of the last tick (levels, slacks, statuses), for tests and telemetry.
  const HierarchicalQp& solver() const { return *solvers_[last_nc_]; }
  int variables(int stance_feet) const { return robot_.model.nu + 3 * stance_feet; }
  const TaskLevel& level(WbcLevel l) const { return levels_[l]; }

 private:
  const model::Robot& robot_;
  WbcGains gains_;
  model::Data data_;  // for update(q, u, ref)
  int base_frame_;
  int feet_;
  EquationsOfMotion eom_;
  StanceFeetStill stance_still_;
  FrictionPyramids friction_;
  TorqueLimits torque_limits_;
  BaseLinearMotion base_linear_;
  CentreOfMassMotion com_motion_;
  BaseAngularMotion base_angular_;
  SwingFeet swing_feet_;
  LeastForces least_forces_;
  std::array<TaskLevel, kLevelCount> levels_;
  std::vector<int> foot_frames_;
  std::vector<double> effort_;
  std::vector<std::unique_ptr<HierarchicalQp>> solvers_;  // by number of stance feet
  std::array<int, model::kLegs> stance_index_{};          // foot -> its λ block, or −1
  Eigen::MatrixXd J_foot_;                                // 3 × nu per foot, stacked
  Eigen::MatrixXd J_base_;                                // 6 × nu
  Eigen::Matrix<double, 3 * model::kLegs, 1> drift_foot_;
  WbcOutput out_;
  int last_nc_ = 0;
};

}  // namespace pronk::wbc
