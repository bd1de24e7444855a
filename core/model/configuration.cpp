#include "core/model/configuration.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace pronk::model {

void integrate(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::Ref<const Eigen::VectorXd>& u, double dt, Eigen::Ref<Eigen::VectorXd> q_next) {
  q_next.head<3>() = q.head<3>() + u.head<3>() * dt;
  const Eigen::Quaterniond q_WB(q[6], q[3], q[4], q[5]);
  const Eigen::Vector3d phi = u.segment<3>(3) * dt;
  const double angle = phi.norm();
  const Eigen::Quaterniond dq = angle < 1e-12 ? Eigen::Quaterniond(1.0, 0.5 * phi.x(), 0.5 * phi.y(), 0.5 * phi.z())
                                              : Eigen::Quaterniond(Eigen::AngleAxisd(angle, phi / angle));
  const Eigen::Quaterniond next = (q_WB * dq).normalized();
  q_next.segment<4>(3) = next.coeffs();
  q_next.tail(model.nj) = q.tail(model.nj) + u.tail(model.nj) * dt;
}

std::string checkConfiguration(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, double quaternion_tol) {
  if (q.size() != model.nq) {
    return "q has " + std::to_string(q.size()) + " entries, the model needs " + std::to_string(model.nq) +
           " (3 position, 4 quaternion x y z w, " + std::to_string(model.nj) + " joints)";
  }
  if (!q.allFinite()) return "q has a NaN or infinite entry";
  const double n = q.segment<4>(3).norm();
  if (std::abs(n - 1.0) > quaternion_tol) {
    return "base quaternion (q[3..6]) has norm " + std::to_string(n) + ", must be 1";
  }
  return {};
}

}  // namespace pronk::model
