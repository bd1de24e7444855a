// The whole-body controller's tasks as named builders: each declares how many equality and
// inequality rows it has for a number of stance feet, and fills exactly those rows of its level.
// A level is a list of tasks; its shape is the sum of theirs and each task's rows start where the
// previous task's end, so what the solver is sized for and what is filled agree by construction.
// Decision ξ = [u̇; λ], λ the stance feet's contact forces in stance order. Nothing allocates.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "core/model/data.hpp"
#include "core/model/model.hpp"
#include "core/model/robot_config.hpp"
#include "core/wbc/hierarchical_qp.hpp"

namespace pronk::wbc {

struct WbcGains;
struct WbcReference;

// The control frame C of the base's motion tasks: z along the terrain normal n (unit, n_z > 0),
// x in the vertical plane of the heading yaw, y = z × x; on level ground the heading frame. The
// planner tilts the base's reference to the same frame (planning::baseOnSlope).
Eigen::Matrix3d controlFrame(const Eigen::Vector3d& n, double yaw);

// What every task reads in a tick: the model at the state, the reference, the gains, and the
// stance feet's Jacobians, computed once per tick by the controller.
struct TaskInputs {
  const model::Model* model = nullptr;
  const model::Data* data = nullptr;
  const WbcReference* ref = nullptr;
  const WbcGains* gains = nullptr;
  const Eigen::VectorXd* u = nullptr;
  int feet = 0;                                                            // legs of the robot
  int stance_feet = 0;                                                     // n_c
  const std::array<int, model::kLegs>* stance_index = nullptr;             // foot → its λ block, or −1
  const int* foot_frames = nullptr;                                        // per foot
  const double* effort = nullptr;                                          // per joint, N·m
  const Eigen::MatrixXd* J_foot = nullptr;                                 // 3 × nu per foot, stacked
  const Eigen::Matrix<double, 3 * model::kLegs, 1>* drift_foot = nullptr;  // J̇u per foot
  const Eigen::MatrixXd* J_base = nullptr;                                 // 6 × nu, world-aligned
  model::Vector6d v_base = model::Vector6d::Zero();                        // J_base u
  model::Vector6d drift_base = model::Vector6d::Zero();                    // J̇_base u
  int base_frame = 0;
};

// The rows of one task within its level.
struct TaskRows {
  Eigen::Ref<Eigen::MatrixXd> A;
  Eigen::Ref<Eigen::VectorXd> b;
  Eigen::Ref<Eigen::MatrixXd> D;
  Eigen::Ref<Eigen::VectorXd> f;
};

class Task {
 public:
  virtual ~Task() = default;
  virtual const char* name() const = 0;
  // Rows for n_c stance feet of `feet`, with nj joints.
  virtual LevelShape shape(int stance_feet, int feet, int nj) const = 0;
  // Fills its rows (zeroed before the call).
  virtual void fill(const TaskInputs& in, TaskRows rows) const = 0;
};

// The floating base's equations of motion: [M_fb  −J_s,fbᵀ] ξ = −h_fb.
class EquationsOfMotion final : public Task {
 public:
  const char* name() const override { return "equations of motion"; }
  LevelShape shape(int, int, int) const override { return {6, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// No motion at the stance feet: [J_s  0] ξ = −J̇_s u.
class StanceFeetStill final : public Task {
 public:
  const char* name() const override { return "stance feet still"; }
  LevelShape shape(int nc, int, int) const override { return {3 * nc, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// Per stance foot: the friction pyramid about the terrain normal (μ the gains' times the
// reference's friction_scale) and the normal-force bounds, scaled by the foot's load (0..1) so
// forces rise and fall smoothly.
class FrictionPyramids final : public Task {
 public:
  const char* name() const override { return "friction pyramids"; }
  LevelShape shape(int nc, int, int) const override { return {0, 6 * nc}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// τ_min − h_j ≤ [M_j  −J_s,jᵀ] ξ ≤ τ_max − h_j for every joint.
class TorqueLimits final : public Task {
 public:
  const char* name() const override { return "torque limits"; }
  LevelShape shape(int, int, int nj) const override { return {0, 2 * nj}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// The base's position (PD plus feed-forward), in the control frame (controlFrame).
class BaseLinearMotion final : public Task {
 public:
  const char* name() const override { return "base linear motion"; }
  LevelShape shape(int, int, int) const override { return {3, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// The robot's centre of mass (PD plus feed-forward), in the control frame, through the contact
// forces: Newton's law for the whole robot, (1/m) Σ λ = p̈_C − g, which the equations of motion
// hold, sets the CoM's acceleration with no J̇_CoM u to form. With no foot down it has nothing to
// act on: the CoM falls freely whatever the joints do.
class CentreOfMassMotion final : public Task {
 public:
  const char* name() const override { return "centre of mass motion"; }
  LevelShape shape(int, int, int) const override { return {3, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// The base's orientation (the error as a rotation vector), in the control frame.
class BaseAngularMotion final : public Task {
 public:
  const char* name() const override { return "base angular motion"; }
  LevelShape shape(int, int, int) const override { return {3, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// Every swing foot on its trajectory (PD plus feed-forward), world axes.
class SwingFeet final : public Task {
 public:
  const char* name() const override { return "swing feet"; }
  LevelShape shape(int nc, int feet, int) const override { return {3 * (feet - nc), 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// Least contact forces: [0  I] ξ = 0.
class LeastForces final : public Task {
 public:
  const char* name() const override { return "least contact forces"; }
  LevelShape shape(int nc, int, int) const override { return {3 * nc, 0}; }
  void fill(const TaskInputs& in, TaskRows rows) const override;
};

// A level: its tasks, highest priority first among levels.
struct TaskLevel {
  const char* name;
  std::vector<const Task*> tasks;
  LevelShape shape(int stance_feet, int feet, int nj) const;
  // Zeroes the level's rows and has each task fill its own.
  void fill(const TaskInputs& in, Level& level) const;
};

}  // namespace pronk::wbc
