#include "core/model/leg_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/model/algorithms.hpp"
#include "core/model/data.hpp"

namespace pronk::model {
namespace {

// The part of a joint's range within half a turn of `around`: a wrapping joint (ANYmal's ±9.42
// rad) is searched once, not three times.
std::pair<double, double> searchRange(const JointLimits& l, double around) {
  return {std::max(l.q_min, around - M_PI), std::min(l.q_max, around + M_PI)};
}

}  // namespace

Eigen::Vector3d footUnderHip(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  const Model& m = robot.model;
  Data data(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  q.tail(m.nj) = q_j;
  forwardKinematics(m, data, q);
  const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
  return data.p_WF[l.foot_frame] - data.p_AB[m.joint_body[l.joints[1]]];
}

namespace {

// |foot − hip| in the plane the hip pitch joint turns in: the part of the foot's offset along the
// joint's axis (the lateral offsets of the links) is not reach.
double planarReach(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  const Model& m = robot.model;
  Data data(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  q.tail(m.nj) = q_j;
  forwardKinematics(m, data, q);
  const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
  const int hip_body = m.joint_body[l.joints[1]];
  const Eigen::Vector3d axis = data.R_WB[hip_body] * m.axis_J[hip_body];
  const Eigen::Vector3d d = data.p_WF[l.foot_frame] - data.p_AB[hip_body];
  return (d - d.dot(axis) * axis).norm();
}

}  // namespace

LegFold legFold(const Robot& robot, int leg) {
  const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
  const int knee = l.joints.back();
  // The URDF's limits: the geometry's, where the controller's may stop short of straight.
  const JointLimits& lim = robot.model.limits[knee];
  const double nominal = robot.config.nominal_joints[knee];
  Eigen::VectorXd q = robot.config.nominal_joints;
  const auto [lo, hi] = searchRange(lim, nominal);
  LegFold fold;
  double longest = -1.0;
  constexpr int kSteps = 720;
  for (int i = 0; i <= kSteps; ++i) {
    q[knee] = lo + (hi - lo) * i / kSteps;
    const double len = planarReach(robot, leg, q);
    if (len > longest) {
      longest = len;
      fold.straight_knee = q[knee];
    }
  }
  fold.length = longest;
  // A stance bent to neither side folds toward the side with more room.
  if (std::abs(nominal - fold.straight_knee) > 0.05) {
    fold.sign = nominal > fold.straight_knee ? 1 : -1;
  } else {
    fold.sign = hi - fold.straight_knee > fold.straight_knee - lo ? 1 : -1;
  }
  return fold;
}

Eigen::VectorXd foldedJoints(const Robot& robot) {
  Eigen::VectorXd q = robot.config.nominal_joints;
  for (int leg = 0; leg < kLegs; ++leg) {
    const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
    const int knee = l.joints.back();
    const int hip = l.joints[1];
    const LegFold fold = legFold(robot, leg);
    const JointLimits& kl = robot.config.joint_limits[knee];
    q[knee] = fold.sign > 0 ? std::min(fold.straight_knee + kMaxFold, kl.q_max - kFoldMargin)
                            : std::max(fold.straight_knee - kMaxFold, kl.q_min + kFoldMargin);
    // The hip angle that puts the foot under the hip: a sign change of the fore-aft offset,
    // refined by bisection; of the roots with the foot below the hip, the one nearest nominal.
    const JointLimits& hl = robot.config.joint_limits[hip];
    const double nominal = robot.config.nominal_joints[hip];
    const auto [lo, hi] = searchRange(hl, nominal);
    auto dx = [&](double a) {
      Eigen::VectorXd qq = q;
      qq[hip] = a;
      return footUnderHip(robot, leg, qq);
    };
    double best = std::numeric_limits<double>::quiet_NaN();
    constexpr int kSteps = 360;
    double a0 = lo;
    Eigen::Vector3d f0 = dx(a0);
    for (int i = 1; i <= kSteps; ++i) {
      const double a1 = lo + (hi - lo) * i / kSteps;
      const Eigen::Vector3d f1 = dx(a1);
      if ((f0.x() <= 0.0) != (f1.x() <= 0.0)) {
        double x0 = a0, x1 = a1, g0 = f0.x();
        for (int it = 0; it < 60; ++it) {
          const double mid = 0.5 * (x0 + x1);
          const double g = dx(mid).x();
          if ((g <= 0.0) == (g0 <= 0.0)) {
            x0 = mid;
            g0 = g;
          } else {
            x1 = mid;
          }
        }
        const double root = 0.5 * (x0 + x1);
        if (dx(root).z() < 0.0 && (std::isnan(best) || std::abs(root - nominal) < std::abs(best - nominal))) {
          best = root;
        }
      }
      a0 = a1;
      f0 = f1;
    }
    // No such root inside the limits: as near to one as they allow.
    if (std::isnan(best)) {
      double least = std::numeric_limits<double>::infinity();
      for (int i = 0; i <= kSteps; ++i) {
        const double a = lo + (hi - lo) * i / kSteps;
        const Eigen::Vector3d f = dx(a);
        if (f.z() < 0.0 && std::abs(f.x()) < least) {
          least = std::abs(f.x());
          best = a;
        }
      }
      if (std::isnan(best)) best = nominal;
    }
    q[hip] = best;
  }
  return q;
}

}  // namespace pronk::model
