// The robot in an ODE world, built from the same Model the controller uses: one ODE body per
// model body (fixed joints already merged), placed at its centre of mass; hinge joints with the
// URDF's limits; the URDF's primitive collision shapes; terrain patches with their friction.
// State goes in and out in the model's q and u (docs/conventions.md), so the two can be compared.
#pragma once

#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/model/model.hpp"
#include "sim/world_config.hpp"

namespace pronk::sim {

struct FootContact {
  bool in_contact = false;
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  // ground on foot
};

class OdeWorld {
 public:
  // foot_collisions: the model's collision spheres that are feet (their contact forces reported),
  // model::Leg::foot_collision of each leg.
  OdeWorld(const model::Model& model, const WorldConfig& world, const std::vector<int>& foot_collisions);
  ~OdeWorld();
  OdeWorld(const OdeWorld&) = delete;
  OdeWorld& operator=(const OdeWorld&) = delete;

  void setState(const Eigen::VectorXd& q, const Eigen::VectorXd& u);
  void getState(Eigen::VectorXd& q, Eigen::VectorXd& u) const;

  // Held for the following steps until changed: joint torques (q_j order) and a wrench on the
  // base at its origin, world frame.
  void setJointTorques(const Eigen::VectorXd& tau);
  void setBaseWrench(const Eigen::Vector3d& force_W, const Eigen::Vector3d& torque_W);
  void setGravity(const Eigen::Vector3d& g);
  void enableContacts(bool on) { contacts_on_ = on; }

  // One physics step of the world's dt (or dt given).
  void step();
  void step(double dt);

  double time() const { return time_; }
  double dt() const { return dt_; }
  const std::vector<FootContact>& feet() const { return feet_; }
  // Kinetic and potential energy (potential relative to z = 0).
  double kineticEnergy() const;
  double potentialEnergy() const;
  // Centre of mass of all bodies and its velocity (world), from ODE's bodies: the truth the
  // controller's model-based CoM is judged against.
  void centreOfMass(Eigen::Vector3d& p, Eigen::Vector3d& v) const;
  // Deepest penetration of any robot geometry into the terrain in the last step (m).
  double maxPenetration() const { return max_penetration_; }
  // Linear acceleration of the base origin over the last step (world), for the IMU.
  const Eigen::Vector3d& baseAcceleration() const { return base_accel_W_; }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
  const model::Model& model_;
  double dt_;
  double time_ = 0.0;
  bool contacts_on_ = true;
  std::vector<FootContact> feet_;
  double max_penetration_ = 0.0;
  Eigen::Vector3d base_accel_W_ = Eigen::Vector3d::Zero();
};

}  // namespace pronk::sim
