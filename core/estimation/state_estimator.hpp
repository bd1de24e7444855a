// Base state estimation: orientation and angular rate from the IMU, base
// position and linear velocity from a linear Kalman filter that fuses the IMU's acceleration
// (process) with the leg kinematics of the stance feet (measurements).
//
// State x = [p_WB, v_WB, p_WF1..p_WF4] (18). With the orientation R_WB from the IMU the model is
// linear: p ← p + v dt + ½a dt², v ← v + a dt, a = R_WB f_B + g. Per foot the kinematics give
// r_BF = p_BF(q) (base frame), its rate and the foot's angular velocity ω_WF; the measurements
// are
//   p_WF − p_WB = R_WB r_BF,   v_WB = −R_WB (ω_B × r_BF + J_BF q̇) + ω_WF × r ẑ  (stance feet)
// p_WF is the centre of the foot's sphere (radius r). A stance foot rolls: its material point
// at the contact is still, so the centre moves at ω_WF × r ẑ, which the prediction adds. With
// the centre taken as still, a flying trot at 1.31 m/s read 1.14 m/s.
// Absolute position is not observable: it drifts slowly, as on every legged robot without
// exteroception; the velocity is what the controller needs.
// A swing foot's process noise and measurement noise are made huge, so it neither drives nor
// follows the base; a foot that lands re-enters with its kinematic position, and a tighter gate
// while it settles: without a foot the velocity's variance grows, and a foot that grazed the
// ground for one tick while its leg extended at 2.6 m/s passed the stance gate and threw the
// estimate up by 2 m/s (the m9 off a 12 cm step). Fixed-size
// matrices throughout: an update allocates nothing.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/model/data.hpp"
#include "core/model/robot_config.hpp"

namespace pronk::estimation {

inline constexpr int kStates = 6 + 3 * model::kLegs;
inline constexpr int kMeasurements = 3 * model::kLegs + 3 * model::kLegs;

// The filter's two matrices are mostly zeros and ones: the transition F = I + dt E, E the
// identity block from v to p, and the observation H, whose rows 3f.. read p_WFf − p_WB and rows
// 12 + 3f.. read v_WB. Products with them are written out as the sums they are: as dense
// products they cost about 10 µs of a 57 µs control tick. test_state_estimator checks each
// against the dense F and H.
namespace filter {

// P ← F P Fᵀ.
template <typename M>
void propagate(M& P, double dt) {
  P.template topRows<3>() += dt * P.template middleRows<3>(3);
  P.template leftCols<3>() += dt * P.template middleCols<3>(3);
}

// H X, for X with kStates rows.
template <typename X, typename Y>
void observe(const X& x, Y& y) {
  for (int f = 0; f < model::kLegs; ++f) {
    y.template middleRows<3>(3 * f) = x.template middleRows<3>(6 + 3 * f) - x.template topRows<3>();
    y.template middleRows<3>(3 * model::kLegs + 3 * f) = x.template middleRows<3>(3);
  }
}

// X Hᵀ, for X with kStates columns.
template <typename X, typename Y>
void observeTransposed(const X& x, Y& y) {
  for (int f = 0; f < model::kLegs; ++f) {
    y.template middleCols<3>(3 * f) = x.template middleCols<3>(6 + 3 * f) - x.template leftCols<3>();
    y.template middleCols<3>(3 * model::kLegs + 3 * f) = x.template middleCols<3>(3);
  }
}

// X H, for X with kMeasurements columns.
template <typename X, typename Y>
void timesObservation(const X& x, Y& y) {
  y.template leftCols<3>().setZero();
  y.template middleCols<3>(3).setZero();
  for (int f = 0; f < model::kLegs; ++f) {
    y.template leftCols<3>() -= x.template middleCols<3>(3 * f);
    y.template middleCols<3>(3) += x.template middleCols<3>(3 * model::kLegs + 3 * f);
    y.template middleCols<3>(6 + 3 * f) = x.template middleCols<3>(3 * f);
  }
}

}  // namespace filter

struct EstimatorNoise {
  double accel = 0.5;              // m/s² (IMU specific force, white), process
  double foot_stance = 0.002;      // m/√s, stance foot drift, process
  double foot_swing = 10.0;        // m/√s, a swing foot's "drift": effectively free
  double kinematics = 0.005;       // m, foot position relative to the base
  double foot_velocity = 0.05;     // m/s, stance foot velocity (the base velocity measurement)
  double swing_measurement = 1e3;  // the same measurements of a swing foot: ignored
  double gate = 100.0;             // a stance foot's normalized innovation beyond this: left out
  // A foot that has just landed may not be still (it bounces, or grazed the ground for a tick
  // with its leg still moving): for its first `settle` s it is taken only within landing_gate.
  // Nine landings in ten show 0.1 or less (the a30's HIL trot, flying trot, bound, step down).
  double landing_gate = 3.0;
  double settle = 0.01;  // s
  double reject_time = 0.05;       // s out of the gate (one foot, or all) before `diverged`
};

struct EstimatorInput {
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  // IMU orientation
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();         // IMU rate
  Eigen::Vector3d f_B = Eigen::Vector3d::Zero();             // IMU specific force
  Eigen::VectorXd q_j, qd_j;                                 // joint states (model order)
  std::array<bool, model::kLegs> contact{};                  // stance per foot (legs in config order)
  // The tick's placement pass at q_j and q_WB (any base position), if the caller has one;
  // without it the estimator runs its own.
  const model::Data* kinematics = nullptr;
};

struct BaseEstimate {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_B = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, model::kLegs> p_WF{};
  double innovation = 0.0;  // normalized innovation squared of the accepted feet, per measurement
  bool diverged = false;    // non-finite state, or stance feet out of the gate for too long
};

class StateEstimator {
 public:
  explicit StateEstimator(const model::Robot& robot, const EstimatorNoise& noise = {});

