// How each leg of a robot folds, found from its kinematics instead of a sign convention: the
// knee folds toward the side its nominal stance bends to (knees back, knees in, knees out alike),
// and a folded leg keeps its foot under the hip. Start-up and emulator code, not the control loop:
// these allocate.
#pragma once

#include <Eigen/Core>

#include "core/model/robot_config.hpp"

namespace pronk::model {

struct LegFold {
  double straight_knee = 0.0;  // knee angle of the longest leg (within half a turn of nominal,
                               // whatever the limits)
  int sign = -1;               // the knee folds from straight toward +1 (its upper limit) or −1
  double length = 0.0;         // m, hip pitch joint to foot centre, straight, in the plane the
                               // hip pitch turns in
};

// The leg's fold, with the hip and abduction at their nominal angles.
LegFold legFold(const Robot& robot, int leg);

// Joint angles (q_j order) of the robot lying on its belly: each knee folded kMaxFold from
// straight, or to kFoldMargin inside its (controller's) joint limit when that comes first; each hip pitched so
// the foot's centre is under its hip pitch joint (in the base's x, the root with the foot below
// the hip nearest the nominal angle); abduction as in the nominal stance.
inline constexpr double kMaxFold = 2.65;     // rad
inline constexpr double kFoldMargin = 0.05;  // rad
Eigen::VectorXd foldedJoints(const Robot& robot);

// The hip pitch angle that puts the leg's foot centre under its hip pitch joint (base level, the
// other joints at q_j): of the angles inside the joint's limits with the foot below the hip, the
// one nearest q_j's; without one, the angle nearest to it.
double hipPitchWithFootUnderHip(const Robot& robot, int leg, const Eigen::VectorXd& q_j);

// |foot centre − hip pitch joint| in the plane the hip pitch joint turns in (the links' lateral
// offsets along its axis are not reach), for the joint angles q_j.
double planarReach(const Robot& robot, int leg, const Eigen::VectorXd& q_j);

// The foot centre relative to the leg's hip pitch joint, base axes, for the joint angles q_j
// (base level at the origin).
Eigen::Vector3d footUnderHip(const Robot& robot, int leg, const Eigen::VectorXd& q_j);

}  // namespace pronk::model
