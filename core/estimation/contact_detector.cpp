#include "core/estimation/contact_detector.hpp"

#include <Eigen/LU>

#include "core/model/algorithms.hpp"

namespace pronk::estimation {

ContactDetector::ContactDetector(const model::Robot& robot, double threshold_N)
    : robot_(robot), threshold_(threshold_N), J_(3, robot.model.nu) {}

void ContactDetector::update(const model::Data& data, const Eigen::VectorXd& tau, LegContacts& out) {
  for (int f = 0; f < model::kLegs; ++f) {
    const model::Leg& l = robot_.config.legs[f];
    model::frameTranslationJacobian(robot_.model, data, l.foot_frame, J_);
    Eigen::Matrix3d Jl;
    Eigen::Vector3d tau_leg;
    for (int i = 0; i < 3; ++i) {
      Jl.col(i) = J_.col(6 + l.joints[i]);
      tau_leg[i] = tau[l.joints[i]];
    }
    out.J_leg[f] = Jl;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(Jl.transpose());
    const Eigen::Vector3d F = lu.isInvertible() ? Eigen::Vector3d(-lu.solve(tau_leg)) : Eigen::Vector3d::Zero();
    out.normal_force[f] = F.z();
    out.contact[f] = F.z() > threshold_;
  }
}

}  // namespace pronk::estimation
