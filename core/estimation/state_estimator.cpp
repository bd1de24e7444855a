#include "core/estimation/state_estimator.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <stdexcept>

#include "core/model/algorithms.hpp"

namespace pronk::estimation {

StateEstimator::StateEstimator(const model::Robot& robot, const EstimatorNoise& noise)
    : robot_(robot), noise_(noise), data_(robot.model), q_(robot.nominalConfiguration()), J_(6, robot.model.nu) {
  if (robot.config.legs.size() != model::kLegs) throw std::invalid_argument("StateEstimator: needs 4 legs");
  q_.head<3>().setZero();
}

void StateEstimator::legKinematics(const EstimatorInput& in) {
  const model::Data* d = in.kinematics;
  if (d == nullptr) {  // no pass given: this one's own, at the base origin
    q_.segment<4>(3) = in.q_WB.coeffs();
    q_.tail(robot_.model.nj) = in.q_j;
    model::forwardKinematics(robot_.model, data_, q_);
    d = &data_;
  }
  // Relative to the base, base axes: positions from the placements, rates from the leg columns
  // of the foot's Jacobian (the base held still).
  const Eigen::Matrix3d Rt = d->R_WB[0].transpose();
  const int nj = robot_.model.nj;
  for (int f = 0; f < model::kLegs; ++f) {
    const int frame = robot_.config.legs[f].foot_frame;
    r_BF_[f] = Rt * (d->p_WF[frame] - d->p_WA);
    model::frameJacobian(robot_.model, *d, frame, model::ReferenceFrame::kLocalWorldAligned, J_);
    const model::Vector6d v = J_.rightCols(nj) * in.qd_j;
    rd_BF_[f] = Rt * v.head<3>();
    w_BF_[f] = Rt * v.tail<3>();
  }
}

Eigen::Vector3d StateEstimator::rollingVelocity(const Eigen::Matrix3d& R_WB, const EstimatorInput& in, int f) const {
  const Eigen::Vector3d w_WF = R_WB * (in.omega_B + w_BF_[f]);
  return model::rollingCentreVelocity(robot_.config, w_WF);
}

void StateEstimator::reset(const EstimatorInput& in, const Eigen::Vector3d& p_WB0) {
  legKinematics(in);
  const Eigen::Matrix3d R = in.q_WB.toRotationMatrix();
  x_.setZero();
  x_.head<3>() = p_WB0;
  for (int f = 0; f < model::kLegs; ++f) x_.segment<3>(6 + 3 * f) = p_WB0 + R * r_BF_[f];
  P_.setZero();
  P_.diagonal().head<3>().setConstant(1e-6);
  P_.diagonal().segment<3>(3).setConstant(0.01);
  P_.diagonal().tail<3 * model::kLegs>().setConstant(noise_.kinematics * noise_.kinematics);
  was_contact_ = in.contact;
  landed_s_.fill(noise_.settle);  // the feet down at the start are settled
  nis_filtered_ = 0.0;
  rejected_s_.fill(0.0);
  all_rejected_s_ = 0.0;
  est_ = BaseEstimate{};
  est_.p_WB = p_WB0;
  est_.q_WB = in.q_WB;
  est_.omega_B = in.omega_B;
  for (int f = 0; f < model::kLegs; ++f) est_.p_WF[f] = x_.segment<3>(6 + 3 * f);
}

void StateEstimator::update(const EstimatorInput& in, double dt) {
  legKinematics(in);
  const Eigen::Matrix3d R = in.q_WB.toRotationMatrix();
  const Eigen::Vector3d a = R * in.f_B + robot_.model.gravity_W;

  // Predict.
  x_.head<3>() += x_.segment<3>(3) * dt + 0.5 * a * dt * dt;
  x_.segment<3>(3) += a * dt;
  for (int f = 0; f < model::kLegs; ++f) {
    v_roll_[f] = rollingVelocity(R, in, f);
    if (in.contact[f]) x_.segment<3>(6 + 3 * f) += v_roll_[f] * dt;
  }
  Q_.setZero();
  const double sa = noise_.accel * noise_.accel;
  Q_.block<3, 3>(0, 0).diagonal().setConstant(sa * dt * dt * dt / 3);
  Q_.block<3, 3>(0, 3).diagonal().setConstant(sa * dt * dt / 2);
  Q_.block<3, 3>(3, 0).diagonal().setConstant(sa * dt * dt / 2);
  Q_.block<3, 3>(3, 3).diagonal().setConstant(sa * dt);
  for (int f = 0; f < model::kLegs; ++f) {
    const double s = in.contact[f] ? noise_.foot_stance : noise_.foot_swing;
    Q_.block<3, 3>(6 + 3 * f, 6 + 3 * f).diagonal().setConstant(s * s * dt);
  }
  filter::propagate(P_, dt);
  P_ += Q_;

  // A foot that just landed starts where the kinematics put it, uncorrelated with the rest.
  for (int f = 0; f < model::kLegs; ++f) {
    if (in.contact[f] && !was_contact_[f]) {
      const int i = 6 + 3 * f;
      x_.segment<3>(i) = x_.head<3>() + R * r_BF_[f];
      P_.middleRows<3>(i).setZero();
      P_.middleCols<3>(i).setZero();
      P_.block<3, 3>(i, i).diagonal().setConstant(noise_.kinematics * noise_.kinematics);
      landed_s_[f] = 0.0;
    } else if (in.contact[f]) {
      landed_s_[f] += dt;
    }
  }
  was_contact_ = in.contact;

  // Measure.
  int stance = 0;
  for (int f = 0; f < model::kLegs; ++f) {
    const int row = 3 * f, vrow = 3 * model::kLegs + 3 * f;
    z_.segment<3>(row) = R * r_BF_[f];
    z_.segment<3>(vrow) = -R * (in.omega_B.cross(r_BF_[f]) + rd_BF_[f]) + v_roll_[f];
    const double w = in.contact[f] ? 1.0 : noise_.swing_measurement;
    r_.segment<3>(row).setConstant(std::pow(w * noise_.kinematics, 2));
    r_.segment<3>(vrow).setConstant(std::pow(w * noise_.foot_velocity, 2));
    stance += in.contact[f] ? 1 : 0;
  }
  MeasVector Hx;
  filter::observe(x_, Hx);
  y_ = z_ - Hx;
  filter::observe(P_, HP_);
  filter::observeTransposed(HP_, S_);
  S_.diagonal() += r_;

  // Gate each stance foot on its own innovation (position and velocity rows together): a foot
  // that slips, or a leg whose reply is broken, is left out rather than absorbed; one that has
  // just landed, within the tighter landing gate.
  bool any_rejected = false;
  int accepted = 0;
  double nis = 0.0;
  for (int f = 0; f < model::kLegs; ++f) {
    if (!in.contact[f]) {
      rejected_s_[f] = 0.0;
      continue;
    }
    const int row = 3 * f, vrow = 3 * model::kLegs + 3 * f;
    Eigen::Matrix<double, 6, 6> Sf;
    Sf << S_.block<3, 3>(row, row), S_.block<3, 3>(row, vrow), S_.block<3, 3>(vrow, row), S_.block<3, 3>(vrow, vrow);
    Eigen::Matrix<double, 6, 1> yf;
    yf << y_.segment<3>(row), y_.segment<3>(vrow);
    const double nis_f = yf.dot(Sf.ldlt().solve(yf)) / 6.0;
    if (!(nis_f <= (landed_s_[f] < noise_.settle ? noise_.landing_gate : noise_.gate))) {
      any_rejected = true;
      rejected_s_[f] += dt;
      r_.segment<3>(row).setConstant(std::pow(noise_.swing_measurement * noise_.kinematics, 2));
      r_.segment<3>(vrow).setConstant(std::pow(noise_.swing_measurement * noise_.foot_velocity, 2));
    } else {
      rejected_s_[f] = 0.0;
      nis += nis_f;
      ++accepted;
    }
  }
  if (any_rejected) {
    filter::observeTransposed(HP_, S_);
    S_.diagonal() += r_;
  }
  const Eigen::LLT<MeasMatrix> llt(S_);
  // K = P Hᵀ S⁻¹, from S Kᵀ = H P.
  K_ = llt.solve(HP_).transpose();
  x_ += K_ * y_;
  // Joseph form: stays symmetric positive definite under round-off.
  StateMatrix KH;
  filter::timesObservation(K_, KH);
  const StateMatrix IKH = StateMatrix::Identity() - KH;
  P_ = IKH * P_ * IKH.transpose() + K_ * r_.asDiagonal() * K_.transpose();
  nis_filtered_ = accepted > 0 ? nis / accepted : nis_filtered_;
  // Untrustworthy: a non-finite state, or a stance foot out of the gate for longer than a blip
  // (an impact lasts a few ms), or stance feet but none accepted for as long.
  bool stuck = false;
  for (int f = 0; f < model::kLegs; ++f) stuck |= rejected_s_[f] > noise_.reject_time;
  stuck |= stance > 0 && accepted == 0 && (all_rejected_s_ += dt) > noise_.reject_time;
  if (accepted > 0 || stance == 0) all_rejected_s_ = 0.0;

  est_.p_WB = x_.head<3>();
  est_.v_WB = x_.segment<3>(3);
  est_.q_WB = in.q_WB;
  est_.omega_B = in.omega_B;
  for (int f = 0; f < model::kLegs; ++f) est_.p_WF[f] = x_.segment<3>(6 + 3 * f);
  est_.innovation = nis_filtered_;
  est_.diverged = !x_.allFinite() || stuck;
}

void StateEstimator::fullState(const EstimatorInput& in, Eigen::Ref<Eigen::VectorXd> q,
                               Eigen::Ref<Eigen::VectorXd> u) const {
  q.head<3>() = est_.p_WB;
  q.segment<4>(3) = est_.q_WB.coeffs();
  q.tail(robot_.model.nj) = in.q_j;
  u.head<3>() = est_.v_WB;
  u.segment<3>(3) = est_.omega_B;
  u.tail(robot_.model.nj) = in.qd_j;
}

}  // namespace pronk::estimation
