// Bring-up's direction test: one joint at a time, a small guarded move at low gains, and what the
// robot says about it.
//
// A driver closes its loop in its own frame, so its encoder follows the command whatever its
// direction, zero or id: the reading alone cannot show a reversed joint. What can is something
// referenced to the robot's kinematics, here the IMU: on a robot that floats or hangs free enough
// for the base to turn (on a stand it does not), the joints moving by Δq_j turn the base by
//   Δθ_B ≈ −[M_bb⁻¹ M_bj]_ω Δq_j   (total momentum stays zero: the first six rows of M u),
// which the model predicts from the readings of every joint (the limp ones swing with the
// reaction). The IMU turning the predicted way agrees; the other
// way, the joint is reversed; another way, the driver that moved is another joint's (swapped
// ids). The readings show the rest: a joint that did not move (blocked, too weak, or no driver),
// and a velocity reading that is not the slope of the positions read (a driver of another model than
// the config names: its velocity field is scaled by its ranges).
//
// Guarded: the target moves at most `speed`, stays within torque_cap / kp of the reading (so the
// spring never pushes harder than the cap at the config's scaling), only while the operator holds
// the dead-man; released or e-stopped, the joint leaves motor mode at once.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "core/bringup/session.hpp"

namespace pronk::bringup {

struct DirectionOptions {
  double step = 0.15;       // rad, the move, away from the nearer limit
  double speed = 0.5;       // rad/s, the target's speed
  double kp = 10.0;         // N·m/rad, joint side
  double kd = 0.5;          // N·m·s/rad
  double torque_cap = 3.0;  // N·m
  double settle_s = 0.3;    // every joint held before the move, so that the robot is still
  double hold_s = 0.3;      // at the far end before the reading is taken
  double rate_hz = 200.0;   // commands per second
  double wait_s = 30.0;     // for the operator to take the dead-man before the move
};

struct DirectionResult {
  enum class Verdict {
    kAgrees,      // moved as commanded, and the IMU turned as the model predicts
    kMovedOnly,   // moved as commanded; the IMU too still to tell (a robot on a stand)
    kReversed,    // the IMU turned against the prediction
    kOtherJoint,  // the IMU turned another way: the driver that moved is not this joint's
    kDidNotMove,
    kNoAnswer,
    kAborted  // dead-man released or e-stop
  };
  Verdict verdict = Verdict::kNoAnswer;
  double step = 0.0;            // commanded, rad
  double moved = 0.0;           // the reading's change, rad
  double velocity_ratio = 1.0;  // q̇ read / q̇ of the positions read, mid-ramp: 1 when scaled as configured
  bool velocityScaled() const { return std::abs(velocity_ratio - 1.0) > 0.25; }
  Eigen::Vector3d turned = Eigen::Vector3d::Zero();     // the IMU's rotation, base axes, rad
  Eigen::Vector3d predicted = Eigen::Vector3d::Zero();  // the model's
  int untrusted = 0;  // readings beyond their stops, taken at nominal in the model's configuration
};

// Below this predicted base rotation the IMU cannot tell (its orientation resolves ~1e-4 rad).
inline constexpr double kImuShows = 2e-3;  // rad

// The base's rotation (base axes) the model predicts for the joints moving by dq_j from q (nq),
// the robot free and at rest: total momentum stays zero.
Eigen::Vector3d predictedBaseTurn(const model::Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& dq_j);

DirectionResult testDirection(const model::Robot& robot, Session& session, Operator& op, int joint,
                              const DirectionOptions& o);

std::string formatDirection(const model::Robot& robot, int joint, const DirectionResult& r);

}  // namespace pronk::bringup