  // Starts at p_WB0, at rest, with the feet where the kinematics put them.
  void reset(const EstimatorInput& in, const Eigen::Vector3d& p_WB0);
  void update(const EstimatorInput& in, double dt);
  const BaseEstimate& estimate() const { return est_; }
  // The model state q, u of the estimate (for the controller's model update).
  void fullState(const EstimatorInput& in, Eigen::Ref<Eigen::VectorXd> q, Eigen::Ref<Eigen::VectorXd> u) const;

 private:
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using MeasVector = Eigen::Matrix<double, kMeasurements, 1>;
  using MeasMatrix = Eigen::Matrix<double, kMeasurements, kMeasurements>;
  using ObsMatrix = Eigen::Matrix<double, kMeasurements, kStates>;

  // Foot positions and velocities relative to the base, base frame, from the joints'
  // placements (in.kinematics or the estimator's own pass).
  void legKinematics(const EstimatorInput& in);
  // Velocity of a stance foot's centre as it rolls on the ground, world frame.
  Eigen::Vector3d rollingVelocity(const Eigen::Matrix3d& R_WB, const EstimatorInput& in, int f) const;

  const model::Robot& robot_;
  EstimatorNoise noise_;
  model::Data data_;
  Eigen::VectorXd q_;  // the configuration of the estimator's own pass
  Eigen::MatrixXd J_;  // 6 × nu, a foot's Jacobian
  std::array<Eigen::Vector3d, model::kLegs> r_BF_{}, rd_BF_{}, w_BF_{};  // w_BF_: foot rate relative to the base
  std::array<Eigen::Vector3d, model::kLegs> v_roll_{};                   // rollingVelocity of this update
  StateVector x_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Identity();
  StateMatrix Q_;
  ObsMatrix HP_;  // H P
  MeasVector z_, y_;
  MeasVector r_;  // the measurement noise R, diagonal
  MeasMatrix S_;
  Eigen::Matrix<double, kStates, kMeasurements> K_;
  double nis_filtered_ = 0.0;
  std::array<double, model::kLegs> rejected_s_{};
  double all_rejected_s_ = 0.0;
  std::array<bool, model::kLegs> was_contact_{};
  std::array<double, model::kLegs> landed_s_{};  // s since each stance foot landed
  BaseEstimate est_;
};

}  // namespace pronk::estimation
