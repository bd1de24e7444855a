// Preallocated evaluation state for a Model. Construct once per thread at start-up.
//
// Internally every spatial quantity is expressed in frame A: world-aligned axes with its origin
// at the base origin p_WB at the instant of evaluation (an inertial frame that happens to
// coincide with the base now). Lever arms stay short, so sums of inertias lose no precision
// however far the robot walks from the world origin.
#pragma once

#include <vector>

#include "core/model/model.hpp"

namespace pronk::model {

// Spatial inertia expressed in A: mass, first moment h = m p_AC, rotational inertia about A's
// origin. Linear in mass distribution, so composite inertias are plain sums.
struct SpatialInertia {
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d I_O = Eigen::Matrix3d::Zero();
};

struct Data {
  explicit Data(const Model& model);

  // Kinematics (forwardKinematics).
  Eigen::Vector3d p_WA;               // = p_WB
  std::vector<Eigen::Matrix3d> R_WB;  // body orientations
  std::vector<Eigen::Vector3d> p_AB;  // body origins relative to the base origin
  std::vector<Eigen::Matrix3d> R_WF;  // frame orientations
  std::vector<Eigen::Vector3d> p_WF;  // frame positions in W
  std::vector<Vector6d> S_A;          // joint motion subspace of body i, in A
  std::vector<Vector6d> V_A;          // spatial velocity of body i, in A
  std::vector<Vector6d> a_A;          // spatial acceleration of body i, in A, for u̇ = 0
                                      //   and no gravity (the drift that gives J̇u)
  std::vector<Vector6d> a_rnea;       // body accelerations of the last rnea / h pass
  bool has_velocity = false;

  // Dynamics.
  std::vector<SpatialInertia> Y_A;   // body inertias in A
  std::vector<SpatialInertia> Yc_A;  // composite (subtree) inertias in A
  std::vector<Vector6d> f_A;         // RNEA body forces in A
  Eigen::MatrixXd M;                 // joint-space inertia, nu × nu, symmetric
  Eigen::VectorXd h;                 // nonlinear effects: Coriolis, centrifugal, gravity
  Eigen::VectorXd g;                 // gravity term alone
  Eigen::VectorXd tau;               // rnea() output

  // Centre of mass and momentum (computeAll / crba).
  Eigen::Vector3d p_WCoM;
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_CoM;  // ṗ_CoM = J_CoM u
  Matrix6Xd A_G;                                   // centroidal momentum [P; L_CoM] in W = A_G u
};

}  // namespace pronk::model
