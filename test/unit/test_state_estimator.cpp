// The base estimator on synthetic motions whose truth is known exactly: the base sways and
// turns over feet on the ground (joint angles by the leg IK, so the kinematics are the model's
// own), or trots with feet that lift and land; the feet are spheres that roll in stance, as the
// emulator's do. The IMU and joints are sampled from the truth with noise. Checked: velocity and
// position error, consistency, divergence detection, that rolling does not bias the velocity,
// that a foot just down with its leg still moving is not taken in, and that an update allocates
// nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/estimation/contact_detector.hpp"
#include "core/estimation/state_estimator.hpp"
#include "core/model/algorithms.hpp"
#include "core/planning/leg_ik.hpp"
#include "core/planning/swing.hpp"
#include "test/support/alloc_counter.hpp"
#include "test/support/random_robot.hpp"

namespace pronk::estimation {
namespace {

const model::Robot& robot() {
  static const model::Robot r = model::loadRobot(test::robotConfigPath("a30"));
  return r;
}

// The true motion: base pose and its derivatives at t, and the foot frames in the world.
struct Truth {
  Eigen::Vector3d p, v, a;
  Eigen::Quaterniond q;
  std::array<Eigen::Vector3d, model::kLegs> feet;
  std::array<bool, model::kLegs> contact;
};

class Motion {
 public:
  explicit Motion(bool trot, double vx = 0.3) : trot_(trot), vx_(vx), ik_(robot()) {
    model::Data d(robot().model);
    const Eigen::VectorXd q = robot().nominalConfiguration();
    model::forwardKinematics(robot().model, d, q);
    p0_ = q.head<3>();
    for (int f = 0; f < model::kLegs; ++f) nominal_[f] = d.p_WF[robot().config.legs[f].foot_frame];
  }

  // Sway of a few cm and a few degrees; in the trot also vx forward.
  void base(double t, Eigen::Vector3d& p, Eigen::Vector3d& v, Eigen::Vector3d& a, Eigen::Quaterniond& q) const {
    const double w = 2 * M_PI * 0.8;
    const double vx = trot_ ? vx_ : 0.0;
    p = p0_ + Eigen::Vector3d(vx * t + 0.03 * std::sin(w * t), 0.02 * std::sin(2 * w * t), 0.015 * std::sin(w * t));
    v = Eigen::Vector3d(vx + 0.03 * w * std::cos(w * t), 0.04 * w * std::cos(2 * w * t), 0.015 * w * std::cos(w * t));
    a = Eigen::Vector3d(-0.03 * w * w * std::sin(w * t), -0.08 * w * w * std::sin(2 * w * t),
                        -0.015 * w * w * std::sin(w * t));
    q = Eigen::AngleAxisd(0.05 * std::sin(w * t), Eigen::Vector3d::UnitZ()) *
        Eigen::AngleAxisd(0.03 * std::sin(2 * w * t), Eigen::Vector3d::UnitY()) *
        Eigen::AngleAxisd(0.02 * std::cos(w * t), Eigen::Vector3d::UnitX());
  }

  Truth at(double t) const {
    Truth tr;
    base(t, tr.p, tr.v, tr.a, tr.q);
    const double cycle = 0.6;
    for (int f = 0; f < model::kLegs; ++f) {
      tr.feet[f] = nominal_[f];
      tr.contact[f] = true;
      if (!trot_) continue;
      // Diagonal pairs LF+RH (0, 3) and RF+LH (1, 2) swing in turn: each foot 0.25 s in every
      // 0.6 s, a step of vx × 0.6 s forward each time.
      const double tc = t - ((f == 0 || f == 3) ? 0.0 : 0.3);
      if (tc < 0) continue;
      const double step = vx_ * cycle, k = std::floor(tc / cycle), ph = tc - k * cycle;
      const Eigen::Vector3d from = nominal_[f] + Eigen::Vector3d(k * step, 0, 0);
      if (ph < 0.25) {
        const planning::SwingSpec s{from, from + Eigen::Vector3d(step, 0, 0), 0.0, 0.25, 0.08};
        tr.feet[f] = planning::swingState(s, ph).p;
        tr.contact[f] = false;
      } else {
        tr.feet[f] = from + Eigen::Vector3d(step, 0, 0);
      }
    }
    return tr;
  }

