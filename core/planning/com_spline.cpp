#include "core/planning/com_spline.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace pronk::planning {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return S;
}

}  // namespace

Vector6d eta(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (Vector6d() << t3 * t2, t2 * t2, t3, t2, t, 1.0).finished();
}

Vector6d etaDot(double t) {
  const double t2 = t * t, t3 = t2 * t;
  return (Vector6d() << 5 * t2 * t2, 4 * t3, 3 * t2, 2 * t, 1.0, 0.0).finished();
}

Vector6d etaDdot(double t) {
  const double t2 = t * t;
  return (Vector6d() << 20 * t2 * t, 12 * t2, 6 * t, 2.0, 0.0, 0.0).finished();
}

// η̈ = [20t³ 12t² 6t 2 0 0]: entries c_i t^e_i; ∫ c_i c_j t^(e_i+e_j) = c_i c_j Δt^(e+1) / (e+1).
Matrix6d accelerationCost(double dt) {
  const double c[4] = {20.0, 12.0, 6.0, 2.0};
  const int e[4] = {3, 2, 1, 0};
  Matrix6d Q = Matrix6d::Zero();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      const int p = e[i] + e[j] + 1;
      Q(i, j) = c[i] * c[j] * std::pow(dt, p) / p;
    }
  }
  return Q;
}

Eigen::Vector3d zmp(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& n,
                    const Eigen::Vector3d& g) {
  const Eigen::Vector3d a = g - p_ddot;
  return n.cross(p.cross(a)) / n.dot(a);
}

double zmpConstraint(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& d, double r,
                     const Eigen::Vector3d& n, const Eigen::Vector3d& g) {
  const Eigen::Vector3d a = g - p_ddot;
  return d.dot(skew(n) * skew(p) * a) + r * n.dot(a);
}

void zmpConstraintGradient(const Eigen::Vector3d& p, const Eigen::Vector3d& p_ddot, const Eigen::Vector3d& d, double r,
                           const Eigen::Vector3d& n, const Eigen::Vector3d& g, Eigen::Vector3d& grad_p,
                           Eigen::Vector3d& grad_p_ddot) {
  const Eigen::Matrix3d Gamma = skew(skew(n).transpose() * d);
  grad_p = Gamma * (p_ddot - g);
  grad_p_ddot = -Gamma * p - r * n;
}

}  // namespace pronk::planning
