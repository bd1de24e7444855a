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

// The foot centre relative to the leg's hip pitch joint and that joint's axis, base axes, for
// the joint angles q_j (base level at the origin).
struct HipToFoot {
  Eigen::Vector3d d;
  Eigen::Vector3d axis;
};
HipToFoot hipToFoot(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  const Model& m = robot.model;
  Data data(m);
  Eigen::VectorXd q = m.neutralConfiguration();
  q.tail(m.nj) = q_j;
  forwardKinematics(m, data, q);
  const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
  const int hip_body = m.joint_body[l.joints[1]];
  return {data.p_WF[l.foot_frame] - data.p_AB[hip_body], data.R_WB[hip_body] * m.axis_J[hip_body]};
}

}  // namespace

double planarReach(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  const HipToFoot h = hipToFoot(robot, leg, q_j);
  return (h.d - h.d.dot(h.axis) * h.axis).norm();
}

Eigen::Vector3d footUnderHip(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  return hipToFoot(robot, leg, q_j).d;
}

LegFold legFold(const Robot& robot, int leg) {
  const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
  const int knee = l.joints.back();
  // A whole turn, whatever the limits: a knee whose limits stop short of straight (Unitree's
  // stop 0.9 rad before it) still has its straight angle, and folds from there.
  const double nominal = robot.config.nominal_joints[knee];
  Eigen::VectorXd q = robot.config.nominal_joints;
  const double lo = nominal - M_PI, hi = nominal + M_PI;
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
  // Refined between the grid's neighbours: the reach has one maximum there.
  double a = fold.straight_knee - (hi - lo) / kSteps, b = fold.straight_knee + (hi - lo) / kSteps;
  auto reach = [&](double k) {
    q[knee] = k;
    return planarReach(robot, leg, q);
  };
  for (int it = 0; it < 100; ++it) {
    const double m1 = a + (b - a) / 3, m2 = b - (b - a) / 3;
    if (reach(m1) < reach(m2)) {
      a = m1;
    } else {
      b = m2;
    }
  }
  fold.straight_knee = 0.5 * (a + b);
  fold.length = std::max(longest, reach(fold.straight_knee));
  // A stance bent to neither side folds toward the side with more room.
  if (std::abs(nominal - fold.straight_knee) > 0.05) {
    fold.sign = nominal > fold.straight_knee ? 1 : -1;
  } else {
    fold.sign = hi - fold.straight_knee > fold.straight_knee - lo ? 1 : -1;
  }
  return fold;
}

double hipPitchWithFootUnderHip(const Robot& robot, int leg, const Eigen::VectorXd& q_j) {
  const int hip = robot.config.legs[static_cast<std::size_t>(leg)].joints[1];
  // A sign change of the fore-aft offset, refined by bisection; of the roots with the foot below
  // the hip, the one nearest the angle q_j has.
  const double around = q_j[hip];
  const auto [lo, hi] = searchRange(robot.config.joint_limits[hip], around);
  auto offset = [&](double a) {
    Eigen::VectorXd q = q_j;
    q[hip] = a;
    return footUnderHip(robot, leg, q);
  };
  double best = std::numeric_limits<double>::quiet_NaN();
  // Without such a root inside the limits: the grid angle nearest to one, the foot below the hip.
  double nearest = around, least = std::numeric_limits<double>::infinity();
  constexpr int kSteps = 360;
  double a0 = lo;
  Eigen::Vector3d f0 = offset(a0);
  for (int i = 0; i <= kSteps; ++i) {
    const double a1 = lo + (hi - lo) * i / kSteps;
    const Eigen::Vector3d f1 = i == 0 ? f0 : offset(a1);
    if (f1.z() < 0.0 && std::abs(f1.x()) < least) {
      least = std::abs(f1.x());
      nearest = a1;
    }
    if (i > 0 && (f0.x() <= 0.0) != (f1.x() <= 0.0)) {
      double x0 = a0, x1 = a1, g0 = f0.x();
      for (int it = 0; it < 60; ++it) {
        const double mid = 0.5 * (x0 + x1);
        const double g = offset(mid).x();
        if ((g <= 0.0) == (g0 <= 0.0)) {
          x0 = mid;
          g0 = g;
        } else {
          x1 = mid;
        }
      }
      const double root = 0.5 * (x0 + x1);
      if (offset(root).z() < 0.0 && (std::isnan(best) || std::abs(root - around) < std::abs(best - around))) {
        best = root;
      }
    }
    a0 = a1;
    f0 = f1;
  }
  if (std::isnan(best)) best = nearest;
  return best;
}

Eigen::VectorXd foldedJoints(const Robot& robot) {
  Eigen::VectorXd q = robot.config.nominal_joints;
  for (int leg = 0; leg < kLegs; ++leg) {
    const Leg& l = robot.config.legs[static_cast<std::size_t>(leg)];
    const int knee = l.joints.back();
    const LegFold fold = legFold(robot, leg);
    const JointLimits& kl = robot.config.joint_limits[knee];
    q[knee] = fold.sign > 0 ? std::min(fold.straight_knee + kMaxFold, kl.q_max - kFoldMargin)
                            : std::max(fold.straight_knee - kMaxFold, kl.q_min + kFoldMargin);
    q[l.joints[1]] = hipPitchWithFootUnderHip(robot, leg, q);
  }
  return q;
}

}  // namespace pronk::model
