// Free functions over (Model, Data): kinematics, Jacobians, CRBA, RNEA, CoM and centroidal
// momentum. None allocates; each writes into the Data it is given. Output matrices passed in
// must already have the documented size.
#pragma once

#include <Eigen/Core>

#include "core/model/data.hpp"
#include "core/model/model.hpp"

namespace pronk::model {

using ConstVectorRef = Eigen::Ref<const Eigen::VectorXd>;

// How a frame's 6-D velocity [linear; angular] is expressed (Pinocchio's three choices).
enum class ReferenceFrame {
  kWorld,              // spatial velocity of the body, at the world origin, world axes
  kLocal,              // twist of frame F at F's origin, F's axes
  kLocalWorldAligned,  // velocity of F's origin and angular velocity, both in world axes
};

// Placements of all bodies and frames.
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q);
// Placements, spatial velocities and the velocity-product accelerations (u̇ = 0, no gravity).
void forwardKinematics(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u);

// Joint-space inertia M (composite-rigid-body algorithm), gravity term g, CoM, J_CoM and the
// centroidal momentum matrix A_G. Runs the placement pass itself.
const Eigen::MatrixXd& crba(const Model& model, Data& data, const ConstVectorRef& q);

// Inverse dynamics τ = M(q) u̇ + h(q, u) (recursive Newton–Euler), into data.tau.
const Eigen::VectorXd& rnea(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u,
                            const ConstVectorRef& u_dot);

// h(q, u) = τ for u̇ = 0, into data.h.
const Eigen::VectorXd& nonlinearEffects(const Model& model, Data& data, const ConstVectorRef& q,
                                        const ConstVectorRef& u);

// One pass for the control loop: kinematics with velocities, all frames, M, h, g, CoM, J_CoM, A_G.
void computeAll(const Model& model, Data& data, const ConstVectorRef& q, const ConstVectorRef& u);

// --- The same pass in two halves, for a loop that needs the placements before it knows u. ---

// computeAll for the placements already in data (a forwardKinematics(q) pass): velocities, h,
// M, g, CoM, J_CoM, A_G. forwardKinematics(q) then this equals computeAll(q, u).
void computeAllAtPlacements(const Model& model, Data& data, const ConstVectorRef& u);

// Moves the evaluation's base origin to p_WB without another pass: everything in Data but the
// frame positions and the CoM is relative to the base origin (A), so placements computed with
// any base position become those at p_WB. Velocities and dynamics are unchanged by it.
void moveBase(const Model& model, Data& data, const Eigen::Vector3d& p_WB);

// --- Frame queries; they read the last forwardKinematics/computeAll. ---

// 6 × nu Jacobian of a frame: [v; ω] = J u.
void frameJacobian(const Model& model, const Data& data, int frame, ReferenceFrame rf, Eigen::Ref<Eigen::MatrixXd> J);
// 3 × nu translational Jacobian in world axes: ṗ_WF = J u (rows 0–2 of kLocalWorldAligned).
void frameTranslationJacobian(const Model& model, const Data& data, int frame, Eigen::Ref<Eigen::MatrixXd> J);
// Velocity of the frame, kLocalWorldAligned: [ṗ_WF; ω_WF].
Vector6d frameVelocity(const Model& model, const Data& data, int frame);
// J̇u of the frame, kLocalWorldAligned: the frame origin's classical acceleration and angular
// acceleration for u̇ = 0, so that [p̈_WF; ω̇_WF] = J u̇ + J̇u. Needs the (q, u) kinematics.
Vector6d frameDrift(const Model& model, const Data& data, int frame);

// Centre of mass alone (placement pass plus a mass-weighted sum).
Eigen::Vector3d centerOfMass(const Model& model, Data& data, const ConstVectorRef& q);

// Kinetic energy ½ uᵀ M u computed body by body from the last velocity pass.
double kineticEnergy(const Model& model, const Data& data);

// --- One frame's chain alone: a leg's few joints instead of the whole tree. ---

// The bodies from the base out to a frame's body (a foot: its leg's joints), built once.
struct FrameChain {
  static constexpr int kMaxBodies = 8;
  int frame = -1;
  std::vector<int> bodies;  // base outward; at most kMaxBodies
};
FrameChain frameChain(const Model& model, int frame);

// The frame's position in the base frame B for the joint angles q_j (all nj; only the chain's
// are read): the same placements as forwardKinematics, for the chain's bodies only.
Eigen::Vector3d chainFramePosition(const Model& model, const FrameChain& chain, const ConstVectorRef& q_j);
// The same, with J (3 × chain length) = ∂p_BF/∂q of the chain's joints, in chain order, and
// the joint axes in B (3 × chain length). With them the second derivatives are closed-form: for
// revolute joints i ≤ j in chain order, ∂²p_BF/∂q_i∂q_j = a_i × J_j.
Eigen::Vector3d chainFramePosition(const Model& model, const FrameChain& chain, const ConstVectorRef& q_j,
                                   Eigen::Ref<Eigen::Matrix3Xd> J, Eigen::Ref<Eigen::Matrix3Xd> axes);

}  // namespace pronk::model