  // Joint angles that put the feet at the truth's positions (warm-started from the last).
  Eigen::VectorXd joints(const Truth& tr) {
    const auto& cfg = robot().config;
    if (q_.size() == 0) q_ = cfg.nominal_joints;
    for (int f = 0; f < model::kLegs; ++f) {
      const model::Leg& l = cfg.legs[f];
      Eigen::Vector3d ql(q_[l.joints[0]], q_[l.joints[1]], q_[l.joints[2]]);
      ik_.solve(f, tr.q.inverse() * (tr.feet[f] - tr.p), ql);
      for (int i = 0; i < 3; ++i) q_[l.joints[i]] = ql[i];
    }
    return q_;
  }

 private:
  bool trot_;
  double vx_;
  planning::LegIk ik_;
  Eigen::Vector3d p0_;
  std::array<Eigen::Vector3d, model::kLegs> nominal_{};
  Eigen::VectorXd q_;
};

struct RunResult {
  double v_rms = 0, v_max = 0, p_final = 0, nis_mean = 0;
  double vx_mean_error = 0;  // signed: a bias
  bool diverged = false;
};

struct RunOptions {
  bool trot = false;
  double seconds = 4.0;
  double vx = 0.3;  // of the trot
  Eigen::Vector3d accel_bias = Eigen::Vector3d::Zero();
  // Joint 1 reads 1 rad off for 0.2 s from t = 1 s (a broken encoder or reply).
  bool glitch = false;
  // The feet are spheres that roll without slipping while in stance: the centre (the foot
  // frame) moves at r (ω_y, −ω_x, 0) with ω the foot's angular velocity in the world, here
  // from the finite difference of its orientation, independent of the estimator's Jacobians.
  // As the emulator's (and real) feet do; off, the centres are held still.
  bool rolling = true;
};

// 1 kHz, the IMU and joints sampled with noise.
RunResult run(const RunOptions& o) {
  Motion m(o.trot, o.vx);
  StateEstimator est(robot());
  model::Data truth_kin(robot().model);
  std::array<Eigen::Vector3d, model::kLegs> rolled{};  // of each foot's centre so far
  rolled.fill(Eigen::Vector3d::Zero());
  std::array<Eigen::Matrix3d, model::kLegs> R_WF_before{};
  const double r_foot = robot().config.foot_radius;
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const double dt = 0.001;
  EstimatorInput in;
  Truth tr = m.at(0.0);
  Eigen::VectorXd q_now = m.joints(tr);
  auto footOrientations = [&](const Truth& at, const Eigen::VectorXd& q_j,
                              std::array<Eigen::Matrix3d, model::kLegs>& R) {
    Eigen::VectorXd q(7 + 12);
    q << at.p, at.q.coeffs(), q_j;
    model::forwardKinematics(robot().model, truth_kin, q);
    for (int f = 0; f < model::kLegs; ++f) R[f] = truth_kin.R_WF[robot().config.legs[f].foot_frame];
  };
  footOrientations(tr, q_now, R_WF_before);
  in.q_j = q_now;
  in.qd_j = Eigen::VectorXd::Zero(12);
  in.q_WB = tr.q;
  in.contact = tr.contact;
  est.reset(in, tr.p);
  RunResult r;
  double sum = 0, nis = 0, ex = 0;
  int samples = 0;
  for (int k = 1; k <= static_cast<int>(o.seconds / dt); ++k) {
    const double t = k * dt;
    tr = m.at(t);
    for (int f = 0; f < model::kLegs; ++f) tr.feet[f] += rolled[f];
    const Eigen::VectorXd q = m.joints(tr);
    if (o.rolling) {
      std::array<Eigen::Matrix3d, model::kLegs> R_WF;
      footOrientations(tr, q, R_WF);
      for (int f = 0; f < model::kLegs; ++f) {
        const Eigen::AngleAxisd d(R_WF[f] * R_WF_before[f].transpose());  // world-frame increment
        const Eigen::Vector3d w = d.axis() * d.angle() / dt;
        if (tr.contact[f]) rolled[f] += r_foot * Eigen::Vector3d(w.y(), -w.x(), 0.0) * dt;
      }
      R_WF_before = R_WF;
    }
    // IMU: orientation, body rate from the rotation over the step, specific force.
    const Truth before = m.at(t - 1e-6), after = m.at(t + 1e-6);
    const Eigen::AngleAxisd dq(before.q.inverse() * after.q);
    in.q_WB = tr.q;
    in.omega_B = dq.axis() * dq.angle() / 2e-6 + 0.005 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    in.f_B = tr.q.inverse() * (tr.a - robot().model.gravity_W) + o.accel_bias +
             0.05 * Eigen::Vector3d(n(rng), n(rng), n(rng));
    for (int j = 0; j < 12; ++j) {
      in.qd_j[j] = (q[j] - q_now[j]) / dt + 0.01 * n(rng);
      in.q_j[j] = q[j] + 2e-4 * n(rng);
    }
    if (o.glitch && t >= 1.0 && t < 1.2) in.q_j[1] += 1.0;
    q_now = q;
    in.contact = tr.contact;
    est.update(in, dt);
    const BaseEstimate& e = est.estimate();
    r.diverged |= e.diverged;
    if (t > 0.5) {  // after the start-up transient
      const double ev = (e.v_WB - tr.v).norm();
      sum += ev * ev;
      ex += e.v_WB.x() - tr.v.x();
      r.v_max = std::max(r.v_max, ev);
      nis += e.innovation;
      ++samples;
    }
    r.p_final = (e.p_WB - tr.p).norm();
  }
  r.v_rms = std::sqrt(sum / samples);
  r.vx_mean_error = ex / samples;
  r.nis_mean = nis / samples;
  return r;
}

TEST(StateEstimator, TracksASwayingBaseOverFeetOnTheGround) {
  const RunResult r = run({});
  EXPECT_LT(r.v_rms, 0.02);
  EXPECT_LT(r.p_final, 0.02);
  EXPECT_FALSE(r.diverged);
  // The innovation stays inside what the filter's (conservative) noise model expects.
  EXPECT_LT(r.nis_mean, 1.0);
  std::printf("sway: v rms %.4f m/s, max %.4f, final position error %.4f m, NIS %.2f\n", r.v_rms, r.v_max, r.p_final,
              r.nis_mean);
}

TEST(StateEstimator, TracksATrotWithFeetLiftingAndLanding) {
  const RunResult r = run({.trot = true});
  EXPECT_LT(r.v_rms, 0.05) << "the issue's goal while trotting";
  EXPECT_LT(r.p_final, 0.05);
  EXPECT_FALSE(r.diverged);
  std::printf("trot: v rms %.4f m/s, max %.4f, final position error %.4f m, NIS %.2f\n", r.v_rms, r.v_max, r.p_final,
              r.nis_mean);
}

TEST(StateEstimator, RollingFeetDoNotBiasAFastTrot) {
  // At 0.6 m/s the stance shanks turn at over 1 rad/s: a 3 cm foot taken as still reads the
  // velocity slow by a few cm/s.
  const RunResult r = run({.trot = true, .vx = 0.6});
  EXPECT_LT(std::abs(r.vx_mean_error), 0.01);
  EXPECT_LT(r.v_rms, 0.05);
  EXPECT_FALSE(r.diverged);
  std::printf("rolling trot at 0.6 m/s: v rms %.4f m/s, mean v_x error %+.4f m/s, NIS %.2f\n", r.v_rms, r.vx_mean_error,
              r.nis_mean);
}

TEST(StateEstimator, FlagsDivergenceWhenALegsKinematicsBreak) {
  // A leg whose kinematics jump by a radian: the innovation leaves its distribution.
  EXPECT_TRUE(run({.seconds = 2.0, .glitch = true}).diverged);
  // An accelerometer bias of 1 m/s² is not divergence: the legs hold the velocity.
  const RunResult biased = run({.seconds = 2.0, .accel_bias = Eigen::Vector3d(1.0, 0, 0)});
  EXPECT_FALSE(biased.diverged);
  EXPECT_LT(biased.v_rms, 0.02);
  StateEstimator est(robot());
  EstimatorInput in;
  in.q_j = robot().config.nominal_joints;
  in.qd_j = Eigen::VectorXd::Zero(12);
  in.contact = {true, true, true, true};
  est.reset(in, Eigen::Vector3d(0, 0, 0.5));
  in.f_B = Eigen::Vector3d(0, 0, std::nan(""));
  est.update(in, 0.001);
  EXPECT_TRUE(est.estimate().diverged);
}

// Held at rest with no foot down for 60 ms, so that the velocity's variance has grown; then
// one foot counts as down with its leg at `leg_velocity` relative to the base (base axes), for
// `ticks` ticks, with the IMU reading `accel_error` more than the truth throughout. Returns the
// base velocity estimate at the end (the truth is zero throughout).
Eigen::Vector3d afterOneFootDown(const Eigen::Vector3d& leg_velocity, int ticks, double accel_error = 0.0) {
  const model::Model& m = robot().model;
  StateEstimator est(robot());
  EstimatorInput in;
  in.q_j = robot().config.nominal_joints;
  in.qd_j = Eigen::VectorXd::Zero(12);
  in.f_B = -m.gravity_W + Eigen::Vector3d(0, 0, accel_error);
  in.contact = {true, true, true, true};
  est.reset(in, Eigen::Vector3d(0, 0, 0.5));
  const double dt = 0.001;
  in.contact = {false, false, false, false};
  for (int k = 0; k < 60; ++k) est.update(in, dt);
  // The leg's joint rates that move its foot at leg_velocity: J_leg q̇ = v, with the leg's
  // Jacobian the contact detector forms (world axes; the base is level).
  model::Data d(m);
  model::forwardKinematics(m, d, robot().nominalConfiguration());
  LegContacts legs;
  ContactDetector(robot(), 0.0).update(d, Eigen::VectorXd::Zero(m.nj), legs);
  const Eigen::Vector3d qd_leg = legs.J_leg[0].lu().solve(leg_velocity);
  const model::Leg& leg = robot().config.legs[0];
  for (int i = 0; i < 3; ++i) in.qd_j[leg.joints[i]] = qd_leg[i];
  in.contact[0] = true;
  for (int k = 0; k < ticks; ++k) est.update(in, dt);
  in.contact[0] = false;
  in.qd_j.setZero();
  for (int k = 0; k < 10; ++k) est.update(in, dt);
  return est.estimate().v_WB;
}

TEST(StateEstimator, AFootThatGrazesTheGroundDoesNotThrowTheEstimate) {
  // A leg extending at 2.5 m/s while its foot touches for a tick reads the base rising at
  // 2.5 m/s: the m9 off a 12 cm step took that in (its normalized innovation was under the
  // gate) and was thrown up by 2 m/s. A foot just down passes a tighter gate until it settles.
  const Eigen::Vector3d extending(0, 0, -2.5);
  for (int ticks : {1, 2, 5}) {
    const Eigen::Vector3d v = afterOneFootDown(extending, ticks);
    EXPECT_LT(v.norm(), 0.02) << ticks << " ticks down";
    std::printf("%d ticks down at 2.5 m/s: base velocity read %.3f m/s\n", ticks, v.norm());
  }
  // Nor one whose leg has slowed to 0.7 m/s (as the m9's had, 5 ticks on): that is inside the
  // stance gate, and outside the landing one.
  const Eigen::Vector3d slowed = afterOneFootDown(Eigen::Vector3d(0, 0, -0.7), 5);
  EXPECT_LT(slowed.norm(), 0.02);
  std::printf("5 ticks down at 0.7 m/s: base velocity read %.3f m/s\n", slowed.norm());
  // A foot that stays down and still does correct the velocity: with the IMU reading 2 m/s²
  // high, the 70 ms without feet drift it by 0.14 m/s; 100 ms on one foot take most of it out.
  const double drifted = afterOneFootDown(Eigen::Vector3d::Zero(), 0, 2.0).z();
  const double corrected = afterOneFootDown(Eigen::Vector3d::Zero(), 100, 2.0).z();
  EXPECT_GT(drifted, 0.1);
  EXPECT_LT(std::abs(corrected), 0.3 * drifted);
  std::printf("IMU 2 m/s² high: %.3f m/s without feet, %.3f m/s after 100 ms on one\n", drifted, corrected);
}

// The filter's products written out as sums (filter::) against the dense F and H they stand for.
TEST(StateEstimator, TheFiltersProductsAreTheDenseOnes) {
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using ObsMatrix = Eigen::Matrix<double, kMeasurements, kStates>;
  const double dt = 0.0025;
  StateMatrix F = StateMatrix::Identity();
  F.block<3, 3>(0, 3).diagonal().setConstant(dt);
  ObsMatrix H = ObsMatrix::Zero();
  for (int f = 0; f < model::kLegs; ++f) {
    H.block<3, 3>(3 * f, 0) = -Eigen::Matrix3d::Identity();
    H.block<3, 3>(3 * f, 6 + 3 * f) = Eigen::Matrix3d::Identity();
    H.block<3, 3>(3 * model::kLegs + 3 * f, 3) = Eigen::Matrix3d::Identity();
  }
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  auto random = [&](auto m) {
    for (int i = 0; i < m.rows(); ++i) {
      for (int j = 0; j < m.cols(); ++j) m(i, j) = n(rng);
    }
    return m;
  };
  for (int trial = 0; trial < 10; ++trial) {
    const StateMatrix A = random(StateMatrix());
    const StateMatrix P0 = A * A.transpose();
    StateMatrix P = P0;
    filter::propagate(P, dt);
    EXPECT_LT((P - F * P0 * F.transpose()).norm(), 1e-12 * P0.norm());

    ObsMatrix HP;
    filter::observe(P0, HP);
    EXPECT_LT((HP - H * P0).norm(), 1e-12 * P0.norm());
    Eigen::Matrix<double, kMeasurements, kMeasurements> S;
    filter::observeTransposed(HP, S);
    EXPECT_LT((S - H * P0 * H.transpose()).norm(), 1e-12 * P0.norm());

    const Eigen::Matrix<double, kStates, kMeasurements> K = random(Eigen::Matrix<double, kStates, kMeasurements>());
    StateMatrix KH;
    filter::timesObservation(K, KH);
    EXPECT_LT((KH - K * H).norm(), 1e-12 * K.norm());
  }
}

TEST(StateEstimator, AnUpdateAllocatesNothing) {
  if (!test::allocationCountingAvailable()) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  StateEstimator est(robot());
  EstimatorInput in;
  in.q_j = robot().config.nominal_joints;
  in.qd_j = Eigen::VectorXd::Zero(12);
  in.contact = {true, true, true, true};
  in.f_B = Eigen::Vector3d(0, 0, 9.81);
  est.reset(in, Eigen::Vector3d(0, 0, 0.5));
  test::AllocationScope scope;
  for (int k = 0; k < 100; ++k) {
    in.contact[k % 4] = k % 8 < 4;
    est.update(in, 0.001);
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace pronk::estimation
