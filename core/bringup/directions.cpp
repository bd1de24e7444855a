#include "core/bringup/directions.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/model/algorithms.hpp"
#include "core/bringup/check.hpp"
#include "core/model/data.hpp"

namespace pronk::bringup {

Eigen::Vector3d predictedBaseTurn(const model::Robot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& dq_j) {
  const model::Model& m = robot.model;
  model::Data data(m);
  const Eigen::MatrixXd& M = model::crba(m, data, q);
  const Eigen::Matrix<double, 6, 1> du_b = -M.topLeftCorner(6, 6).ldlt().solve(M.topRightCorner(6, m.nj) * dq_j);
  return du_b.tail<3>();
}

namespace {

// The configuration the readings and the IMU say, base at the origin; a reading beyond its stops
// (a driver set up wrongly: `check`) is taken at its nominal angle instead, and counted.
Eigen::VectorXd configuration(const model::Robot& robot, const Session& s, int& untrusted) {
  Eigen::VectorXd q = robot.nominalConfiguration();
  q.head<3>().setZero();
  if (s.imu()) {
    const Eigen::Quaterniond& r = s.imu()->q_WB;
    q.segment<4>(3) << r.x(), r.y(), r.z(), r.w();
  }
  untrusted = 0;
  for (int k = 0; k < robot.model.nj; ++k) {
    const double q_k = s.readings()[k].q;
    if (insideStops(robot.model.limits[k], q_k)) {
      q[7 + k] = q_k;
    } else {
      ++untrusted;
    }
  }
  return q;
}

}  // namespace

DirectionResult testDirection(const model::Robot& robot, Session& s, Operator& op, int joint,
                              const DirectionOptions& o) {
  using V = DirectionResult::Verdict;
  DirectionResult r;
  Pacer pace(s, o.rate_hz);
  auto probe = [&] {
    s.probe();
    pace.wait();
  };
  // The dead-man let go or an e-stop: every driver out of motor mode at once.
  auto letGo = [&] {
    op.update(pace.now());
    if (!op.estop() && op.held(pace.now())) return false;
    s.allOutOfMotorMode();
    r.verdict = V::kAborted;
    return true;
  };
  // Readings first, everything out of motor mode: the joint must answer within 0.5 s.
  bool answered = false;
  for (int i = 0; i < static_cast<int>(0.5 * o.rate_hz) && !(answered && s.imu()); ++i) {
    probe();
    answered = answered || s.readings()[joint].fresh;
  }
  if (!answered) return r;  // kNoAnswer
  // Then until the operator holds the dead-man.
  const std::int64_t give_up = pace.now() + static_cast<std::int64_t>(o.wait_s * 1e9);
  for (op.update(pace.now()); !op.held(pace.now()); op.update(pace.now())) {
    if (op.estop() || pace.now() > give_up) {
      r.verdict = V::kAborted;
      return r;
    }
    probe();
  }
  const auto& lim = robot.config.joint_limits[joint];
  double q0 = s.readings()[joint].q;
  r.step = (q0 - lim.q_min < lim.q_max - q0 ? 1.0 : -1.0) * o.step;  // away from the nearer limit

  // Every joint into motor mode, the others held where they read (a driver holds its own reading
  // whatever its zero, direction or id), so that only this joint moves.
  const int nj = robot.model.nj;
  std::vector<JointCommand> c(static_cast<std::size_t>(nj));
  for (int k = 0; k < nj; ++k) {
    c[k].q_des = s.readings()[k].q;
    c[k].kp = o.kp;
    c[k].kd = o.kd;
    s.special(k, can::mit::Special::kEnterMotorMode);
  }
  // Held still first: the robot's internal motion (a limp leg still swinging) stops, and with it
  // the base's turning, before the turn is measured.
  for (int i = 0; i < static_cast<int>(o.settle_s * o.rate_hz); ++i) {
    if (letGo()) return r;
    s.command(c);
    pace.wait();
  }
  const Eigen::VectorXd q_start = configuration(robot, s, r.untrusted);
  const bool imu = s.imu().has_value();
  const Eigen::Quaterniond R0 = imu ? s.imu()->q_WB : Eigen::Quaterniond::Identity();
  Eigen::VectorXd dq_j = Eigen::VectorXd::Zero(nj);
  const double ramp_s = std::abs(r.step) / o.speed;
  const double band = o.torque_cap / o.kp;
  const int there = static_cast<int>(std::ceil(ramp_s * o.rate_hz)), hold = static_cast<int>(o.hold_s * o.rate_hz);
  // The middle half of the ramp out, where the joint moves at the ramp's speed: its velocity
  // readings against the slope of its positions over the whole span (a late reply shifts one
  // sample's time, not the slope over 0.15 s).
  std::vector<double> v_mid;
  JointReading mid_first, mid_last;
  bool held_end = false;  // a reading came at the far end
  std::vector<double> q_hold(static_cast<std::size_t>(nj));
  for (int k = 0; k < nj; ++k) q_hold[k] = c[k].q_des;
  q0 = s.readings()[joint].q;
  // Out (ramp and hold), then back: the reading and the IMU at the end of the hold.
  for (int i = 0; i <= 2 * there + hold; ++i) {
    if (letGo()) return r;
    const double f = i <= there ? static_cast<double>(i) / there
                                : (i <= there + hold ? 1.0 : 1.0 - static_cast<double>(i - there - hold) / there);
    for (int k = 0; k < nj; ++k) {
      const double target = k == joint ? q0 + f * r.step : q_hold[k];
      const double q_now = s.readings()[k].q;
      c[k].q_des = std::clamp(target, q_now - band, q_now + band);
    }
    s.command(c);
    pace.wait();
    const JointReading& now = s.readings()[joint];
    if (!now.fresh) continue;
    if (4 * i >= there && 4 * i <= 3 * there) {
      if (v_mid.empty()) mid_first = now;
      mid_last = now;
      v_mid.push_back(now.qd);
    }
    if (i >= there && i <= there + hold) {
      // At the far end, the last reading of the hold (a slow bus may miss one): every joint's
      // change, since the held ones give a little and the base's turn is the whole robot's.
      held_end = true;
      r.moved = now.q - q0;
      for (int k = 0; k < nj; ++k) dq_j[k] = s.readings()[k].q - q_hold[k];
      if (imu) {
        const Eigen::AngleAxisd turn(R0.conjugate() * s.imu()->q_WB);
        r.turned = turn.angle() * turn.axis();
      }
    }
  }
  probe();
  if (!held_end) return r;  // kNoAnswer: silent through the whole hold
  if (std::abs(r.moved) < 0.4 * std::abs(r.step)) {
    r.verdict = V::kDidNotMove;
    return r;
  }
  const double span_s = static_cast<double>(mid_last.at_ns - mid_first.at_ns) * 1e-9;
  if (v_mid.size() >= 5 && span_s > 0.05) {
    std::nth_element(v_mid.begin(), v_mid.begin() + v_mid.size() / 2, v_mid.end());
    r.velocity_ratio = v_mid[v_mid.size() / 2] / ((mid_last.q - mid_first.q) / span_s);
  }
  r.predicted = predictedBaseTurn(robot, q_start, dq_j);
  if (!imu || r.predicted.norm() < kImuShows) {
    r.verdict = V::kMovedOnly;
    return r;
  }
  const double cosine = r.turned.dot(r.predicted) / (r.turned.norm() * r.predicted.norm() + 1e-12);
  const double ratio = r.turned.norm() / r.predicted.norm();
  // The model's inertias and the held joints' give make the magnitude approximate; the sign and
  // the axis are what tell.
  const bool like = ratio > 0.4 && ratio < 2.5;
  if (cosine > 0.7 && like) {
    r.verdict = V::kAgrees;
  } else if (cosine < -0.7 && like) {
    r.verdict = V::kReversed;
  } else {
    r.verdict = V::kOtherJoint;
  }
  return r;
}

std::string formatDirection(const model::Robot& robot, int joint, const DirectionResult& r) {
  using V = DirectionResult::Verdict;
  char line[320];
  const char* name = robot.model.joint_names[joint].c_str();
  std::string out;
  switch (r.verdict) {
    case V::kNoAnswer:
      std::snprintf(line, sizeof line, "%-8s NO ANSWER (`scan` says why)\n", name);
      return line;
    case V::kAborted:
      std::snprintf(line, sizeof line, "%-8s ABORTED: dead-man released or e-stop; out of motor mode\n", name);
      return line;
    case V::kDidNotMove:
      std::snprintf(line, sizeof line,
                    "%-8s DID NOT MOVE: %+.3f rad of %+.3f commanded (blocked, gains too low for its load, or "
                    "another model's gain scaling)\n",
                    name, r.moved, r.step);
      return line;
    default:
      break;
  }
  std::snprintf(line, sizeof line, "%-8s moved %+.3f rad of %+.3f; IMU turned %.4f rad, model predicts %.4f: ", name,
                r.moved, r.step, r.turned.norm(), r.predicted.norm());
  out = line;
  switch (r.verdict) {
    case V::kAgrees: out += "ok, the base turned as predicted"; break;
    case V::kMovedOnly: out += "moves as commanded; the IMU is too still to tell its direction (look at it)"; break;
    case V::kReversed: out += "REVERSED: the base turned against the prediction (flip its direction in the config)"; break;
    default: out += "ANOTHER JOINT: the base turned another way; the driver that moved is not this joint's (swapped ids?)";
  }
  if (r.untrusted > 0) {
    std::snprintf(line, sizeof line, " (%d joint%s read beyond their stops and were taken at nominal: `check` first)",
                  r.untrusted, r.untrusted == 1 ? "" : "s");
    out += line;
  }
  if (r.velocityScaled()) {
    std::snprintf(line, sizeof line,
                  "; its velocity reads x%.2f of the slope of its positions: the driver's ranges are not the config model's", r.velocity_ratio);
    out += line;
  }
  return out + "\n";
}

}  // namespace pronk::bringup
